"""Commands that run many model solves from one file (sweep, fitk, steer, compare-exp)."""
