"""Part files, manifests, checksums, the writer lock and the merge of an ensemble (private; pyarrow).

Layout, for ``output = mc.parquet``:

- ``mc.parquet.parts/``: the unfinished ensemble. ``ensemble.json`` holds its
  fingerprint, ``manifest.json`` lists every part file with its run indices and the
  SHA-256 of its bytes, ``lock`` is the writer lock (:mod:`._lock`), and
  ``part-*.parquet`` hold the rows. A part file is only counted once the manifest,
  rewritten atomically after it, lists it; a part that is not listed (a crash
  between the two) is ignored and its runs are run again.
- ``mc.parquet``: the finished ensemble, rows sorted by run, and
  ``mc.parquet.manifest.json``: its SHA-256, row count and fingerprint.

Every file is written to a unique temporary name in its folder and moved into
place with :func:`os.replace`; every file is checked against its SHA-256 before it
is parsed, so a corrupted or edited file is refused naming the file, never read as
other data. Symlinked outputs, sidecars and parts folders are refused.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import uuid
from pathlib import Path
from typing import Any

from ..errors import InvalidValueError
from ..simulation import atomic_write
from ._lock import EnsembleLock
from .fingerprint import FORMAT, describe_changes

__all__ = ["EnsembleStore", "read_results", "read_table", "row_schema", "rows_table", "store_paths"]

_INT = ("run", "seed", "steps")
_TEXT = ("status", "error", "reason")
_META_KEY = b"rigidmotion.ensemble"


def row_schema(paths: list[str], fingerprint_sha: str = "") -> Any:
    """The fixed Arrow schema of the rows (every part and the merged file agree)."""
    import pyarrow as pa

    from .chunks import COLUMNS

    fields = []
    for name in COLUMNS:
        kind = pa.int64() if name in _INT else pa.string() if name in _TEXT else pa.float64()
        fields.append(pa.field(name, kind))
    fields += [pa.field(f"value:{p}", pa.float64()) for p in paths]
    return pa.schema(fields, metadata={_META_KEY: fingerprint_sha.encode()})


def store_paths(output: str | os.PathLike[str]) -> tuple[Path, Path, Path]:
    """``(output, parts folder, manifest of the merged file)``."""
    output = Path(output)
    return output, output.with_name(output.name + ".parts"), output.with_name(output.name + ".manifest.json")


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _read_bytes(path: Path) -> bytes:
    """The bytes of ``path``, refusing a symlink (``O_NOFOLLOW``)."""
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0))
    except OSError as exc:
        what = "is a symlink (refused)" if path.is_symlink() else f"cannot be read: {exc.strerror}"
        raise InvalidValueError(f"{path} {what}") from None
    with os.fdopen(fd, "rb") as handle:
        return handle.read()


def _read_json(path: Path, what: str, fix: str) -> dict[str, Any]:
    try:
        value = json.loads(_read_bytes(path).decode("utf-8"))
    except (UnicodeDecodeError, ValueError) as exc:
        raise InvalidValueError(f"{path} is not a valid {what} ({exc}); {fix}") from None
    if not isinstance(value, dict):
        raise InvalidValueError(f"{path} is not a valid {what} (not a JSON object); {fix}")
    return value


def _write_json(path: Path, value: Any) -> None:
    atomic_write(path, json.dumps(value, sort_keys=True, indent=1, allow_nan=False) + "\n")


def _table_bytes(rows_or_table: Any, schema: Any) -> bytes:
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = rows_or_table if isinstance(rows_or_table, pa.Table) else rows_table(rows_or_table, schema)
    if not table.schema.equals(schema, check_metadata=True):  # cast imports pyarrow.compute (~0.07 s)
        table = table.cast(schema)
    sink = pa.BufferOutputStream()
    pq.write_table(table.combine_chunks(), sink)
    return sink.getvalue().to_pybytes()


def rows_table(rows: list[dict[str, Any]], schema: Any) -> Any:
    """The Arrow table of ``rows`` (dicts with every field of ``schema``): ``Table.from_pylist``'s.

    ``pyarrow.array`` and ``Table.from_pylist`` import pandas on their first call (to test
    for pandas objects), about 0.5 s of CPU that a command writing an ensemble's rows does
    not need otherwise; so the columns of the row types an ensemble records (ints, floats,
    strings and missing values) are built from their buffers, which gives the very arrays
    ``from_pylist`` builds. Any other value (a user sampler's ``Fraction``, a ``bool``) takes
    ``from_pylist``, with its conversions and errors.
    """
    import pyarrow as pa

    columns = []
    for field in schema:
        column = _column(pa, [row[field.name] for row in rows], field.type)
        if column is None:
            return pa.Table.from_pylist(rows, schema)
        columns.append(column)
    return pa.Table.from_arrays(columns, schema=schema)


def _column(pa: Any, values: list[Any], kind: Any) -> Any:
    """The Arrow array of ``values`` (of ``kind``: int64, float64 or string, None missing), or None
    if a value is not exactly an int, a float or a str (see :func:`rows_table`)."""
    import numpy as np

    valid = np.array([v is not None for v in values], dtype=bool)
    present = [v for v in values if v is not None]
    if kind == pa.string():
        if not all(type(v) is str for v in present):
            return None
        try:
            encoded = [v.encode("utf-8") if v is not None else b"" for v in values]
        except UnicodeEncodeError:  # a lone surrogate: from_pylist reports it
            return None
        offsets = np.zeros(len(values) + 1, dtype=np.int32)
        np.cumsum([len(b) for b in encoded], out=offsets[1:])
        data = [pa.py_buffer(offsets), pa.py_buffer(b"".join(encoded))]
    elif kind == pa.int64():
        if not all(type(v) is int and -(2**63) <= v < 2**63 for v in present):
            return None
        data = [pa.py_buffer(np.array([0 if v is None else v for v in values], dtype=np.int64))]
    elif kind == pa.float64():
        if not all(isinstance(v, float) for v in present):  # float, np.float64
            return None
        data = [pa.py_buffer(np.array([0.0 if v is None else v for v in values], dtype=np.float64))]
    else:
        return None
    nulls = len(values) - len(present)
    bitmap = pa.py_buffer(np.packbits(valid, bitorder="little")) if nulls else None
    return pa.Array.from_buffers(kind, len(values), [bitmap, *data], null_count=nulls)


def _verified_table(path: Path, sha256: str, manifest: Path, schema: Any = None) -> Any:
    """The Parquet table in ``path`` after checking its bytes against ``sha256``."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    data = _read_bytes(path)
    actual = _sha256(data)
    if actual != sha256:
        raise InvalidValueError(
            f"{path} is corrupted or was edited: its SHA-256 is {actual[:16]}..., {manifest} records "
            f"{str(sha256)[:16]}...; delete it (and {manifest}) to start over"
        )
    try:  # ParquetFile.read, unlike read_table, does not import pandas
        table = pq.ParquetFile(pa.BufferReader(data)).read()
    except (pa.ArrowException, OSError, ValueError) as exc:  # pragma: no cover - the checksum matched
        raise InvalidValueError(f"{path} is not a readable ensemble Parquet file: {exc}") from None
    if schema is not None and not table.schema.equals(schema):
        raise InvalidValueError(f"{path} does not hold the rows of this ensemble (other columns)")
    return table


def _refuse_symlinks(*paths: Path) -> None:
    for path in paths:
        if path.is_symlink():
            raise InvalidValueError(
                f"{path} is a symlink; refused (give the real path of the ensemble output)"
            )


class EnsembleStore:
    """The files of one ensemble: verify, lock, stream parts, merge (see the module docs)."""

    def __init__(self, output: str | os.PathLike[str], fingerprint: dict[str, Any]) -> None:
        self.output, self.parts, self.sidecar = store_paths(output)
        self.fingerprint = fingerprint
        self.paths = [d["path"] for d in fingerprint["dispersions"]]
        self.schema = row_schema(self.paths, fingerprint["sha256"])
        self.lock = EnsembleLock(self.parts / "lock")
        self._manifest: dict[str, Any] = {"format": FORMAT, "parts": []}
        _refuse_symlinks(self.output, self.parts, self.sidecar)

    # ------------------------------------------------------------------ finished output
    def complete(self) -> int | None:
        """The run count if ``output`` already holds this finished ensemble, else None.

        Raises if ``output`` holds something else: another ensemble (saying what
        differs) or a file without its manifest.
        """
        if not self.output.exists() or self.parts.exists():
            return None
        fix = f"delete {self.output} and {self.sidecar}, or choose another output file"
        if not self.sidecar.exists():
            raise InvalidValueError(
                f"{self.output} exists but is not a finished ensemble (no {self.sidecar}); "
                "delete it or choose another output file"
            )
        manifest = _read_json(self.sidecar, "ensemble manifest", fix)
        changes = describe_changes(manifest.get("fingerprint", {}), self.fingerprint)
        if changes:
            raise InvalidValueError(f"{self.output} holds a finished ensemble with other settings: "
                                    f"{'; '.join(changes)}; {fix}")  # fmt: skip
        table = _verified_table(self.output, manifest.get("sha256", ""), self.sidecar, self.schema)
        return table.num_rows

    # ------------------------------------------------------------------ unfinished parts
    def open(self) -> None:
        """Create or reopen the parts folder, take the lock, check the fingerprint."""
        try:
            self.parts.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InvalidValueError(f"cannot create the parts folder {self.parts}: {exc.strerror}") from None
        self.lock.acquire()
        try:
            self._check_fingerprint()
        except BaseException:
            self.lock.release()
            raise

    def _check_fingerprint(self) -> None:
        meta, manifest = self.parts / "ensemble.json", self.parts / "manifest.json"
        fix = f"delete {self.parts} to start over"
        _refuse_symlinks(meta, manifest)
        if meta.exists():
            old = _read_json(meta, "ensemble fingerprint", fix)
            changes = describe_changes(old, self.fingerprint)
            if changes:
                raise InvalidValueError(
                    f"{self.parts} holds an unfinished ensemble with other settings: "
                    f"{'; '.join(changes)}; delete {self.parts} or restore the settings"
                )
        else:
            _write_json(meta, self.fingerprint)
        if manifest.exists():
            self._manifest = _read_json(manifest, "parts manifest", fix)
            if not isinstance(self._manifest.get("parts"), list):
                raise InvalidValueError(f"{manifest} is not a valid parts manifest (no 'parts' list); {fix}")
        else:
            _write_json(manifest, self._manifest)

    def close(self) -> None:
        """Release the lock."""
        self.lock.release()

    def done(self) -> set[int]:
        """Indices of the runs already recorded (from the manifest)."""
        return {int(run) for part in self._manifest["parts"] for run in part["runs"]}

    def write(self, rows: list[dict[str, Any]]) -> None:
        """Write ``rows`` as one new part file, then list it in the manifest (each atomically)."""
        if not rows:
            return
        data = _table_bytes(rows, self.schema)
        name = f"part-{min(r['run'] for r in rows):09d}-{uuid.uuid4().hex[:8]}.parquet"
        atomic_write(self.parts / name, data)
        entry = {"file": name, "sha256": _sha256(data), "runs": sorted(int(r["run"]) for r in rows)}
        self._manifest = {**self._manifest, "parts": [*self._manifest["parts"], entry]}
        _write_json(self.parts / "manifest.json", self._manifest)

    def tables(self) -> list[Any]:
        """The verified tables of every listed part."""
        manifest = self.parts / "manifest.json"
        return [_verified_table(self.parts / p["file"], p["sha256"], manifest, self.schema)
                for p in self._manifest["parts"]]  # fmt: skip

    def merge(self) -> Path:
        """Merge the parts, sorted by run, into the output (with its manifest) and remove them."""
        import numpy as np
        import pyarrow as pa

        # The parts in the order of their first run: an ensemble's chunks are runs in order, so
        # their concatenation is usually sorted already; only otherwise is it sorted by Arrow
        # (Table.sort_by imports pyarrow.compute and pandas, about 0.5 s of CPU).
        parts = sorted(((_run_numbers(t), t) for t in self.tables()), key=lambda p: p[0][:1].tolist())
        table = pa.concat_tables([t for _, t in parts]) if parts else self.schema.empty_table()
        runs = np.concatenate([r for r, _ in parts]) if parts else np.zeros(0, np.int64)
        if np.any(runs[1:] < runs[:-1]):
            table = table.sort_by("run")
            runs = np.sort(runs)
        expected = np.arange(self.fingerprint["runs"])
        if not np.array_equal(runs, expected):
            missing = np.setdiff1d(expected, runs)[:10].tolist()
            raise InvalidValueError(f"the ensemble in {self.parts} is incomplete or has duplicate runs "
                                    f"(missing {missing}); delete it to start over")  # fmt: skip
        data = _table_bytes(table, self.schema)
        _refuse_symlinks(self.output, self.sidecar)
        atomic_write(self.output, data)
        _write_json(self.sidecar, {"format": FORMAT, "file": self.output.name, "sha256": _sha256(data),
                                   "rows": len(runs), "fingerprint": self.fingerprint})  # fmt: skip
        shutil.rmtree(self.parts)  # the lock goes with it: this writer is done
        self.lock.release()
        return self.output


def _run_numbers(table: Any) -> Any:
    """The ``run`` column of ``table`` (int64, never missing) as a NumPy array, read from its buffers
    (``to_numpy`` imports pandas and pyarrow.compute)."""
    import numpy as np

    chunks = table.column("run").chunks
    return np.concatenate([np.frombuffer(c.buffers()[1], np.int64, len(c), c.offset * 8) for c in chunks]
                          or [np.zeros(0, np.int64)])  # fmt: skip


def saved_runs(output: str | os.PathLike[str]) -> int:
    """How many runs are saved for ``output`` (finished or in parts); 0 if none or unreadable."""
    output, parts, sidecar = store_paths(output)
    try:
        if output.exists() and sidecar.exists():
            return int(json.loads(sidecar.read_text())["rows"])
        manifest = json.loads((parts / "manifest.json").read_text())
        return sum(len(p["runs"]) for p in manifest["parts"])
    except (OSError, ValueError, KeyError, TypeError):
        return 0


def read_results(path: str | os.PathLike[str]) -> Any:
    """The rows of an ensemble file (or of the parts of an unfinished one) as a pandas DataFrame.

    Every file is checked against the SHA-256 its manifest records before it is
    read; a corrupted or edited file raises :class:`~rigidmotion.errors.InvalidValueError`
    naming it.
    """
    return read_table(path).to_pandas()


def read_table(path: str | os.PathLike[str]) -> Any:
    """The rows of an ensemble file (or of the parts of an unfinished one) as a pyarrow Table,
    sorted by run (what :func:`read_results` converts; reading it does not import pandas)."""
    import pyarrow as pa

    output, parts, sidecar = store_paths(path)
    _refuse_symlinks(output, parts, sidecar)
    if output.exists():
        if not sidecar.exists():
            raise InvalidValueError(f"cannot verify {output}: its manifest {sidecar} is missing")
        manifest = _read_json(sidecar, "ensemble manifest", f"delete {output} and {sidecar}")
        return _verified_table(output, manifest.get("sha256", ""), sidecar)
    listing = parts / "manifest.json"
    if not listing.exists():
        raise InvalidValueError(f"no ensemble results at {output} (nor unfinished parts in {parts})")
    manifest = _read_json(listing, "parts manifest", f"delete {parts} to start over")
    tables = [_verified_table(parts / p["file"], p["sha256"], listing) for p in manifest.get("parts", [])]
    if not tables:
        raise InvalidValueError(f"the unfinished ensemble in {parts} has no finished runs yet")
    return pa.concat_tables(tables).sort_by("run")
