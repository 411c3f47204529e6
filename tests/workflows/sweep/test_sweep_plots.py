"""Sweep plots: each report kind, the optimiser's history and the no-report defaults draw PNGs from a run folder."""

from __future__ import annotations

import itertools
import json

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
import yaml

from afms_cli.workflows.sweep.plot import plot_run

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _write_sweep(folder, columns: dict, units: dict, report: list | None = None, optimise: dict | None = None):
    """A fake sweep run folder: sweep.parquet (with afms.units) and case.yaml."""
    n = len(next(iter(columns.values())))
    columns = {"point": list(range(n)), **columns}
    columns.setdefault("error", [None] * n)
    columns.setdefault("warnings", [""] * n)
    arrays = {name: pa.array(values, type=pa.string() if name in ("error", "warnings") else None)
              for name, values in columns.items()}
    table = pa.table(arrays).replace_schema_metadata({"afms.units": json.dumps(units)})
    pq.write_table(table, folder / "sweep.parquet")
    case = {"command": "beam1d", "base": {"groups": {"Sp": 1}}}
    if optimise is not None:
        case["optimise"] = optimise
    if report is not None:
        case["report"] = report
    (folder / "case.yaml").write_text(yaml.safe_dump(case, sort_keys=False))


def _summary(axes: list[tuple[str, str | None, list]], reports: list | None = None, **extra) -> dict:
    return {"command": "sweep", "result": {
        "axes": [{"parameter": p, "unit": u, "values": len(v), "min": min(v), "max": max(v)} for p, u, v in axes],
        "reports": reports or [], **extra}}


def _assert_pngs(folder, names, expected):
    assert names == expected
    for name in names:
        data = (folder / name).read_bytes()
        assert data.startswith(PNG_SIGNATURE) and len(data) > 1000
    assert not list(folder.glob(".*"))  # no temporary file left behind


def _grid(**axes):
    """Columns of a full grid over the given axes (first varies slowest)."""
    names = list(axes)
    rows = list(itertools.product(*axes.values()))
    return {name: [float(row[i]) for row in rows] for i, name in enumerate(names)}


def test_log_contour_with_zero_and_failed_points(tmp_path):
    sp = [0.0, 5.0, 10.0, 15.0]
    omega = [0.0, 100.0, 200.0, 300.0, 400.0]
    columns = _grid(**{"groups.Sp": sp, "groups.omega_ns": omega})
    v = [s * w * 1e-3 for s, w in zip(columns["groups.Sp"], columns["groups.omega_ns"])]  # zero on two edges
    error = [None] * len(v)
    v[7], error[7] = None, "solver did not converge"
    columns.update({"V_cs_1e6": v, "error": error})
    report = [{"kind": "contour", "x": "groups.omega_ns", "y": "groups.Sp", "colour": "log"}]
    _write_sweep(tmp_path, columns, {"groups.Sp": None, "groups.omega_ns": None}, report)
    names = plot_run(tmp_path, _summary([("groups.Sp", None, sp), ("groups.omega_ns", None, omega)]))
    _assert_pngs(tmp_path, names, ["report-0-contour.png"])


def test_lines_one_per_value_with_units_and_log_axes(tmp_path):
    length = [100e-6, 200e-6, 300e-6]
    frequency = [1e6, 1.5e6, 2e6, 2.5e6]
    columns = _grid(**{"flagellum.length": length, "actuation.frequency": frequency})
    columns["v_um_s"] = [metres * f for metres, f in zip(columns["flagellum.length"], columns["actuation.frequency"])]
    report = [{"kind": "lines", "x": "actuation.frequency", "lines": "flagellum.length", "value": "v_um_s",
               "log_x": True, "log_y": True, "title": "speed against frequency"},
              {"kind": "lines", "x": "actuation.frequency", "value": "v_um_s"},  # one line: max over length
              {"kind": "lines", "x": "actuation.frequency", "value": "no_such_column"}]  # draws nothing
    _write_sweep(tmp_path, columns, {"flagellum.length": "m", "actuation.frequency": "Hz"}, report)
    summary = _summary([("flagellum.length", "m", length), ("actuation.frequency", "Hz", frequency)])
    _assert_pngs(tmp_path, plot_run(tmp_path, summary), ["report-0-lines.png", "report-1-lines.png"])


def _gamma_sweep():
    gamma = [0.5, 1.0, 2.0, 4.0, 8.0]
    sp = [2.0, 4.0]
    omega = [10.0, 20.0, 30.0]
    columns = _grid(**{"groups.gamma": gamma, "groups.Sp": sp, "groups.omega_ns": omega})
    columns["V_cs_1e6"] = [w / 30.0 / g * (1 + 0.01 * s) for g, s, w in
                           zip(columns["groups.gamma"], columns["groups.Sp"], columns["groups.omega_ns"])]
    return gamma, sp, omega, columns


def test_maximum_with_power_law_fit(tmp_path):
    gamma, sp, omega, columns = _gamma_sweep()
    report = [{"kind": "maximum", "x": "groups.gamma", "lines": "groups.Sp", "fit": "power_law"}]
    _write_sweep(tmp_path, columns, {"groups.gamma": None, "groups.Sp": None, "groups.omega_ns": None}, report)
    maxima = [{"groups.Sp": s, "groups.gamma": g, "V_cs_1e6": (1 + 0.01 * s) / g} for s in sp for g in gamma]
    reduction = {"report": 0, "kind": "maximum", "x": "groups.gamma", "value": "V_cs_1e6", "lines": "groups.Sp",
                 "maxima": maxima, "fit": {"slope": -1.0, "intercept": 0.013, "points": 10, "slope_stderr": 0.001},
                 "spread": [{"x": g, "spread": 0.02} for g in gamma]}
    summary = _summary([("groups.gamma", None, gamma), ("groups.Sp", None, sp), ("groups.omega_ns", None, omega)],
                       [reduction])
    _assert_pngs(tmp_path, plot_run(tmp_path, summary), ["report-0-maximum.png"])


