"""Ensemble files: fingerprint and refused resumes, lock, checksums, symlinks, rerun, Ctrl-C, pickling."""

from __future__ import annotations

import argparse
import json
import os
import shlex
import subprocess
import sys

import pytest

pytest.importorskip("pyarrow")

from rigidmotion.errors import InvalidValueError
from rigidmotion.montecarlo import (
    EnsembleLockedError,
    Normal,
    ProcessExecutor,
    Uniform,
    UserSampler,
    add_parser,
    read_results,
    run_ensemble,
    run_from_args,
    run_scenarios,
)
from rigidmotion.montecarlo._lock import EnsembleLock
from rigidmotion.montecarlo.progress import EnsembleProgress
from rigidmotion.scenario import load_scenario

MOTOR = "time_s,thrust_N\n0.0,0\n0.1,200\n1.0,200\n1.1,0\n"
SCENARIO = """
[body]
kind = "3dof"
mass = 2.0
[initial]
velocity = [5.0, 0.0, 20.0]
[environment]
elevation = 1400.0
[[forces]]
type = "thrust"
curve = "motor.csv"
[[forces]]
type = "drag"
reference_area = 0.005
cd = 0.5
[integrator]
rtol = 1e-7
atol = 1e-7
[end]
t_end = 200.0
"""
RUNS = 6


def dispersions(std: float = 0.2) -> dict:
    return {"body.mass": Normal(std), "initial.velocity.0": Uniform(4.0, 6.0)}


@pytest.fixture
def folder(tmp_path):
    (tmp_path / "motor.csv").write_text(MOTOR)
    (tmp_path / "s.toml").write_text(SCENARIO)
    return tmp_path


def interrupted(folder, after: int = 2, **kw) -> None:
    """Start the ensemble and interrupt it (Ctrl-C) after ``after`` finished runs."""
    seen = []

    def stop(row: dict) -> None:
        seen.append(row)
        if len(seen) == after:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_ensemble(load_scenario(folder / "s.toml"), kw.get("disp", dispersions()), RUNS, 7,
                     folder / "mc.parquet", executor="inprocess", chunk_size=1, flush_every=1,
                     progress=stop)  # fmt: skip


def resume(folder, disp=None, runs=RUNS, seed=7, **kw):
    return run_ensemble(load_scenario(folder / "s.toml"), disp or dispersions(), runs, seed,
                        folder / "mc.parquet", executor="inprocess", **kw)  # fmt: skip


def test_resume_refuses_a_changed_dispersion(folder) -> None:
    interrupted(folder)
    parts = folder / "mc.parquet.parts"
    expected = (
        rf"dispersion 'body.mass' changed: Normal\(std=0.2\) -> Normal\(std=3.0\); delete {parts} or "
        "restore the settings"
    )
    with pytest.raises(InvalidValueError, match=expected):
        resume(folder, dispersions(3.0))
    with pytest.raises(InvalidValueError, match=r"runs changed: 6 -> 7"):
        resume(folder, runs=RUNS + 1)
    with pytest.raises(InvalidValueError, match=r"seed changed: 7 -> 8"):
        resume(folder, seed=8)
    assert len(read_results(folder / "mc.parquet")) == 2  # nothing was mixed in


def test_resume_refuses_an_edited_scenario_or_data_file(folder) -> None:
    interrupted(folder)
    scenario = folder / "s.toml"
    scenario.write_text(SCENARIO.replace("mass = 2.0", "mass = 2.5"))
    with pytest.raises(InvalidValueError, match=r"scenario value 'body.mass' changed: 2.0 -> 2.5"):
        resume(folder)
    scenario.write_text(SCENARIO)
    (folder / "motor.csv").write_text(MOTOR.replace("200", "210"))
    with pytest.raises(InvalidValueError, match=r"data file 'forces.0.curve' \(motor.csv\) changed: sha256"):
        resume(folder)
    (folder / "motor.csv").write_text(MOTOR)
    assert len(read_results(resume(folder))) == RUNS  # restored: it resumes


def test_a_data_file_edited_while_the_ensemble_runs_changes_no_run(folder) -> None:
    # Every run of an ensemble uses the data files as they were when it started (and as
    # its fingerprint records them): a thrust curve edited after the first chunk must not
    # reach the later runs. With no dispersion every run is the same run, so all rows
    # must be equal; had the edited curve (+50 % thrust) been read, the later apogees
    # would differ by metres.
    edited = []

    def runner(scenarios):
        rows = run_scenarios(scenarios)
        if not edited:
            (folder / "motor.csv").write_text(MOTOR.replace("200", "300"))
            edited.append(True)
        return rows

    output = run_ensemble(load_scenario(folder / "s.toml"), {}, 4, 7, folder / "mc.parquet",
                          executor="inprocess", chunk_size=1, runner=runner)  # fmt: skip
    apogees = read_results(output)["apogee_altitude_agl_m"].tolist()
    assert edited and len(apogees) == 4 and len(set(apogees)) == 1


