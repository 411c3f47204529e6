"""afms fitk: calibrating the CRFT factor K against FSI results (Sec 4.6-4.7)."""
