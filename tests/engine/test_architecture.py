"""The package's import graph, read from the source with `ast` (lazy imports inside functions included).

Three rules, each a test that reports every offence at once:
- no import cycle between afms_cli modules (strongly connected components of the graph);
- no module imports or uses another module's underscore name (`from m import _x`, `m._x`);
- every import follows the layer rules of LAYERS (written down in the README's "Where things live").

`python -m pytest tests/engine/test_architecture.py -v -s` prints the counts (0 cycles, 0 private imports).
"""

from __future__ import annotations

import ast
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "afms_cli"


@dataclass
class Module:
    name: str  # dotted, e.g. afms_cli.models.bar2d.solve
    path: Path
    imports: set[str] = field(default_factory=set)  # afms modules it imports (anywhere in the file)
    private: list[str] = field(default_factory=list)  # "line: what" for each private cross-module use
    third_party: set[str] = field(default_factory=set)


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


@cache
def modules() -> dict[str, Module]:
    found = {module_name(path): Module(module_name(path), path) for path in PACKAGE.rglob("*.py")}
    for module in found.values():
        _read(module, found)
    return found


def _read(module: Module, found: dict[str, Module]) -> None:
    tree = ast.parse(module.path.read_text())
    package = module.name if module.path.name == "__init__.py" else module.name.rpartition(".")[0]
    aliases: dict[str, str] = {}  # local name -> afms module it names
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("afms_cli"):
                    target = _nearest(alias.name, found)
                    module.imports.add(target)
                    aliases[alias.asname or alias.name] = target
                else:
                    module.third_party.add(alias.name.split(".")[0])
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = ".".join(package.split(".")[: len(package.split(".")) - node.level + 1] + ([base] if base else []))
            if not base.startswith("afms_cli"):
                module.third_party.add(base.split(".")[0])
                continue
            for alias in node.names:
                submodule = f"{base}.{alias.name}"
                if submodule in found:  # `from package import module`
                    module.imports.add(submodule)
                    aliases[alias.asname or alias.name] = submodule
                    continue
                target = _nearest(base, found)
                module.imports.add(target)
                if _private(alias.name) and target != module.name:
                    module.private.append(f"{node.lineno}: from {base} import {alias.name}")
    for node in ast.walk(tree):
        if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id in aliases
                and _private(node.attr) and aliases[node.value.id] != module.name):
            module.private.append(f"{node.lineno}: {node.value.id}.{node.attr} ({aliases[node.value.id]})")


def _nearest(name: str, found: dict[str, Module]) -> str:
    while name not in found and "." in name:
        name = name.rpartition(".")[0]
    return name


def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def cycles() -> list[list[str]]:
    """Strongly connected components with more than one module, or a module importing itself (Tarjan)."""
    graph = {name: sorted(m.imports - {name}) for name, m in modules().items()}
    index, low, stack, on_stack, components = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                components.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return components


def test_no_import_cycles():
    found = cycles()
    print(f"\n{len(modules())} modules, {len(found)} import cycles")
    assert not found, "import cycles: " + "; ".join(" <-> ".join(c) for c in found)


def test_no_module_uses_another_modules_private_names():
    offences = [f"{m.name}:{line}" for m in modules().values() for line in m.private]
    print(f"\n{len(offences)} private cross-module imports or uses")
    assert not offences, "\n".join(offences)


# --- the layer rules -------------------------------------------------------------------------------------------

#: Modules everyone may import: exceptions and exit codes, units, the version.
BASE = ("afms_cli", "afms_cli.errors", "afms_cli.units")


def _own_folder(name: str) -> str:
    """The model's or workflow's folder a module is in (afms_cli.models.bar2d for ...models.bar2d.solve)."""
    parts = name.split(".")
    return ".".join(parts[:3]) if len(parts) >= 3 and parts[1] in ("models", "workflows") else name


