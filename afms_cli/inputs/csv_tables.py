"""Reading CSV tables whose column names carry their units (FSI results, DMA sweeps, experiments).

Owns the conventions every CSV afms reads shares, and nothing about what a table means (that stays with
the command reading it: afms_cli.workflows.fitk.fsi, afms_cli.workflows.compare_exp.experiments):

- cells are separated by commas; blank lines and lines starting with `#` are skipped; a UTF-8 byte-order
  mark is dropped; the first line is the header;
- a column's unit is the longest suffix of its name (after an underscore) found in UNIT_SUFFIXES:
  `mu_Pa_s` is mu in Pa*s, `L_um` a length in um; a column without one is a plain number, or a name that
  the reading command checks;
- data rows count from 1 (the header is not counted);
- every problem is one CaseError line naming the file (its `source`), the row and the column
  (`csv_problem`).
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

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
#: What a dimension (pint's dimensionality text) is called in a message.
DIMENSION_NAMES = {"[time]": "time", "[length]": "length", "[length] / [time]": "speed",
                   "[temperature]": "temperature", "1 / [time]": "frequency", "[mass] / [length] / [time] ** 2": "pressure",
                   "[mass] * [length] ** 2 / [time] ** 3 / [current]": "voltage"}
#: A suffix of each dimension, for the message of a column that has none.
EXAMPLE_SUFFIX = {"[time]": "s", "[length]": "um", "[length] / [time]": "um_s", "[temperature]": "C", "1 / [time]": "Hz",
                  "[mass] / [length] / [time] ** 2": "Pa", "[mass] * [length] ** 2 / [time] ** 3 / [current]": "V"}


def column_unit(name: str) -> tuple[str, str | None]:
    """(symbol, pint unit or None) of a column name: 'mu_Pa_s' -> ('mu', 'Pa*s'), 'lambda' -> ('lambda', None).

    Parameters
    ----------
    name : str
        A column name of a CSV header.

    Returns
    -------
    symbol : str
        The name without its unit suffix.
    unit : str or None
        The pint unit of the longest suffix found in UNIT_SUFFIXES; None without one.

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
    """`column_unit` of a column of the file `path`, its ValueError raised as that file's CaseError.

    Parameters
    ----------
    path : Path
        The CSV file (named by the error).
    column : str
        The column name.

    Returns
    -------
    tuple of (str, str or None)
        As `column_unit`.

    Raises
    ------
    CaseError
        A unit suffix that cannot be read, naming the file and the column.
    """
    try:
        return column_unit(column)
    except ValueError as error:
        raise csv_problem(path, None, column, str(error)) from None


def csv_problem(path: Path, row: int | None, column: str | None, message: str) -> CaseError:
    """The CaseError of one problem of a CSV file: 'row 3, column f_Hz: message', the file as its source.

    Parameters
    ----------
    path : Path
        The file (the error's `source`).
    row : int or None
        Data row number, from 1 (None: a problem of the header or of the whole file).
    column : str or None
        The column (None or '': not one column's problem).
    message : str
        What is wrong.

    Returns
    -------
    CaseError
        To be raised by the caller.
    """
    where = ", ".join(part for part in (f"row {row}" if row is not None else "",
                                        f"column {column}" if column else "") if part)
    return CaseError(f"{where}: {message}" if where else message, source=str(path))


def read_rows(path: Path) -> tuple[list[str], list[list[str]]]:
    """The header and data rows of a CSV file, each cell stripped of surrounding blanks.

    Parameters
    ----------
    path : Path
        The CSV file.

    Returns
    -------
    header : list of str
        Column names, each non-empty and distinct.
    body : list of list of str
        The data rows (at least one), each with as many cells as the header.

    Raises
    ------
    CaseError
        A file that cannot be read or is not UTF-8, an empty file, a header of one column holding ';' or a
        tab, an empty or repeated header cell, a row whose cell count differs from the header's, no data rows.
    """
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
    """A cell as a finite float (in the column's own unit).

    Parameters
    ----------
    path : Path
        The CSV file (named by an error).
    row : int
        Data row number, from 1.
    column : str
        The column name.
    text : str
        The cell.

    Returns
    -------
    float

    Raises
    ------
    CaseError
        A cell that is not a number (Python's digit separators '1_000' included) or is NaN or infinite.
    """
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
    """Whether a cell reads as a float, as in `read_number` (which then refuses NaN and infinities)."""
    try:
        if "_" in text:
            return False
        float(text)
    except ValueError:
        return False
    return True


def unit_of_column(path: Path, column: str, dimension: str | None) -> str | None:
    """The column's unit, checked against a dimension when one is needed.

    Parameters
    ----------
    path : Path
        The CSV file (named by an error).
    column : str
        The column name.
    dimension : str or None
        pint's dimensionality text the unit must have (a key of DIMENSION_NAMES); None: any unit, or none.

    Returns
    -------
    str or None
        The pint unit of the column's suffix (None only when `dimension` is None and there is no suffix).

    Raises
    ------
    CaseError
        A suffix that cannot be read; with `dimension`, no suffix or a unit of another dimension.
    """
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


def si_factor(column: str) -> float:
    """The factor from a column's unit to SI base units ('L_um' -> 1e-6, 'f_kHz' -> 1e3).

    Parameters
    ----------
    column : str
        A column name with a unit suffix (checked before, e.g. by `unit_of_column`).

    Returns
    -------
    float
    """
    from afms_cli.units import unit_registry

    _, unit = column_unit(column)
    return float(unit_registry().Quantity(1.0, unit).to_base_units().magnitude)
