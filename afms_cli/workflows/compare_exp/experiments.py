"""Reading DMA sweeps and swimmer experiments for `afms compare-exp` (Sec 3.9, Chapter 5).

Two CSV forms, documented in the README (the conventions of afms_cli.inputs.csv_tables, as for fitk's FSI
tables: the unit is the suffix of the column name, `#` lines are comments, data rows count from 1):

- a **DMA table**, one row per measurement of a frequency sweep: `T_C, f_Hz, E_storage_Pa, tan_delta`
  (any frequency or pressure suffix: `f_kHz`, `E_storage_MPa`; `E_loss_Pa` instead of `tan_delta` gives
  tan delta = E''/E');
- an **experiment table**, one row per measured swimmer state: `swimmer, f_Hz` and any of `Vpp_V` (drive
  voltage), `y0a_um` and `y0a_err_um` (head amplitude), `V_ave_um_s` and `V_ave_err_um_s` (terminal
  velocity), `V_fsi_um_s` (an FSI prediction for the row), `case` (a row label) and `note`. An empty cell
  is "not measured". A row needs a head amplitude or a voltage (with a calibration, Fig 5-13).

Owns DmaData and read_dma, ExperimentRow and read_experiments. Every problem is one line naming the file,
the row and the column (a CaseError).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from afms_cli.inputs.csv_tables import checked_column_unit, csv_problem, read_number, read_rows, si_factor, unit_of_column

#: DMA columns: symbol -> (dimension, meaning).
DMA_COLUMNS = {
    "T": ("[temperature]", "temperature"),
    "f": ("1 / [time]", "frequency"),
    "E_storage": ("[mass] / [length] / [time] ** 2", "storage modulus"),
    "E_loss": ("[mass] / [length] / [time] ** 2", "loss modulus"),
    "tan_delta": (None, "loss factor"),
}
#: Experiment columns: symbol -> (dimension or None for a plain number, 'text' for a label).
EXPERIMENT_COLUMNS = {
    "swimmer": "text", "case": "text", "note": "text",
    "f": "1 / [time]",
    "Vpp": "[mass] * [length] ** 2 / [time] ** 3 / [current]",
    "y0a": "[length]", "y0a_err": "[length]",
    "V_ave": "[length] / [time]", "V_ave_err": "[length] / [time]",
    "V_fsi": "[length] / [time]",
}
#: Experiment values that must be > 0 when given (the errors may be 0).
POSITIVE = ("f", "Vpp", "y0a", "V_ave")


@dataclass(frozen=True)
class DmaData:
    """A DMA table in SI.

    Attributes
    ----------
    path : Path
    temperature_C : ndarray, shape (n,), degC
    frequency_Hz : ndarray, shape (n,), Hz
    storage_modulus_Pa : ndarray, shape (n,), Pa
    tan_delta : ndarray, shape (n,)
        The loss factor (E''/E' when the table gives E_loss).
    """

    path: Path
    temperature_C: np.ndarray
    frequency_Hz: np.ndarray
    storage_modulus_Pa: np.ndarray
    tan_delta: np.ndarray


def _symbols(path: Path, header: list[str], known) -> dict[str, str]:
    symbols: dict[str, str] = {}
    for name in header:
        symbol, _ = checked_column_unit(path, name)
        if symbol not in known:
            raise csv_problem(path, None, name, f"not a column afms reads here (known: {', '.join(known)})")
        if symbol in symbols:
            raise csv_problem(path, None, name, f"a second '{symbol}' column beside {symbols[symbol]}")
        symbols[symbol] = name
    return symbols


def read_dma(path: Path) -> DmaData:
    """Read and check a DMA table (see the module docstring).

    Parameters
    ----------
    path : Path
        The DMA CSV file.

    Returns
    -------
    DmaData

    Raises
    ------
    CaseError
        A missing or unknown column, a unit of the wrong dimension, a cell that is not a finite number, a
        frequency, modulus or tan delta that is not > 0, fewer than two temperatures.
    """
    header, body = read_rows(path)
    symbols = _symbols(path, header, DMA_COLUMNS)
    for symbol in ("T", "f", "E_storage"):
        if symbol not in symbols:
            example = {"T": "T_C", "f": "f_Hz", "E_storage": "E_storage_Pa"}[symbol]
            raise csv_problem(path, None, example, "missing (a DMA table has columns T_C, f_Hz, E_storage_Pa, tan_delta)")
    if ("tan_delta" in symbols) == ("E_loss" in symbols):
        raise csv_problem(path, None, "tan_delta", "give exactly one of tan_delta and E_loss_Pa")
    loss_symbol = "tan_delta" if "tan_delta" in symbols else "E_loss"
    columns = {}
    for symbol in ("T", "f", "E_storage", loss_symbol):
        name = symbols[symbol]
        dimension = DMA_COLUMNS[symbol][0]
        unit = unit_of_column(path, name, dimension) if dimension else checked_column_unit(path, name)[1]
        if symbol == "tan_delta" and unit is not None:
            raise csv_problem(path, None, name, "tan delta is a plain number (no unit suffix)")
        if symbol == "T" and unit != "degC":
            raise csv_problem(path, None, name, "temperatures are read in degrees Celsius: name the column T_C")
        scale = 1.0 if symbol in ("T", "tan_delta") else si_factor(name)
        index = header.index(name)
        values = np.array([read_number(path, row, name, cells[index]) for row, cells in enumerate(body, start=1)]) * scale
        if symbol != "T":
            bad = np.flatnonzero(~(values > 0))
            if bad.size:
                what = DMA_COLUMNS[symbol][1]
                raise csv_problem(path, int(bad[0]) + 1, name, f"the {what} must be > 0, got {body[bad[0]][index]}")
        columns[symbol] = values
    tan_delta = columns[loss_symbol] if loss_symbol == "tan_delta" else columns["E_loss"] / columns["E_storage"]
    from afms_cli.workflows.compare_exp.wlf import MIN_SWEEP_FREQUENCIES, MIN_TEMPERATURES

    first_row: dict[tuple[float, float], int] = {}
    for row, point in enumerate(zip(columns["T"], columns["f"]), start=1):
        if point in first_row:
            raise csv_problem(path, row, symbols["f"], f"repeats row {first_row[point]}'s measurement at "
                              f"{symbols['T']} = {body[row - 1][header.index(symbols['T'])].strip()}, "
                              f"{symbols['f']} = {body[row - 1][header.index(symbols['f'])].strip()} (a repeated "
                              "point counts twice in the fit): remove it, or average repeated measurements into one row")
        first_row[point] = row
    if np.unique(columns["T"]).size < MIN_TEMPERATURES:
        raise csv_problem(path, None, symbols["T"], f"needs at least {MIN_TEMPERATURES} temperatures (two fix only one "
                          "shift difference, not both WLF constants of Eq 5.3)")
    for temperature in np.unique(columns["T"]):
        count = np.unique(columns["f"][columns["T"] == temperature]).size
        if count < MIN_SWEEP_FREQUENCIES:
            raise csv_problem(path, None, symbols["f"], f"the sweep at {temperature:g} degC has {count} distinct "
                              f"frequenc{'y' if count == 1 else 'ies'}; the shift between sweeps (Eq 5.3) needs at least "
                              f"{MIN_SWEEP_FREQUENCIES} per temperature (with two, a curve fits them at any shift)")
    return DmaData(path, columns["T"], columns["f"], columns["E_storage"], tan_delta)


@dataclass(frozen=True)
class ExperimentRow:
    """One measured swimmer state, SI units (None where not measured).

    Attributes
    ----------
    label : str
        The row's `case` cell, else '<swimmer>-<row>'.
    row : int
        Data row number (from 1).
    swimmer : str
    frequency : float, Hz
    voltage : float or None, V
        Vpp, the drive voltage.
    y0a, y0a_err : float or None, m
        Head amplitude and its uncertainty.
    V_ave, V_ave_err : float or None, m/s
        Terminal velocity and its uncertainty.
    V_fsi : float or None, m/s
        An FSI prediction for the row.
    note : str
    """

    label: str
    row: int
    swimmer: str
    frequency: float
    voltage: float | None = None
    y0a: float | None = None
    y0a_err: float | None = None
    V_ave: float | None = None
    V_ave_err: float | None = None
    V_fsi: float | None = None
    note: str = ""


def read_experiments(path: Path, needs_velocity: bool = False) -> list[ExperimentRow]:
    """Read and check an experiment table (see the module docstring).

    Parameters
    ----------
    path : Path
        The experiment CSV file.
    needs_velocity : bool
        Require a measured V_ave in every row (a calibration table does not).

    Returns
    -------
    list of ExperimentRow
        In file order.

    Raises
    ------
    CaseError
        A missing or unknown column, a unit of the wrong dimension, a cell that is not a finite number, a
        frequency, voltage, amplitude or velocity that is not > 0, a negative uncertainty, a label used twice.
    """
    header, body = read_rows(path)
    symbols = _symbols(path, header, EXPERIMENT_COLUMNS)
    for symbol, example in (("swimmer", "swimmer"), ("f", "f_Hz")):
        if symbol not in symbols:
            raise csv_problem(path, None, example, "missing (an experiment table has swimmer, f_Hz and any of Vpp_V, "
                              "y0a_um, V_ave_um_s, ...)")
    if needs_velocity and "V_ave" not in symbols:
        raise csv_problem(path, None, "V_ave_um_s", "missing (the measured terminal velocity)")
    scales = {}
    for symbol, name in symbols.items():
        kind = EXPERIMENT_COLUMNS[symbol]
        if kind == "text":
            if checked_column_unit(path, name)[1] is not None:
                raise csv_problem(path, None, name, "a label column has no unit suffix")
            continue
        unit_of_column(path, name, kind)
        scales[symbol] = si_factor(name)
    rows, labels = [], set()
    for number, cells in enumerate(body, start=1):
        cell = {symbol: cells[header.index(name)] for symbol, name in symbols.items()}
        values: dict[str, float | None] = {}
        for symbol, scale in scales.items():
            text = cell[symbol]
            if text == "":
                if symbol == "f":
                    raise csv_problem(path, number, symbols[symbol], "empty cell (each row needs its frequency)")
                values[symbol] = None
                continue
            value = read_number(path, number, symbols[symbol], text) * scale
            if symbol in POSITIVE and not value > 0:
                raise csv_problem(path, number, symbols[symbol], f"must be > 0, got {text}")
            if symbol not in POSITIVE and value < 0:
                raise csv_problem(path, number, symbols[symbol], f"an uncertainty or velocity must be >= 0, got {text}")
            values[symbol] = value
        if not cell["swimmer"]:
            raise csv_problem(path, number, symbols["swimmer"], "empty cell (name the swimmer)")
        if needs_velocity and values.get("V_ave") is None:
            raise csv_problem(path, number, symbols["V_ave"], "empty cell (the measured terminal velocity)")
        label = cell.get("case") or f"{cell['swimmer']}-{number}"
        if label in labels:
            raise csv_problem(path, number, symbols.get("case", "swimmer"), f"the row label {label!r} appears twice")
        labels.add(label)
        for symbol, partner in (("y0a_err", "y0a"), ("V_ave_err", "V_ave")):
            if values.get(symbol) is not None and values.get(partner) is None:
                raise csv_problem(path, number, symbols[symbol], f"an uncertainty without its value ({symbols.get(partner, partner)})")
        rows.append(ExperimentRow(label=label, row=number, swimmer=cell["swimmer"], frequency=values["f"],
                                  voltage=values.get("Vpp"), y0a=values.get("y0a"), y0a_err=values.get("y0a_err"),
                                  V_ave=values.get("V_ave"), V_ave_err=values.get("V_ave_err"),
                                  V_fsi=values.get("V_fsi"), note=cell.get("note", "")))
    return rows

