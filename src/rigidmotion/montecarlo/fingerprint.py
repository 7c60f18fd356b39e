"""The fingerprint of an ensemble: everything that determines its results.

An ensemble's rows depend on the scenario's normalized content, the bytes of every
data file it names (thrust curves, atmosphere tables: the schema's ``path`` keys),
the dispersions with their full parameters, the seed, the run count, and the
versions of rigidmotion and NumPy (whose generators draw the values). The
fingerprint records each of them in a canonical, JSON-serialisable form, so that a
resumed ensemble can be checked against the one that started, and a difference
reported by name (:func:`describe_changes`).

>>> from rigidmotion.montecarlo import Normal
>>> describe_dispersion(Normal(0.2))
'Normal(std=0.2)'
>>> old = {"dispersions": [{"path": "body.mass", "text": "Normal(std=0.2)"}]}
>>> new = {"dispersions": [{"path": "body.mass", "text": "Normal(std=3.0)"}]}
>>> describe_changes(old, new)
["dispersion 'body.mass' changed: Normal(std=0.2) -> Normal(std=3.0)"]
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import types
from collections.abc import Iterator, Mapping
from importlib.metadata import PackageNotFoundError, version
from typing import Any

import numpy as np

from ..scenario.schema import SCHEMA, ArrayOf, Key, Table, Union

__all__ = [
    "FORMAT",
    "canonical_json",
    "describe_changes",
    "describe_dispersion",
    "dispersion_spec",
    "ensemble_fingerprint",
    "scenario_files",
]

#: Version of the layout of the fingerprint and of the part files.
FORMAT = 1


def canonical_json(value: Any) -> str:
    """Sorted keys, no spaces, exact float repr: equal content gives equal text."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), allow_nan=False, default=str)


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _library_version() -> str:
    try:
        return version("rigidmotion")
    except PackageNotFoundError:  # pragma: no cover - running from a source tree
        return "0+unknown"


def _code_digest(code: types.CodeType) -> str:
    """A digest of what a function computes: bytecode, constants, names (not line numbers)."""
    digest = hashlib.sha256(code.co_code)
    for const in code.co_consts:
        digest.update(
            _code_digest(const).encode() if isinstance(const, types.CodeType) else repr(const).encode()
        )
    digest.update(repr(code.co_names).encode())
    return digest.hexdigest()[:16]


def _field_value(value: Any) -> Any:
    if callable(value):
        name = f"{getattr(value, '__module__', '?')}.{getattr(value, '__qualname__', repr(value))}"
        code = getattr(value, "__code__", None)
        return {"function": name, "code": _code_digest(code) if code is not None else None}
    if isinstance(value, np.generic):
        return value.item()
    return value


def dispersion_spec(dispersion: Any) -> dict[str, Any]:
    """The canonical form of a dispersion: its class and every parameter.

    >>> from rigidmotion.montecarlo import Uniform
    >>> dispersion_spec(Uniform(1.0, 2.0))
    {'kind': 'rigidmotion.montecarlo.dispersions.Uniform', 'low': 1.0, 'high': 2.0}
    """
    cls = type(dispersion)
    spec: dict[str, Any] = {"kind": f"{cls.__module__}.{cls.__qualname__}"}
    if dataclasses.is_dataclass(dispersion):
        fields = {f.name: getattr(dispersion, f.name) for f in dataclasses.fields(dispersion)}
    else:
        fields = dict(sorted(vars(dispersion).items()))
    spec.update({name: _field_value(value) for name, value in fields.items()})
    return spec


def describe_dispersion(dispersion: Any) -> str:
    """A short readable form: ``Normal(std=0.2)`` (parameters left at None are omitted)."""
    spec = dispersion_spec(dispersion)
    params = []
    for name, value in spec.items():
        if name == "kind" or value is None:
            continue
        if isinstance(value, dict) and "function" in value:
            value = f"{value['function']} (code {value['code']})"
        params.append(f"{name}={value}")
    return f"{type(dispersion).__name__}({', '.join(params)})"


def _path_keys(data: Any, spec: Any, where: str) -> Iterator[tuple[str, str]]:
    """``(dotted key, relative path)`` of every ``path`` value in normalized ``data``."""
    if isinstance(spec, Key):
        if spec.kind == "path" and isinstance(data, str):
            yield where, data
    elif isinstance(spec, ArrayOf) and isinstance(data, list):
        for i, item in enumerate(data):
            yield from _path_keys(item, spec.item, f"{where}.{i}")
    elif isinstance(spec, Union) and isinstance(data, dict):
        variant = spec.variants.get(data.get(spec.tag))
        if variant is not None:
            yield from _path_keys(data, variant, where)
    elif isinstance(spec, Table) and isinstance(data, dict):
        for name, child in spec.keys.items():
            if name in data:
                yield from _path_keys(data[name], child, f"{where}.{name}" if where else name)


