"""Solvers: run one validated case point of a model and return a PointResult (no I/O).

The table of which solver serves which subcommand is afms_cli.registry.
"""
