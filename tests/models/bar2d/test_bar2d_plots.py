"""bar2d plots: trajectory.png and speed.png from small fake run folders (no solver runs), and from the run
folder of a small real two-series run."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from afms_cli import api
from afms_cli.models.bar2d import plot as bar2d
from afms_cli.models.bar2d.plot import plot_run
from tests.helpers import CONFIGS

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"

BARS, BAR_UM, SAMPLES, INSTANTS = 4, 10.0, 16, 4


def _swim(periods: int, speed_um_per_period: float, radius: float, heave: float = 5.0, angle: float = 0.0):
    """Trajectory, centreline and per-period rows of a swimmer travelling along -x with a travelling wave."""
    period = np.arange(periods * SAMPLES + 1) / SAMPLES
    t_s = period / 1000.0  # f = 1 kHz
    direction = np.array([math.cos(angle), math.sin(angle)])
    x = -speed_um_per_period * period * direction[0]
    y = -speed_um_per_period * period * direction[1] + heave * np.sin(2 * np.pi * period)
    theta = angle + 0.3 * np.sin(2 * np.pi * period[:, None] - np.arange(BARS)[None, :])
    trajectory = {"t_s": t_s, "period": period, "x_um": x, "y_um": y}
    trajectory.update({f"theta_{i + 1}_rad": theta[:, i] for i in range(BARS)})
    columns = {"instant": [], "t_s": [], "node": [], "x_um": [], "y_um": []}
    start = len(period) - SAMPLES - 1
    for k in range(INSTANTS):
        row = start + k * SAMPLES // INSTANTS
        tangent = np.stack([np.cos(theta[row]), np.sin(theta[row])], axis=1)
        root = np.array([x[row], y[row]]) + radius * tangent[0]
        nodes = root + np.vstack([np.zeros((1, 2)), np.cumsum(BAR_UM * tangent, axis=0)])
        columns["instant"] += [k] * (BARS + 1)
        columns["t_s"] += [t_s[row]] * (BARS + 1)
        columns["node"] += list(range(BARS + 1))
        columns["x_um"] += list(nodes[:, 0])
        columns["y_um"] += list(nodes[:, 1])
    steps = np.full(periods, speed_um_per_period)
    steps[0] *= 1.5  # the start-up period
    per_period = {"period": np.arange(1, periods + 1), "V_um_s": steps * 1000.0, "dx_um": -steps,
                  "dy_um": np.zeros(periods), "heading_deg": np.full(periods, 180.0)}
    return {"trajectory": trajectory, "centreline": columns, "periods": per_period}


def _figures(speed: float, radius: float, periods: int = 6) -> dict:
    return {"V_ave_um_s": speed * 1000.0, "heading_deg": 180.0, "y0a_um": 5.0, "F_a_N": 1e-6, "periods": periods,
            "velocity_periods": 3, "settled": True, "bars": BARS, "head_radius_um": radius,
            "length_um": BARS * BAR_UM}


def _write(folder: Path, points: list[tuple[dict, dict]]) -> None:
    """Parquet tables of a run folder: each point's tables, with its labels as leading columns."""
    tables: dict[str, list] = {}
    for labels, point_tables in points:
        for name, columns in point_tables.items():
            frame = pd.DataFrame(columns)
            for i, (column, value) in enumerate(labels.items()):
                frame.insert(i, column, [value] * len(frame))
            tables.setdefault(name, []).append(frame)
    bars = pd.DataFrame({"bar": np.arange(1, BARS + 1), "width_um": np.full(BARS, 2.0),
                         "second_moment_m4": np.full(BARS, 1e-24), "c_par_Pa_s": np.full(BARS, 0.2),
                         "c_perp_Pa_s": np.full(BARS, 0.5)})
    tables["bars"] = [bars]
    for name, frames in tables.items():
        pd.concat(frames, ignore_index=True).to_parquet(folder / f"{name}.parquet", index=False)


def _multi_result(points: list[tuple[dict, dict]], scan_parameter=None, scan_unit=None, best: int = 0) -> dict:
    rows = [{"series": labels.get("series"), "scan_value": labels.get("scan_value"), **figures}
            for labels, figures in points]
    return {**points[best][1], "points": rows, "scan_parameter": scan_parameter, "scan_unit": scan_unit,
            "best_point": {"series": rows[best]["series"], "scan_value": rows[best]["scan_value"], "ranked_by": None}}


def _assert_pngs(folder: Path, names: list[str]) -> None:
    assert names == ["trajectory.png", "speed.png"]
    for name in names:
        data = (folder / name).read_bytes()
        assert data.startswith(PNG_SIGNATURE) and len(data) > 1000
    assert not list(folder.glob(".*"))  # no temporary file left behind


