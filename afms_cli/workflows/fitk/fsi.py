"""Reading FSI results for `afms fitk`: CSV tables of cases and time series of the head (Sec 4.6-4.7).

Two forms, documented in the README:

- a **table**, one row per FSI case: a `case` label, parameter columns with their unit in the name
  (`L_um`, `Wy0_um`, `f_Hz`, `mu_Pa_s`, `E_MPa`, `lambda`), and either the measured `V_ave_um_s` or a
  `trajectory` column naming a time-series file (relative to the table);
- a **time series** of the head (or the driven end of a headless flagellum): `t_s, x_um, y_um`, from
  t = 0, times increasing.

A column's unit is the longest suffix of its name (after an underscore) found in UNIT_SUFFIXES; a
column without one is a plain number, or a name (e.g. `head`: none or cylinder) that the case checks. Every problem is one line naming the file, the row (data rows
count from 1) and the column, raised as a CaseError.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from afms_cli.errors import CaseError

#: Unit suffixes of column names and the pint units they stand for.
UNIT_SUFFIXES = {
    "nm": "nm", "um": "um", "mm": "mm", "m": "m",
    "s": "s", "ms": "ms", "us": "us",
    "Hz": "Hz", "kHz": "kHz", "MHz": "MHz",
    "Pa": "Pa", "kPa": "kPa", "MPa": "MPa", "GPa": "GPa",
    "Pa_s": "Pa*s", "mPa_s": "mPa*s",
    "kPa_s": "kPa*s", "nm_s": "nm/s", "um_s": "um/s", "mm_s": "mm/s", "m_s": "m/s",
    "N": "N", "mN": "mN", "uN": "uN", "nN": "nN",
    "N_m": "N*m", "uN_m": "uN*m", "nN_m": "nN*m",
    "kg_m3": "kg/m^3", "deg": "deg", "rad": "rad",
    "V": "V", "mV": "mV", "kV": "kV", "C": "degC",
}
#: Columns of a table that are not case parameters (the velocity in any speed suffix: V_ave_mm_s).
LABEL_COLUMN, VELOCITY_COLUMN, TRAJECTORY_COLUMN = "case", "V_ave_um_s", "trajectory"
VELOCITY_SYMBOL = "V_ave"
DIMENSION_NAMES = {"[time]": "time", "[length]": "length", "[length] / [time]": "speed",
                   "[temperature]": "temperature", "1 / [time]": "frequency", "[mass] / [length] / [time] ** 2": "pressure",
                   "[mass] * [length] ** 2 / [time] ** 3 / [current]": "voltage"}
EXAMPLE_SUFFIX = {"[time]": "s", "[length]": "um", "[length] / [time]": "um_s", "[temperature]": "C", "1 / [time]": "Hz",
                  "[mass] / [length] / [time] ** 2": "Pa", "[mass] * [length] ** 2 / [time] ** 3 / [current]": "V"}
#: The columns of a time series (symbol and the dimension its unit must have).
SERIES_COLUMNS = (("t", "[time]"), ("x", "[length]"), ("y", "[length]"))


def column_unit(name: str) -> tuple[str, str | None]:
    """(symbol, pint unit or None) of a column name: 'mu_Pa_s' -> ('mu', 'Pa*s'), 'lambda' -> ('lambda', None).

    Raises
    ------
    ValueError
        When the part before the matched suffix ends in a unit too ('mu_kPa_s' is not 'mu_kPa' in s):
        a compound unit afms does not know, which must not be read as a shorter one.
    """
    parts = name.split("_")
    for cut in range(1, len(parts)):  # the longest suffix first
        suffix = "_".join(parts[cut:])
        if suffix in UNIT_SUFFIXES:
            if parts[cut - 1] in UNIT_SUFFIXES:
                raise ValueError(f"cannot read the unit '{'_'.join(parts[cut - 1:])}' (known suffixes: "
                                 f"{', '.join(UNIT_SUFFIXES)})")
            return "_".join(parts[:cut]), UNIT_SUFFIXES[suffix]
    return name, None


def checked_column_unit(path: Path, column: str) -> tuple[str, str | None]:
    try:
        return column_unit(column)
    except ValueError as error:
        raise csv_problem(path, None, column, str(error)) from None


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
    """

    case: str
    row: int
    parameters: dict
    V_ave: float | None = None
    trajectory: Path | None = None


@dataclass(frozen=True)
class FsiTable:
    """A validated FSI table: its rows, and which column feeds which case path."""

    path: Path
    rows: list[FsiRow]
    columns: dict = field(default_factory=dict)


def csv_problem(path: Path, row: int | None, column: str | None, message: str) -> CaseError:
    where = ", ".join(part for part in (f"row {row}" if row is not None else "",
                                        f"column {column}" if column else "") if part)
    return CaseError(f"{where}: {message}" if where else message, source=str(path))


