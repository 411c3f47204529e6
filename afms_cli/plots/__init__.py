"""Plots of finished runs. They read a run folder's Parquet tables and summary.json and never solve."""
