"""Whether a sweep's chunks go through the solver's block route, and its plan: chosen once, on a seeded probe.

A solver with a block route (the registry's `plan_block` and `solve_block`: beam1d's uniform closed form)
looks at a seeded sample of PROBE_POINTS points of the sweep plus the corners of its axes and returns a
plan (e.g. the modes to keep) valid for every point, or None when the sweep does not suit it; then, or
when the sweep asks for `route: point`, the points are solved one case at a time.
"""

from __future__ import annotations

from afms_cli.workflows.sweep.chunks import point_indices

#: Probe points the block planner sees (seeded sample; plus the corners of the axes).
PROBE_POINTS = 2048
PROBE_SEED = 20261214


def block_plan(entry, sweep, progress):
    """The solver's block plan for this sweep, or None (then points go one at a time).

    Parameters
    ----------
    entry : ModelCommand
        The base command's registry entry.
    sweep : Sweep
    progress : callable
        Told the plan chosen, or why the block route is not taken when the planner raises.

    Returns
    -------
    object or None
        The plan (its `describe()` gives the summary's 'route'); None when the solver has no block route, the
        sweep asks for the point route, an axis takes names, or the planner declines or raises.
    """
    if not getattr(entry, "solve_block", None) or sweep.route == "point":
        return None
    import itertools

    import numpy as np

    n = sweep.n_points
    rng = np.random.default_rng(PROBE_SEED)
    sample = np.sort(rng.choice(n, size=min(n, PROBE_POINTS), replace=False))
    if sweep.combine == "zip":
        corners = np.array(sorted({0, n - 1}))
    else:
        ends = [sorted({0, size - 1}) for size in sweep.shape]
        corners = np.array([np.ravel_multi_index(index, sweep.shape) for index in itertools.product(*ends)])
    probe_index = np.union1d(sample, corners)
    probe = {}
    for axis, index in zip(sweep.axes, point_indices(sweep, probe_index)):
        if not all(isinstance(value, (int, float)) for value in axis.values):
            return None
        probe[axis.parameter] = np.asarray(axis.values, dtype=float)[index]
    try:
        plan = entry.resolve("plan_block")(sweep.base, probe)
    except Exception as error:  # noqa: BLE001 - the point route still works; say why the block route does not
        progress(f"block route unavailable ({type(error).__name__}: {error}); solving one case at a time")
        return None
    if plan is not None:
        progress("block route: " + ", ".join(f"{k} = {v:.3g}" if isinstance(v, float) else f"{k} = {v}"
                                             for k, v in plan.route_report().items()))
    return plan
