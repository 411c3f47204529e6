"""Small, fast example runs of every command (each into a folder given), shared by the tests that need
real run folders: tests/engine/test_plot_labels.py (every plot labelled) and tests/engine/test_contract.py
(every registry entry validates, solves to finite numbers, plots and redraws).

CASES maps each command to {case name: a function running it into a folder}; together a command's cases
draw every plot its module can draw.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import yaml

from afms_cli import api
from tests.helpers import CONFIGS, INITIAL_SWIMMER, SEC39_SWIMMER, SEED

DMA_HEADER = "T_C,f_Hz,E_storage_Pa,tan_delta\n"


def synthetic_dma(rng, C1=10.0, C2=60.0, temperatures=(5, 10, 15, 20, 25)) -> str:
    """DMA rows from a cubic master curve (exact for the fit) shifted by Eq 5.3, with 1 % / 2 % noise."""
    lines = [DMA_HEADER.strip()]
    for T in temperatures:
        shift = -C1 * (T - 25.0) / (C2 + T - 25.0)
        for f in np.logspace(-1, 2, 13):
            x = (math.log10(f) + shift - 2.5) / 3.0
            E = 10 ** (7.5 + 0.5 * x + 0.1 * x**2 - 0.05 * x**3) * (1 + 0.01 * rng.standard_normal())
            tan = 10 ** (-0.8 + 0.2 * x - 0.15 * x**2) * (1 + 0.02 * rng.standard_normal())
            lines.append(f"{T},{f:.6g},{E:.6g},{tan:.6g}")
    return "\n".join(lines) + "\n"


def write(folder: Path, name: str, content) -> Path:
    """`content` (text, or a mapping as YAML) written as `folder/name`; its path."""
    path = folder / name
    path.write_text(content if isinstance(content, str) else yaml.safe_dump(content, sort_keys=False))
    return path


def head_band(tmp_path):
    return api.head({"fluid": {"viscosity": "0.01 Pa*s"}, "head": {"radius": "25 um"},
                     "actuation": {"band": {"start": "0.75 MHz", "stop": "3.75 MHz", "points": 31},
                                   "intensity": "0.125 W/cm^2", "head_motion": "droplet-phi90"},
                     "series": [{"label": "I = 0.125 W/cm^2", "set": {"actuation.intensity": "0.125 W/cm^2"}},
                                {"label": "I = 3 W/cm^2", "set": {"actuation.intensity": "3 W/cm^2"}}]},
                    runs_root=tmp_path)


def head_scan(tmp_path):
    """Fig 3-7's pressure scan, its two series at two frequencies."""
    return api.head({"fluid": {"viscosity": "0.01 Pa*s"}, "head": {"radius": "25 um"},
                     "actuation": {"frequency": "0.75 MHz", "pressure": "60 kPa", "head_motion": "droplet-phi90"},
                     "scan": {"parameter": "actuation.pressure",
                              "values": {"start": "60 kPa", "stop": "300 kPa", "num": 5}},
                     "series": [{"label": "f = 0.75 MHz", "set": {"actuation.frequency": "0.75 MHz"}},
                                {"label": "f = 3.75 MHz", "set": {"actuation.frequency": "3.75 MHz"}}]},
                    runs_root=tmp_path)


def beam1d_one_frequency(tmp_path):
    case = copy.deepcopy(SEC39_SWIMMER)
    case["numerics"] = {"modes": 8, "transient": {"periods": 3, "samples_per_period": 16}}
    return api.beam1d(case, runs_root=tmp_path)


def beam1d_band(tmp_path):
    case = copy.deepcopy(INITIAL_SWIMMER)
    case["actuation"] = {**case["actuation"], "band": {"start": "1 MHz", "stop": "3 MHz", "points": 201}}
    del case["actuation"]["frequency"]
    case["series"] = [{"label": "E = 200 MPa", "set": {"material.youngs_modulus": "200 MPa"}},
                      {"label": "E = 150 MPa", "set": {"material.youngs_modulus": "150 MPa"}}]
    return api.beam1d(case, runs_root=tmp_path)


