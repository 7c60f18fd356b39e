"""A 180-s F-16 check-case (NASA case 11) on the compiled engine and on the Python path.

``F16Flight.run(180.0, engine=...)``, RK4 at the study's 0.01 s (18,000 steps, 72,000 force
evaluations), the engine already compiled and loaded by a first run outside the clock; CPU and
wall time, medians of interleaved repeats, the ratio measured in the same run, and the load
average (the machine is shared).

Before that, the start-up costs of this process (CPU and wall time): building the flight (trim, and the
generated code of the aerodynamics, propulsion and control law, compiled by numba or loaded
from its cache), the first 1-s run of each engine (the compiled one builds and loads its
model and engine), and building the control law again at another design point (the trim's
``trimmedAlpha`` moved by 0.01 deg: does it compile a new module?). With ``--cold`` the cache
folder is a new empty one (every compile happens in this process); without it, the one set
by ``RIGIDMOTION_CACHE_DIR`` (warm once filled).

Run: ``python benchmarks/bench_f16.py [--repeats R] [--cold]``.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import tempfile
import time


def _timed(what: str, function: object) -> object:
    cpu, wall = time.process_time(), time.perf_counter()
    value = function()  # type: ignore[operator]
    print(f"{what}: {time.process_time() - cpu:.2f} s CPU, {time.perf_counter() - wall:.2f} s wall")
    return value


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--cold", action="store_true", help="compile everything in a new empty cache folder")
    args = parser.parse_args()
    folder = tempfile.mkdtemp(prefix="rm-bench-f16-") if args.cold else None
    if folder is not None:
        os.environ["RIGIDMOTION_CACHE_DIR"] = folder
    try:
        cache = "cold" if folder else "cache " + os.environ.get("RIGIDMOTION_CACHE_DIR", "default")
        _run(args.repeats, cache)
    finally:
        if folder is not None:
            shutil.rmtree(folder, ignore_errors=True)


def _run(repeats: int, cache: str) -> None:
    from rigidmotion.verify import check_case
    from rigidmotion.verify.autopilot import F16ControlLaw

    print(f"start-up ({cache}):")
    case = check_case("11")
    flight = _timed("  build the flight (trim, generated code)", case.flight)
    _timed("  first 1-s run, python", lambda: flight.run(1.0, engine="python"))
    _timed("  first 1-s run, compiled", lambda: flight.run(1.0, engine="compiled"))
    law = flight.forces.controller
    alpha = law.model.variables["trimmedAlpha"].initial_value
    moved = law.model.with_constants({"trimmedAlpha": alpha + 0.01})
    condition = flight.forces.condition(0.0, flight.initial_state())

    def another_design_point() -> None:  # numba compiles (or loads) the law at its first call
        F16ControlLaw(moved, law.commands, law.course_line).controls(0.0, condition)

    _timed("  the control law at another design point, built and called once", another_design_point)
    times: dict[str, list[tuple[float, float]]] = {"compiled": [], "python": []}
    for _ in range(repeats):
        for engine, samples in times.items():
            cpu, wall = time.process_time(), time.perf_counter()
            trajectory = flight.run(180.0, engine=engine)
            samples.append((time.process_time() - cpu, time.perf_counter() - wall))
            assert trajectory.metadata["engine"] == engine
    medians = {engine: (statistics.median(c for c, _ in samples), statistics.median(w for _, w in samples))
               for engine, samples in times.items()}  # fmt: skip
    for engine, (cpu, wall) in medians.items():
        print(f"case 11, 180 s, {engine}: {cpu:.3f} s CPU, {wall:.3f} s wall (median of {repeats})")
    print(f"ratio python / compiled (CPU): {medians['python'][0] / medians['compiled'][0]:.1f}; "
          f"load average {os.getloadavg()[0]:.1f}")  # fmt: skip


if __name__ == "__main__":
    main()
