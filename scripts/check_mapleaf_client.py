"""On-demand check: MAPLEAF 0.8.16's own simulator on its Motion and on ``rigidmotion.mapleaf``.

Builds MAPLEAF 0.8.16 from its PyPI sdist in a throw-away virtual environment (reused
when present), then runs MAPLEAF's example simulations both on MAPLEAF's own
``MAPLEAF.Motion`` and on the layer, switched on with ``rigidmotion.mapleaf.install()``,
in interleaved repeats, and prints apogee, landing point, flight time and the median
wall-time ratio side by side. Nothing of MAPLEAF is copied into this repository.

Not part of CI: it takes minutes. Usage::

    python scripts/check_mapleaf_client.py                 # build if needed, run all examples
    python scripts/check_mapleaf_client.py --repeats 3 --examples Jake1 Canards
    python scripts/check_mapleaf_client.py --setup-only
    python scripts/check_mapleaf_client.py --profile Jake1 # cProfile one run on the layer
    python scripts/check_mapleaf_client.py --force-eval --examples Jake1 Canards  # per evaluation
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

MAPLEAF_VERSION = "0.8.16"
REPO = Path(__file__).resolve().parents[1]
DEFAULT_VENV = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / (
    f"rigidmotion-check/mapleaf-{MAPLEAF_VERSION}-py{sys.version_info[0]}{sys.version_info[1]}"
)
BUILD_REQUIREMENTS = [
    "setuptools<70",
    "wheel",
    "Cython<3",
    "numpy==1.26.4",
    "scipy<1.16",
    "pandas<3",
    "matplotlib>=3.7",
    # MAPLEAF's other run-time requirements (its requirements.txt; pyswarms only for optimisation)
    "pyserial>=3.4",
    "tqdm>=4.0",
]
EXAMPLES = {
    "Jake1": "Jake1.mapleaf",
    "Recovery": "Recovery.mapleaf",
    "Staging": "Staging.mapleaf",
    "Canards": "Canards.mapleaf",
}

# Runs inside the venv, in a fresh interpreter per simulation; prints one JSON line.
RUNNER = r"""
import json, os, sys, time
mode, sim_path, profile_path, overrides = sys.argv[1], sys.argv[2], sys.argv[3], json.loads(sys.argv[4])
if mode == "layer":
    import rigidmotion.mapleaf
    rigidmotion.mapleaf.install()
import MAPLEAF.Motion
from MAPLEAF.IO import SimDefinition
from MAPLEAF.SimulationRunners import Simulation
sim_def = SimDefinition(sim_path, silent=True)
sim_def.setValue("SimControl.plot", "None")
sim_def.setValue("SimControl.loggingLevel", "0")
for key, value in overrides.items():
    sim_def.setValue(key, value)
sim = Simulation(simDefinition=sim_def, silent=True)
start, cpu_start = time.perf_counter(), time.process_time()
if profile_path:
    import cProfile
    profiler = cProfile.Profile()
    profiler.enable()
paths, _ = sim.run()
if profile_path:
    profiler.disable()
    profiler.dump_stats(profile_path)
wall, cpu = time.perf_counter() - start, time.process_time() - cpu_start
stage0 = paths[0]
positions = [s.position for s in stage0.rigidBodyStates]
end = positions[-1]
sys.__stdout__.write("RESULT " + json.dumps({
    "motion": getattr(MAPLEAF.Motion, "__file__", None) or MAPLEAF.Motion.__name__,
    "apogee": max(p.Z for p in positions),
    "end": [end.X, end.Y, end.Z],
    "flight_time": stage0.times[-1],
    "steps": len(stage0.times),
    "wall": wall,
    "cpu": cpu,
}) + "\n")
"""

# One force evaluation of MAPLEAF's rocket (rocket._getAppliedForce), off the rail, repeated on
# four nearby states in turn (so that neither side's single-entry caches hit across calls):
# less sensitive to machine load than whole runs. Prints one JSON line.
FORCE_EVAL_RUNNER = r"""
import json, sys, time
mode, sim_path, evaluations = sys.argv[1], sys.argv[2], int(sys.argv[3])
if mode == "layer":
    import rigidmotion.mapleaf
    rigidmotion.mapleaf.install()