def beam1d_scan(tmp_path):
    case = copy.deepcopy(INITIAL_SWIMMER)
    case["scan"] = {"parameter": "flagellum.length", "values": {"start": "200 um", "stop": "300 um", "num": 5}}
    return api.beam1d(case, runs_root=tmp_path)


def beam1d_groups_scan(tmp_path):
    return api.beam1d({"groups": {"Sp": 5, "omega_ns": 298, "gamma": 0, "xi0a": 1e-4, "theta0a": 1e-4,
                                  "phi_h": "180 deg"}, "numerics": {"modes": 20},
                       "scan": {"parameter": "groups.omega_ns", "values": {"start": 290, "stop": 306, "num": 9}}},
                      runs_root=tmp_path)


SWEEP_GROUPS = {"Sp": 5, "omega_ns": 298, "gamma": 0.001, "xi0a": 1e-4, "theta0a": 1e-4, "phi_h": "180 deg"}


def sweep_reports(tmp_path):
    """Every report kind over a beam1d groups grid (the block route: a few ms per point)."""
    sweep = {"command": "beam1d", "base": {"groups": dict(SWEEP_GROUPS), "numerics": {"modes": 20}},
             "axes": [{"parameter": "Sp", "values": [float(v) for v in np.linspace(3, 8, 13)]},
                      {"parameter": "omega_ns", "values": [float(v) for v in np.linspace(290, 306, 9)]},
                      {"parameter": "gamma", "values": [0.001, 0.002, 0.004]}],
             "report": [{"kind": "contour", "x": "omega_ns", "y": "Sp", "value": "V_cs_1e6", "colour": "log"},
                        {"kind": "lines", "x": "omega_ns", "lines": "gamma", "value": "V_cs_1e6"},
                        {"kind": "maximum", "x": "gamma", "value": "V_cs_1e6", "fit": "power_law"},
                        {"kind": "band", "x": "omega_ns", "lines": "gamma", "value": "V_cs_1e6", "threshold": 0.1},
                        {"kind": "band", "x": "omega_ns", "lines": "Sp", "value": "V_cs_1e6", "threshold": 0.1}]}
    return api.sweep(sweep, runs_root=tmp_path, jobs=1)


def sweep_dimensional_defaults(tmp_path):
    """No report: the default line plots of a dimensional one-axis sweep (units on the axes)."""
    sweep = {"command": "beam1d", "base": copy.deepcopy(INITIAL_SWIMMER),
             "axes": [{"parameter": "flagellum.length", "values": ["200 um", "250 um", "300 um"]}]}
    return api.sweep(sweep, runs_root=tmp_path, jobs=1)


def sweep_dimensional_contour(tmp_path):
    sweep = {"command": "beam1d", "base": copy.deepcopy(INITIAL_SWIMMER),
             "axes": [{"parameter": "flagellum.length", "values": ["200 um", "250 um", "300 um"]},
                      {"parameter": "actuation.frequency", "values": ["1.8 MHz", "1.9 MHz", "2 MHz"]}]}
    return api.sweep(sweep, runs_root=tmp_path, jobs=1)


def sweep_optimisation(tmp_path):
    sweep = {"command": "beam1d", "base": {"groups": dict(SWEEP_GROUPS), "numerics": {"modes": 20}},
             "optimise": {"maximise": "V_cs", "seed": SEED, "generations": 3, "population": 4,
                          "parameters": [{"parameter": "Sp", "bounds": [2, 10]},
                                         {"parameter": "omega_ns", "bounds": [290, 310]}]}}
    return api.sweep(sweep, runs_root=tmp_path, jobs=1)


