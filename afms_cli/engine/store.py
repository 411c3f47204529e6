"""The run store: one folder per (command, normalised case), `runs/<command>/<key>/`.

The key is a SHA-256 of the canonical JSON of the command, the normalised case, the output schema
version, the package's model version (afms_cli.MODEL_VERSION) and a digest of the result-determining
code (afms_cli.engine.provenance), so a change of the case, of the tables' layout or of the numerics gives a
new folder. A folder is complete when it exists: it is
written as a staging folder and renamed into place in one step (POSIX rename is atomic), and every
file inside it is itself written to a temporary name and renamed.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import tempfile
import uuid
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Iterator

from afms_cli import MODEL_VERSION, __version__
from afms_cli.engine.provenance import code_digest

#: Version of the layout of run folders and tables; part of the key.
SCHEMA_VERSION = "1"
#: Hex digits of the hash used as folder name (64 bits).
KEY_LENGTH = 16
#: Name of the file whose presence marks a finished run.
SUMMARY_FILE = "summary.json"
#: Permissions of written files (tempfile creates them 0600; results are for everyone who may read runs/).
FILE_MODE = 0o644


def canonical_json(value: Any) -> str:
    """Deterministic JSON: sorted keys, no whitespace, no NaN."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), ensure_ascii=True, allow_nan=False)


def case_key(command: str, normalised_case: dict) -> str:
    """The run folder's key for a command and a normalised case (and the code that computes it)."""
    payload = {
        "command": command,
        "case": normalised_case,
        "schema_version": SCHEMA_VERSION,
        "model_version": MODEL_VERSION,
        "code_digest": code_digest(),
    }
    return hashlib.sha256(canonical_json(payload).encode()).hexdigest()[:KEY_LENGTH]


@contextmanager
def atomic_path(path: Path) -> Iterator[Path]:
    """A temporary path beside `path` to write into; renamed onto `path` when the block ends without error.

    Every file afms writes goes through here (text, Parquet tables, plots, animations): it is written under a
    hidden temporary name in the same folder, made readable (FILE_MODE), and moved into place by one rename
    (atomic on POSIX), so a reader sees the old file or the new one, never half of one. The temporary file is
    removed if the block fails.
    """
    path = Path(path)
    handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)  # no suffix: never globbed as a table
    os.close(handle)
    try:
        yield Path(temporary)
        os.chmod(temporary, FILE_MODE)
        os.replace(temporary, path)
    finally:
        Path(temporary).unlink(missing_ok=True)


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write `data` to `path` atomically (atomic_path), flushed to disk before the rename."""
    with atomic_path(path) as temporary, open(temporary, "wb") as stream:
        stream.write(data)
        stream.flush()
        os.fsync(stream.fileno())


def atomic_write_text(path: Path, text: str) -> None:
    """`atomic_write_bytes` of `text` as UTF-8."""
    atomic_write_bytes(path, text.encode())


def write_table(path: Path, columns, metadata: dict[str, str]) -> None:
    """Write a table (column name -> 1D array or list, None a null; or a pyarrow.Table) as Parquet, atomically.

    `metadata` is stored in the Parquet schema's key-value metadata (e.g. the normalised case).
    """
    import pyarrow as pa

    if isinstance(columns, pa.Table):
        write_arrow_table(path, columns, metadata)
        return

    arrays = {name: pa.array(list(values) if isinstance(values, (list, tuple)) else values) for name, values in columns.items()}
    write_arrow_table(path, pa.table(arrays), metadata)


def write_arrow_table(path: Path, table, metadata: dict[str, str]) -> None:
    """Write a pyarrow Table as Parquet, atomically, with `metadata` added to its schema's metadata."""
    import pyarrow.parquet as pq

    table = table.replace_schema_metadata({**(table.schema.metadata or {}), **metadata})
    with atomic_path(path) as temporary:
        pq.write_table(table, temporary)


