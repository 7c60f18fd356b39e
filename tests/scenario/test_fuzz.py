"""Fuzz test: mutated built-in scenarios never give a Python traceback.

A seeded mutator takes each built-in scenario in ``rigidmotion/examples``, parses it,
applies one to three random mutations (delete a key, change a type, huge, tiny, NaN,
negative or infinite numbers, deeply nested tables, strings, arrays of the wrong
length, garbage bytes in the text) and runs ``rigidmotion validate`` on the result,
in-process. Every case must end with exit code 0 (the file is still valid) or 2 (the
file is refused with a message naming it), and standard error must never hold a
traceback.
"""

from __future__ import annotations

import contextlib
import copy
import io
import json
import math
import random
import shutil
import tomllib
from importlib.resources import files
from pathlib import Path
from typing import Any

import pytest

from rigidmotion import cli

EXAMPLES = files("rigidmotion.examples")
SCENARIOS = sorted(p.name for p in EXAMPLES.iterdir() if p.name.endswith(".toml"))
CASES_PER_SCENARIO = 150
SEED = 20240613

_NUMBERS = [0, -1, -1e300, 1e300, 2**63, 10**400, 5e-324, -5e-324, 1e-310, math.nan, math.inf,
            -math.inf, 0.5, 3, -0.0, 1e12]  # fmt: skip
_OTHERS = ["", "x" * 5000, "RK4", "rk4", "\u00e9\u00e8", True, [], [1.0], [1.0, 2.0], [[1.0, 2.0, 3.0]],
           [1.0, 2.0, 3.0, 4.0, 5.0], {}, {"model": "uniform"}, ["a", "b"], [0.0, 0.0, 0.0]]  # fmt: skip


# ---------------------------------------------------------------------- a small TOML writer
class Nested:
    """A value nested ``depth`` levels deep (tables or arrays), written as text."""

    def __init__(self, depth: int, tables: bool) -> None:
        self.depth, self.tables = depth, tables

    def text(self) -> str:
        if self.tables:
            return "{a = " * self.depth + "1" + "}" * self.depth
        return "[" * self.depth + "1" + "]" * self.depth


def _key(name: str) -> str:
    return json.dumps(name)


def _value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        return "[" + ", ".join(_value(item) for item in value) + "]"
    if isinstance(value, Nested):
        return value.text()
    if isinstance(value, dict):
        return "{" + ", ".join(f"{_key(k)} = {_value(v)}" for k, v in value.items()) + "}"
    raise TypeError(type(value))  # pragma: no cover - the mutator makes only TOML values


def dump(data: dict[str, Any]) -> str:
    """TOML text of ``data`` (every top-level key as ``key = inline value``)."""
    return "".join(f"{_key(k)} = {_value(v)}\n" for k, v in data.items())


# ---------------------------------------------------------------------- the mutator
def _paths(node: Any, prefix: tuple = ()) -> list[tuple]:
    out = [prefix] if prefix else []
    if isinstance(node, dict):
        for k, v in node.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += _paths(v, (*prefix, i))
    return out


def _parent(data: Any, path: tuple) -> Any:
    for step in path[:-1]:
        data = data[step]
    return data


def _replacement(rng: random.Random, old: Any) -> Any:
    choice = rng.random()
    if choice < 0.45:
        return rng.choice(_NUMBERS)
    if choice < 0.55 and isinstance(old, int | float) and not isinstance(old, bool):
        return -old if rng.random() < 0.5 else old * rng.choice([1e6, 1e-6, 1e300])
    if choice < 0.6:
        return Nested(rng.choice([5, 50, 3000]), rng.random() < 0.5)
    return rng.choice(_OTHERS)


def mutate(rng: random.Random, data: dict[str, Any]) -> dict[str, Any]:
    """One to three random mutations of a copy of ``data``."""
    data = copy.deepcopy(data)
    for _ in range(rng.randint(1, 3)):
        paths = _paths(data)
        path = rng.choice(paths)
        parent = _parent(data, path)
        if rng.random() < 0.25:
            del parent[path[-1]]
        elif rng.random() < 0.1 and isinstance(parent, dict):
            parent[rng.choice(["extra", "mas", "t_end", "model"])] = _replacement(rng, None)
        else:
            parent[path[-1]] = _replacement(rng, parent[path[-1]])
    return data


def _garbage(rng: random.Random, text: bytes) -> bytes:
    position = rng.randrange(len(text))
    junk = bytes(rng.randrange(256) for _ in range(rng.randint(1, 20)))
    return text[:position] + junk + text[position:]


def _validate(path: Path) -> tuple[int, str]:
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            code = cli.main(["validate", str(path)])
        except SystemExit as exc:  # pragma: no cover - argparse only, never for a file
            code = exc.code
    return code, err.getvalue()


@pytest.mark.parametrize("name", SCENARIOS)
def test_mutated_scenarios_never_give_a_traceback(name, tmp_path):
    for data_file in EXAMPLES.iterdir():
        if data_file.name.endswith(".csv"):
            shutil.copyfile(str(data_file), tmp_path / data_file.name)
    original = EXAMPLES.joinpath(name).read_bytes()
    data = tomllib.loads(original.decode())
    rng = random.Random(f"{SEED}-{name}")
    outcomes = {0: 0, 2: 0}
    for case in range(CASES_PER_SCENARIO):
        path = tmp_path / f"case{case}.toml"
        if case % 10 == 9:
            path.write_bytes(_garbage(rng, original))
        else:
            path.write_text(dump(mutate(rng, data)), encoding="utf-8")
        code, err = _validate(path)
        assert "Traceback" not in err, f"case {case}:\n{path.read_text(errors='replace')[:2000]}\n{err}"
        assert code in (0, 2), f"case {case}: exit {code}\n{err}"
        if code == 2:
            assert str(path) in err, f"case {case}: the message does not name the file:\n{err}"
            assert max(len(line) for line in err.splitlines()) < 600, f"case {case}: message too long"
        outcomes[code] += 1
    # The mutator is meant to break files: most cases must be refused, some stay valid.
    assert outcomes[2] > CASES_PER_SCENARIO // 2