#: bar2d, coarse (tests/test_fitk.py's CHEAP swimmer: 8 bars, 6 periods).
BAR2D_CHEAP = {"fluid": {"viscosity": "0.1 Pa*s"}, "head": {"shape": "none"},
               "flagellum": {"length": "200 um", "section": "rectangular", "width": "12 um", "depth": "40 um",
                             "second_moment": "out_of_plane"},
               "material": {"youngs_modulus": "10 MPa", "viscosity": "10 Pa*s"},
               "drag": {"model": "crft", "K": 2.5},
               "actuation": {"frequency": "1000 Hz", "force_y": {"amplitude": "2.7 uN", "phase": "0 deg"}},
               "numerics": {"bars": 8, "periods": 6, "velocity_periods": 2}}


def bar2d_headless(tmp_path):
    return api.bar2d(copy.deepcopy(BAR2D_CHEAP), runs_root=tmp_path)


def bar2d_with_head_and_series(tmp_path):
    case = copy.deepcopy(BAR2D_CHEAP)
    case["head"] = {"shape": "sphere", "radius": "20 um"}
    case["series"] = [{"label": "K = 2.5", "set": {"drag.K": 2.5}}, {"label": "K = 4", "set": {"drag.K": 4.0}}]
    return api.bar2d(case, runs_root=tmp_path)


def bar2d_long_scan(tmp_path):
    """More scan points than speed.png draws lines: V_ave against the scanned length instead."""
    case = copy.deepcopy(BAR2D_CHEAP)
    case["numerics"] = {"bars": 4, "periods": 3, "velocity_periods": 1}
    case["scan"] = {"parameter": "flagellum.length", "values": {"start": "150 um", "stop": "250 um", "num": 12}}
    return api.bar2d(case, runs_root=tmp_path)


def bar2d_truth(case: dict):
    """The bar2d solution the synthetic "FSI" rows are made of (solved directly: no run folder, no plots)."""
    from afms_cli.models.bar2d.case import Bar2DCase
    from afms_cli.models.bar2d.solve import solve_point

    return solve_point(Bar2DCase.model_validate(copy.deepcopy(case)))


def fitk_scan_regression_series(tmp_path):
    """A per-case fit of a table row and a time-series row, a K scan, and a regression of K points."""
    import pandas as pd

    truth = bar2d_truth(BAR2D_CHEAP)
    series = pd.DataFrame({column: truth.tables["trajectory"][column] for column in ("t_s", "x_um", "y_um")})
    series.to_csv(tmp_path / "head.csv", index=False)
    V = truth.summary["V_ave_um_s"]
    write(tmp_path, "fsi.csv", f"case,V_ave_um_s,trajectory\ntable-form,{V!r},\nseries-form,,head.csv\n")
    write(tmp_path, "k.csv", "set,alpha,K\nw,0.05,2.9\nw,0.055,2.55\nw,0.06,2.2\nw,0.065,1.85\n")
    path = write(tmp_path, "fit.yaml", {
        "base": copy.deepcopy(BAR2D_CHEAP), "fsi": {"table": "fsi.csv"},
        "fit": {"K_start": 1.5, "v_rtol": 1e-3}, "scan": {"K": [1.0, 5.0], "points": 4},
        "k_points": "k.csv",
        "regression": [{"name": "w", "x": "alpha", "form": "linear", "points": "k_points", "set": "w",
                        "second_moment": "out_of_plane"}]})
    return api.fitk(path, runs_root=tmp_path / "runs", jobs=1)


def fitk_per_bar(tmp_path):
    base = copy.deepcopy(BAR2D_CHEAP)
    base["flagellum"]["taper"] = 0.5
    write(tmp_path, "fsi.csv", f"case,V_ave_um_s\ntapered,{bar2d_truth(base).summary['V_ave_um_s']!r}\n")
    path = write(tmp_path, "fit.yaml", {
        "base": base, "fsi": {"table": "fsi.csv"},
        "fit": {"mode": "per_bar", "K_start": 2.0, "v_rtol": 1e-3,
                "K_formula": {"from": str(CONFIGS / "k-formulas" / "table4-1.yaml"), "name": "fig4-10-RH20-Wz20"}}})
    return api.fitk(path, runs_root=tmp_path / "runs", jobs=1)