from MAPLEAF.IO import SimDefinition
from MAPLEAF.Motion import AngularVelocity, Vector
from MAPLEAF.SimulationRunners import Simulation
sim_def = SimDefinition(sim_path, silent=True)
sim_def.setValue("SimControl.plot", "None")
sim_def.setValue("SimControl.loggingLevel", "0")
rocket = Simulation(simDefinition=sim_def, silent=True).createRocket()
for _ in range(150):  # 1.5 s of flight: off the launch rail, motor burning or coasting
    rocket.timeStep(0.01)
state, t = rocket.rigidBody.state, rocket.rigidBody.time
states = []
for i in range(4):
    s = state + state * 0.0  # a copy
    s.velocity = s.velocity + Vector(1e-3 * i, 0.0, 0.0)
    w = s.angularVelocity
    s.angularVelocity = AngularVelocity(w.X + 1e-3 * i, w.Y, w.Z)
    states.append(s)
best = float("inf")
for _ in range(7):
    cpu_start = time.process_time()
    for k in range(evaluations):
        rocket._getAppliedForce(t, states[k & 3])
    best = min(best, time.process_time() - cpu_start)
sys.__stdout__.write("RESULT " + json.dumps({"cpu_us": best / evaluations * 1e6}) + "\n")
"""


def force_eval_costs(
    python: Path, examples_dir: Path, names: list[str], repeats: int, layer_src: Path | None = None
) -> list[str]:
    """CPU time of one rocket force evaluation, MAPLEAF's Motion vs the layer.

    Best of 7 loops of 400 evaluations in each run; median of ``repeats`` interleaved runs.
    """
    env = dict(os.environ)
    if layer_src is not None:
        env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(layer_src), env.get("PYTHONPATH")]))
    rows = ["| force evaluation | MAPLEAF CPU us | layer CPU us | CPU ratio |", "|---|---|---|---|"]
    for name in names:
        costs: dict[str, list[float]] = {"mapleaf": [], "layer": []}
        for _ in range(repeats):
            for mode in costs:
                simulation = str(examples_dir / EXAMPLES[name])
                with tempfile.TemporaryDirectory() as work:
                    done = subprocess.run(
                        [str(python), "-c", FORCE_EVAL_RUNNER, mode, simulation, "400"],
                        env=env, cwd=work, capture_output=True, text=True,
                    )  # fmt: skip
                line = next((x for x in done.stdout.splitlines() if x.startswith("RESULT ")), None)
                if line is None:
                    print(done.stderr[-2000:], file=sys.stderr)
                    continue
                costs[mode].append(json.loads(line[len("RESULT ") :])["cpu_us"])
        if all(costs.values()):
            m, layer = statistics.median(costs["mapleaf"]), statistics.median(costs["layer"])
            rows.append(f"| {name} | {m:.1f} | {layer:.1f} | {layer / m:.2f}x |")
        else:
            rows.append(f"| {name} | failed | failed | n/a |")
        print(rows[-1], flush=True)
    return rows


# RigidBody.timeStep alone (trivial callbacks), MAPLEAF's Motion or the layer; one JSON line.
TIMESTEP_RUNNER = r"""
import json, sys, time
mode, method, steps = sys.argv[1], sys.argv[2], int(sys.argv[3])
if mode == "layer":
    import rigidmotion.mapleaf
    rigidmotion.mapleaf.install()
