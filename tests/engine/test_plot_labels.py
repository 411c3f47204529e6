"""Every plot of every command is labelled (issue #14): axis labels with units, a title, a legend where
several labelled series are drawn, labelled colour bars.

For each command of the registry that draws plots, small fast cases are run into tmp_path with the
command's plot function wrapped (_record_plots): while it draws, Figure.savefig records each figure
before saving it, and an exception is kept, so a plotting error fails the test instead of becoming the
run's progress warning. Every recorded figure is then checked (figure_problems). A command added to the
registry with a `plot` and no case here fails at once, naming what to add.

The unit check is a heuristic on the label's text (DIMENSIONAL_WORDS, UNIT_TOKENS): a label naming a
dimensional quantity must end its unit in brackets; a named group or a ratio ('X = x / L') is taken as
dimensionless; a result column's raw name ('v_um_s') is never a label. Twin axes and colour bars are
found through matplotlib's `_twinned_axes` and `_colorbar` attributes (matplotlib 3.x).
"""

from __future__ import annotations

import importlib
import re
from pathlib import Path

import numpy as np
import pytest

from afms_cli.engine.registry import COMMANDS
from tests.examples import CASES, head_scan

#: The commands that draw plots.
PLOTTING = sorted(name for name, entry in COMMANDS.items() if entry.plot)

#: Words naming a dimensional quantity: a label holding one must give its unit in brackets.
DIMENSIONAL_WORDS = ("velocity", "speed", "frequency", "amplitude", "length", "modulus", "pressure", "temperature",
                     "viscosity", "force", "voltage", "radius", "heave", "angle", "heading", "time", "position",
                     "distance", "width", "diameter", "density", "x", "y", "t", "f", "v", "vpp", "y0a", "a_acou")
#: A result column written as its name, unit suffix included ('v_um_s', 'y0a_m', 'F_a_N'): not a label.
RAW_COLUMN = re.compile(r"_(um_s|m_s|um|nm|m|hz|pa|n|s|deg|rad|1e6)$", re.IGNORECASE)
#: Tokens a bracketed unit may be made of (besides numbers and exponents such as 1e-6).
UNIT_TOKENS = {"nm", "um", "mm", "m", "s", "ms", "us", "hz", "khz", "mhz", "pa", "kpa", "mpa", "gpa", "n", "un", "mn",
               "nn", "deg", "rad", "v", "c", "%", "kg", "w", "cm", "t", "mt", "a", "periods", "j", "1"}


# ------------------------------------------------------------------------------------------ the checker


def _words(text: str) -> set[str]:
    return {word for word in re.split(r"[^a-z0-9_]+", text.lower().replace(".", " ")) if word}


def _unit_problem(label: str) -> str | None:
    """Why a label of a dimensional quantity lacks its unit (None when it is fine)."""
    bare = label.strip()
    if RAW_COLUMN.search(bare):
        return f"{bare!r} is a column name, not a label with its unit in brackets"
    brackets = re.findall(r"\(([^()]*)\)", bare)
    if brackets:
        tokens = [token for token in re.split(r"[\s/*^·]+", brackets[-1].lower()) if token]
        if all(token in UNIT_TOKENS or re.fullmatch(r"[-+]?\d+(\.\d+)?(e[-+]?\d+)?", token) for token in tokens):
            return None
    if " = " in bare or " / " in bare:  # a named group or a ratio ('X = x / L', 'beta = mu f / E'): dimensionless
        return None
    dimensional = sorted(_words(bare) & set(DIMENSIONAL_WORDS))
    if dimensional:
        return f"{bare!r} names a dimensional quantity ({', '.join(dimensional)}) without its unit in brackets"
    return None


def _has_data(ax) -> bool:
    return bool(ax.lines or ax.collections or ax.images or ax.patches or ax.containers)


def _twins(ax, axes) -> list:
    """The axes drawn over the same area as `ax` (twinx/twiny partners)."""
    return [other for other in axes if other is not ax and other in ax._twinned_axes.get_siblings(ax)]


def _titles(ax) -> list[str]:
    return [ax.get_title(loc) for loc in ("center", "left", "right") if ax.get_title(loc).strip()]


def _data_lines(ax) -> list:
    """The lines drawn in data coordinates with more than one point (not axhline/axvline references)."""
    return [line for line in ax.lines if line.get_transform() == ax.transData and np.size(line.get_xdata()) > 1]


