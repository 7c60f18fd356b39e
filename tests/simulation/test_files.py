"""Tests of trajectory files: exact round trips, atomic writing (including a writer
killed mid-write) and rejection of truncated or corrupt files."""

from __future__ import annotations

import contextlib
import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rigidmotion import AngularVelocity, InvalidTypeError, InvalidValueError, Quaternion, Vector
from rigidmotion.simulation import MissingDependencyError, Trajectory, TrajectoryFileError, atomic_write

# A deterministic trajectory builder, run both here and in the writer subprocesses.
BUILDER = """
import numpy as np
from rigidmotion.simulation import Trajectory

def build(n):
    t = np.linspace(0.0, 50.0, n)
    angle = 0.3 * t
    half = 0.5 * angle
    quaternion = np.column_stack([np.cos(half), np.zeros(n), np.zeros(n), np.sin(half)])
    position = np.column_stack([10.0 * t, np.sin(t), 200.0 * t - 4.9 * t * t])
    velocity = np.column_stack([np.full(n, 10.0), np.cos(t), 200.0 - 9.8 * t])
    rates = np.column_stack([np.zeros(n), np.zeros(n), np.full(n, 0.3)])
    probes = {"mach": np.abs(velocity[:, 2]) / 340.0}
    metadata = {"scenario": "kill test", "n": n}
    return Trajectory(t, position, velocity, quaternion, rates, probes=probes, metadata=metadata)
"""
_namespace: dict = {}
exec(BUILDER, _namespace)
build = _namespace["build"]

FORMATS = ["csv", "parquet"]


def needs(fmt: str) -> None:
    if fmt == "parquet":
        pytest.importorskip("pyarrow")


def stateful_6dof() -> Trajectory:
    rng = np.random.default_rng(11)
    n = 30
    quats = [list(Quaternion(*rng.normal(size=4).tolist()).normalized()) for _ in range(n)]
    return Trajectory(
        np.sort(rng.uniform(-5.0, 5.0, n)),
        rng.normal(size=(n, 3)) * 1e5,
        rng.normal(size=(n, 3)) * 1e-7,
        quats,
        rng.normal(size=(n, 3)),
        variables={
            "fuel_kg": rng.uniform(0, 1, n),
            "spin": rng.normal(size=(n, 3)),
            "gimbal": quats[::-1],
        },
        variable_kinds={"spin": "angular_velocity"},
        probes={
            "mach": np.where(np.arange(n) % 7 == 0, np.nan, 0.3),
            "force": rng.normal(size=(n, 3)),
            "q_inf": np.full(n, np.inf),
        },
        metadata={
            "scenario": "Gießen ✓",
            "rtol": 1e-9,
            "events": [{"name": "apogee", "time": 0.1}],
            "ok": True,
            "none": None,
        },
    )


def three_dof() -> Trajectory:
    return Trajectory([0.0, 0.5, 0.5, 1.0], np.arange(12.0).reshape(4, 3), -np.arange(12.0).reshape(4, 3))


def bits(array: np.ndarray) -> list[int]:
    return np.ascontiguousarray(array, dtype=np.float64).view(np.uint64).ravel().tolist()


def write(traj: Trajectory, path: Path, fmt: str) -> Path:
    return traj.to_csv(path) if fmt == "csv" else traj.to_parquet(path)


# ---------------------------------------------------------------------- round trips
@pytest.mark.parametrize("fmt", FORMATS)
@pytest.mark.parametrize(
    "make", [stateful_6dof, three_dof, lambda: build(50)], ids=["stateful", "3dof", "6dof"]
)
def test_round_trip_is_exact(tmp_path, fmt, make):
    needs(fmt)
    traj = make()
    loaded = Trajectory.load(write(traj, tmp_path / f"run.{fmt}", fmt))
    assert loaded == traj
    for a, b in [(traj.t, loaded.t), (traj.position, loaded.position), (traj.velocity, loaded.velocity)]:
        assert bits(a) == bits(b)
    if traj.kind == "6dof":
        assert bits(traj.quaternion) == bits(loaded.quaternion)
        assert loaded.states() == traj.states()
    assert loaded.variable_kinds == traj.variable_kinds and loaded.metadata == traj.metadata