from MAPLEAF.IO import SimDefinition
from MAPLEAF.Motion import AngularVelocity, ForceMomentSystem, Inertia, Quaternion, RigidBody
from MAPLEAF.Motion import RigidBodyState, Vector
force = ForceMomentSystem(Vector(0.0, 0.0, 20.0), moment=Vector(0.01, 0.0, 0.0))
inertia = Inertia(Vector(1.0, 1.0, 0.2), Vector(0.0, 0.0, 0.0), 2.0)
spin = AngularVelocity(0.1, 0.0, 3.0)
state = RigidBodyState(Vector(0, 0, 0), Vector(0, 0, 1), Quaternion(1, 0, 0, 0), spin)
sim_def = SimDefinition(dictionary={"SimControl.TimeStepAdaptation.controller": "PID"}, silent=True)
body = RigidBody(state, lambda t, s: force, lambda t, s: inertia, method, simDefinition=sim_def)
dt = 0.01
# The first step apart: it holds each side's one-time costs (the layer generates its fused
# rates on first use), which are reported on their own, not spread over the steps timed.
first = time.perf_counter()
result = body.timeStep(dt)
dt = result.dt * result.timeStepAdaptationFactor
start, cpu_start = time.perf_counter(), time.process_time()
for _ in range(steps):
    result = body.timeStep(dt)
    dt = result.dt * result.timeStepAdaptationFactor
wall, cpu = time.perf_counter() - start, time.process_time() - cpu_start
record = {"per_step_us": wall / steps * 1e6, "cpu_us": cpu / steps * 1e6, "first_ms": (start - first) * 1e3}
sys.__stdout__.write("RESULT " + json.dumps(record) + "\n")
"""


def timestep_ratios(python: Path, repeats: int, layer_src: Path | None = None) -> list[str]:
    """Median ``RigidBody.timeStep`` cost, MAPLEAF's Motion vs the layer, RK4 and RK45Adaptive."""
    env = dict(os.environ)
    if layer_src is not None:
        env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(layer_src), env.get("PYTHONPATH")]))
    rows = [
        "| RigidBody.timeStep | MAPLEAF us/step | layer us/step | ratio | CPU us/step (MAPLEAF / layer) "
        "| CPU ratio | first step ms (MAPLEAF / layer) |",
        "|---|---|---|---|---|---|---|",
    ]
    for method in ("RK4", "RK45Adaptive"):
        costs: dict[str, list[float]] = {"mapleaf": [], "layer": []}
        cpu: dict[str, list[float]] = {"mapleaf": [], "layer": []}
        first: dict[str, list[float]] = {"mapleaf": [], "layer": []}
        for _ in range(repeats):
            for mode in costs:
                done = subprocess.run(
                    [str(python), "-c", TIMESTEP_RUNNER, mode, method, "2000"],
                    env=env, capture_output=True, text=True,
                )  # fmt: skip
                line = next((x for x in done.stdout.splitlines() if x.startswith("RESULT ")), None)
                if line is None:
                    print(done.stderr[-2000:], file=sys.stderr)
                    continue
                record = json.loads(line[len("RESULT ") :])
                costs[mode].append(record["per_step_us"])
                cpu[mode].append(record["cpu_us"])
                first[mode].append(record["first_ms"])
        if all(costs.values()):
            m, layer = statistics.median(costs["mapleaf"]), statistics.median(costs["layer"])
            cm, cl = statistics.median(cpu["mapleaf"]), statistics.median(cpu["layer"])
            fm, fl = statistics.median(first["mapleaf"]), statistics.median(first["layer"])
            cells = (f"{m:.1f} | {layer:.1f} | {layer / m:.2f}x | {cm:.1f} / {cl:.1f} | {cl / cm:.2f}x "
                     f"| {fm:.1f} / {fl:.1f}")  # fmt: skip
            rows.append(f"| {method} | {cells} |")
        else:
            rows.append(f"| {method} | failed | failed | n/a | failed | n/a | n/a |")
        print(rows[-1], flush=True)
    return rows


def _run(cmd: list[str], cwd: Path | None = None) -> None:
    print("+", " ".join(str(c) for c in cmd), flush=True)
    subprocess.run(cmd, check=True, cwd=cwd)