def figure_problems(fig, name: str) -> list[str]:
    """Everything unlabelled in one figure, as readable sentences (empty when all is labelled)."""
    problems = []
    suptitle = fig._suptitle.get_text().strip() if fig._suptitle is not None else ""
    axes = [ax for ax in fig.axes if ax.get_visible()]
    any_legend = bool(fig.legends) or any(ax.get_legend() is not None for ax in axes)
    for index, ax in enumerate(axes):
        where = f"{name} axes {index}"
        colorbar = getattr(ax, "_colorbar", None)
        if colorbar is not None:
            label = colorbar.ax.get_ylabel() if colorbar.orientation == "vertical" else colorbar.ax.get_xlabel()
            if not label.strip():
                problems.append(f"{where}: colour bar without a label")
            elif (problem := _unit_problem(label)) is not None:
                problems.append(f"{where}: colour bar {problem}")
            continue
        if not _has_data(ax):
            continue
        twins = _twins(ax, axes)
        xlabel = ax.get_xlabel() or next((t.get_xlabel() for t in twins if t.get_xlabel()), "")
        ylabel = ax.get_ylabel() or next((t.get_ylabel() for t in twins if t.get_ylabel()), "")
        labels = ax.get_legend_handles_labels()[1]
        for axis, label in (("x", xlabel), ("y", ylabel)):
            if not label.strip():
                problems.append(f"{where}: no {axis} label")
            elif label in labels:  # a loop variable over the curves' labels overwrote the axis label
                problems.append(f"{where}: {axis} label {label!r} is a legend entry, not the axis quantity")
            elif (problem := _unit_problem(label)) is not None:
                problems.append(f"{where}: {axis} label {problem}")
        if not (_titles(ax) or any(_titles(t) for t in twins) or suptitle):
            problems.append(f"{where}: no title (on the axes or the figure)")
        legends = [ax.get_legend()] + [t.get_legend() for t in twins] + list(fig.legends)
        if len(labels) > 1 and not any(legend is not None for legend in legends):
            problems.append(f"{where}: {len(labels)} labelled series and no legend")
        if len(_data_lines(ax)) > 1 and not labels and not any_legend:
            problems.append(f"{where}: {len(_data_lines(ax))} lines drawn, none labelled, no legend")
    return problems


def test_the_checker_finds_what_is_missing():
    """The checker itself: each kind of omission is found, and a labelled figure passes."""
    from matplotlib.figure import Figure

    fig = Figure()
    ax = fig.subplots()
    ax.plot([0, 1], [0, 1], label="a")
    ax.plot([0, 1], [1, 0], label="b")
    ax.set_xlabel("frequency f")
    found = figure_problems(fig, "bad.png")
    assert any("no y label" in p for p in found)
    assert any("no title" in p for p in found)
    assert any("no legend" in p for p in found)
    assert any("without its unit" in p for p in found)
    ax.set(xlabel="frequency f (MHz)", ylabel="v_um_s")
    assert any("column name" in p for p in figure_problems(fig, "bad.png"))
    ax.set(ylabel="b")
    assert any("is a legend entry" in p for p in figure_problems(fig, "bad.png"))
    ax.set(ylabel="terminal velocity (um/s)", title="labelled")
    ax.legend()
    mesh = ax.pcolormesh(np.arange(3), np.arange(3), np.ones((2, 2)))
    fig.colorbar(mesh, ax=ax)
    assert figure_problems(fig, "bar.png") == ["bar.png axes 1: colour bar without a label"]
    fig.axes[1].set_ylabel("V_cs (1e-6)")
    assert figure_problems(fig, "good.png") == []
    for fine in ("x (um)", "X = x / L", "V_cs (1e-6)", "S_p", "K", "period", "lg a_T", "t (periods)",
                 "|V_CRFT / V_FSI - 1| (%)", "groups.omega_ns", "flagellum.length (um)", "angle from x (deg)"):
        assert _unit_problem(fine) is None, fine
    for bad in ("terminal velocity", "x", "amplitude (best point)", "y0a_um", "V_cs_1e6", "flagellum.length"):
        assert _unit_problem(bad) is not None, bad


#: Every file each command's cases must draw between them.
EXPECTED = {
    "head": {"amplitudes.png"},
    "beam1d": {"response.png", "efficiency.png", "scan.png", "profile.png", "transient.png"},
    "sweep": {"report-0-contour.png", "report-1-lines.png", "report-2-maximum.png", "report-3-band.png",
              "report-4-band.png", "sweep-lines-V_cs_1e6.png", "sweep-lines-v_um_s.png",
              "sweep-contour-v_um_s.png", "optimisation-history.png"},
    "bar2d": {"trajectory.png", "speed.png"},
    "fitk": {"k_scan.png", "k_regression.png", "k_per_bar.png", "trajectory_comparison.png"},
    "steer": {"heading.png", "path.png", "swimmer.gif"},
    "compare-exp": {"master_curves.png", "velocity.png", "deviation.png", "calibration.png"},
}


# ------------------------------------------------------------------------------------------ the test


