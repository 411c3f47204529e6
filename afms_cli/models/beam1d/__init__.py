"""afms beam1d: the 1D beam swimmer (Chapter 3, Appendix A)."""