def test_a_second_writer_is_refused_and_a_stale_lock_taken_over(folder) -> None:
    interrupted(folder)
    lock = folder / "mc.parquet.parts" / "lock"
    with (
        EnsembleLock(lock),
        pytest.raises(EnsembleLockedError, match=rf"another process \(pid {os.getpid()}"),
    ):
        resume(folder)
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True,
                          text=True, check=True).stdout.strip()  # fmt: skip
    holder = json.loads(EnsembleLock(lock)._content())
    lock.write_text(json.dumps({**holder, "pid": int(dead)}))
    with pytest.warns(RuntimeWarning, match=rf"took over the stale lock .* of pid {dead}"):
        assert len(read_results(resume(folder))) == RUNS
    lock.parent.mkdir()
    lock.write_text(json.dumps({**holder, "host": "elsewhere"}))
    with pytest.raises(EnsembleLockedError, match="on host 'elsewhere'"):
        EnsembleLock(lock).acquire()


def test_corrupted_parts_and_merged_files_are_refused(folder) -> None:
    interrupted(folder)
    part = sorted((folder / "mc.parquet.parts").glob("part-*.parquet"))[0]
    data = bytearray(part.read_bytes())
    data[len(data) // 2] ^= 0x01
    part.write_bytes(bytes(data))
    with pytest.raises(InvalidValueError, match=rf"{part.name} is corrupted or was edited"):
        resume(folder)
    with pytest.raises(InvalidValueError, match=rf"{part.name} is corrupted or was edited"):
        read_results(folder / "mc.parquet")
    (folder / "mc.parquet.parts" / "manifest.json").write_text('{"parts": [')  # truncated
    with pytest.raises(InvalidValueError, match=r"manifest.json is not a valid parts manifest"):
        resume(folder)


def test_every_mutation_of_the_merged_file_is_refused(folder) -> None:
    output = resume(folder)
    original = output.read_bytes()
    refused = 0
    positions = range(0, len(original), max(1, len(original) // 40))
    for i in positions:  # one flipped bit at 40 places, header to footer
        output.write_bytes(original[:i] + bytes([original[i] ^ 0x04]) + original[i + 1 :])
        with pytest.raises(InvalidValueError, match=r"mc.parquet is corrupted or was edited"):
            read_results(output)
        refused += 1
    output.write_bytes(original[: len(original) // 2])
    with pytest.raises(InvalidValueError, match=r"mc.parquet is corrupted or was edited"):
        resume(folder)
    assert refused == len(positions) >= 40
    sidecar = folder / "mc.parquet.manifest.json"
    sidecar.write_text(sidecar.read_text()[:20])
    output.write_bytes(original)
    with pytest.raises(InvalidValueError, match=r"mc.parquet.manifest.json is not a valid ensemble manifest"):
        read_results(output)


def test_a_finished_ensemble_rerun_is_complete(folder) -> None:
    output = resume(folder)
    first = output.read_bytes()
    calls = []
    assert resume(folder, progress=calls.append) == output and calls == []  # nothing is run again
    assert output.read_bytes() == first
    with pytest.raises(InvalidValueError, match=r"holds a finished ensemble with other settings: dispersion"):
        resume(folder, dispersions(3.0))


def test_symlinked_output_or_parts_are_refused(folder) -> None:
    (folder / "real").mkdir()
    (folder / "mc.parquet.parts").symlink_to(folder / "real")
    with pytest.raises(InvalidValueError, match=r"mc.parquet.parts is a symlink; refused"):
        resume(folder)
    (folder / "mc.parquet.parts").unlink()
    (folder / "mc.parquet").symlink_to(folder / "elsewhere.parquet")
    with pytest.raises(InvalidValueError, match=r"mc.parquet is a symlink; refused"):
        resume(folder)


def test_unpicklable_samplers_fail_at_once_with_processes(folder) -> None:
    disp = {"body.mass": UserSampler(lambda rng, nominal: nominal)}
    with (
        ProcessExecutor(1) as pool,
        pytest.raises(
            InvalidValueError, match=r"dispersion 'body.mass' .* cannot be sent to worker processes"
        ),
    ):
        run_ensemble(load_scenario(folder / "s.toml"), disp, 2, 0, folder / "mc.parquet", executor=pool)
    assert not (folder / "mc.parquet.parts").exists()


def _cli(folder, *extra: str) -> argparse.Namespace:
    root = argparse.ArgumentParser()
    add_parser(root.add_subparsers(dest="command"))
    disp = folder / "d.toml"
    disp.write_text('["body.mass"]\nkind = "normal"\nstd = 0.2\n')
    return root.parse_args(["montecarlo", str(folder / "s.toml"), "--runs", str(RUNS), "--seed", "3",
                            "--dispersions", str(disp), "--executor", "inprocess", "--chunk-size", "1",
                            "-o", str(folder / "mc.parquet"), *extra])  # fmt: skip


def test_ctrl_c_saves_runs_and_prints_the_resume_command(folder, tmp_path_factory, capsys, monkeypatch):
    reference = tmp_path_factory.mktemp("reference")
    for name in ("s.toml", "motor.csv"):
        (reference / name).write_bytes((folder / name).read_bytes())
    assert run_from_args(_cli(reference, "--quiet")) == 0
    capsys.readouterr()
    update = EnsembleProgress.update

    def interrupt_after_two(self, row):
        update(self, row)
        if self.done == 2:
            raise KeyboardInterrupt

    monkeypatch.setattr(EnsembleProgress, "update", interrupt_after_two)
    assert run_from_args(_cli(folder)) == 130
    err = capsys.readouterr().err
    assert f"2 of {RUNS} runs are saved" in err and "Traceback" not in err
    command = err.strip().splitlines()[-1].strip()
    assert command.startswith("rigidmotion montecarlo ")
    monkeypatch.setattr(EnsembleProgress, "update", update)
    root = argparse.ArgumentParser()
    add_parser(root.add_subparsers(dest="command"))
    assert run_from_args(root.parse_args(shlex.split(command)[1:])) == 0  # the printed command resumes
    assert f"complete: {RUNS} runs in" in capsys.readouterr().err
    assert (folder / "mc.parquet").read_bytes() == (reference / "mc.parquet").read_bytes()
    assert run_from_args(root.parse_args(shlex.split(command)[1:])) == 0  # rerun when finished
    assert f"complete: {RUNS} runs in {folder / 'mc.parquet'}" in capsys.readouterr().err


def test_help_is_plain_text_and_documents_the_dispersions_file() -> None:
    root = argparse.ArgumentParser(prog="rigidmotion")
    parser = add_parser(root.add_subparsers(dest="command"))
    text = parser.format_help()
    assert "`" not in text and "rerun to resume" in " ".join(text.split())
    assert 'kind = "normal"' in text and '["body.mass"]' in text and "truncated_normal" in text
    missing = [a.dest for a in parser._actions if not a.help]
    assert missing == []


def test_the_snapshot_hashes_the_bytes_it_parsed(folder, monkeypatch) -> None:
    # The thrust curve is edited just before the snapshot parses it and restored just after:
    # a digest taken by reading the file again matches the fingerprint, while the ensemble
    # would fly the edited curve. The snapshot must fly the fingerprinted bytes or refuse.
    from rigidmotion.errors import RigidMotionError
    from rigidmotion.forcemodels import ThrustCurve
    from rigidmotion.montecarlo.ensemble import snapshot
    from rigidmotion.montecarlo.fingerprint import scenario_files

    scenario = load_scenario(folder / "s.toml")
    files = scenario_files(scenario.data, scenario.source)  # the fingerprint's digests
    original = ThrustCurve.from_csv.__func__

    def edited_meanwhile(cls, path, **options):
        path.write_text(MOTOR.replace("200", "300"))
        try:
            return original(cls, path, **options)
        finally:
            path.write_text(MOTOR)

    monkeypatch.setattr(ThrustCurve, "from_csv", classmethod(edited_meanwhile))
    try:
        nominal = snapshot(scenario, files)
    except RigidMotionError as exc:  # refusing is right too
        assert "changed" in str(exc)
        return
    (curve,) = [v for (name, how), v in nominal.source.files.items() if how == "thrust csv"]
    assert max(curve.thrusts) == 200.0  # the fingerprinted curve, not the 300 N one


def test_a_file_whose_readings_differ_is_refused(folder) -> None:
    from rigidmotion.errors import RigidMotionError
    from rigidmotion.montecarlo.ensemble import snapshot
    from rigidmotion.montecarlo.fingerprint import scenario_files

    scenario = load_scenario(folder / "s.toml")
    files = scenario_files(scenario.data, scenario.source)
    (folder / "motor.csv").write_text(MOTOR.replace("200", "210"))  # after the fingerprint
    with pytest.raises(RigidMotionError, match=r"data file 'forces\.0\.curve' of the scenario changed"):
        snapshot(scenario, files)