def scenario_files(data: Mapping[str, Any], source: Any) -> dict[str, dict[str, str]]:
    """The data files a scenario names, with the SHA-256 of their bytes, by dotted key.

    For a source that holds the files it read (:attr:`~rigidmotion.scenario.checks.Source.files`,
    an ensemble's snapshot), the digest of the very bytes that were parsed; otherwise the
    file is read and hashed here. A file that cannot be read is recorded as ``"unreadable"``
    (a later change is still detected).
    """
    files = {}
    held = getattr(source, "files", None) or {}
    for key, relative in _path_keys(data, SCHEMA, ""):
        if (relative, "sha256") in held:
            files[key] = {"file": relative, "sha256": held[(relative, "sha256")]}
            continue
        try:
            with source.path(relative) as path:
                digest = _sha256(path.read_bytes())
        except OSError:
            digest = "unreadable"
        files[key] = {"file": relative, "sha256": digest}
    return files


def ensemble_fingerprint(
    scenario: Any, dispersions: Mapping[str, Any], runs: int, seed: int
) -> dict[str, Any]:
    """The fingerprint of an ensemble (JSON-serialisable; ``"sha256"`` digests the rest)."""
    data = scenario.data
    record: dict[str, Any] = {
        "format": FORMAT,
        "rigidmotion": _library_version(),
        "numpy": np.__version__,
        "runs": int(runs),
        "seed": int(seed),
        "scenario": {"sha256": _sha256(canonical_json(data).encode()), "data": data},
        "files": scenario_files(data, scenario.source),
        "dispersions": [
            {"path": path, "spec": dispersion_spec(d), "text": describe_dispersion(d)}
            for path, d in dispersions.items()
        ],
    }
    record["sha256"] = _sha256(canonical_json(record).encode())
    return json.loads(canonical_json(record))  # the form it has once read back from a file


def _data_changes(old: Any, new: Any, where: str) -> list[str]:
    if isinstance(old, dict) and isinstance(new, dict):
        out = []
        for key in sorted(set(old) | set(new), key=str):
            sub = f"{where}.{key}" if where else str(key)
            out += _data_changes(old.get(key), new.get(key), sub)
        return out
    if isinstance(old, list) and isinstance(new, list) and len(old) == len(new):
        return [
            c
            for i, (a, b) in enumerate(zip(old, new, strict=True))
            for c in _data_changes(a, b, f"{where}.{i}")
        ]
    return [] if old == new else [f"scenario value '{where}' changed: {old!r} -> {new!r}"]


def _dispersion_changes(old: list[dict], new: list[dict]) -> list[str]:
    before = {d["path"]: d for d in old}
    after = {d["path"]: d for d in new}
    out = [f"dispersion '{p}' removed (was {before[p]['text']})" for p in before if p not in after]
    out += [f"dispersion '{p}' added: {after[p]['text']}" for p in after if p not in before]
    for path in before.keys() & after.keys():
        a, b = before[path], after[path]
        if a.get("spec") != b.get("spec") or a["text"] != b["text"]:
            out.append(f"dispersion '{path}' changed: {a['text']} -> {b['text']}")
    if not out and [d["path"] for d in old] != [d["path"] for d in new]:
        out.append(f"dispersion order changed (values are drawn in order): {list(before)} -> {list(after)}")
    return sorted(out)


def describe_changes(old: Mapping[str, Any], new: Mapping[str, Any]) -> list[str]:
    """What differs between two fingerprints, one readable line per difference."""
    out = []
    for key, what in (("format", "file format"), ("rigidmotion", "rigidmotion version"),
                      ("numpy", "numpy version"), ("runs", "runs"), ("seed", "seed")):  # fmt: skip
        if old.get(key) != new.get(key):
            out.append(f"{what} changed: {old.get(key)!r} -> {new.get(key)!r}")
    old_sc, new_sc = old.get("scenario", {}), new.get("scenario", {})
    if old_sc.get("sha256") != new_sc.get("sha256"):
        changes = _data_changes(old_sc.get("data"), new_sc.get("data"), "")
        out += changes or ["scenario content changed"]
    old_files, new_files = old.get("files", {}), new.get("files", {})
    for key in sorted(old_files.keys() | new_files.keys()):
        a, b = old_files.get(key), new_files.get(key)
        if a != b:
            name = (b or a)["file"]
            was = a["sha256"][:12] if a else "none"
            now = b["sha256"][:12] if b else "none"
            out.append(f"data file '{key}' ({name}) changed: sha256 {was}... -> {now}...")
    out += _dispersion_changes(old.get("dispersions", []), new.get("dispersions", []))
    if not out and old.get("sha256") != new.get("sha256"):
        out.append("the ensemble settings changed")
    return out
