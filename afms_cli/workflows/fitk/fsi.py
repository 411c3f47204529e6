"""Reading FSI results for `afms fitk`: CSV tables of cases and time series of the head (Sec 4.6-4.7).

Two forms, documented in the README:

- a **table**, one row per FSI case: a `case` label, parameter columns with their unit in the name
  (`L_um`, `Wy0_um`, `f_Hz`, `mu_Pa_s`, `E_MPa`, `lambda`), and either the measured `V_ave_um_s` or a
  `trajectory` column naming a time-series file (relative to the table);
- a **time series** of the head (or the driven end of a headless flagellum): `t_s, x_um, y_um`, from
  t = 0, times increasing.

Owns these two forms (FsiRow, FsiTable, read_fsi_table; Trajectory, read_trajectory) and the K-points
table of a regression (read_k_points). The CSV conventions they share with compare-exp's tables (a
column's unit is the longest suffix of its name found in UNIT_SUFFIXES, `#` comment lines, data rows
counted from 1, every problem one CaseError line naming the file, the row and the column) are those
of afms_cli.inputs.csv_tables. A column without a unit is a plain number, or a name (e.g. `head`: none or
cylinder) that the case checks.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from afms_cli.inputs.csv_tables import (
    checked_column_unit,
    csv_problem,
    is_numeric,
    read_number,
    read_rows,
    si_factor,
    unit_of_column,
)

#: Columns of a table that are not case parameters (the velocity in any speed suffix: V_ave_mm_s).
LABEL_COLUMN, VELOCITY_COLUMN, TRAJECTORY_COLUMN = "case", "V_ave_um_s", "trajectory"
#: The symbol of the velocity column, whatever its speed suffix.
VELOCITY_SYMBOL = "V_ave"
#: The columns of a time series (symbol and the dimension its unit must have).
SERIES_COLUMNS = (("t", "[time]"), ("x", "[length]"), ("y", "[length]"))


@dataclass(frozen=True)
class FsiRow:
    """One FSI case of a table.

    Attributes
    ----------
    case : str
    row : int
        Data row number (from 1).
    parameters : dict
        CSV column -> the cell as case text ('200 um', or a plain number).
    V_ave : float or None
        Measured terminal velocity, m/s (None when the row names a trajectory).
    trajectory : Path or None
    cells : dict
        The mapped columns' cells as written in the file.
    """

    case: str
    row: int
    parameters: dict
    V_ave: float | None = None
    trajectory: Path | None = None
    cells: dict = field(default_factory=dict)


@dataclass(frozen=True)
class FsiTable:
    """A validated FSI table: its rows, and which column feeds which case path.

    Attributes
    ----------
    path : Path
    rows : list of FsiRow
    columns : dict
        CSV column -> bar2d case path (fsi.columns).
    """

    path: Path
    rows: list[FsiRow]
    columns: dict = field(default_factory=dict)


def read_fsi_table(path: Path, columns: dict[str, str], ignore: list[str] = (), solved: str | None = None) -> FsiTable:
    """Read and check an FSI table.

    Parameters
    ----------
    path : Path
    columns : dict
        CSV column -> bar2d case path (e.g. {'L_um': 'flagellum.length'}).
    ignore : list of str
        Columns kept in the file for reference only.
    solved : str, optional
        The model that solves every row (fsi.model's `from`): the table then gives parameters only.

    Returns
    -------
    FsiTable
        Its rows in file order, each with its parameters as case text and its velocity (m/s) or series file.

    Raises
    ------
    CaseError
        A missing or unknown column, a unit that cannot be read, a cell that is not a finite number, a
        trajectory file that does not exist, a case label used twice.
    """
    header, body = read_rows(path)
    if LABEL_COLUMN not in header:
        raise csv_problem(path, None, LABEL_COLUMN, "missing (each row needs a case label)")
    both = sorted(set(columns) & set(ignore))
    if both:
        raise csv_problem(path, None, both[0], "is both mapped (fsi.columns) and ignored (fsi.ignore_columns)")
    velocities = [name for name in header if name not in columns and name not in ignore
                  and (name == VELOCITY_SYMBOL or checked_column_unit(path, name)[0] == VELOCITY_SYMBOL)]
    if len(velocities) > 1:
        raise csv_problem(path, None, velocities[1], f"a second velocity column beside {velocities[0]}: keep one, or "
                       "list the other in fsi.ignore_columns")
    velocity_column = velocities[0] if velocities else VELOCITY_COLUMN
    has_velocity, has_trajectory = velocity_column in header, TRAJECTORY_COLUMN in header
    if solved is not None and (has_velocity or has_trajectory):
        column = velocity_column if has_velocity else TRAJECTORY_COLUMN
        raise csv_problem(path, None, column, f"fsi.model solves every row with {solved}: the table gives the cases' "
                          "parameters only (remove this column, list it in fsi.ignore_columns, or drop fsi.model to fit to it)")
    if solved is None and not (has_velocity or has_trajectory):
        raise csv_problem(path, None, VELOCITY_COLUMN, f"missing (give the measured {VELOCITY_COLUMN} or a "
                       f"{TRAJECTORY_COLUMN} column naming time-series files)")
    for column in columns:
        if column not in header:
            raise csv_problem(path, None, column, f"missing (the fit file maps it to {columns[column]})")
    known = {LABEL_COLUMN, velocity_column, TRAJECTORY_COLUMN, *columns, *ignore}
    for column in header:
        if column not in known:
            raise csv_problem(path, None, column, "not mapped to a case parameter: add it to fsi.columns "
                           "(column: case.path) or to fsi.ignore_columns")
    units = {column: unit_of_column(path, column, None) for column in columns}
    if has_velocity:
        unit_of_column(path, velocity_column, "[length] / [time]")
    rows, labels = [], set()
    for number, cells in enumerate(body, start=1):
        cell = dict(zip(header, cells))
        label = cell[LABEL_COLUMN]
        if not label:
            raise csv_problem(path, number, LABEL_COLUMN, "empty case label")
        if label in labels:
            raise csv_problem(path, number, LABEL_COLUMN, f"case {label!r} appears twice")
        labels.add(label)
        parameters = {}
        for column in columns:
            if units[column] is None and not is_numeric(cell[column]):  # a name (head: cylinder), checked by the case
                if not cell[column]:
                    raise csv_problem(path, number, column, "empty cell")
                parameters[column] = cell[column]
                continue
            value = read_number(path, number, column, cell[column])
            parameters[column] = f"{value!r} {units[column]}" if units[column] else f"{value!r}"
        V_ave, trajectory = None, None
        if has_velocity and cell[velocity_column]:
            V_ave = read_number(path, number, velocity_column, cell[velocity_column]) * si_factor(velocity_column)
            if not V_ave > 0:
                raise csv_problem(path, number, velocity_column, "must be > 0 (K is fitted to a speed)")
        if has_trajectory and cell[TRAJECTORY_COLUMN]:
            trajectory = Path(cell[TRAJECTORY_COLUMN])
            trajectory = trajectory if trajectory.is_absolute() else path.parent / trajectory
            if not trajectory.is_file():
                problem = "is not a file" if trajectory.exists() else "no such file"
                raise csv_problem(path, number, TRAJECTORY_COLUMN, f"{problem}: {trajectory}")
        if solved is None and (V_ave is None) == (trajectory is None):
            raise csv_problem(path, number, velocity_column, f"give exactly one of {velocity_column} and "
                           f"{TRAJECTORY_COLUMN} in each row")
        rows.append(FsiRow(label, number, parameters, V_ave, trajectory, {column: cell[column] for column in columns}))
    return FsiTable(path, rows, dict(columns))


@dataclass(frozen=True)
class Trajectory:
    """A head time series in SI.

    Attributes
    ----------
    path : Path
    t : ndarray, shape (n,), s
        From 0, increasing.
    r : ndarray, shape (n, 2), m
        The head's (x, y).
    """

    path: Path
    t: np.ndarray
    r: np.ndarray


def read_trajectory(path: Path) -> Trajectory:
    """Read and check a time series `t_s, x_um, y_um` (other time and length units allowed).

    Parameters
    ----------
    path : Path
        The series file.

    Returns
    -------
    Trajectory
        t (s) and the head position r (m), in SI.

    Raises
    ------
    CaseError
        A missing column, a unit of the wrong dimension, a cell that is not a finite number, times that
        do not increase, a series that does not start at t = 0 or has fewer than 2 rows.
    """
    header, body = read_rows(path)
    symbols: dict[str, str] = {}
    for name in header:
        symbol = checked_column_unit(path, name)[0]
        if symbol in symbols and symbol in dict(SERIES_COLUMNS):
            raise csv_problem(path, None, name, f"a second '{symbol}' column beside {symbols[symbol]}")
        symbols[symbol] = name
    chosen, scales = [], []
    for symbol, dimension in SERIES_COLUMNS:
        if symbol not in symbols:
            raise csv_problem(path, None, f"{symbol}_{'s' if symbol == 't' else 'um'}", "missing (a time series has "
                           "columns t_s, x_um, y_um)")
        column = symbols[symbol]
        unit_of_column(path, column, dimension)
        chosen.append(header.index(column))
        scales.append(si_factor(column))
    data = np.empty((len(body), 3))
    for number, cells in enumerate(body, start=1):
        for k, index in enumerate(chosen):
            data[number - 1, k] = read_number(path, number, header[index], cells[index]) * scales[k]
    if data.shape[0] < 2:
        raise csv_problem(path, None, None, "needs at least two rows")
    steps = np.diff(data[:, 0])
    if np.any(steps <= 0):
        bad = int(np.argmax(steps <= 0)) + 2
        raise csv_problem(path, bad, header[chosen[0]], "times must increase from row to row")
    if abs(data[0, 0]) > 1e-9 * max(abs(data[-1, 0]), 1e-300):
        raise csv_problem(path, 1, header[chosen[0]], "the series must start at t = 0 (the swimmer at rest)")
    return Trajectory(path, data[:, 0], data[:, 1:])


def read_k_points(path: Path) -> tuple[list[str], dict[str, np.ndarray], list[str]]:
    """A table of K values for a regression: columns `set` (optional), a regressor column and `K`.

    Parameters
    ----------
    path : Path
        The K-points CSV file.

    Returns
    -------
    header : list of str
    columns : dict of column -> ndarray (numeric columns)
    sets : list of str, one per row ('' without a set column)

    Raises
    ------
    CaseError
        No K column, or a cell of a numeric column that is not a finite number.
    """
    header, body = read_rows(path)
    if "K" not in header:
        raise csv_problem(path, None, "K", "missing (a K-points table has a K column and a regressor column)")
    numeric = [name for name in header if name != "set"]
    columns = {name: np.array([read_number(path, number, name, cells[header.index(name)])
                               for number, cells in enumerate(body, start=1)]) for name in numeric}
    sets = [cells[header.index("set")] for cells in body] if "set" in header else [""] * len(body)
    return header, columns, sets
