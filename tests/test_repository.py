"""The repository's own consistency: every case file runs under a make target and validates;
imports point downward (physics never reaches up to the store, pandas or matplotlib)."""

import ast
import re

import pytest

from afms_cli.cases.load import load_case
from afms_cli.registry import SOLVERS
from tests.conftest import CONFIGS, REPO

MAKE_LINE = re.compile(r"^\t\$\(AFMS\) (\S+) (configs/\S+\.yaml)$", re.MULTILINE)


def make_targets():
    return MAKE_LINE.findall((REPO / "Makefile").read_text())


def test_every_case_file_is_run_by_a_make_target():
    listed = {path for _, path in make_targets()}
    materials = [path for path in (CONFIGS / "materials").glob("*.yaml") if not path.name.endswith(".master.yaml")]
    shipped = {str(path.relative_to(REPO)) for path in [*CONFIGS.glob("*.yaml"), *(CONFIGS / "fsi").glob("*.yaml"),
                                                        *materials]}
    assert shipped == listed


@pytest.mark.parametrize("command, path", make_targets())
def test_every_case_file_validates(command, path):
    if command == "compare-exp":
        from afms_cli.compare_exp import load_compare

        loaded = load_compare(REPO / path, run_fits=False)  # validates the fit files without solving them
        assert loaded.dma is not None or loaded.tasks
        return
    if command == "steer":
        from afms_cli.steer import load_steer

        assert load_steer(REPO / path).spec.periods
        return
    if command == "fitk":
        from afms_cli.fitk import load_fit

        loaded = load_fit(REPO / path)
        assert loaded.rows or loaded.spec.regression
        return
    if command == "sweep":
        from afms_cli.cases.sweep import load_sweep

        sweep = load_sweep(REPO / path, lambda name: SOLVERS[name].load("case_model"),
                           lambda name: SOLVERS[name].ignored_sections)
        assert sweep.n_points or sweep.parameters
        return
    entry = SOLVERS[command]
    loaded = load_case(REPO / path, entry.load("case_model"), entry.ignored_sections)
    assert loaded.points


#: The swimmer cases other files refer to (configs/swimmers/), and the command each one is a case of.
SWIMMERS = {"sec3-9-kaynak": "beam1d", "kaynak-bar2d": "bar2d", "L1": "bar2d"}


def test_every_swimmer_case_validates():
    assert {path.stem for path in (CONFIGS / "swimmers").glob("*.yaml")} == set(SWIMMERS)
    for name, command in SWIMMERS.items():
        entry = SOLVERS[command]
        assert load_case(CONFIGS / "swimmers" / f"{name}.yaml", entry.load("case_model")).points


#: What each layer may import from afms_cli (prefixes) and which third-party packages it must not.
LAYERS = {
    "afms_cli/physics": ({"afms_cli.physics"}, {"pandas", "matplotlib", "pyarrow", "yaml", "typer", "pydantic"}),
    "afms_cli/solvers": ({"afms_cli.physics", "afms_cli.solvers", "afms_cli.cases", "afms_cli.errors"},
                         {"pandas", "matplotlib", "pyarrow", "typer"}),
    "afms_cli/plots": ({"afms_cli.plots", "afms_cli.store"}, {"scipy", "typer"}),
    # cases may call physics kernels (a master curve's E at a case's frequency, Sec 5.2), never solvers
    "afms_cli/cases": ({"afms_cli.cases", "afms_cli.units", "afms_cli.errors", "afms_cli.physics"},
                       {"pandas", "matplotlib", "scipy"}),
}


def imports_of(path):
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            yield from (alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            yield node.module


@pytest.mark.parametrize("layer", sorted(LAYERS))
def test_imports_point_downward(layer):
    allowed_internal, forbidden = LAYERS[layer]
    for path in (REPO / layer).glob("*.py"):
        for name in imports_of(path):
            top = name.split(".")[0]
            if top == "afms_cli" and name != "afms_cli":
                assert any(name.startswith(prefix) for prefix in allowed_internal), f"{path.name} imports {name}"
            assert top not in forbidden, f"{path.name} imports {name}"
