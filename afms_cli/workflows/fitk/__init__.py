"""afms fitk: calibrating the CRFT factor K against FSI results (Sec 4.6-4.7).

The folder, one job a module (imports nothing here):

- case.py: the fit file's schema (FitFile and its sections);
- fsi.py: reading FSI tables, head time series and K-points tables (read_fsi_table, read_trajectory,
  read_k_points; the CSV conventions are those of afms_cli.inputs.csv_tables);
- load.py: a fit file with everything it refers to, one bar2d case per FSI row (load_fit -> LoadedFit);
- fit.py: the K search and regressions on validated cases (VelocityOfK, fit_K, fit_shared, direct_K,
  regress);
- rows.py: one row's fit, the task the workers run (fit_row);
- tables.py: the run folder's tables (fit_entry, run_tables);
- run.py: the pipeline's load_input and compute (every row, the shared K, the regressions);
- plot.py, describe.py: the run's plots (from its tables) and printed lines.
"""
