"""afms bar2d: the 2D bar-joint swimmer with corrected RFT (Chapter 4)."""