def venv_python(venv: Path) -> Path:
    """The interpreter of the check venv."""
    return venv / "bin" / "python"


def setup_venv(venv: Path) -> Path:
    """Create the venv with MAPLEAF built from its sdist and rigidmotion installed editable.

    Returns the folder of MAPLEAF's example simulations.
    """
    marker = venv / "mapleaf-check-ready"
    python = venv_python(venv)
    if not marker.exists():
        pip = [str(python), "-m", "pip", "install", "-q"]
        if not (venv / "build-requirements-ready").exists():
            if venv.exists():
                shutil.rmtree(venv)
            _run([sys.executable, "-m", "venv", str(venv)])
            _run([*pip, "--upgrade", "pip"])
            _run([*pip, *BUILD_REQUIREMENTS])
            (venv / "build-requirements-ready").write_text("\n".join(BUILD_REQUIREMENTS))
        downloads = venv / "sdist"
        if not list(downloads.glob("*.tar.gz")):
            # --no-build-isolation: the metadata step uses the build requirements above
            # (an isolated build would compile numpy from source under --no-binary).
            _run(
                [
                    str(python),
                    "-m",
                    "pip",
                    "download",
                    "-q",
                    "--no-deps",
                    "--no-binary",
                    ":all:",
                    "--no-build-isolation",
                    f"MAPLEAF=={MAPLEAF_VERSION}",
                    "-d",
                    str(downloads),
                ]
            )
        with tempfile.TemporaryDirectory() as tmp:
            sdist = next(downloads.glob("*.tar.gz"))
            with tarfile.open(sdist) as archive:
                archive.extractall(tmp, filter="data")
            source = next(p for p in Path(tmp).iterdir() if p.is_dir())
            for generated in source.rglob("*.c"):
                generated.unlink()  # regenerate with this Cython for this Python
            _run([*pip, "--no-deps", "--no-build-isolation", str(source)])
        _run([*pip, "--no-deps", "-e", str(REPO)])
        marker.write_text(MAPLEAF_VERSION)
    found = subprocess.run(
        [str(python), "-c", "import MAPLEAF, os; print(os.path.dirname(MAPLEAF.__file__))"],
        check=True,
        capture_output=True,
        text=True,
    )
    return Path(found.stdout.strip()) / "Examples" / "Simulations"


def run_one(
    python: Path,
    mode: str,
    simulation: Path,
    profile: str = "",
    layer_src: Path | None = None,
    overrides: dict[str, str] | None = None,
) -> dict:
    """Run one simulation in a fresh interpreter of the venv; return its RESULT record.

    ``layer_src`` (a ``src`` folder) takes rigidmotion from there instead of the
    editable install of this checkout (to measure a patched tree).
    """
    env = dict(os.environ)
    if layer_src is not None:
        env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(layer_src), env.get("PYTHONPATH")]))
    with tempfile.TemporaryDirectory() as work:  # MAPLEAF writes its result folders here
        done = subprocess.run(
            [str(python), "-c", RUNNER, mode, str(simulation), profile, json.dumps(overrides or {})],
            env=env,
            cwd=work,
            capture_output=True,
            text=True,
        )
    for line in done.stdout.splitlines():
        if line.startswith("RESULT "):
            return json.loads(line[len("RESULT ") :])
    tail = "\n".join((done.stdout + done.stderr).splitlines()[-25:])
    return {"error": f"{mode} run of {simulation.name} failed (rc={done.returncode}):\n{tail}"}


def _cell(record: dict, key: str) -> str:
    if "error" in record:
        return "failed"
    value = record[key]
    if key == "end":
        return "({:.1f}, {:.1f}, {:.1f})".format(*value)
    return f"{value:.2f}"


