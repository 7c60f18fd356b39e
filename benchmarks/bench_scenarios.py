"""Scenario-level speed: ``rigidmotion run`` and ``rigidmotion montecarlo`` of the built-in sounding rocket.

1. ``run``: the integration of the built-in example (``ScenarioRun.run()``, the engine
   already loaded, as the CLI's printed run time measures it) on the compiled engine
   and on the Python path, medians of interleaved repeats; target (issue 12): the
   compiled integration at most 20 ms warm.
2. ``montecarlo``: the whole command (``python -m rigidmotion montecarlo``: draws,
   validation of every dispersed scenario, the runs, rows, Parquet parts, merge) with
   a few dispersions, warm (engines compiled), on the default process executor, against
   the same dispersed runs through the batch engine directly (one
   ``simulate_batch`` call on every core, the scenarios built beforehand);
   targets: 1000 runs in at most 10 s on 2 cores and at most 1.5x the batch engine.
   Medians of interleaved repeats of the wall time, and of the CPU time (the command's
   with its worker processes; the batch call's over its threads), whose ratio a loaded
   machine disturbs less; the load average is printed before and after. The same command
   with 8 runs gives its fixed cost (a fresh process: imports, numba's compiler set-up,
   the dispersion plan, the files), and the command's cost beyond it, per run, against
   the batch engine's per run: what the command adds to each run.

Run: ``python benchmarks/bench_scenarios.py [--runs N] [--repeats R]``.
"""

from __future__ import annotations

import argparse
import os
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


def _direct(folder: Path, runs: int, dispersions: dict) -> tuple[float, float]:
    """The same dispersed runs through one simulate_batch call (scenarios built before the clock)."""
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
    states = np.array([p.state for p in plans])
    params = pad_parameters([p.params for p in plans])
    simulate_batch(plans[0].model, states[:2], params[:2], simulation.t_end, **arguments)  # warm
    start, cpu = time.perf_counter(), time.process_time()
    simulate_batch(plans[0].model, states, params, simulation.t_end, **arguments)
    return time.perf_counter() - start, time.process_time() - cpu


def bench_montecarlo(runs: int, repeats: int) -> None:
    from rigidmotion.montecarlo.cli import load_dispersions

    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        write_example("sounding-rocket", folder)
        scenario_file = next(folder.glob("*.toml"))
        (folder / "dispersions.toml").write_text(DISPERSIONS)
        dispersions = load_dispersions(str(folder / "dispersions.toml"))

        def command(n: int, name: str) -> tuple[float, float]:
            out = folder / f"{name}.parquet"
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            start = time.perf_counter()
            words = ["montecarlo", str(scenario_file), "--runs", str(n), "--dispersions",
                     str(folder / "dispersions.toml"), "-o", str(out), "--quiet"]  # fmt: skip
            subprocess.run([sys.executable, "-m", "rigidmotion", *words], check=True, capture_output=True,
                           env=os.environ)  # fmt: skip
            wall = time.perf_counter() - start
            after = resource.getrusage(resource.RUSAGE_CHILDREN)  # the command and its workers, reaped
            return wall, after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime

        command(FEW, "warm")  # compiles or loads the engines
        load = os.getloadavg()
        cli_times, direct_times, few_times = [], [], []
        for k in range(repeats):
            cli_times.append(command(runs, f"ensemble{k}"))
            direct_times.append(_direct(folder, runs, dispersions))
            few_times.append(command(FEW, f"few{k}"))
        load_after = os.getloadavg()
    every = (cli_times, direct_times, few_times)
    cli, direct, few = (statistics.median(t[0] for t in times) for times in every)
    cli_cpu, direct_cpu, few_cpu = (statistics.median(t[1] for t in times) for times in every)
    cores = os.cpu_count()
    print(f"montecarlo, sounding rocket, {runs} runs, 3 dispersions, {cores} cores, medians of {repeats}")
    print(f"  (load average {load[0]:.1f} before, {load_after[0]:.1f} after):")
    print("                                            wall       CPU")
    print(f"  rigidmotion montecarlo (whole command)  {cli:7.2f} s {cli_cpu:7.2f} s   (target <= 10 s wall)")
    print(f"  batch engine directly (simulate_batch)  {direct:7.2f} s {direct_cpu:7.2f} s")
    print(f"  ratio command / batch engine            {cli / direct:7.2f}   {cli_cpu / direct_cpu:7.2f}     "
          "(target <= 1.5)")
    print(f"  the command with {FEW} runs (fixed cost)     {few:7.2f} s {few_cpu:7.2f} s")
    marginal = [(c - f) / ((runs - FEW) / runs * d) for c, f, d in
                ((cli, few, direct), (cli_cpu, few_cpu, direct_cpu))]  # fmt: skip
    print(f"  per run beyond it / batch engine        {marginal[0]:7.2f}   {marginal[1]:7.2f}")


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
