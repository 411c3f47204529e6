"""afms compare-exp: materials (DMA/WLF) and experiments against the models (Chapter 5).

The folder, one job a module (imports nothing here):

- case.py: the compare-exp file's schema (CompareExpFile and its sections);
- experiments.py: reading DMA tables and experiment tables (read_dma, read_experiments; the CSV
  conventions are those of afms_cli.inputs.csv_tables);
- wlf.py: the WLF master-curve fit (fit_master_curves, iet_factor);
- materials.py: the materials step of a run: the fit's result, tables and master.yaml (fit_materials);
- calibration.py: the pure regressions and figures (fit_calibration, deviations, swimmer_reynolds);
- predict.py: one model solve through the registry (case_model, validated_case, predict);
- load.py: a compare-exp file with its CSVs, models and every model case (load_compare -> LoadedCompare);
- compare.py: the solves in workers and the comparison's result and tables (compare_with_experiments);
- run.py: the pipeline's load_input and compute;
- plot.py, describe.py: the run's plots (from its tables) and printed lines.
"""
