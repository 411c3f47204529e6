"""Shared machinery: the command registry, the one run pipeline, the run store, provenance, parallel execution."""