#: tests/test_steer.py's coarse Fig 4-3 swimmer.
def steer_swimmer() -> dict:
    swimmer = yaml.safe_load((CONFIGS / "fig4-3.yaml").read_text())
    swimmer.pop("title", None)
    swimmer["numerics"] = {"bars": 8, "rtol": 1e-5, "velocity_periods": 2}
    return swimmer


def steer_schedule_with_magnet(tmp_path):
    return api.steer({"swimmer": steer_swimmer(), "periods": 6, "magnet": {"moment": "2e-9 A*m^2"},
                      "schedule": [{"actuator": "acoustic_force", "periods": [0, 6], "value": "4 uN"},
                                   {"actuator": "acoustic_angle", "periods": [0, 6], "ramp": ["90 deg", "60 deg"]},
                                   {"actuator": "field_angle", "periods": [0, 6], "value": "90 deg"},
                                   {"actuator": "field_strength", "periods": [0, 6], "value": "1 mT"}],
                      "outputs": {"animation": True, "frames": 4}}, runs_root=tmp_path)


def steer_navigation(tmp_path):
    navigation = {"waypoints": [["-100 um", "0 um"]], "actuators": "acoustic+magnetic", "acoustic_force": "4 uN",
                  "field_strength": "10 mT", "arrival_radius": "30 um"}
    return api.steer({"swimmer": steer_swimmer(), "periods": 8, "magnet": {"moment": "2e-9 A*m^2"},
                      "navigation": navigation}, runs_root=tmp_path)


def compare_experiments(tmp_path):
    """tests/test_compare_exp.py::test_every_plot_is_drawn's experiments: calibration, curves, FSI column."""
    write(tmp_path, "rows.csv", "swimmer,f_Hz,Vpp_V,y0a_um,V_ave_um_s,V_fsi_um_s\n"
                                 "s,4600,100,10,150,160\ns,4600,200,16,400,\n")
    path = write(tmp_path, "compare.yaml", {
        "experiments": {"table": "rows.csv", "calibration": {}},
        "models": [{"name": "beam", "command": "beam1d", "case": copy.deepcopy(SEC39_SWIMMER)}],
        "curves": {"points": 3}})
    return api.compare_exp(path, runs_root=tmp_path / "runs", jobs=1)


def compare_materials(tmp_path):
    write(tmp_path, "dma.csv", synthetic_dma(np.random.default_rng(SEED)))
    path = write(tmp_path, "m.yaml", {"dma": {"table": "dma.csv", "degree": 3, "iet": {"modulus": "20 MPa"}}})
    return api.compare_exp(path, runs_root=tmp_path / "runs")


#: command -> {case name: a function running it into a folder}. Together a command's cases draw every
#: plot its module can draw (EXPECTED).
CASES = {
    "head": {"band with series": head_band, "pressure scan": head_scan},
    "beam1d": {"one frequency with transient": beam1d_one_frequency, "band with series": beam1d_band,
               "length scan": beam1d_scan, "groups scan": beam1d_groups_scan},
    "sweep": {"every report": sweep_reports, "dimensional defaults": sweep_dimensional_defaults,
              "dimensional contour": sweep_dimensional_contour, "optimisation": sweep_optimisation},
    "bar2d": {"headless": bar2d_headless, "head and series": bar2d_with_head_and_series,
              "long scan": bar2d_long_scan},
    "fitk": {"scan, regression, series": fitk_scan_regression_series, "per bar": fitk_per_bar},
    "steer": {"schedule with magnet and animation": steer_schedule_with_magnet, "navigation": steer_navigation},
    "compare-exp": {"experiments": compare_experiments, "materials": compare_materials},
}

