"""Point models: a case gives one PointResult, and a sweep can vary it (head, beam1d, bar2d)."""
