"""Reading YAML input files safely: bounded size, bounded alias expansion, UTF-8, no duplicate keys.

Every YAML file afms reads (case, sweep, fit, steering and compare-exp files, K-formula and master-curve
files) goes through `read_yaml`. What it refuses, each as one CaseError line naming the file:

* a file larger than `MAX_YAML_BYTES` (read through a bounded read, so `/dev/zero` cannot hang it; a FIFO
  nobody writes to reads as empty);
* an empty file;
* text that is not UTF-8 (a byte-order mark is accepted);
* YAML whose aliases expand to more than `MAX_EXPANDED_NODES` nodes (a "billion laughs" file of a few
  hundred bytes), nests deeper than `MAX_DEPTH`, or refers to itself. The composed node graph is measured
  before anything is constructed, so such a file costs milliseconds, not gigabytes;
* a key written twice in one mapping (PyYAML keeps the last one silently). Merge keys (`<<: *anchor`,
  standard YAML) are accepted; the mapping's own keys override merged ones.

PyYAML's C loader (libyaml) is used where it is installed, the pure-Python one otherwise: the same
documents, about 5x faster.
"""

from __future__ import annotations

import os
from pathlib import Path

from afms_cli.errors import CaseError, shorten, shown

#: Largest YAML input file (bytes). Case files are a few kB; 1 MiB holds some 70,000 written-out values
#: (a longer scan is a {start, stop, num} range).
MAX_YAML_BYTES = 1 << 20
#: Most nodes a document may have once its aliases are expanded (a 1 MiB file without aliases has fewer).
MAX_EXPANDED_NODES = 250_000
#: Deepest nesting of sequences and mappings.
MAX_DEPTH = 64


def _loader_base():
    import yaml

    return getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def _construct_mapping(loader, node, deep=False):
    """A mapping that refuses a key written twice, with merge keys (<<) resolved as YAML defines them."""
    import yaml

    seen: set = set()
    for key_node, _ in node.value:
        if key_node.tag == "tag:yaml.org,2002:merge":
            continue
        key = loader.construct_object(key_node, deep=True)
        try:
            duplicate = key in seen
        except TypeError:  # a list or a mapping as a key
            raise CaseError(f"line {key_node.start_mark.line + 1}: a key must be a plain value, not a "
                            f"{'list' if isinstance(key, list) else 'mapping'}") from None
        if duplicate:
            raise CaseError(f"line {key_node.start_mark.line + 1}: key {shown(key)} appears twice")
        seen.add(key)
    if not isinstance(node, yaml.MappingNode):
        raise yaml.constructor.ConstructorError(None, None, f"expected a mapping node, but found {node.id}",
                                                node.start_mark)
    loader.flatten_mapping(node)  # merged keys first, the mapping's own after them (they win)
    mapping = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=deep)
        mapping[key] = loader.construct_object(value_node, deep=deep)
    return mapping


def _loader_class():
    import yaml

    class Loader(_loader_base()):
        pass

    Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)
    return Loader


def expanded_size(root) -> int:
    """Nodes of a composed YAML graph once every alias is expanded (shared nodes counted each time).

    Linear in the graph's size (each node's expanded size is computed once). CaseError if the graph refers
    to itself, nests deeper than MAX_DEPTH or expands beyond MAX_EXPANDED_NODES.
    """
    import yaml

    sizes: dict[int, int] = {}
    on_path: set[int] = set()
    # iterative post-order walk: (node, depth, children pushed?)
    stack = [(root, 1, False)]
    while stack:
        node, depth, expanded = stack.pop()
        key = id(node)
        children = []
        if isinstance(node, yaml.SequenceNode):
            children = node.value
        elif isinstance(node, yaml.MappingNode):
            children = [item for pair in node.value for item in pair]
        if expanded:
            on_path.discard(key)
            total = 1 + sum(sizes[id(child)] for child in children)
            if total > MAX_EXPANDED_NODES:
                raise CaseError(f"line {node.start_mark.line + 1}: its aliases expand to more than "
                                f"{MAX_EXPANDED_NODES:,} values (an alias bomb?)")
            sizes[key] = total
            continue
        if key in sizes:
            continue
        if key in on_path:
            raise CaseError(f"line {node.start_mark.line + 1}: an alias refers to the node that contains it")
        if depth > MAX_DEPTH:
            raise CaseError(f"line {node.start_mark.line + 1}: nested deeper than {MAX_DEPTH} levels")
        on_path.add(key)
        stack.append((node, depth, True))
        for child in children:
            if id(child) in on_path:
                raise CaseError(f"line {child.start_mark.line + 1}: an alias refers to the node that contains it")
            if id(child) not in sizes:
                stack.append((child, depth + 1, False))
    return sizes[id(root)]


def read_text(path: str | Path, what: str, limit: int = MAX_YAML_BYTES) -> str:
    """The UTF-8 text of an input file of at most `limit` bytes; CaseError (naming the file) otherwise."""
    path = Path(path)
    try:
        # non-blocking open: a FIFO nobody writes to gives end-of-file instead of waiting forever (a pipe
        # with a writer, `afms beam1d <(generate-case)`, is read as usual: the reads below block again)
        handle = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
        os.set_blocking(handle, True)
        with os.fdopen(handle, "rb") as stream:
            data = stream.read(limit + 1)
    except OSError as error:
        raise CaseError(f"cannot read the {what} ({error.strerror or error})", source=str(path)) from None
    if not data.strip():
        raise CaseError(f"the {what} is empty", source=str(path))
    if len(data) > limit:
        raise CaseError(f"the {what} is larger than {limit / 2**20:g} MiB, the most afms reads as YAML "
                        "(tables belong in CSV files)", source=str(path))
    try:
        return data.decode("utf-8-sig")  # a byte-order mark is dropped
    except UnicodeDecodeError as error:
        raise CaseError(f"is not UTF-8 text (byte {error.start}): save the {what} as UTF-8", source=str(path)) from None


def read_yaml(path: str | Path, what: str = "case file") -> dict:
    """The mapping in a YAML file; CaseError if it cannot be read or is not a mapping (`what` names it)."""
    import yaml

    text = read_text(path, what)
    loader = _loader_class()(text)
    try:
        node = loader.get_single_node()
        if node is None:  # nothing but comments
            raise CaseError(f"the {what} is empty")
        expanded_size(node)
        data = loader.construct_document(node)
    except CaseError as error:
        raise CaseError(error.problems, source=str(path)) from None
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        where = f"line {mark.line + 1}: " if mark is not None else ""
        problem = getattr(error, "problem", None) or str(error)
        raise CaseError(f"not valid YAML: {where}{shorten(problem)}", source=str(path)) from None
    except RecursionError:
        raise CaseError(f"nested deeper than {MAX_DEPTH} levels", source=str(path)) from None
    finally:
        loader.dispose()
    if not isinstance(data, dict):
        raise CaseError(f"a {what} must be a mapping of sections", source=str(path))
    return data


def referenced_path(name: str | Path, folder: Path) -> Path:
    """A path a file names: as given if absolute, else relative to `folder` (the naming file's folder)."""
    path = Path(str(name))
    return path if path.is_absolute() else folder / path


def referenced_file(name: str | Path, folder: Path, where: str, what: str = "file") -> Path:
    """`referenced_path`, which must be a file; else a CaseError naming the field `where` and `what` it is."""
    path = referenced_path(name, folder)
    if not path.is_file():
        raise CaseError(f"{where}: {'is not a file' if path.exists() else f'no such {what}'}: {path}")
    return path
