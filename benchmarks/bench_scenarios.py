"""Scenario-level speed: ``rigidmotion run`` and ``rigidmotion montecarlo`` of the built-in sounding rocket.

1. ``run``: the integration of the built-in example (``ScenarioRun.run()``, the engine
   already loaded, as the CLI's printed run time measures it) on the compiled engine
   and on the Python path, medians of interleaved repeats; target (issue 12): the
   compiled integration at most 20 ms warm.
2. ``montecarlo``: the whole command (``python -m rigidmotion montecarlo``: draws,
   validation of every dispersed scenario, the runs, rows, Parquet parts, merge) with
   a few dispersions, warm (engines compiled), on the default process executor, against
   the same dispersed runs (their start states and parameter vectors built beforehand)
   through the batch engine directly, on every core, in two ways:

   - *warm, in process*: one ``simulate_batch`` call in this process, whose engine is
     already loaded (the engine's cost alone: no interpreter, import or engine load);
   - *fresh process*: a new Python process that imports ``rigidmotion.compiled``, loads
     the runs' arrays, calls ``simulate_batch`` once (loading the engine from the warm
     disk cache) and exits: what a user scripting the batch engine pays for the same
     ensemble (interpreter start, imports, engine load, run, exit), like the command.

   Targets: 1000 runs in at most 10 s on 2 cores and at most 1.5x the batch engine.
   Medians of interleaved repeats of the wall time, and of the CPU time (the command's
   and the fresh process's with their worker processes and threads; the warm call's
   over its threads), whose ratio a loaded machine disturbs less; the load average is
   printed before and after. The same command with 8 runs gives its fixed cost (a fresh
   process: imports, numba's compiler set-up, the dispersion plan, the files), and the
   command's cost beyond it, per run, against the warm batch engine's per run: what the
   command adds to each run.

Run: ``python benchmarks/bench_scenarios.py [--runs N] [--repeats R]``.
"""

from __future__ import annotations

import argparse
import os
import pickle
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from rigidmotion.compiled import pad_parameters, simulate_batch
from rigidmotion.examples import load_example, write_example
from rigidmotion.montecarlo.chunks import validated_scenario
from rigidmotion.montecarlo.dispersions import apply_dispersions
from rigidmotion.simulation.engines import compiled_arguments, load_engine

DISPERSIONS = """
["body.mass"]
kind = "normal"
std = 0.2

["initial.euler_deg.1"]
kind = "uniform"
low = 3.0
high = 5.0

["environment.wind.velocities.2.0"]
kind = "normal"
std = 2.0
"""


#: Runs of the command whose cost is its fixed cost (a chunk of 8 runs costs 40 ms of integration).
FEW = 8


def bench_run(repeats: int) -> None:
    scenario = load_example("sounding-rocket")
    times: dict[str, list[float]] = {"compiled": [], "python": []}
    for _ in range(repeats):
        for engine in times:
            run = scenario.build()
            run.simulation.engine = engine
            _choice, plan = run.simulation.choose_engine()
            if plan is not None:
                load_engine(plan, run.simulation)
            start = time.perf_counter()
            result = run.run()
            times[engine].append(time.perf_counter() - start)
            assert result.engine == engine
    compiled, python = (statistics.median(times[k]) for k in ("compiled", "python"))
    print(f"run, built-in sounding rocket ({result.steps} steps), medians of {repeats}:")
    print(f"  compiled engine  {compiled * 1e3:8.2f} ms   (target <= 20 ms)")
    print(f"  Python path      {python * 1e3:8.2f} ms   python / compiled = {python / compiled:.1f}")


#: The fresh process of the batch-engine reference: the runs' arrays from a pickle, one call.
_FRESH_BATCH = """
import importlib, pickle, sys
from rigidmotion.compiled import simulate_batch
with open(sys.argv[1], "rb") as handle:
    job = pickle.load(handle)
named = {key: getattr(importlib.import_module(module), name) for key, (module, name) in job["named"].items()}
batch = simulate_batch(named["model"], job["states"], job["params"], job["t_end"], probes=named["probes"],
                       **job["arguments"])
batch.raise_failures()
"""


def _batch_job(runs: int, dispersions: dict) -> dict:
    """The command's dispersed runs as one ``simulate_batch`` call's arguments (built once, untimed)."""
    scenario = load_example("sounding-rocket")
    plans, simulation = [], None
    for index in range(runs):
        rng = np.random.default_rng(np.random.SeedSequence(0, spawn_key=(index,)))
        data, _ = apply_dispersions(scenario.data, dispersions, rng)
        run = validated_scenario(data, scenario.source, list(dispersions)).build()
        simulation = run.simulation
        simulation.record_steps = False  # as the ensemble's runs: start, events and end only
        plans.append(simulation.choose_engine()[1])
    arguments = compiled_arguments(simulation, plans[0])
    probes = arguments.pop("probes")
    named = {key: (f.py_func.__module__, f.py_func.__name__) for key, f in (("model", plans[0].model),
                                                                            ("probes", probes))}  # fmt: skip
    return {"named": named, "model": plans[0].model, "probes": probes, "arguments": arguments,
            "states": np.array([p.state for p in plans]), "params": pad_parameters([p.params for p in plans]),
            "t_end": simulation.t_end}  # fmt: skip