def test_maximum_without_a_reduction_draws_nothing_band_draws_its_threshold(tmp_path):
    gamma, sp, omega, columns = _gamma_sweep()
    report = [{"kind": "maximum", "x": "groups.gamma", "fit": "power_law"},
              {"kind": "band", "x": "groups.omega_ns", "lines": "groups.Sp", "threshold": 0.5}]
    _write_sweep(tmp_path, columns, {"groups.gamma": None, "groups.Sp": None, "groups.omega_ns": None}, report)
    summary = _summary([("groups.gamma", None, gamma), ("groups.Sp", None, sp), ("groups.omega_ns", None, omega)])
    _assert_pngs(tmp_path, plot_run(tmp_path, summary), ["report-1-band.png"])


def test_band_shades_the_widest_band(tmp_path):
    frequency = list(np.linspace(1e6, 3e6, 21))
    line = [0.1, 0.2]
    columns = _grid(**{"groups.xi0a": line, "actuation.frequency": frequency})
    columns["v_um_s"] = [a * 1e3 * np.exp(-(((f - 2e6) / 4e5) ** 2))
                         for a, f in zip(columns["groups.xi0a"], columns["actuation.frequency"])]
    report = [{"kind": "band", "x": "actuation.frequency", "lines": "groups.xi0a", "value": "v_um_s",
               "threshold": 50.0}]
    _write_sweep(tmp_path, columns, {"groups.xi0a": None, "actuation.frequency": "Hz"}, report)
    bands = [{"line": 0.1, "low": 1.7e6, "high": 2.3e6, "width": 6e5},
             {"line": 0.2, "low": 1.6e6, "high": 2.4e6, "width": 8e5}]
    reduction = {"report": 0, "kind": "band", "x": "actuation.frequency", "value": "v_um_s", "threshold": 50.0,
                 "lines": "groups.xi0a", "bands": bands, "widest": bands[1]}
    summary = _summary([("groups.xi0a", None, line), ("actuation.frequency", "Hz", frequency)], [reduction])
    _assert_pngs(tmp_path, plot_run(tmp_path, summary), ["report-0-band.png"])


def test_optimisation_history(tmp_path):
    columns = {"material.youngs_modulus": [1e7, 5e7, 2e8, 8e8], "v_max_um_s": [10.0, 30.0, 55.0, 20.0]}
    optimise = {"maximise": "v_max_um_s", "parameters": [{"parameter": "material.youngs_modulus",
                                                          "bounds": [1e7, 1e9], "scale": "log"}]}
    _write_sweep(tmp_path, columns, {"material.youngs_modulus": "Pa"}, optimise=optimise)
    pq.write_table(pa.table({"generation": [0, 1, 2, 3], "best": [30.0, 55.0, 55.0, 56.0],
                             "mean": [12.0, 30.0, 44.0, 52.0]}), tmp_path / "history.parquet")
    summary = _summary([], optimum={"v_max_um_s": 56.0, "material.youngs_modulus": 2.1e8})
    _assert_pngs(tmp_path, plot_run(tmp_path, summary), ["optimisation-history.png"])


def test_default_lines_for_one_axis(tmp_path):
    length = [100e-6, 150e-6, 200e-6, 250e-6]
    columns = {"flagellum.length": length, "v_um_s": [1.0, 4.0, None, 2.0], "V_cs_1e6": [0.1, 0.4, None, 0.2],
               "error": [None, None, "failed", None]}
    _write_sweep(tmp_path, columns, {"flagellum.length": "m"})
    names = plot_run(tmp_path, _summary([("flagellum.length", "m", length)]))
    _assert_pngs(tmp_path, names, ["sweep-lines-v_um_s.png", "sweep-lines-V_cs_1e6.png"])


def test_default_contour_for_two_axes(tmp_path):
    sp = [1.0, 2.0, 3.0]
    omega = [10.0, 20.0, 30.0, 40.0]
    columns = _grid(**{"groups.Sp": sp, "groups.omega_ns": omega})
    columns["V_cs_1e6"] = [s + w for s, w in zip(columns["groups.Sp"], columns["groups.omega_ns"])]
    _write_sweep(tmp_path, columns, {"groups.Sp": None, "groups.omega_ns": None})
    names = plot_run(tmp_path, _summary([("groups.Sp", None, sp), ("groups.omega_ns", None, omega)]))
    _assert_pngs(tmp_path, names, ["sweep-contour-V_cs_1e6.png"])


@pytest.mark.parametrize("kind", ["lines", "contour"])
def test_a_preset_name_axis_is_drawn_as_categories(tmp_path, kind):
    motion = ["droplet-phi90", "droplet-phi180"]
    sp = [1.0, 2.0, 3.0]
    rows = list(itertools.product(motion, sp))
    columns = {"actuation.head_motion": [m for m, _ in rows], "groups.Sp": [s for _, s in rows],
               "V_cs_1e6": [s * (1 + i) for i, (_, s) in enumerate(rows)]}
    report = [{"kind": kind, "x": "groups.Sp", "y": "actuation.head_motion", "lines": "actuation.head_motion"}]
    if kind == "contour":
        del report[0]["lines"]
    _write_sweep(tmp_path, columns, {"actuation.head_motion": None, "groups.Sp": None}, report)
    names = plot_run(tmp_path, _summary([("actuation.head_motion", None, motion), ("groups.Sp", None, sp)]))
    _assert_pngs(tmp_path, names, [f"report-0-{kind}.png"])
