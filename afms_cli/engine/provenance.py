"""What produced a result: a digest of the code that determines results, for the run store's key.

MODEL_VERSION marks deliberate changes of the numerics; the digest also catches the changes nobody
marked (a constant edited in a solver): any edit of the code of the modules below gives new run folders,
so a cached result is never one an older code computed. Plots, the printed lines, the CLI and the API do
not enter it.

The digest is of each module's text without its comments and docstrings, and without trailing spaces and
blank lines (comments found by Python's `tokenize`, docstrings by `ast`; the text itself is hashed, so the
digest does not depend on the Python version): rewording a comment or a docstring changes no key; any other
edit (a constant, a name, a string such as a message or a table column, an indentation) does.
"""

from __future__ import annotations

import ast
import functools
import hashlib
import io
import tokenize
from pathlib import Path

#: Package-relative globs of the modules whose code determines results (every plot.py is excluded below:
#: a plot fix does not invalidate stored results; `afms plot RUN_DIR` redraws them).
RESULT_MODULES = ("physics/*.py", "schema/*.py", "inputs/*.py", "models/*.py", "models/*/*.py",
                  "workflows/*/*.py", "units.py", "engine/pipeline.py", "engine/points.py", "engine/tables.py",
                  "engine/parallel.py", "engine/store.py", "engine/registry.py")
#: File names never hashed, wherever they are: drawing and printing change no result.
EXCLUDED_NAMES = ("plot.py", "describe.py")
@functools.lru_cache(maxsize=1)
def code_digest() -> str:
    """SHA-256 (16 hex digits) of the result-determining source files' code, in a fixed order."""
    package = Path(__file__).resolve().parents[1]
    digest = hashlib.sha256()
    for pattern in RESULT_MODULES:
        for path in sorted(package.glob(pattern)):
            if path.name in EXCLUDED_NAMES:
                continue
            digest.update(path.relative_to(package).as_posix().encode())
            digest.update(code_text(path.read_text()).encode())
    return digest.hexdigest()[:16]


def code_text(source: str) -> str:
    """The code of a module: its text without comments, docstrings, trailing spaces and blank lines.

    Parameters
    ----------
    source : str
        A module's text.

    Returns
    -------
    str
        The remaining lines, joined by newlines.
    """
    lines = source.splitlines(keepends=True)
    offsets = [0]
    for line in lines:
        offsets.append(offsets[-1] + len(line))

    def offset(row: int, column: int) -> int:  # tokenize's (row, column in characters), rows from 1
        return offsets[row - 1] + column

    cuts = [(offset(*token.start), offset(*token.end)) for token in
            tokenize.generate_tokens(io.StringIO(source).readline) if token.type == tokenize.COMMENT]
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)) and node.body:
            first = node.body[0]
            if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant) and isinstance(first.value.value, str):
                start = _characters(lines[first.lineno - 1], first.col_offset)  # ast counts UTF-8 bytes
                end = _characters(lines[first.end_lineno - 1], first.end_col_offset)
                cuts.append((offset(first.lineno, start), offset(first.end_lineno, end)))
    kept, position = [], 0
    for start, end in sorted(cuts):
        kept.append(source[position:start])
        position = max(position, end)
    kept.append(source[position:])
    return "\n".join(line.rstrip() for line in "".join(kept).splitlines() if line.strip())


def _characters(line: str, byte_offset: int) -> int:
    """A column given in UTF-8 bytes (ast) as a column in characters (tokenize, str indexing)."""
    return len(line.encode()[:byte_offset].decode(errors="ignore"))