def compare(
    python: Path,
    examples_dir: Path,
    names: list[str],
    repeats: int,
    layer_src: Path | None = None,
    overrides: dict[str, str] | None = None,
) -> list[str]:
    """Interleaved repeats (MAPLEAF, layer, MAPLEAF, ...) of each example; the table rows."""
    rows = [
        "| example | apogee m (MAPLEAF / layer) | end point m (MAPLEAF / layer) | flight time s "
        "(MAPLEAF / layer) | steps | wall s (MAPLEAF / layer, median) | ratio | CPU s (median) | CPU ratio |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name in names:
        simulation = examples_dir / EXAMPLES[name]
        runs: dict[str, list[dict]] = {"mapleaf": [], "layer": []}
        for _ in range(repeats):
            for mode in ("mapleaf", "layer"):
                record = run_one(python, mode, simulation, layer_src=layer_src, overrides=overrides)
                runs[mode].append(record)
                if "error" in record:
                    print(record["error"], file=sys.stderr)
        first = {mode: records[0] for mode, records in runs.items()}
        timing_cells = []
        for key in ("wall", "cpu"):
            medians = {
                mode: statistics.median(r[key] for r in records) if all(key in r for r in records) else None
                for mode, records in runs.items()
            }
            both = None not in medians.values()
            timing_cells.append(" / ".join("failed" if m is None else f"{m:.2f}" for m in medians.values()))
            timing_cells.append(f"{medians['layer'] / medians['mapleaf']:.2f}x" if both else "n/a")
        steps = " / ".join("-" if "error" in r else str(r["steps"]) for r in first.values())
        cells = [
            " / ".join(_cell(first[m], key) for m in ("mapleaf", "layer"))
            for key in ("apogee", "end", "flight_time")
        ]
        rows.append(f"| {name} | {' | '.join(cells)} | {steps} | {' | '.join(timing_cells)} |")
        print(rows[-1], flush=True)
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--venv", type=Path, default=DEFAULT_VENV, help="the check venv (reused)")
    parser.add_argument("--examples", nargs="+", choices=sorted(EXAMPLES), default=list(EXAMPLES))
    parser.add_argument("--repeats", type=int, default=3, help="interleaved runs per mode (median wall)")
    parser.add_argument("--setup-only", action="store_true", help="build the venv and stop")
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a simulation-definition value, e.g. Environment.LaunchSite.railLength=5",
    )
    parser.add_argument("--no-timestep", action="store_true", help="skip the RigidBody.timeStep ratios")
    parser.add_argument("--layer-src", type=Path, help="take rigidmotion from this src folder")
    parser.add_argument("--profile", choices=sorted(EXAMPLES), help="cProfile one layer run, print the top")
    parser.add_argument(
        "--force-eval",
        action="store_true",
        help="only the CPU time of one rocket force evaluation per example (steadier under load)",
    )
    args = parser.parse_args()
    overrides = dict(item.split("=", 1) for item in args.set)
    examples_dir = setup_venv(args.venv)
    python = venv_python(args.venv)
    if args.setup_only:
        print(f"venv ready: {args.venv}; examples in {examples_dir}")
        return
    if args.profile:
        stats_path = Path(tempfile.gettempdir()) / f"mapleaf-layer-{args.profile}.prof"
        simulation = examples_dir / EXAMPLES[args.profile]
        record = run_one(python, "layer", simulation, str(stats_path), args.layer_src, overrides)
        print(record)
        import pstats

        pstats.Stats(str(stats_path)).sort_stats("tottime").print_stats(30)
        return
    if args.force_eval:
        force_eval_costs(python, examples_dir, args.examples, args.repeats, args.layer_src)
        return
    rows = compare(python, examples_dir, args.examples, args.repeats, args.layer_src, overrides)
    step_rows = [] if args.no_timestep else timestep_ratios(python, args.repeats, args.layer_src)
    print()
    print(
        f"MAPLEAF {MAPLEAF_VERSION} on its own Motion vs on rigidmotion.mapleaf "
        f"({args.repeats} interleaved repeats, median wall and CPU time; ratio = layer / MAPLEAF)"
    )
    print("\n".join(rows))
    print()
    print("\n".join(step_rows))


if __name__ == "__main__":
    main()
