"""What produced a result: a digest of the code that determines results, for the run store's key.

MODEL_VERSION marks deliberate changes of the numerics; the digest also catches the changes nobody
marked (a constant edited in a solver): any edit of the modules below gives new run folders, so a
cached result is never one an older code computed. Plots, the printed lines, the CLI and the API do not
enter it. The files' bytes are hashed (2 ms for the package; stripping comments and docstrings with
tokenize first was tried and cost 3 s on every cached answer).
"""

from __future__ import annotations

import functools
import hashlib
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
    """SHA-256 (16 hex digits) of the result-determining source files, in a fixed order."""
    package = Path(__file__).resolve().parents[1]
    digest = hashlib.sha256()
    for pattern in RESULT_MODULES:
        for path in sorted(package.glob(pattern)):
            if path.name in EXCLUDED_NAMES:
                continue
            digest.update(path.relative_to(package).as_posix().encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()[:16]
