"""The part files' Arrow tables built from buffers (no pandas import) are ``Table.from_pylist``'s, and
the command's summary from a pyarrow Table is the DataFrame's."""

from __future__ import annotations

import math
import subprocess
import sys
import textwrap
from fractions import Fraction

import numpy as np
import pytest

pa = pytest.importorskip("pyarrow")

from rigidmotion.montecarlo._storage import _table_bytes, row_schema, rows_table  # noqa: E402
from rigidmotion.montecarlo.chunks import COLUMNS  # noqa: E402
from rigidmotion.montecarlo.statistics import summarize  # noqa: E402

PATHS = ["body.mass", "initial.euler_deg.1"]


def _rows(n: int, seed: int, span: int = 300) -> list[dict]:
    """Rows of every kind an ensemble records: ok, invalid (missing values), failed (an error text);
    floats over 10**-span .. 10**span, and with ``span`` 300 an inf, a NaN and a -0.0."""
    rng = np.random.default_rng(seed)
    rows = []
    for i in range(n):
        row = dict.fromkeys(COLUMNS) | {f"value:{p}": None for p in PATHS}
        status = ("ok", "invalid", "failed")[i % 3]
        error = "" if status == "ok" else f"drawn mass {i} < 0: é ∆"
        row.update(run=i, seed=seed, status=status, error=error)
        if status == "ok":
            floats = [c for c in COLUMNS if c not in ("run", "seed", "status", "error", "reason", "steps")]
            row.update({c: float(rng.normal()) * 10.0 ** int(rng.integers(-span, span + 1)) for c in floats})
            row.update(reason="ground_impact", steps=int(rng.integers(0, 2**62)), impact_speed_m_s=None)
            row.update({f"value:{p}": np.float64(rng.normal()) for p in PATHS})
        if i == 4 and span == 300:
            row.update(apogee_time_s=math.inf, impact_x_m=-0.0, t_final_s=math.nan, seed=-(2**63))
        rows.append(row)
    return rows


@pytest.mark.parametrize("n", [0, 1, 7, 64])
def test_the_rows_table_is_from_pylists_and_writes_the_same_bytes(n: int) -> None:
    schema = row_schema(PATHS, "abc")
    rows = _rows(n, 11)
    expected = pa.Table.from_pylist(rows, schema)
    table = rows_table(rows, schema)
    assert table.schema.equals(expected.schema, check_metadata=True)
    assert [c.null_count for c in table.columns] == [c.null_count for c in expected.columns]
    assert repr(table.to_pylist()) == repr(expected.to_pylist())  # repr: NaN equal to NaN, -0.0 apart
    assert _table_bytes(rows, schema) == _table_bytes(expected, schema)


@pytest.mark.parametrize("chunked", [False, True], ids=["runs-shuffled", "chunks-of-runs-in-reverse"])
def test_the_merged_file_is_the_sorted_concatenation_of_the_parts(tmp_path, chunked) -> None:
    # What Table.sort_by gives, whether the parts' rows need sorting (shuffled runs) or only the parts
    # need ordering (an ensemble's chunks: consecutive runs, finished in any order).
    from rigidmotion.montecarlo._storage import EnsembleStore

    rows = _rows(40, 3)
    fingerprint = {"sha256": "f" * 64, "runs": 40, "dispersions": [{"path": p} for p in PATHS], "files": {}}
    store = EnsembleStore(tmp_path / "mc.parquet", fingerprint)
    store.open()
    if chunked:  # chunks of 7 consecutive runs, the last chunk first
        order = np.concatenate([np.arange(k, min(k + 7, 40)) for k in range(35, -1, -7)])
    else:
        order = np.random.default_rng(1).permutation(40)
    parts = [[rows[i] for i in order[k : k + 7]] for k in range(0, 40, 7)]
    for part in parts:
        store.write(part)
    expected = pa.concat_tables(store.tables()).sort_by("run")
    output = store.merge()
    assert output.read_bytes() == _table_bytes(expected, store.schema)


@pytest.mark.parametrize("value", [Fraction(1, 3), True, 2**70])
def test_a_value_of_another_type_takes_from_pylist(value) -> None:
    # from_pylist's own conversion, or its own error, whatever it is
    schema = row_schema(PATHS)
    rows = _rows(3, 2)
    rows[0]["value:body.mass" if not isinstance(value, int) or isinstance(value, bool) else "steps"] = value
    try:
        expected = pa.Table.from_pylist(rows, schema)
    except (pa.ArrowException, TypeError, OverflowError) as exc:
        with pytest.raises(type(exc)):
            rows_table(rows, schema)
    else:
        assert rows_table(rows, schema).equals(expected)


def test_the_summary_of_a_table_is_the_summary_of_its_dataframe() -> None:
    pytest.importorskip("pandas")
    rows = _rows(30, 5, span=3)
    for row in rows:
        if row["status"] == "ok":
            row.update(apogee_time_s=float(row["run"]), impact_x_m=float(row["run"] % 7))
    rows[3]["impact_y_m"] = None  # an ok run without an impact point
    table = rows_table(rows, row_schema(PATHS))
    assert summarize(table) == summarize(table.to_pandas())


def test_the_command_imports_neither_pandas_nor_the_check_cases(tmp_path) -> None:
    from rigidmotion.examples import write_example

    write_example("ballistic", tmp_path)
    (tmp_path / "d.toml").write_text('["body.mass"]\nkind = "normal"\nstd = 0.01\n')
    code = """
        import sys
        from rigidmotion.cli import main
        code = main(["montecarlo", "ballistic.toml", "--runs", "4", "--dispersions", "d.toml",
                     "-o", "mc.parquet", "--quiet", "--executor", "inprocess"])
        unneeded = ("pandas", "pyarrow.compute", "matplotlib", "rigidmotion.verify")
        print(code, sorted(m for m in unneeded if m in sys.modules))
    """
    done = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                          cwd=tmp_path, check=True)  # fmt: skip
    assert done.stdout.strip().splitlines()[-1] == "0 []"