def _file_name(target) -> str:
    """The file a savefig target becomes: plotting.save writes '.<name>.<random>' (engine.store.atomic_path) and
    renames it; a buffer is the first frame of steer's animation."""
    if isinstance(target, (str, Path)):
        name = Path(target).name
        match = re.fullmatch(r"\.(.+?\.png)\.[^.]+", name)
        return match.group(1) if match else name
    return "swimmer.gif"  # the animation's first frame, drawn into a buffer


def _pyplot_figures() -> int:
    """Figures open in pyplot's registry (0 when pyplot was never imported)."""
    import sys

    pyplot = sys.modules.get("matplotlib.pyplot")
    return len(pyplot.get_fignums()) if pyplot is not None else 0


def _figure_titles(fig) -> tuple[str, ...]:
    """The suptitle and every axes title of a figure: what tells one plot from another."""
    suptitle = fig._suptitle.get_text() if fig._suptitle is not None else ""
    return (suptitle, *(title for ax in fig.axes for title in _titles(ax)))


def _record_plots(command: str, patch) -> list[dict]:
    """Wrap the command's plot function so that each call records its figures as they are saved.

    The run itself then draws through the wrapper (runs.draw_plots looks the function up at each call),
    so nothing is drawn twice; an exception is recorded before draw_plots turns it into a warning.
    """
    from matplotlib.figure import Figure

    module_name, _, name = COMMANDS[command].plot.partition(":")
    module = importlib.import_module(module_name)
    plot, savefig = getattr(module, name), Figure.savefig
    calls: list[dict] = []

    def recorded(folder, summary):
        call = {"folder": Path(folder), "figures": {}, "names": None, "error": None}
        calls.append(call)

        def recording(fig, target, *args, **kwargs):
            call["figures"].setdefault(id(fig), (fig, _file_name(target)))
            return savefig(fig, target, *args, **kwargs)

        open_before = _pyplot_figures()
        Figure.savefig = recording
        try:
            call["names"] = plot(folder, summary)
        except Exception as error:  # re-raised; kept for the test's message
            call["error"] = error
            raise
        finally:
            Figure.savefig = savefig
            call["left_open"] = _pyplot_figures() - open_before
        return call["names"]

    patch.setattr(module, name, recorded)
    return calls


@pytest.mark.parametrize("command", PLOTTING)
def test_every_plot_is_labelled(command, tmp_path, monkeypatch):
    assert command in CASES, (f"{command} draws plots but tests/test_plot_labels.py has no case of it: "
                              f"add a small, fast one to CASES and its plot files to EXPECTED")
    drawn_names, problems = set(), []
    for label, run_case in CASES[command].items():
        folder = tmp_path / re.sub(r"\W+", "-", label)
        folder.mkdir()
        with monkeypatch.context() as patch:
            calls = _record_plots(command, patch)
            run = run_case(folder)
        key = run.run_dir.name  # the plots are drawn in the run's staging folder (store.staging), then renamed
        mine = [call for call in calls
                if call["folder"].name == key or call["folder"].name.startswith(f".staging-{key}-")]
        assert len(mine) == 1, f"{command} {label}: the run's plots were drawn {len(mine)} times"
        call = mine[0]
        assert call["error"] is None, f"{command} {label}: plotting failed: {call['error']!r}"
        assert call["names"] and call["names"] == run.summary["plots"], f"{command} {label}"
        assert call["left_open"] == 0, f"{command} {label}: figures left open in pyplot"
        assert {name for _, name in call["figures"].values()} == set(call["names"]), (
            f"{command} {label}: a file written without Figure.savefig")
        titles = {}
        for fig, name in call["figures"].values():
            problems += [f"{command} ({label}): {problem}" for problem in figure_problems(fig, name)]
            titles.setdefault(_figure_titles(fig), []).append(name)
        problems += [f"{command} ({label}): {', '.join(same)} carry the same title" for same in titles.values()
                     if len(same) > 1]
        drawn_names |= set(call["names"])
    assert not problems, "\n".join(problems)
    assert drawn_names == EXPECTED[command], "the cases no longer draw every plot of the command"


def test_ahead_scan_is_drawn_against_the_scanned_parameter(tmp_path, monkeypatch):
    """Fig 3-7: its two series differ in frequency, yet each curve runs along the scanned pressure."""
    calls = _record_plots("head", monkeypatch)
    run = head_scan(tmp_path)
    (fig, name), = calls[0]["figures"].values()
    ax = fig.axes[0]
    assert ax.get_xlabel() == "actuation.pressure (MPa)"
    assert len(ax.lines) == 4  # heave and fluid amplitude of each series
    for line in ax.lines:
        # Pa shown in MPa: the values to the round-off of one multiplication by 1e-6
        np.testing.assert_allclose(line.get_xdata(), np.linspace(0.06, 0.3, 5), rtol=1e-12)
    assert run.summary["plots"] == [name]
