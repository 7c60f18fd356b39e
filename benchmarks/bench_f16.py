"""A 180-s F-16 check-case (NASA case 11) on the compiled engine and on the Python path.

``F16Flight.run(180.0, engine=...)``, RK4 at the study's 0.01 s (18,000 steps, 72,000 force
evaluations), the engine already compiled and loaded by a first run outside the clock; CPU and
wall time, medians of interleaved repeats, the ratio measured in the same run, and the load
average (the machine is shared).

Run: ``python benchmarks/bench_f16.py [--repeats R]``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

from rigidmotion.verify import check_case


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    flight = check_case("11").flight()
    flight.run(1.0, engine="compiled")  # load (or compile) the engine outside the clock
    times: dict[str, list[tuple[float, float]]] = {"compiled": [], "python": []}
    for _ in range(args.repeats):
        for engine, samples in times.items():
            cpu, wall = time.process_time(), time.perf_counter()
            trajectory = flight.run(180.0, engine=engine)
            samples.append((time.process_time() - cpu, time.perf_counter() - wall))
            assert trajectory.metadata["engine"] == engine
    medians = {engine: (statistics.median(c for c, _ in samples), statistics.median(w for _, w in samples))
               for engine, samples in times.items()}  # fmt: skip
    for engine, (cpu, wall) in medians.items():
        print(f"case 11, 180 s, {engine}: {cpu:.3f} s CPU, {wall:.3f} s wall (median of {args.repeats})")
    print(f"ratio python / compiled (CPU): {medians['python'][0] / medians['compiled'][0]:.1f}; "
          f"load average {os.getloadavg()[0]:.1f}")  # fmt: skip


if __name__ == "__main__":
    main()
