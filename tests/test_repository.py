"""The repository's own consistency: every case file runs under a make target and validates;
imports point downward (physics never reaches up to the store, pandas or matplotlib)."""

import ast
import re

import pytest

from afms_cli.inputs.expand import load_case
from afms_cli.engine.registry import COMMANDS
from tests.helpers import CONFIGS, REPO

MAKE_LINE = re.compile(r"^\t\$\(AFMS\) (\S+) (configs/\S+\.yaml)$", re.MULTILINE)


def make_targets():
    return MAKE_LINE.findall((REPO / "Makefile").read_text())


def test_every_case_file_is_run_by_a_make_target():
    listed = {path for _, path in make_targets()}
    materials = [path for path in (CONFIGS / "materials").glob("*.yaml") if not path.name.endswith(".master.yaml")]
    shipped = {str(path.relative_to(REPO)) for path in [*CONFIGS.glob("*.yaml"), *(CONFIGS / "fsi").glob("*.yaml"),
                                                        *(CONFIGS / "fsi2d").glob("*.yaml"),
                                                        *(CONFIGS / "fsi2d" / "studies").glob("*.yaml"),
                                                        *(CONFIGS / "sbt3d").glob("*.yaml"),
                                                        *(CONFIGS / "sbt3d" / "studies").glob("*.yaml"), *materials]}
    assert shipped == listed


@pytest.mark.parametrize("command, path", make_targets())
def test_every_case_file_validates(command, path):
    if command == "compare-exp":
        from afms_cli.workflows.compare_exp.load import load_compare

        loaded = load_compare(REPO / path, run_fits=False)  # validates the fit files without solving them
        assert loaded.dma is not None or loaded.tasks
        return
    if command == "steer":
        from afms_cli.workflows.steer.run import load_steer

        assert load_steer(REPO / path).spec.periods
        return
    if command == "fitk":
        from afms_cli.workflows.fitk.load import load_fit

        loaded = load_fit(REPO / path)
        assert loaded.rows or loaded.spec.regression
        return
    if command == "sweep":
        from afms_cli.workflows.sweep.load import load_sweep

        sweep = load_sweep(REPO / path, lambda name: COMMANDS[name].resolve("case_model"),
                           lambda name: COMMANDS[name].ignored_sections)
        assert sweep.n_points or sweep.parameters
        return
    entry = COMMANDS[command]
    loaded = load_case(REPO / path, entry.resolve("case_model"), entry.ignored_sections)
    assert loaded.points


#: The swimmer cases other files refer to (configs/swimmers/), and the command each one is a case of.
SWIMMERS = {"sec3-9-kaynak": "beam1d", "kaynak-bar2d": "bar2d", "L1": "bar2d", "kaynak-stokes2d": "bar2d",
            "kaynak-sbt3d": "bar2d", "kaynak-sbt3d-fsi": "bar2d"}


def test_every_swimmer_case_validates():
    assert {path.stem for path in (CONFIGS / "swimmers").glob("*.yaml")} == set(SWIMMERS)
    for name, command in SWIMMERS.items():
        entry = COMMANDS[command]
        assert load_case(CONFIGS / "swimmers" / f"{name}.yaml", entry.resolve("case_model")).points


def imports_of(path):
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            yield from (alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            yield node.module
            yield from (f"{node.module}.{alias.name}" for alias in node.names)


def test_the_code_digest_covers_every_module_that_computes_results():
    """Regression test for issue #7's review: compare_exp.py was missing, so a changed IET anchor was answered
    from the run store. Every runner, and every module a runner reads its inputs with, is in the digest."""
    import fnmatch

    from afms_cli.engine.provenance import EXCLUDED_NAMES, RESULT_MODULES

    def covered(relative: str) -> bool:
        return any(fnmatch.fnmatch(relative, pattern) for pattern in RESULT_MODULES)

    for entry in COMMANDS.values():
        for attribute in ("load_input", "compute", "solve_point", "case_model", "plan_block", "solve_block"):
            target = getattr(entry, attribute, None)
            if target:
                module = target.partition(":")[0].removeprefix("afms_cli.").replace(".", "/") + ".py"
                assert covered(module), f"{entry.name}.{attribute}: {module} is not in provenance.RESULT_MODULES"
    package = REPO / "afms_cli"
    hashed = {path.relative_to(package).as_posix() for pattern in RESULT_MODULES for path in package.glob(pattern)
              if path.name not in EXCLUDED_NAMES}
    for relative in sorted(hashed):
        for name in imports_of(package / relative):
            for module in (name.removeprefix("afms_cli.").replace(".", "/") + ".py",
                           name.removeprefix("afms_cli.").replace(".", "/") + "/__init__.py"):
                if (name.startswith("afms_cli.") and (package / module).is_file()
                        and module not in ("errors.py", "engine/provenance.py", "engine/progress.py", "plotting.py")
                        and not module.endswith(("plot.py", "describe.py", "__init__.py"))):
                    assert module in hashed, f"{relative} imports {name}, which is not in provenance.RESULT_MODULES"