def allowed(importer: str, imported: str) -> bool:
    """Whether `importer` may import `imported` (both afms modules); the README states these rules."""
    if imported in BASE or imported == importer:
        return True
    layer = importer.split(".")[1] if "." in importer else ""
    if importer.endswith(".plot") or importer == "afms_cli.plotting":  # plots read tables, never solve
        return imported in ("afms_cli.plotting", "afms_cli.engine.store")
    if layer == "physics":  # pure kernels
        return imported.startswith("afms_cli.physics")
    if layer == "schema":
        return imported.startswith(("afms_cli.physics", "afms_cli.schema"))
    if layer == "inputs":
        return imported.startswith(("afms_cli.schema", "afms_cli.inputs"))
    if importer == "afms_cli.models.base" or importer == "afms_cli.models":
        return imported.startswith(("afms_cli.physics", "afms_cli.schema"))
    if layer == "models":  # a model: never another model, a workflow or the engine
        return (imported.startswith(("afms_cli.physics", "afms_cli.schema", "afms_cli.inputs"))
                or imported == "afms_cli.models.base" or imported.startswith(_own_folder(importer)))
    if layer == "workflows":  # a workflow: models' public modules, the engine; never another workflow
        if imported.startswith("afms_cli.workflows"):
            return imported.startswith(_own_folder(importer))
        return imported.startswith(("afms_cli.physics", "afms_cli.schema", "afms_cli.inputs", "afms_cli.models",
                                    "afms_cli.engine"))
    if layer == "engine":  # reaches models and workflows only through the registry's strings
        return imported.startswith(("afms_cli.engine", "afms_cli.inputs", "afms_cli.schema")) or imported == "afms_cli.models.base"
    if importer in ("afms_cli.cli", "afms_cli.api", "afms_cli.__main__"):
        return imported.startswith("afms_cli.engine") or imported in ("afms_cli.cli",)
    if importer in BASE:
        return imported in BASE
    return False


#: Third-party packages a layer must not import.
FORBIDDEN = {
    "physics": {"pandas", "matplotlib", "pyarrow", "yaml", "typer", "pydantic", "joblib"},
    "schema": {"pandas", "matplotlib", "pyarrow", "typer", "joblib"},
    "inputs": {"pandas", "matplotlib", "pyarrow", "typer", "joblib", "scipy"},
    "models": {"typer", "joblib"},
    "plot": {"scipy", "typer", "joblib", "pydantic"},
}


def test_imports_follow_the_layer_rules():
    offences = []
    for module in modules().values():
        offences += [f"{module.name} imports {name}" for name in sorted(module.imports) if not allowed(module.name, name)]
        kind = "plot" if module.name.endswith(".plot") else module.name.split(".")[1] if "." in module.name else ""
        offences += [f"{module.name} imports {name}" for name in sorted(module.third_party & FORBIDDEN.get(kind, set()))]
    assert not offences, "\n".join(offences)


@pytest.mark.parametrize("importer, imported, expected", [
    ("afms_cli.physics.drag", "afms_cli.engine.store", False),
    ("afms_cli.models.bar2d.solve", "afms_cli.models.beam1d.solve", False),
    ("afms_cli.models.bar2d.solve", "afms_cli.models.bar2d.case", True),
    ("afms_cli.workflows.fitk.run", "afms_cli.workflows.sweep.run", False),
    ("afms_cli.workflows.fitk.run", "afms_cli.models.bar2d.solve", True),
    ("afms_cli.models.bar2d.plot", "afms_cli.models.bar2d.solve", False),
    ("afms_cli.engine.pipeline", "afms_cli.models.bar2d.solve", False),
    ("afms_cli.cli", "afms_cli.models.bar2d.solve", False),
])
def test_the_layer_rules_say_what_they_mean(importer, imported, expected):
    assert allowed(importer, imported) is expected


def test_the_checker_sees_lazy_imports_and_private_uses(tmp_path):
    """The graph reader itself: an import inside a function counts, and so does `module._name`."""
    found = {"afms_cli.a": Module("afms_cli.a", tmp_path / "a.py"), "afms_cli.b": Module("afms_cli.b", tmp_path / "b.py")}
    (tmp_path / "a.py").write_text("def f():\n    from afms_cli import b\n    return b._hidden\n")
    (tmp_path / "b.py").write_text("from afms_cli.a import _g\n")
    for module in found.values():
        _read(module, found)
    assert found["afms_cli.a"].imports == {"afms_cli.b"} and found["afms_cli.b"].imports == {"afms_cli.a"}
    assert len(found["afms_cli.a"].private) == 1 and len(found["afms_cli.b"].private) == 1