def read_rows(path: Path) -> tuple[list[str], list[list[str]]]:
    if path.exists() and not path.is_file():
        raise csv_problem(path, None, None, "is not a file")
    try:
        with open(path, newline="", encoding="utf-8-sig") as handle:  # a byte-order mark is dropped
            lines = [line for line in handle if line.strip() and not line.lstrip().startswith("#")]
    except OSError as error:
        raise csv_problem(path, None, None, f"cannot read the file ({error.strerror})") from None
    except UnicodeDecodeError as error:
        raise csv_problem(path, None, None, f"is not UTF-8 text (byte {error.start}): save the CSV as UTF-8") from None
    rows = list(csv.reader(lines, skipinitialspace=True))
    if not rows:
        raise csv_problem(path, None, None, "the file is empty (it needs a header line)")
    header = [name.strip() for name in rows[0]]
    if len(header) == 1 and (";" in header[0] or "\t" in header[0]):
        raise csv_problem(path, None, None, "the header has one column: cells must be separated by commas")
    for index, name in enumerate(header, start=1):
        if not name:
            raise csv_problem(path, None, None, f"header cell {index} is empty (a trailing comma?)")
    duplicates = sorted({name for name in header if header.count(name) > 1})
    if duplicates:
        raise csv_problem(path, None, duplicates[0], "appears twice in the header")
    body = []
    for number, cells in enumerate(rows[1:], start=1):
        if len(cells) != len(header):
            raise csv_problem(path, number, None, f"has {len(cells)} cells, the header {len(header)}")
        body.append([cell.strip() for cell in cells])
    if not body:
        raise csv_problem(path, None, None, "has a header but no rows")
    return header, body


def read_number(path: Path, row: int, column: str, text: str) -> float:
    try:
        if "_" in text:
            raise ValueError
        value = float(text)
    except ValueError:
        raise csv_problem(path, row, column, f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise csv_problem(path, row, column, f"{text!r}: NaN or infinite values cannot be fitted")
    return value


def is_numeric(text: str) -> bool:
    try:
        if "_" in text:
            return False
        float(text)
    except ValueError:
        return False
    return True


def unit_of_column(path: Path, column: str, dimension: str | None) -> str | None:
    """The column's unit, checked against a dimension when one is needed."""
    from afms_cli.units import unit_registry

    symbol, unit = checked_column_unit(path, column)
    if dimension is None:
        return unit
    if unit is None:
        raise csv_problem(path, None, column, f"no unit in the column name (write e.g. {symbol}_{EXAMPLE_SUFFIX[dimension]}; "
                       f"known suffixes: {', '.join(UNIT_SUFFIXES)})")
    registry = unit_registry()
    if str(registry.Quantity(1.0, unit).dimensionality) != dimension:
        raise csv_problem(path, None, column, f"its unit {unit} is not a {DIMENSION_NAMES[dimension]}")
    return unit


def read_table(path: Path, columns: dict[str, str], ignore: list[str] = ()) -> FsiTable:
    """Read and check an FSI table.

    Parameters
    ----------
    path : Path
    columns : dict
        CSV column -> bar2d case path (e.g. {'L_um': 'flagellum.length'}).
    ignore : list of str
        Columns kept in the file for reference only.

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
    if not (has_velocity or has_trajectory):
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
        if (V_ave is None) == (trajectory is None):
            raise csv_problem(path, number, velocity_column, f"give exactly one of {velocity_column} and "
                           f"{TRAJECTORY_COLUMN} in each row")
        rows.append(FsiRow(label, number, parameters, V_ave, trajectory))
    return FsiTable(path, rows, dict(columns))


def si_factor(column: str) -> float:
    from afms_cli.units import unit_registry

    _, unit = column_unit(column)
    return float(unit_registry().Quantity(1.0, unit).to_base_units().magnitude)


@dataclass(frozen=True)
class Trajectory:
    """A head time series in SI: t (s), r (m, shape (n, 2))."""

    path: Path
    t: np.ndarray
    r: np.ndarray


def read_trajectory(path: Path) -> Trajectory:
    """Read and check a time series `t_s, x_um, y_um` (other time and length units allowed).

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

    Returns
    -------
    header : list of str
    columns : dict of column -> ndarray (numeric columns)
    sets : list of str, one per row ('' without a set column)
    """
    header, body = read_rows(path)
    if "K" not in header:
        raise csv_problem(path, None, "K", "missing (a K-points table has a K column and a regressor column)")
    numeric = [name for name in header if name != "set"]
    columns = {name: np.array([read_number(path, number, name, cells[header.index(name)])
                               for number, cells in enumerate(body, start=1)]) for name in numeric}
    sets = [cells[header.index("set")] for cells in body] if "set" in header else [""] * len(body)
    return header, columns, sets