finite = st.floats(allow_nan=False, allow_infinity=False, width=64)


@settings(max_examples=30, deadline=None)
@given(
    st.integers(1, 6).flatmap(
        lambda n: st.tuples(
            st.lists(finite, min_size=n, max_size=n),
            st.lists(finite, min_size=6 * n, max_size=6 * n),
            st.lists(st.floats(width=64), min_size=n, max_size=n),
        )
    )
)
def test_csv_round_trip_is_bitwise_for_any_floats(data):
    times, values, probe = data
    n = len(times)
    state = np.array(values).reshape(n, 6)
    traj = Trajectory(sorted(times), state[:, :3], state[:, 3:], probes={"p": probe})
    with tempfile.TemporaryDirectory() as directory:
        loaded = Trajectory.load(traj.to_csv(Path(directory) / "t.csv"))
    assert bits(loaded.t) == bits(traj.t) and bits(loaded.position) == bits(traj.position)
    assert bits(loaded.velocity) == bits(traj.velocity)
    assert np.array_equal(loaded.probes["p"], traj.probes["p"], equal_nan=True)


def test_csv_layout_and_pandas_can_read_it_with_no_options(tmp_path):
    traj = stateful_6dof()
    path = traj.to_csv(tmp_path / "run.csv")
    names = path.read_text(encoding="utf-8").splitlines()[0]
    header = json.loads((tmp_path / "run.json").read_text(encoding="utf-8"))
    assert header["rows"] == 30 and header["version"] == 2
    assert header["variables"]["spin"] == "angular_velocity" and header["columns"] == names.split(",")
    assert names.startswith("t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,speed_m_s,qw_-,qx_-,qy_-,qz_-,p_rad_s")
    assert "#" not in path.read_text(encoding="utf-8")
    pd = pytest.importorskip("pandas")
    frame = pd.read_csv(path)
    assert frame.shape == (30, len(header["columns"]))
    assert frame["x_m"].tolist() == traj.position[:, 0].tolist()


def test_every_column_name_carries_a_unit_probes_included(tmp_path):
    traj = Trajectory(
        [0.0, 1.0], [[0, 0, 0], [1, 0, 0]], [[1, 0, 0], [1, 0, 0]],
        probes={"altitude": [0.0, 0.0], "mach": [0.1, 0.1], "wind": [[0, 0, 0], [1, 1, 1]], "raw": [1, 2]},
        metadata={"units": {"altitude": "m", "mach": "-", "wind": "m/s", "density": "kg/m^3"}},
    )  # fmt: skip
    names = traj.to_csv(tmp_path / "run.csv").read_text().splitlines()[0].split(",")
    assert names[8:] == ["altitude_m", "mach_-", "wind_x_m_s", "wind_y_m_s", "wind_z_m_s", "raw_-"]
    assert Trajectory.load(tmp_path / "run.csv") == traj


# ---------------------------------------------------------------------- atomic writes
class BoomError(Exception):
    pass


def failing_writer(handle):
    handle.write(b"partial data")
    raise BoomError("disk on fire")


def test_an_exception_mid_write_leaves_no_file_and_no_litter(tmp_path):
    with pytest.raises(BoomError):
        atomic_write(tmp_path / "new.csv", failing_writer)
    assert list(tmp_path.iterdir()) == []


def test_an_exception_mid_write_keeps_the_previous_file(tmp_path):
    previous = three_dof()
    path = previous.to_csv(tmp_path / "run.csv")
    before = path.read_bytes()
    with pytest.raises(BoomError):
        atomic_write(path, failing_writer)
    assert path.read_bytes() == before and Trajectory.load(path) == previous
    assert sorted(tmp_path.iterdir()) == [path, tmp_path / "run.json"]


