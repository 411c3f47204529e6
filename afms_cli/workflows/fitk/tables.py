"""The tables of a fitk run folder, built from the rows' answers and the regressions (never solving).

Owns fit_entry (one row's entry of the result's `fits`) and run_tables: fits, evaluations (every bar2d
solve), bars (mode per_bar), trajectories (rows with a time series), regression, regression_points and
regression_curves (each fitted formula over its range at REGRESSION_CURVE_POINTS points, for the plots).
"""

from __future__ import annotations

import math

from afms_cli.engine.tables import table_column

#: Points of each fitted formula's curve in regression_curves.parquet.
REGRESSION_CURVE_POINTS = 200


def fit_entry(answer: dict) -> dict:
    """One row's entry of the result's `fits`: its headline figures, regressors, direct-K and RFT velocities.

    Parameters
    ----------
    answer : dict
        A row's answer (workflows.fitk.rows.fit_row) with its `case` label set.

    Returns
    -------
    dict
        case, K, V_fsi_um_s, V_model_um_s, rel_error, solves, converged, bracket, second_moment, y0a_um,
        F_a_N, max_position_error(_all) where present, fsi_source ({'from': 'csv', 'table': ...}, or the
        reference model's report: from, settings, hydrodynamics, run, V_ave_um_s, F_a_N), drag, alpha, lambda,
        beta; with per_bar, direct_K and rft.
    """
    keys = ("case", "K", "V_fsi_um_s", "V_model_um_s", "rel_error", "solves", "converged", "bracket", "second_moment",
            "y0a_um", "F_a_N", "max_position_error", "max_position_error_all", "fsi_source")
    entry = {key: answer[key] for key in keys if key in answer}
    entry["drag"] = "crft"
    entry.update({name: value for name, value in answer["regressors"].items()})
    if "direct" in answer:
        direct = answer["direct"]
        entry["direct_K"] = {"V_model_um_s": direct["V_um_s"], "rel_error": direct["rel_error"],
                             "K_root": direct["K_bars"][0], "K_tip": direct["K_bars"][-1]}
        entry["rft"] = {"V_model_um_s": direct["V_rft_um_s"], "rel_error": direct["rft_rel_error"]}
    return entry


def run_tables(answers: list[dict], points: dict, regressions: list[dict]) -> dict:
    """The tables of a fit's run folder.

    Parameters
    ----------
    answers : list of dict
        The rows' answers (workflows.fitk.rows.fit_row), each with its `case` label.
    points : dict
        The regressions' points: columns name, x, K.
    regressions : list of dict
        The result's `regression` entries (name, x, form, scale, coefficients, uncertainty, r_squared,
        x_range, points).

    Returns
    -------
    dict
        Table name -> columns: fits, evaluations, bars and trajectories (when the rows have them), and
        regression_points, regression, regression_curves (when there are regressions).
    """
    import numpy as np

    tables: dict[str, dict] = {}
    if answers:
        rows = []
        for answer in answers:
            entry = fit_entry(answer)
            row = {key: value for key, value in entry.items() if not isinstance(value, (dict, list))}
            source = entry.get("fsi_source") or {}
            row["fsi_source"], row["fsi_run"] = source.get("from"), source.get("run")
            row["bracket_low"], row["bracket_high"] = (answer["bracket"] or [None, None])
            row["integrations"] = answer["integrations"]
            if "direct" in answer:
                row["V_direct_um_s"] = answer["direct"]["V_um_s"]
                row["rel_error_direct"] = answer["direct"]["rel_error"]
                row["V_rft_um_s"] = answer["direct"]["V_rft_um_s"]
                row["rel_error_rft"] = answer["direct"]["rft_rel_error"]
            rows.append(row)
        keys = list(dict.fromkeys(key for row in rows for key in row))
        tables["fits"] = {key: table_column([row.get(key) for row in rows]) for key in keys}
        evaluations: dict[str, list] = {"case": [], "K": [], "V_model_um_s": [], "V_fsi_um_s": [], "rel_error": [],
                                        "y0a_um": [], "F_a_N": [], "integrations": [], "stage": []}
        for answer in answers:
            for e in answer["evaluations"]:
                evaluations["case"].append(answer["case"])
                evaluations["K"].append(e["K"] if math.isfinite(e["K"]) else None)
                evaluations["V_model_um_s"].append(e["V"] * 1e6)
                evaluations["V_fsi_um_s"].append(answer["V_fsi_um_s"])
                evaluations["rel_error"].append(e["V"] * 1e6 / answer["V_fsi_um_s"] - 1.0)
                evaluations["y0a_um"].append(e["y0a"] * 1e6)
                evaluations["F_a_N"].append(e["F_a"])
                evaluations["integrations"].append(e["integrations"])
                evaluations["stage"].append(e["stage"])
        tables["evaluations"] = {key: table_column(values) for key, values in evaluations.items()}
        bars: dict[str, list] = {"case": [], "bar": [], "K_direct": [], "K_effective": []}
        for answer in answers:
            if "direct" in answer:
                for i, K in enumerate(answer["direct"]["K_bars"]):
                    bars["case"].append(answer["case"])
                    bars["bar"].append(i + 1)
                    bars["K_direct"].append(K)
                    bars["K_effective"].append(answer["K"])
        if bars["bar"]:
            tables["bars"] = {key: table_column(values) for key, values in bars.items()}
        trajectories = [answer for answer in answers if "trajectory" in answer]
        if trajectories:
            columns: dict[str, list] = {"case": []}
            for answer in trajectories:
                table = answer["trajectory"]
                columns["case"].extend([answer["case"]] * len(table["t_s"]))
                for key, values in table.items():
                    columns.setdefault(key, []).extend(np.asarray(values).tolist())
            tables["trajectories"] = {key: table_column(values) for key, values in columns.items()}
    if regressions:
        tables["regression_points"] = {key: table_column(values) for key, values in points.items()}
        coefficients: dict[str, list] = {"name": [], "x": [], "form": [], "scale": [], "coefficient": [], "value": [],
                                         "uncertainty": [], "r_squared": [], "points": []}
        for entry in regressions:
            for name, value in entry["coefficients"].items():
                row = {"name": entry["name"], "x": entry["x"], "form": entry["form"], "scale": entry["scale"],
                       "coefficient": name, "value": value, "uncertainty": entry["uncertainty"][name],
                       "r_squared": entry["r_squared"], "points": entry["points"]}
                for key, item in row.items():
                    coefficients[key].append(item)
        tables["regression"] = {key: table_column(values) for key, values in coefficients.items()}
        from afms_cli.physics.k_formulas import evaluate_form

        curves: dict[str, list] = {"name": [], "x": [], "K": []}
        for entry in regressions:  # the fitted formula over its range, for the plots (which never compute)
            x = np.linspace(*entry["x_range"], REGRESSION_CURVE_POINTS)
            curves["name"].extend([entry["name"]] * x.size)
            curves["x"].extend(x.tolist())
            curves["K"].extend(evaluate_form(entry["form"], x, *entry["coefficients"].values()).tolist())
        tables["regression_curves"] = {key: table_column(values) for key, values in curves.items()}
    return tables
