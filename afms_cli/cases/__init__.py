"""Case files: pydantic models, quantities with units, loading and expansion of scans and series."""