def test_an_exception_inside_a_trajectory_writer_keeps_the_previous_file(tmp_path, monkeypatch):
    previous = three_dof()
    path = previous.to_csv(tmp_path / "run.csv")

    def broken_fsync(fd):
        raise OSError("simulated I/O error during fsync")

    monkeypatch.setattr(os, "fsync", broken_fsync)
    with pytest.raises(OSError, match="simulated"):
        build(100).to_csv(path)
    monkeypatch.undo()
    assert Trajectory.load(path) == previous
    assert sorted(tmp_path.iterdir()) == [tmp_path / "run.csv", tmp_path / "run.json"]


def test_atomic_write_content_kinds_and_modes(tmp_path):
    assert atomic_write(tmp_path / "a", "text ✓").read_text(encoding="utf-8") == "text ✓"
    assert atomic_write(tmp_path / "b", b"\x00\x01").read_bytes() == b"\x00\x01"
    assert atomic_write(tmp_path / "c", lambda f: f.write(b"cb")).read_bytes() == b"cb"
    mask = os.umask(0o022)
    os.umask(mask)
    assert (tmp_path / "a").stat().st_mode & 0o777 == 0o666 & ~mask
    os.chmod(tmp_path / "a", 0o600)
    atomic_write(tmp_path / "a", "new")
    assert (tmp_path / "a").stat().st_mode & 0o777 == 0o600


def test_atomic_write_rejects_bad_destinations(tmp_path):
    with pytest.raises(InvalidValueError, match=r"directory '.*missing' does not exist"):
        atomic_write(tmp_path / "missing" / "x.csv", b"")
    with pytest.raises(InvalidValueError, match="is a directory"):
        atomic_write(tmp_path, b"")
    with pytest.raises(InvalidTypeError, match=r"path must be a str or os\.PathLike, got 3"):
        atomic_write(3, b"")
    with pytest.raises(InvalidTypeError, match="content must be bytes, str or a callable"):
        atomic_write(tmp_path / "x", 3.0)