def test_single_point_headless(tmp_path):
    _write(tmp_path, [({}, _swim(6, 0.4, 0.0))])
    names = plot_run(tmp_path, {"command": "bar2d", "result": _figures(0.4, 0.0)})
    _assert_pngs(tmp_path, names)


def test_single_point_with_head_travelling_far(tmp_path):
    # 40 periods at 5 um per period: five body lengths, so a zoom panel on the last period is drawn
    _write(tmp_path, [({}, _swim(40, 5.0, 8.0, angle=0.4))])
    names = plot_run(tmp_path, {"command": "bar2d", "result": _figures(5.0, 8.0, periods=40)})
    _assert_pngs(tmp_path, names)


def test_two_series(tmp_path):
    points = [({"series": "stiff"}, _swim(6, 0.4, 5.0)), ({"series": "soft"}, _swim(6, 1.2, 5.0))]
    _write(tmp_path, points)
    result = _multi_result([({"series": "stiff"}, _figures(0.4, 5.0)), ({"series": "soft"}, _figures(1.2, 5.0))])
    names = plot_run(tmp_path, {"command": "bar2d", "result": result})
    _assert_pngs(tmp_path, names)


@pytest.mark.parametrize("count", [3, 12])
def test_scan_keeps_trajectory_of_one_point(tmp_path, count):
    # a scan of the flagellum length (m): trajectory and centreline only for the best (here the first) point
    values = [float(v) for v in np.linspace(100e-6, 300e-6, count)]
    speeds = [0.2 + 0.1 * i for i in range(count)]
    runs = [_swim(6, speed, 4.0) for speed in speeds]
    tables = [({"scan_value": value}, {"periods": run["periods"]}) for value, run in zip(values, runs)]
    tables[0] = ({"scan_value": values[0]}, runs[0])
    _write(tmp_path, tables)
    result = _multi_result([({"scan_value": v}, _figures(s, 4.0)) for v, s in zip(values, speeds)],
                           scan_parameter="flagellum.length", scan_unit="m")
    names = plot_run(tmp_path, {"command": "bar2d", "result": result})
    _assert_pngs(tmp_path, names)


def test_missing_tables_are_skipped(tmp_path):
    run = _swim(6, 0.4, 0.0)
    pd.DataFrame(run["periods"]).to_parquet(tmp_path / "periods.parquet", index=False)
    assert plot_run(tmp_path, {"command": "bar2d", "result": _figures(0.4, 0.0)}) == ["speed.png"]


def test_head_centre_from_trajectory_or_behind_the_root():
    run = _swim(6, 0.4, 8.0)
    trajectory, centreline = pd.DataFrame(run["trajectory"]), pd.DataFrame(run["centreline"])
    matched = bar2d._shapes(centreline, trajectory, 8.0)
    assert [round(shape["fraction"], 6) for shape in matched] == [0.0, 0.25, 0.5, 0.75]
    unmatched = bar2d._shapes(centreline.assign(t_s=centreline["t_s"] + 1e-5), trajectory, 8.0)
    assert [shape["fraction"] for shape in unmatched] == [0.0, 0.25, 0.5, 0.75]
    for first, second in zip(matched, unmatched):
        # the head centre is the trajectory point; the fallback puts it R_H behind node 0 along the first bar
        np.testing.assert_allclose(first["centre"], second["centre"], atol=1e-9)
    assert all(shape["centre"] is None for shape in bar2d._shapes(centreline, trajectory, 0.0))


def test_zoom_only_when_the_path_dwarfs_the_swimmer():
    swimmer = 40.0
    near = {("a", None): np.array([0.0, -5, 40, 5]), ("b", None): np.array([10.0, -5, 50, 5])}
    assert bar2d._zoom_boxes(np.array([-20.0, -20, 50, 20]), near, swimmer) == []
    assert len(bar2d._zoom_boxes(np.array([-500.0, -20, 50, 20]), near, swimmer)) == 1
    apart = {("a", None): np.array([0.0, -5, 40, 5]), ("b", None): np.array([-500.0, -5, -460, 5])}
    assert len(bar2d._zoom_boxes(np.array([-500.0, -20, 50, 20]), apart, swimmer)) == 2


def test_real_run_folder(tmp_path):
    """The Fig 4-2 case (two series: both second-moment conventions), coarse: 6 bars, 4 periods, its
    force given instead of solved for the target amplitude (about a second, most of it drawing)."""
    case = yaml.safe_load((CONFIGS / "fig4-2.yaml").read_text())
    case["actuation"].pop("target_y0a")
    case["numerics"] = {"bars": 6, "periods": 4, "velocity_periods": 2}
    run = api.bar2d(copy.deepcopy(case), runs_root=tmp_path)
    assert run.summary["plots"] == ["trajectory.png", "speed.png"]
    folder = run.run_dir
    for stale in folder.glob("*.png"):
        stale.unlink()
    _assert_pngs(folder, plot_run(folder, run.summary))
