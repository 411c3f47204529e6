"""Pure physics kernels of afms: functions on numpy arrays, no I/O, no state.

Each module cites the thesis equations it implements (``../shared/spec/thesis.txt``).
Modules never import pandas, matplotlib, the run store or the case schemas.
"""