def run_until(predicate, process, timeout=60.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        if process.poll() is not None:
            raise AssertionError(f"writer exited early: {process.communicate()}")
        time.sleep(0.0005)
    return False


def temporaries(directory: Path) -> list[Path]:
    return [p for p in directory.iterdir() if p.name.endswith(".tmp")]


def assert_litter_rejected(directory: Path, destination: Path, complete: Trajectory | None = None) -> None:
    """Leftover temporaries are refused by name, and by content unless the kill came
    after the data were complete (then they must hold exactly ``complete``)."""
    for leftover in temporaries(directory):
        assert leftover.name.startswith(f".{destination.name}.")
        with pytest.raises(TrajectoryFileError, match=r"unknown extension '\.tmp'"):
            Trajectory.load(leftover)
        renamed = leftover.with_name("renamed" + destination.suffix)
        leftover.rename(renamed)
        if complete is None:
            with pytest.raises(TrajectoryFileError):
                Trajectory.load(renamed)
        else:
            with contextlib.suppress(TrajectoryFileError):
                assert Trajectory.load(renamed) == complete


@pytest.mark.parametrize("existing", [True, False], ids=["previous-file", "no-file"])
def test_a_writer_killed_half_way_leaves_the_previous_file_or_none(tmp_path, existing):
    destination, marker = tmp_path / "run.csv", tmp_path / "half-written"
    previous = three_dof()
    if existing:
        previous.to_csv(destination)
    script = BUILDER + (
        "import sys, time\nfrom pathlib import Path\nfrom rigidmotion.simulation import atomic_write\n"
        "import io\ntarget, marker = Path(sys.argv[1]), Path(sys.argv[2])\n"
        "scratch = Path(sys.argv[3])\nbuild(2000).to_csv(scratch)\ndata = scratch.read_bytes()\n"
        "def writer(handle):\n"
        "    handle.write(data[: len(data) // 2]); handle.flush(); marker.write_text('half')\n"
        "    time.sleep(120)\n    handle.write(data[len(data) // 2 :])\n"
        "atomic_write(target, writer)\n"
    )
    scratch = tmp_path / "scratch" / "full.csv"
    scratch.parent.mkdir()
    process = subprocess.Popen([sys.executable, "-c", script, str(destination), str(marker), str(scratch)])
    try:
        assert run_until(marker.exists, process), "the writer never reached the middle of its write"
        assert temporaries(tmp_path), "no temporary file while writing"
    finally:
        process.send_signal(signal.SIGKILL)
        process.wait()
    if existing:
        assert Trajectory.load(destination) == previous
    else:
        assert not destination.exists()
    assert_litter_rejected(tmp_path, destination)


@pytest.mark.parametrize("fmt", FORMATS)
def test_a_trajectory_writer_killed_mid_write_never_leaves_a_loadable_partial_file(tmp_path, fmt):
    needs(fmt)
    destination = tmp_path / f"run.{fmt}"
    n = 20000
    script = BUILDER + (
        f"import sys\ntraj = build(int(sys.argv[2]))\nwhile True:\n    traj.to_{fmt}(sys.argv[1])\n"
    )
    process = subprocess.Popen([sys.executable, "-c", script, str(destination), str(n)])
    try:
        # A CSV file is complete with its sidecar (written second): wait for both.
        complete = destination.with_suffix(".json") if fmt == "csv" else destination
        assert run_until(complete.exists, process), "the writer never finished a first file"
        assert run_until(lambda: bool(temporaries(tmp_path)), process), "never saw a write in progress"
    finally:
        process.send_signal(signal.SIGKILL)
        process.wait()
    expected = build(n)
    assert Trajectory.load(destination) == expected
    assert_litter_rejected(tmp_path, destination, complete=expected)


# ---------------------------------------------------------------------- rejection
@pytest.fixture
def csv_bytes(tmp_path) -> bytes:
    return build(20).to_csv(tmp_path / "good.csv").read_bytes()


@pytest.fixture
def sidecar_bytes(tmp_path, csv_bytes) -> bytes:
    return (tmp_path / "good.json").read_bytes()


def cut_after_names(data):
    return data[: data.index(b"\n") + 1]


def cut_rows(data):
    return b"".join(data.splitlines(keepends=True)[:-3])


def cut_mid_number(data):
    return data[:-4] + b"\n"


def cut_mid_row(data):
    return data[: data.rstrip().rindex(b",") - 30]


def change_a_digit(data):
    i = data.index(b"\n") + 40
    return data[:i] + (b"7" if data[i : i + 1] != b"7" else b"3") + data[i + 1 :]


@pytest.mark.parametrize(
    ("damage", "message"),
    [
        (cut_after_names, r"it holds 0 rows of data; its header promises 20"),
        (cut_rows, r"it holds 17 rows of data; its header promises 20"),
        (cut_mid_number, r"do not match the checksum in its header \(truncated, corrupt or edited file\)"),
        (cut_mid_row, r"data rows do not parse \(truncated or corrupt file\)"),
        (change_a_digit, r"do not match the checksum"),
        (lambda d: d.replace(b"x_m,", b"X_m,", 1), r"columns .* do not match the header"),
        (lambda d: b"# rigidmotion-trajectory {}\n" + d, r"a version 1 file .* older rigidmotion"),
        (lambda d: b"\xff\xfe" + d, r"not UTF-8 text"),
        (lambda d: b"", r"columns \[''\] do not match the header"),
    ],
)
def test_load_rejects_truncated_or_corrupt_csv(tmp_path, csv_bytes, sidecar_bytes, damage, message):
    path = tmp_path / "bad.csv"
    path.write_bytes(damage(csv_bytes))
    (tmp_path / "bad.json").write_bytes(sidecar_bytes)
    with pytest.raises(TrajectoryFileError, match=message) as info:
        Trajectory.load(path)
    assert isinstance(info.value, InvalidValueError) and "bad.csv" in str(info.value)


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda h: h["metadata"].update(reason="end_time"), r"data or header do not match the checksum"),
        (
            lambda h: h["metadata"]["events"].append({"name": "apogee", "time": 9.0}),
            r"do not match the checksum",
        ),
        (lambda h: h.update(version=1), r"format version 1 is not supported"),
        (lambda h: h.update(kind="7dof"), r"header kind '7dof'"),
        (lambda h: h.update(rows="20"), r"header entry 'rows' is missing or not a int"),
        (lambda h: h.update(format="other"), r"does not describe a 'rigidmotion.trajectory' file"),
    ],
)
def test_load_rejects_an_edited_sidecar(tmp_path, csv_bytes, sidecar_bytes, edit, message):
    header = json.loads(sidecar_bytes)
    header["metadata"]["events"] = header["metadata"].get("events", [])
    edit(header)
    (tmp_path / "good.json").write_text(json.dumps(header))
    with pytest.raises(TrajectoryFileError, match=message):
        Trajectory.load(tmp_path / "good.csv")


