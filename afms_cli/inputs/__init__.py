"""Reading and expanding input files (YAML, references, scans and series); no solving."""
