"""Running a compare-exp file end to end: `afms compare-exp` (Sec 3.9, Chapter 5), the pipeline's two steps.

Owns load_input (workflows.compare_exp.load: the file, its CSVs and the models' cases; the WLF fit of
workflows.compare_exp.materials done while loading, so that a bad DMA table fails before any fitk file is
run; then the fitk files its models' K come from) and compute (the materials fit's result and tables, and
every model solve of the experiments, workflows.compare_exp.compare). The run folder (written atomically
by the pipeline) holds compare.yaml, predictions.parquet, curves.parquet, calibration.parquet,
calibration_points.parquet, and for a materials fit master_curve.parquet, dma_points.parquet,
shift_factors.parquet, material_at.parquet and master.yaml (a master-curve file that beam1d and bar2d
cases use as `material: {from: .../master.yaml}`), summary.json and the plots.
"""

from __future__ import annotations

from pathlib import Path

from afms_cli.errors import CaseError
from afms_cli.engine.pipeline import Outcome
from afms_cli.workflows.compare_exp.compare import compare_with_experiments
from afms_cli.workflows.compare_exp.load import LoadedCompare, load_compare
from afms_cli.workflows.compare_exp.materials import MASTER_FILE, fit_materials


def load_input(source: str | Path | dict, context) -> LoadedCompare:
    """The pipeline's load step: the file validated, the WLF fit done, and the fitk files its models' K come from
    run (or answered from the run store) in the context's store.

    Parameters
    ----------
    source : path or dict
        The compare-exp file, or its mapping.
    context : RunContext
        Its store (where the fitk files run), progress and `jobs` option are used.

    Returns
    -------
    LoadedCompare
        With its materials fit (`material`) done.

    Raises
    ------
    CaseError
        Bad file or CSV (nothing is written).
    """
    from afms_cli.workflows.compare_exp.case import KFit

    jobs = context.options.get("jobs", 2)
    runs_root = context.store.root
    loaded = load_compare(source, runs_root, context.progress, run_fits=False)
    material = None
    if loaded.dma is not None:  # a few tens of ms: a bad DMA table fails before any fitk file is run
        try:
            material = fit_materials(loaded.spec.dma, loaded.dma)
        except CaseError as error:
            raise CaseError(error.problems, source=error.source or loaded.origin) from None
    if any(isinstance(model.K, KFit) for model in loaded.spec.models):
        context.store.require_writable("fitk")  # the fit files run (or are answered) first
        loaded = load_compare(source, runs_root, context.progress, jobs=jobs)
    loaded.material = material
    return loaded


def compute(loaded: LoadedCompare, context) -> Outcome:
    """The pipeline's compute step: the materials fit's tables and every model solve of the experiments.

    Parameters
    ----------
    loaded : LoadedCompare
    context : RunContext
        Its `jobs` option, progress and partial folder are used.

    Returns
    -------
    Outcome
        The result, tables and warnings of the materials fit and of the comparison, and master.yaml.

    Raises
    ------
    SolverError
        A failed fit or model solve, naming the row, the model and the solver's message (nothing is written).
    """
    result, tables, texts, warnings = {}, {}, {}, []
    material = loaded.material
    if material is not None:
        context.progress(material["message"])
        result.update(material["result"])
        tables.update(material["tables"])
        texts[MASTER_FILE] = material["master_text"]
        warnings += material["warnings"]
    if loaded.tasks:
        partial = context.partial()  # each model solve, kept until the run is committed
        comparison = compare_with_experiments(loaded, context.options["jobs"], context.progress, partial)
        result.update(comparison["result"])
        tables.update(comparison["tables"])
        warnings += comparison["warnings"]
    return Outcome(result=result, tables=tables, warnings=warnings, texts=texts)