def test_an_edited_reason_in_a_real_run_is_refused(tmp_path):
    metadata = {"reason": "ground_impact", "events": [{"name": "ground", "time": 1.0}]}
    traj = Trajectory([0.0, 1.0], [[0, 0, 1], [0, 0, 0]], [[0, 0, -1], [0, 0, -1]], metadata=metadata)
    traj.to_csv(tmp_path / "run.csv")
    sidecar = tmp_path / "run.json"
    sidecar.write_text(sidecar.read_text().replace("ground_impact", "end_time"))
    with pytest.raises(TrajectoryFileError, match="edited file"):
        Trajectory.load(tmp_path / "run.csv")


def test_load_rejects_a_missing_or_corrupt_sidecar(tmp_path, csv_bytes):
    (tmp_path / "good.json").unlink()
    with pytest.raises(TrajectoryFileError, match=r"its header file '.*good.json' is missing"):
        Trajectory.load(tmp_path / "good.csv")
    (tmp_path / "good.json").write_text("{not json")
    with pytest.raises(TrajectoryFileError, match=r"good.json' cannot be read \(truncated or corrupt file\)"):
        Trajectory.load(tmp_path / "good.csv")


def test_load_rejects_invalid_data_behind_a_valid_checksum(tmp_path, csv_bytes, sidecar_bytes):
    from rigidmotion.simulation._formats import _digest

    lines = csv_bytes.decode().splitlines()
    header = json.loads(sidecar_bytes)
    rows = [line.split(",") for line in lines[1:]]
    rows[5][8] = "2.0"  # qw = 2: not a unit quaternion
    header["sha256"] = _digest(header, np.array(rows, dtype=np.float64))
    (tmp_path / "bad.csv").write_text("\n".join([lines[0], *(",".join(r) for r in rows)]) + "\n")
    (tmp_path / "bad.json").write_text(json.dumps(header))
    with pytest.raises(TrajectoryFileError, match=r"not a valid trajectory: quaternion rows must be unit"):
        Trajectory.load(tmp_path / "bad.csv")


def test_load_rejects_unknown_extensions_and_missing_files(tmp_path):
    with pytest.raises(TrajectoryFileError, match=r"unknown extension '.txt'; expected one of \['.csv'"):
        Trajectory.load(tmp_path / "run.txt")
    with pytest.raises(TrajectoryFileError, match=r"'.*absent.csv': there is no such file") as info:
        Trajectory.load(tmp_path / "absent.csv")
    assert not isinstance(info.value, FileNotFoundError)
    with pytest.raises(TrajectoryFileError, match=r"a folder without a manifest.json"):
        Trajectory.load(tmp_path)
    with pytest.raises(InvalidValueError, match=r"cannot be named .*run.json.*: .json is its sidecar"):
        three_dof().to_csv(tmp_path / "run.json")