def _direct(job: dict) -> tuple[float, float]:
    """The runs through one simulate_batch call in this process (its engine loaded before the clock)."""
    model, states, params, t_end = job["model"], job["states"], job["params"], job["t_end"]
    arguments = dict(job["arguments"], probes=job["probes"])
    simulate_batch(model, states[:2], params[:2], t_end, **arguments)  # loads the engine
    start, cpu = time.perf_counter(), time.process_time()
    simulate_batch(model, states, params, t_end, **arguments)
    return time.perf_counter() - start, time.process_time() - cpu


def _child(words: list[str]) -> tuple[float, float]:
    """Wall and CPU time (with its workers and threads) of the Python process ``python words...``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run([sys.executable, *words], capture_output=True, text=True, env=os.environ)
    if done.returncode != 0:
        raise SystemExit(f"python {' '.join(words)[:60]}... failed:\n{done.stderr}")
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)  # the process and its workers, reaped
    return wall, after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime


def bench_montecarlo(runs: int, repeats: int) -> None:
    from rigidmotion.montecarlo.cli import load_dispersions

    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        write_example("sounding-rocket", folder)
        scenario_file = next(folder.glob("*.toml"))
        (folder / "dispersions.toml").write_text(DISPERSIONS)
        dispersions = load_dispersions(str(folder / "dispersions.toml"))
        job = _batch_job(runs, dispersions)
        job_file = folder / "batch.pickle"
        job_file.write_bytes(pickle.dumps({k: v for k, v in job.items() if k not in ("model", "probes")}))
        fresh = ["-c", _FRESH_BATCH, str(job_file)]

        def command(n: int, name: str) -> tuple[float, float]:
            words = ["montecarlo", str(scenario_file), "--runs", str(n), "--dispersions",
                     str(folder / "dispersions.toml"), "-o", str(folder / f"{name}.parquet"),
                     "--quiet"]  # fmt: skip
            return _child(["-m", "rigidmotion", *words])

        command(FEW, "warm")  # compiles or loads the engines
        _child(fresh)
        load = os.getloadavg()
        cli_times, direct_times, fresh_times, few_times = [], [], [], []
        for k in range(repeats):
            cli_times.append(command(runs, f"ensemble{k}"))
            direct_times.append(_direct(job))
            fresh_times.append(_child(fresh))
            few_times.append(command(FEW, f"few{k}"))
        load_after = os.getloadavg()
    every = (cli_times, direct_times, fresh_times, few_times)
    cli, direct, fresh_wall, few = (statistics.median(t[0] for t in times) for times in every)
    cli_cpu, direct_cpu, fresh_cpu, few_cpu = (statistics.median(t[1] for t in times) for times in every)
    cores = os.cpu_count()
    print(f"montecarlo, sounding rocket, {runs} runs, 3 dispersions, {cores} cores, medians of {repeats}")
    print(f"  (load average {load[0]:.1f} before, {load_after[0]:.1f} after):")
    print(f"  {'':44} {'wall':>9} {'CPU':>9}")

    def line(label: str, wall: float, cpu: float, unit: str = " s", note: str = "") -> None:
        print(f"  {label:44} {wall:7.2f}{unit} {cpu:7.2f}{unit}   {note}".rstrip())

    line("rigidmotion montecarlo (whole command)", cli, cli_cpu, note="(target <= 10 s wall)")
    line("batch engine, warm in this process", direct, direct_cpu)
    line("batch engine, a fresh Python process", fresh_wall, fresh_cpu)
    line("ratio command / warm batch engine", cli / direct, cli_cpu / direct_cpu, "  ")
    line("ratio command / fresh-process batch engine", cli / fresh_wall, cli_cpu / fresh_cpu, "  ",
         "(target <= 1.5)")  # fmt: skip
    line(f"the command with {FEW} runs (fixed cost)", few, few_cpu)
    marginal = [(c - f) / ((runs - FEW) / runs * d) for c, f, d in
                ((cli, few, direct), (cli_cpu, few_cpu, direct_cpu))]  # fmt: skip
    line("per run beyond it / warm batch engine", *marginal, "  ")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=1000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--montecarlo-only", action="store_true")
    args = parser.parse_args()
    if not args.montecarlo_only:
        bench_run(max(5, args.repeats))
    bench_montecarlo(args.runs, args.repeats)


if __name__ == "__main__":
    main()
