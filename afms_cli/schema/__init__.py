"""Shared pydantic pieces of case files (sections, quantities with units, presets, master curves, K formulas); no file I/O."""
