"""The command line end to end, in subprocesses: outputs exist, load back and hold physical values."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import rigidmotion
from rigidmotion import examples
from rigidmotion.cli import EXIT_BAD_INPUT, main
from rigidmotion.environment import StandardAtmosphere1976
from rigidmotion.simulation import Trajectory, TrajectoryFileError

G = 9.80665


#: Longest wall time one engine's cold compile took on this machine class: about 9 minutes at a
#: load average of 7-8 on 2 cores (15-70 s of CPU time at a quarter of a core; the session notes).
#: A command compiles at most one engine: ``rigidmotion run`` of one scenario needs the engine of
#: its features, whose fixed-step 1 ms warm-up run it covers.
COLD_COMPILE_WALL_S = 540.0
#: A command's timeout: a cold compile, plus a minute for the process start and the run itself
#: (seconds under that load), so that only a hung child hits it.
COMMAND_TIMEOUT_S = COLD_COMPILE_WALL_S + 60.0


def child_environment(*first: Path) -> dict[str, str]:
    """This process's environment for a child Python: the ``first`` folders, then the rigidmotion
    under test, then the inherited ``PYTHONPATH``, every entry absolute (a relative entry would name
    another folder from the child's working directory, and an installed copy would be imported)."""
    package_root = Path(rigidmotion.__file__).resolve().parents[1]
    inherited = [Path(p).resolve() for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
    path = os.pathsep.join(str(p) for p in (*first, package_root, *inherited))
    return {**os.environ, "PYTHONPATH": path}


def cli(*args: str, cwd: Path, env: dict | None = None) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "rigidmotion", *args]
    env = child_environment() if env is None else env
    return subprocess.run(command, cwd=cwd, capture_output=True, text=True, timeout=COMMAND_TIMEOUT_S,
                          env=env)  # fmt: skip


def test_a_child_process_imports_the_rigidmotion_under_test(tmp_path, monkeypatch):
    # Even when this process found it through a relative PYTHONPATH entry (or an installed copy
    # lies elsewhere): the child starts in another folder.
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(["src", os.environ.get("PYTHONPATH", "")]))
    code = "import rigidmotion, os; print(rigidmotion.__file__); print(os.environ['RIGIDMOTION_CACHE_DIR'])"
    result = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True,
                            env=child_environment(), timeout=COMMAND_TIMEOUT_S)  # fmt: skip
    assert result.returncode == 0, result.stderr
    expected = [str(Path(rigidmotion.__file__).resolve()), os.environ["RIGIDMOTION_CACHE_DIR"]]
    assert result.stdout.split() == expected


def write_example(name: str, folder: Path) -> Path:
    """The example copied into ``folder`` in-process (the example command is tested in test_commands)."""
    return examples.write_example(name, folder)[0]


def has(module: str) -> bool:
    try:
        __import__(module)
    except ImportError:
        return False
    return True