def read_table(path: Path):
    """A Parquet table of a run folder as a pandas DataFrame."""
    import pyarrow.parquet as pq

    return pq.read_table(path).to_pandas()


def read_table_metadata(path: Path) -> dict[str, str]:
    """The key-value metadata of a Parquet table (decoded)."""
    import pyarrow.parquet as pq

    raw = pq.read_schema(path).metadata or {}
    return {key.decode(): value.decode() for key, value in raw.items()}


class RunStore:
    """Run folders under a root directory (default `runs/`).

    Parameters
    ----------
    root : path
    """

    def __init__(self, root: str | Path = "runs"):
        self.root = Path(root)

    def require_writable(self, command: str) -> None:
        """CaseError (bad input, exit 2) unless runs can be written under `root/command`; called before any work.

        Writes and removes a probe file there, so a read-only directory or filesystem, a regular file given
        as the root, or a full disk are found before a solve, not after it. Folders it had to create for the
        probe are removed again: a run that then fails leaves nothing behind.
        """
        from afms_cli.errors import CaseError

        parent = self.root / command
        created = [p for p in [parent, *parent.parents] if not p.exists()]
        try:
            parent.mkdir(parents=True, exist_ok=True)
            handle, probe = tempfile.mkstemp(prefix=".write-probe-", dir=parent)
            os.close(handle)
            os.unlink(probe)
        except OSError as error:
            reason = error.strerror or type(error).__name__
            blocking = next((p for p in [parent, *parent.parents] if p.exists() and not p.is_dir()), None)
            if blocking is not None:
                reason = f"{blocking} is a file, not a folder"
            raise CaseError(f"--runs {self.root}: cannot write runs there ({reason}); give a writable folder "
                            "(--runs DIR or AFMS_RUNS)") from None
        finally:
            for folder in created:  # deepest first
                try:
                    folder.rmdir()
                except OSError:
                    pass

    def folder(self, command: str, key: str) -> Path:
        return self.root / command / key

    def find(self, command: str, key: str) -> Path | None:
        """The finished run folder for this key, or None."""
        folder = self.folder(command, key)
        return folder if (folder / SUMMARY_FILE).is_file() else None

    @staticmethod
    def read_summary(folder: Path) -> dict:
        return json.loads((Path(folder) / SUMMARY_FILE).read_text())

    @contextmanager
    def staging(self, command: str, key: str) -> Iterator[Path]:
        """A private folder to write a run into; removed if the block fails."""
        parent = self.root / command
        parent.mkdir(parents=True, exist_ok=True)
        staged = parent / f".staging-{key}-{os.getpid()}-{uuid.uuid4().hex[:8]}"
        staged.mkdir()
        try:
            yield staged
        except BaseException:
            shutil.rmtree(staged, ignore_errors=True)
            raise

    def commit(self, staged: Path, command: str, key: str, replace: bool) -> Path:
        """Move a staged folder into place. Without `replace`, an existing finished run wins."""
        final = self.folder(command, key)
        if final.exists() and not replace:
            shutil.rmtree(staged, ignore_errors=True)
            return final
        if final.exists():
            retired = final.parent / f".retired-{key}-{uuid.uuid4().hex[:8]}"
            os.replace(final, retired)
            os.replace(staged, final)
            shutil.rmtree(retired, ignore_errors=True)
            return final
        try:
            os.rename(staged, final)
        except OSError:  # another process committed the same key first
            shutil.rmtree(staged, ignore_errors=True)
        return final


def run_metadata(command: str, key: str, normalised_case: dict) -> dict[str, str]:
    """Metadata embedded in every table of a run."""
    return {
        "afms.command": command,
        "afms.case_hash": key,
        "afms.case": canonical_json(normalised_case),
        "afms.schema_version": SCHEMA_VERSION,
        "afms.model_version": MODEL_VERSION,
        "afms.code_digest": code_digest(),
        "afms.version": __version__,
    }