def test_load_rejects_truncated_or_foreign_parquet(tmp_path):
    pa = pytest.importorskip("pyarrow")
    pq = pytest.importorskip("pyarrow.parquet")
    good = build(20).to_parquet(tmp_path / "good.parquet")
    data = good.read_bytes()
    (tmp_path / "cut.parquet").write_bytes(data[: len(data) // 2])
    with pytest.raises(TrajectoryFileError, match=r"cannot be read as Parquet \(truncated or corrupt file\)"):
        Trajectory.load(tmp_path / "cut.parquet")
    table = pq.read_table(good)
    pq.write_table(table.replace_schema_metadata({}), tmp_path / "foreign.parquet")
    with pytest.raises(
        TrajectoryFileError, match=r"no 'rigidmotion\.trajectory' entry in its schema metadata"
    ):
        Trajectory.load(tmp_path / "foreign.parquet")
    changed = table.set_column(1, "x_m", pa.array(np.asarray(table["x_m"]) + 1.0))
    pq.write_table(changed.replace_schema_metadata(table.schema.metadata), tmp_path / "changed.parquet")
    with pytest.raises(TrajectoryFileError, match="do not match the checksum"):
        Trajectory.load(tmp_path / "changed.parquet")
    header = json.loads(table.schema.metadata[b"rigidmotion.trajectory"])
    header["metadata"]["scenario"] = "edited"
    edited = table.replace_schema_metadata({b"rigidmotion.trajectory": json.dumps(header).encode()})
    pq.write_table(edited, tmp_path / "edited.parquet")
    with pytest.raises(TrajectoryFileError, match="data or header do not match the checksum"):
        Trajectory.load(tmp_path / "edited.parquet")
    ints = table.set_column(1, "x_m", pa.array(np.zeros(20, dtype=np.int64)))
    pq.write_table(ints.replace_schema_metadata(table.schema.metadata), tmp_path / "ints.parquet")
    with pytest.raises(TrajectoryFileError, match="column 'x_m' has type int64, expected double"):
        Trajectory.load(tmp_path / "ints.parquet")


# ---------------------------------------------------------------------- optional dependencies
@pytest.mark.parametrize(
    ("module", "call"),
    [
        ("pandas", lambda traj, path: traj.to_dataframe()),
        ("pyarrow", lambda traj, path: traj.to_parquet(path / "x.parquet")),
        ("pyarrow", lambda traj, path: Trajectory.load(path / "existing.parquet")),
    ],
)
def test_missing_optional_dependencies_name_the_extra(tmp_path, monkeypatch, module, call):
    traj = three_dof()
    (tmp_path / "existing.parquet").write_bytes(b"PAR1")  # so that load reaches the Parquet reader
    monkeypatch.setitem(sys.modules, module, None)
    if module == "pyarrow":
        monkeypatch.setitem(sys.modules, "pyarrow.parquet", None)
    with pytest.raises(
        MissingDependencyError, match=rf"'{module}'.*pip install 'rigidmotion\[data\]'"
    ) as info:
        call(traj, tmp_path)
    assert isinstance(info.value, ImportError)


def test_csv_needs_no_optional_dependency(tmp_path, monkeypatch):
    for module in ("pandas", "pyarrow", "pyarrow.parquet"):
        monkeypatch.setitem(sys.modules, module, None)
    traj = stateful_6dof()
    assert Trajectory.load(traj.to_csv(tmp_path / "run.csv")) == traj


def test_loaded_probe_values_keep_nan_and_infinity(tmp_path):
    loaded = Trajectory.load(stateful_6dof().to_csv(tmp_path / "run.csv"))
    assert math.isnan(loaded.probes["mach"][0]) and loaded.probes["q_inf"][0] == math.inf
    assert type(loaded.state_at(0).spin) is AngularVelocity and type(loaded.state_at(0).gimbal) is Quaternion
    assert isinstance(loaded.state_at(0).position, Vector)