# ---------------------------------------------------------------------- the built-in example
def test_the_built_in_example_runs_and_writes_everything(tmp_path):
    result = cli("run", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    out = tmp_path / "rigidmotion-output"
    for label in ("apogee", "max speed", "max Mach", "flight time", "landing", "final attitude",
                  "max dynamic pressure", "max acceleration"):
        assert label in result.stdout
    traj = Trajectory.load(out / "trajectory.csv")
    if has("pyarrow"):
        assert Trajectory.load(out / "trajectory.parquet") == traj
    if has("matplotlib"):
        for name in ("altitude", "velocity", "trajectory_3d", "attitude", "body_rates", "probes"):
            assert (out / f"{name}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    summary = json.loads((out / "summary.json").read_text())
    assert summary["termination"] == "ground_impact" and traj.kind == "6dof"

    # Mass depletion: 11 kg dry plus 4.5 kg of propellant, all burnt after 4.5 s.
    mass, t = traj.probes["mass"], traj.t
    assert mass[0] == pytest.approx(15.5, rel=1e-15) and np.all(mass[t >= 4.5] == 11.0)
    assert np.all(np.diff(mass) <= 0.0)
    # Mach = airspeed / USSA76 speed of sound at the sample's altitude (flat Earth, z).
    sound = StandardAtmosphere1976().speed_of_sound(traj.position[:, 2])
    np.testing.assert_allclose(traj.probes["mach"], traj.probes["airspeed"] / sound, rtol=1e-12)  # round-off
    # Ground impact located on the dense output: z = 0 to round-off of a 6 km trajectory.
    assert abs(traj.position[-1, 2]) < 1e-6
    # The apogee event is the highest point: above every sample, and where vz changes sign.
    flight = summary["flight"]["sounding-rocket"]
    apogee = flight["apogee_time_s"]
    assert flight["apogee_altitude_agl_m"] >= traj.position[:, 2].max() - 1e-9  # round-off
    assert flight["apogee_altitude_asl_m"] == flight["apogee_altitude_agl_m"]  # the pad at sea level
    before, after = traj.velocity[t < apogee, 2][-1], traj.velocity[t > apogee, 2][0]
    assert before > 0.0 > after
    # A statically stable rocket flies nose first: small angle of attack while powered.
    alpha = traj.probes["total_angle_of_attack"]
    assert np.degrees(alpha[(t > 0.5) & (t < 4.5)]).max() < 5.0
    assert summary["max_mach"] > 1.0  # it goes supersonic on the way up


# ---------------------------------------------------------------------- shipped examples
def test_ballistic_example_matches_the_closed_form(tmp_path):
    scenario = write_example("ballistic", tmp_path)
    result = cli("run", str(scenario), "--output", "out", "--no-plots", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    traj = Trajectory.load(tmp_path / "out" / "trajectory.csv")
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    vx, vz = 120.0, 160.0
    # Events are located by Brent's method to a few ulps of t on the dense output, which is
    # exact for this quadratic motion: 1e-12 s.
    flight = summary["flight"]["ballistic"]
    assert flight["apogee_time_s"] == pytest.approx(vz / G, abs=1e-12)
    assert flight["landing_time_s"] == pytest.approx(2 * vz / G, abs=1e-12)
    assert summary["flight_time_s"] == pytest.approx(2 * vz / G, abs=1e-12)
    # Heights and range to round-off of the integration (rtol 1e-10, exact for a parabola).
    assert flight["apogee_altitude_agl_m"] == pytest.approx(vz**2 / (2 * G), rel=1e-12)
    assert flight["landing_east_m"] == pytest.approx(vx * 2 * vz / G, rel=1e-12)
    np.testing.assert_allclose(traj.position[:, 2], vz * traj.t - 0.5 * G * traj.t**2, atol=1e-9)  # round-off


def test_falling_sphere_example_matches_the_quadratic_drag_closed_form(tmp_path):
    scenario = write_example("falling-sphere", tmp_path)
    result = cli("run", str(scenario), "--output", "out", "--no-plots", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    traj = Trajectory.load(tmp_path / "out" / "trajectory.csv")
    m, rho, cd, area, h = 5.0, 1.225, 0.47, math.pi * 0.1**2, 1000.0
    vt = math.sqrt(2 * m * G / (rho * cd * area))
    t = traj.t
    # rtol 1e-10 integration: 1e-8 relative on the whole fall.
    np.testing.assert_allclose(traj.velocity[:, 2], -vt * np.tanh(G * t / vt), rtol=1e-8, atol=1e-9)
    # Positions to 1e-6 m: the local tolerance 1e-10 of ~1000 m, accumulated over the steps.
    np.testing.assert_allclose(traj.position[:, 2], h - vt**2 / G * np.log(np.cosh(G * t / vt)), atol=1e-6)
    assert t[-1] == pytest.approx(vt / G * math.acosh(math.exp(G * h / vt**2)), rel=1e-9)


def test_sounding_rocket_example_file_runs_like_the_built_in_one(tmp_path):
    scenario = write_example("sounding-rocket", tmp_path)
    assert (tmp_path / "sounding_rocket_motor.csv").exists()
    result = cli("run", str(scenario), "--output", "out", "--no-plots", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert not list((tmp_path / "out").glob("*.png"))
    traj = Trajectory.load(tmp_path / "out" / "trajectory.csv")
    assert traj.metadata["termination"] == "ground_impact" and traj.probes["mass"][-1] == 11.0


# ---------------------------------------------------------------------- failures
FAILING = """
[body]
kind = "3dof"
mass = 50.0
[initial]
position = [0.0, 0.0, 85000.0]
velocity = [0.0, 0.0, 600.0]
[[forces]]
type = "drag"
cd = 0.3
reference_area = 0.01
[end]
t_end = 100.0
"""


def test_a_failure_during_the_run_exits_1_and_writes_no_trajectory(tmp_path):
    (tmp_path / "high.toml").write_text(FAILING)  # climbs above the 86 km top of USSA76 ('raise')
    result = cli("run", "high.toml", "--output", "out", cwd=tmp_path)
    assert result.returncode == 1
    assert "high.toml: the run failed at t = " in result.stderr
    assert (
        "TableError: altitude" in result.stderr and "outside the range [-5000.0, 86000.0] m" in result.stderr
    )
    assert not (tmp_path / "out" / "trajectory.csv").exists()


def test_bad_input_exits_2_from_the_shell(tmp_path):
    (tmp_path / "bad.toml").write_text(FAILING.replace("mass = 50.0", "mass = 50.0\nmas = 3"))
    result = cli("run", "bad.toml", cwd=tmp_path)
    assert result.returncode == 2
    expected = (
        "bad.toml: body.mas: unknown key 'mas'; did you mean 'mass'? "
        "(allowed: kind, mass, cg, inertia, axes, name, forces)"
    )
    assert result.stderr.strip() == expected


def test_without_matplotlib_the_run_still_writes_the_csv(tmp_path):
    blocker = tmp_path / "blocker" / "matplotlib"
    blocker.mkdir(parents=True)
    (blocker / "__init__.py").write_text("raise ImportError('matplotlib is hidden for this test')\n")
    env = child_environment(blocker.parent)
    scenario = write_example("ballistic", tmp_path)
    result = cli("run", str(scenario), "--output", "out", cwd=tmp_path, env=env)
    assert result.returncode == 0, result.stderr
    assert "pip install 'rigidmotion[plot]'" in result.stderr
    assert Trajectory.load(tmp_path / "out" / "trajectory.csv").kind == "3dof"
    assert not list((tmp_path / "out").glob("*.png"))


# ---------------------------------------------------------------------- killed while writing
BIG = """
[body]
kind = "3dof"
mass = 1.0
[initial]
velocity = [50.0, 0.0, 150.0]
[end]
t_end = 31.0
ground_impact = false
[output]
interval = 1e-3
record_steps = false
probes = []
formats = ["csv"]
plots = []
"""


def temporaries(parent: Path) -> list[Path]:
    """Temporary files being written in the run's staging folder(s) ``.out.new-*``."""
    return [p for folder in parent.glob(".out.new-*") for p in folder.iterdir() if p.name.endswith(".tmp")]


def test_a_run_killed_while_writing_leaves_no_truncated_file_that_loads(tmp_path):
    (tmp_path / "big.toml").write_text(BIG)  # 31,000 samples: a CSV of about 3 MB
    out = tmp_path / "out"
    command = [sys.executable, "-m", "rigidmotion", "run", "big.toml", "--output", "out"]
    process = subprocess.Popen(command, cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                               env=child_environment())  # fmt: skip
    seen = False
    deadline = time.monotonic() + COMMAND_TIMEOUT_S  # the run may compile its engine first
    try:
        while process.poll() is None and time.monotonic() < deadline:
            if temporaries(tmp_path):
                seen = True
                break
            time.sleep(0.0005)
    finally:
        process.send_signal(signal.SIGKILL)
        process.wait()
    assert seen, "never saw the trajectory being written"
    if out.exists():  # the kill came after the swap: the folder must be complete
        complete = Trajectory.load(out)
        assert complete.t[-1] == 31.0 and len(complete) > 30_000
    for staging in tmp_path.glob(".out.new-*"):  # an unfinished result set has no manifest
        with pytest.raises(TrajectoryFileError, match=r"a folder without a manifest.json"):
            Trajectory.load(staging)
        for leftover in staging.glob(".*.tmp"):
            with pytest.raises(TrajectoryFileError, match=r"unknown extension '\.tmp'"):
                Trajectory.load(leftover)


def test_the_examples_are_package_data_found_from_a_zipped_package(tmp_path):
    # A zip of the package stands in for an installed wheel: files beside the modules are
    # reachable only through importlib.resources, never through __file__ paths.
    import zipfile

    source = Path(examples.__file__).parents[1]
    archive = tmp_path / "rigidmotion.zip"
    with zipfile.ZipFile(archive, "w") as bundle:
        for path in source.rglob("*"):
            if path.is_file() and "__pycache__" not in path.parts:
                bundle.write(path, Path("rigidmotion") / path.relative_to(source))
    env = child_environment(archive)  # the archive first: rigidmotion is imported from it
    code = (
        "import sys, rigidmotion; assert rigidmotion.__file__.startswith(sys.argv[1]), rigidmotion.__file__\n"
        "from rigidmotion.cli import main; sys.exit(main(['run', '--no-plots', '--output', 'out']))"
    )
    result = subprocess.run([sys.executable, "-c", code, str(archive)], cwd=tmp_path, capture_output=True,
                            text=True, env=env, timeout=COMMAND_TIMEOUT_S)  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert Trajectory.load(tmp_path / "out" / "trajectory.csv").probes["mass"][0] == pytest.approx(
        15.5, rel=1e-15
    )


# ---------------------------------------------------------------------- output folders
SCENARIO_A = """
[scenario]
name = "A"
[body]
kind = "3dof"
mass = 1.0
[initial]
velocity = [10.0, 0.0, 20.0]
[end]
t_end = 100.0
[output]
formats = ["csv", "parquet"]
plots = ["altitude"]
"""
SCENARIO_B = SCENARIO_A.replace('name = "A"', 'name = "B"').replace(
    'formats = ["csv", "parquet"]\nplots = ["altitude"]', 'formats = ["csv"]\nplots = []'
)


def test_a_second_run_replaces_the_whole_result_set(tmp_path, capsys):
    pytest.importorskip("pyarrow")
    pytest.importorskip("matplotlib")
    (tmp_path / "a.toml").write_text(SCENARIO_A)
    (tmp_path / "b.toml").write_text(SCENARIO_B)
    out = tmp_path / "out"
    assert main(["run", str(tmp_path / "a.toml"), "-o", str(out)]) == 0
    a_files = {p.name for p in out.iterdir()}
    assert {
        "trajectory.csv",
        "trajectory.json",
        "trajectory.parquet",
        "altitude.png",
        "manifest.json",
    } <= a_files
    assert main(["run", str(tmp_path / "b.toml"), "-o", str(out)]) == 0
    b_files = {p.name for p in out.iterdir()}
    assert b_files == {"trajectory.csv", "trajectory.json", "summary.json", "manifest.json"}
    assert Trajectory.load(out).metadata["scenario"] == "B"
    assert Trajectory.load(out / "trajectory.csv").metadata["scenario"] == "B"
    assert not list(tmp_path.glob(".out.*"))  # no staging or old folder left behind
    capsys.readouterr()


def test_a_stale_file_is_never_loaded_as_current(tmp_path):
    (tmp_path / "b.toml").write_text(SCENARIO_B)
    out = tmp_path / "out"
    assert main(["run", str(tmp_path / "b.toml"), "-o", str(out)]) == 0
    stale = Trajectory.load(out / "trajectory.csv")
    stale.to_csv(out / "old.csv")  # a file that is not part of the run
    with pytest.raises(
        TrajectoryFileError, match=r"'old.csv' is not part of the run recorded in manifest.json"
    ):
        Trajectory.load(out / "old.csv")
    (out / "trajectory.csv").write_bytes((out / "trajectory.csv").read_bytes() + b"\n")
    with pytest.raises(TrajectoryFileError, match=r"differs from the file the run recorded in manifest.json"):
        Trajectory.load(out / "trajectory.csv")


def test_a_folder_with_other_files_is_refused_unless_overwrite(tmp_path, capsys):
    (tmp_path / "b.toml").write_text(SCENARIO_B)
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("precious")
    assert main(["run", str(tmp_path / "b.toml"), "-o", str(out)]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "holds files that are not a rigidmotion run's results (notes.txt)" in err and "--overwrite" in err
    assert (out / "notes.txt").read_text() == "precious"
    assert main(["run", str(tmp_path / "b.toml"), "-o", str(out), "--overwrite"]) == 0
    assert not (out / "notes.txt").exists() and Trajectory.load(out).metadata["scenario"] == "B"


def test_the_script_runs_atexit_handlers_and_keeps_the_exit_code(tmp_path):
    # rigidmotion.__main__.main ends with os._exit (no module teardown); the atexit handlers a
    # normal exit runs (coverage's data file, logging's flush) must still run, and the command's
    # own exit code (2 here: a missing scenario file is bad input) must be the process's.
    flag = tmp_path / "flag"
    code = ("import atexit, sys\n"
            f"atexit.register(lambda: open({str(flag)!r}, 'w').write('ran'))\n"
            "from rigidmotion.__main__ import main\n"
            f"main(['validate', {str(tmp_path / 'missing.toml')!r}])\n"
            "print('not reached')\n")  # fmt: skip
    result = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True,
                            env=child_environment(), timeout=COMMAND_TIMEOUT_S)  # fmt: skip
    assert result.returncode == EXIT_BAD_INPUT, result.stderr
    assert "not reached" not in result.stdout
    assert flag.read_text() == "ran"


def _buffered_environment() -> dict[str, str]:
    # Standard output buffered as in a terminal user's shell: with PYTHONUNBUFFERED a failed write
    # surfaces inside the command, without it only at the final flush; both must be handled.
    env = child_environment()
    env.pop("PYTHONUNBUFFERED", None)
    return env


@pytest.mark.parametrize("buffered", [True, False], ids=["buffered", "unbuffered"])
def test_output_into_a_closed_pipe_ends_quietly(tmp_path, buffered):
    # `rigidmotion methods | head -0`: the reader is gone before the command writes, so its output
    # fails with a broken pipe; the command ends with exit code 1 and no traceback.
    read_end, write_end = os.pipe()
    os.close(read_end)
    env = _buffered_environment() if buffered else {**child_environment(), "PYTHONUNBUFFERED": "1"}
    try:
        result = subprocess.run([sys.executable, "-m", "rigidmotion", "methods"], cwd=tmp_path,
                                stdout=write_end, stderr=subprocess.PIPE, text=True, env=env,
                                timeout=COMMAND_TIMEOUT_S)  # fmt: skip
    finally:
        os.close(write_end)
    assert result.returncode == 1
    assert result.stderr == ""


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="needs /dev/full (its writes fail: disk full)")
def test_output_that_cannot_be_written_is_an_error_not_a_success(tmp_path):
    # A full disk (/dev/full fails every write with ENOSPC): exit code 120 and a message, as a normal
    # Python exit reports a failed flush of standard output, never 0.
    with open("/dev/full", "w") as full:
        result = subprocess.run([sys.executable, "-m", "rigidmotion", "methods"], cwd=tmp_path, stdout=full,
                                stderr=subprocess.PIPE, text=True, env=_buffered_environment(),
                                timeout=COMMAND_TIMEOUT_S)  # fmt: skip
    assert result.returncode == 120
    assert "No space left on device" in result.stderr


def test_a_closed_standard_output_is_not_a_traceback(tmp_path):
    # `rigidmotion methods >&-`: Python starts with sys.stdout None; the command ends normally.
    result = subprocess.run(["/bin/sh", "-c", f"{sys.executable} -m rigidmotion methods >&-"], cwd=tmp_path,
                            stderr=subprocess.PIPE, text=True, env=_buffered_environment(),
                            timeout=COMMAND_TIMEOUT_S)  # fmt: skip
    assert result.returncode == 0
    assert result.stderr == ""


def test_a_running_thread_of_the_caller_is_waited_for(tmp_path):
    # A caller's non-daemon thread still running when the command ends: main returns its code
    # (no os._exit), so the normal exit waits for the thread, which finishes its file.
    flag = tmp_path / "flag"
    code = ("import threading, time, sys\n"
            f"def late(): time.sleep(0.5); open({str(flag)!r}, 'w').write('done')\n"
            "threading.Thread(target=late).start()\n"
            "from rigidmotion.__main__ import main\n"
            "sys.exit(main(['methods']))\n")  # fmt: skip
    result = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True,
                            env=child_environment(), timeout=COMMAND_TIMEOUT_S)  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert flag.read_text() == "done"
