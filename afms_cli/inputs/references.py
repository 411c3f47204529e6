"""Files a case names, replaced by their content: K formulas (`drag.K: {from: ...}`), master curves
(`material: {from: ...}`), and whole cases named by other files (a sweep's base, a steering file's swimmer).

The schemas of what these files hold live in afms_cli.schema (KFormula, MasterCurve); reading them is
here, so schema/ never reads a file. Replacing names by content makes the run key follow the content.
"""

from __future__ import annotations

import copy
from pathlib import Path

from afms_cli.errors import CaseError
from afms_cli.inputs.files import read_yaml, referenced_file
from afms_cli.inputs.paths import EXPANSION_KEYS
from afms_cli.schema.k_formula import FORMULA_FILE_TAG
from afms_cli.schema.k_source import is_model_reference
from afms_cli.schema.master_curve import DERIVED_KEYS, MASTER_FILE_TAG, REFERENCE_KEYS


def read_formulas(path: Path) -> list[dict]:
    """The formula mappings of a formula file (CaseError naming the file if it is not one)."""

    data = read_yaml(path, "K-formula file")
    formulas = data.get("formulas")
    if data.get("afms") != FORMULA_FILE_TAG or not isinstance(formulas, list) or not formulas:
        raise CaseError(f"not a K-formula file (it needs 'afms: {FORMULA_FILE_TAG}' and a list 'formulas', "
                        "as afms fitk writes in regression.yaml)", source=str(path))
    names = []
    for i, item in enumerate(formulas):
        if not isinstance(item, dict):
            raise CaseError(f"formulas[{i}]: a formula is a mapping {{name, x, form, coefficients, ...}}", source=str(path))
        if item.get("name") in names:
            raise CaseError(f"formulas[{i}]: the name {item.get('name')!r} appears twice", source=str(path))
        names.append(item.get("name"))
    return formulas


def pick_formula(reference: dict, folder: Path, where: str) -> dict:
    """The formula a `{from: file, name: ...}` reference names, as a mapping.

    Parameters
    ----------
    reference : dict
        {'from': path (relative to `folder`), 'name': optional}.
    folder : Path
        Folder of the file that holds the reference.
    where : str
        The reference's field path, for messages ('drag.K').
    """
    unknown = set(reference) - {"from", "name"}
    if unknown:
        raise CaseError(f"{where}: a K reference takes 'from' and 'name', not {', '.join(sorted(unknown))}")

    path = referenced_file(reference["from"], folder, f"{where}.from", "K-formula file")
    formulas = read_formulas(path)
    names = [str(item.get("name")) for item in formulas]
    name = reference.get("name")
    if name is None:
        if len(formulas) > 1:
            raise CaseError(f"{where}: {path} holds {len(formulas)} formulas; name one ({', '.join(names)})")
        chosen = formulas[0]
    elif str(name) in names:
        chosen = formulas[names.index(str(name))]
    else:
        raise CaseError(f"{where}.name: no formula {name!r} in {path} (it has: {', '.join(names)})")
    return copy.deepcopy(chosen)  # its own 'source' only: the run key follows the content, not the file's name


def resolve_k_formulas(raw: dict, folder: Path) -> dict:
    """A case mapping with `drag.K: {from: ...}` replaced by the formula it names (a copy if changed)."""
    drag = raw.get("drag")
    if isinstance(drag, dict) and "K_source" in drag:
        raise CaseError("drag.K_source: afms writes it when it calibrates K (K: {from: stokes2d}); remove it")
    if not isinstance(drag, dict) or not isinstance(drag.get("K"), dict) or "from" not in drag["K"]:
        return raw
    if is_model_reference(drag["K"]):  # {from: stokes2d}: calibrated when the case is run, not a file
        return raw
    resolved = copy.deepcopy(raw)
    resolved["drag"]["K"] = pick_formula(drag["K"], folder, "drag.K")
    return resolved


def read_master_file(path: Path) -> dict:
    """The mapping of a master-curve file, without its tag (CaseError naming the file if it is not one)."""

    data = read_yaml(path, "master-curve file")
    if data.get("afms") != MASTER_FILE_TAG:
        raise CaseError(f"not a master-curve file (it needs 'afms: {MASTER_FILE_TAG}', as afms compare-exp writes "
                        "in master.yaml)", source=str(path))
    return {key: value for key, value in data.items() if key != "afms"}


def resolve_material(raw: dict, folder: Path) -> dict:
    """A case mapping with `material: {from: file, ...}` replaced by the curve it names (a copy if changed)."""
    material = raw.get("material")
    if not isinstance(material, dict) or "from" not in material:
        return raw
    derived = [key for key in DERIVED_KEYS if key in material]
    if derived:
        raise CaseError(f"material.{derived[0]}: the master curve in material.from gives E and the damping; "
                        f"remove {', '.join(derived)}")
    unknown = sorted(set(material) - set(REFERENCE_KEYS))
    if unknown:
        raise CaseError(f"material.{unknown[0]}: unknown key beside 'from' (allowed: {', '.join(REFERENCE_KEYS)})")

    path = referenced_file(material["from"], folder, "material.from", "master-curve file")
    try:
        master = read_master_file(path)
    except CaseError as error:
        raise CaseError([f"material.from: {line}" for line in error.lines()]) from None
    resolved = copy.deepcopy(raw)
    resolved["material"] = {key: value for key, value in material.items() if key != "from"}
    resolved["material"]["master"] = master
    resolved["material"].setdefault("at", "actuation")
    return resolved


def read_one_case(reference: str | dict, folder: Path, where: str, expansion_hint: str) -> dict:
    """The mapping of one case another file names (a sweep's base, a fit's base, a steering file's swimmer).

    Parameters
    ----------
    reference : str or dict
        A case file's path (relative to `folder`) or an inline mapping.
    folder : Path
        Folder of the file that holds the reference.
    where : str
        The reference's key, for messages ('base', 'swimmer').
    expansion_hint : str
        What to say when the case has a scan or series (it must be one case).

    Returns
    -------
    dict
        A copy, without its title, with its references resolved (`resolve_references`).
    """
    if isinstance(reference, dict):
        raw, own_folder = copy.deepcopy(reference), folder
    else:
        path = Path(reference) if Path(reference).is_absolute() else folder / reference
        try:
            raw = read_yaml(path)
        except CaseError as error:
            raise CaseError([f"{where}: {problem}" for problem in error.problems]) from None
        own_folder = path.parent
    for key in EXPANSION_KEYS:
        if key in raw:
            raise CaseError(f"{where}.{key}: {expansion_hint}")
    raw.pop("title", None)
    return resolve_references(raw, own_folder)


def resolve_references(raw: dict, folder: Path) -> dict:
    """A case mapping with the files it names replaced by their content: `drag.K: {from: ...}` by the K
    formula (cases.k_formula) and `material: {from: ...}` by the master curve (cases.materials), so the
    run key follows the content, not the file names. `folder` is where relative names start."""

    return resolve_material(resolve_k_formulas(raw, folder), folder)
