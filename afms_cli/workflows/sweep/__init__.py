"""afms sweep: parameter sweeps, maps and design optimisation over any point model.

The folder (the registry names its public face; nothing is imported here, so importing the package is cheap):

- ``case.py``: the sweep file's schema as written (``SweepFile``: axes, ``Optimisation``, ``Report``) and as
  normalised (``Sweep``, ``SweepAxis``, ``SweepParameter``: what the run store hashes).
- ``load.py``: ``load_sweep``, a file read, validated against its base command's case and normalised.
- ``run.py``: the pipeline's ``load_input``, ``compute`` and ``present`` (the registry's): the lock, the
  partial folder, points stored before by a sweep with other reports.
- ``partial.py``: ``compute_points``, a sweep's axes in chunks, each stored as it finishes, resumed after a stop.
- ``block_plan.py``: ``block_plan``, whether the chunks go through the solver's block route (a seeded probe).
- ``chunks.py``: ``SweepPoints``; a chunk's values (``axis_columns``, ``point_overrides``), the worker tasks
  (``block_task``, ``point_task``) and its table (``chunk_table``, ``concat_chunks``, ``warning_messages``).
- ``optimise.py``: ``optimise`` and ``Evolution``, the seeded, resumable differential evolution.
- ``summary.py``: ``run_outcome``, the run folder's result, warnings and tables from the finished points.
- ``report.py``: the ``maximum`` and ``band`` reductions of the summary.
- ``plot.py``: ``plot_run`` (reads the run's tables); ``describe.py``: ``describe`` (the printed lines).

The chunks run on afms_cli.engine.parallel's executor (loky processes or a Dask cluster).
"""
