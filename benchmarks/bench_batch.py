"""Batch integration throughput: body-steps per second for 10,000 bodies with gravity and drag, RK4.

1. The blocked kernel (``rigidmotion.compiled.blocked``: blocks of 64 point masses,
   body index innermost, SIMD over a block, blocks in parallel) on all cores and on
   one core, as a ratio (parallel scaling).
2. The general batch engine (``simulate_batch``: one adaptive-capable compiled loop
   per body, any model, events) with the standard model, fixed-step RK4, same bodies.

Targets (issue 12): blocked kernel >= 150 million body-steps per second on 2 cores; the
general engine >= 2x a NumPy-vectorized RK4 of the same problem (measured here).
Rates are medians of interleaved repeats (the machines are shared and loaded).

Run: ``python benchmarks/bench_batch.py [--bodies N] [--steps S] [--repeats R]``.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numba
import numpy as np

from rigidmotion.compiled import StandardModel, pad_parameters, simulate_batch, standard_model
from rigidmotion.compiled.blocked import rk4_point_mass_drag

G = (0.0, 0.0, -9.80665)
RHO = 1.225


def _bodies(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(0)
    states = np.zeros((n, 6))
    states[:, 2] = 1000.0
    states[:, 3:] = rng.normal([50.0, 0.0, 150.0], 10.0, (n, 3))
    return states, rng.uniform(1.0, 3.0, n), rng.uniform(0.002, 0.01, n)


def numpy_rk4(states: np.ndarray, mass: np.ndarray, cd_area: np.ndarray, dt: float, steps: int) -> np.ndarray:
    """A NumPy-vectorized RK4 of the same problem (all bodies per array operation): the reference."""
    y = states.T.copy()
    k_drag = (0.5 * RHO * cd_area / mass)[None, :]
    g = np.array(G)[:, None]

    def f(y: np.ndarray) -> np.ndarray:
        v = y[3:6]
        return np.concatenate((v, -k_drag * np.sqrt((v * v).sum(axis=0)) * v + g))

    for _ in range(steps):
        k1 = f(y)
        k2 = f(y + 0.5 * dt * k1)
        k3 = f(y + 0.5 * dt * k2)
        k4 = f(y + dt * k3)
        y += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    return y.T


def interleaved(variants: dict, repeats: int) -> dict:
    """Median wall time (s) of each variant, the variants timed in turn ``repeats`` times."""
    times: dict = {name: [] for name in variants}
    for _ in range(repeats):
        for name, function in variants.items():
            start = time.perf_counter()
            function()
            times[name].append(time.perf_counter() - start)
    return {name: statistics.median(values) for name, values in times.items()}


def _with_threads(function, threads: int):
    def run() -> None:
        previous = numba.get_num_threads()
        numba.set_num_threads(threads)
        try:
            function()
        finally:
            numba.set_num_threads(previous)

    return run


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--bodies", type=int, default=10_000)
    parser.add_argument("--steps", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    n, steps, dt = args.bodies, args.steps, 1e-3
    states, mass, cd_area = _bodies(n)
    blocked = lambda: rk4_point_mass_drag(states, mass, cd_area, G, RHO, dt, steps)  # noqa: E731
    rk4_point_mass_drag(states[:64], mass[:64], cd_area[:64], G, RHO, dt, 1)  # compile or load
    params = pad_parameters([StandardModel(mass=m, gravity_values=G, density=RHO, cd=c, area=1.0).vector()
                             for m, c in zip(mass, cd_area, strict=True)])  # fmt: skip
    general = lambda: simulate_batch(standard_model, states, params, steps * dt, six_dof=False,  # noqa: E731
                                     method="RK4", dt=dt, record_steps=False)  # fmt: skip
    res = general()  # compile or load
    threads = numba.get_num_threads()
    reference = lambda: numpy_rk4(states, mass, cd_area, dt, steps)  # noqa: E731
    t = interleaved({"blocked": blocked, "blocked_1": _with_threads(blocked, 1), "general": general,
                     "general_1": _with_threads(general, 1), "numpy": reference}, args.repeats)  # fmt: skip
    rate = {name: n * steps / seconds for name, seconds in t.items()}
    diff = np.max(np.abs(res.final_states - blocked()) / np.maximum(np.abs(res.final_states), 1.0))
    print(f"{n} point masses, gravity + drag, RK4, {steps} steps of {dt} s "
          f"(medians of {args.repeats} interleaved repeats):")  # fmt: skip
    print(f"  blocked kernel, {threads} threads: {rate['blocked'] / 1e6:8.1f} M body-steps/s "
          f"({1e9 / rate['blocked']:.2f} ns per body-step; target >= 150 M/s on 2 cores)")  # fmt: skip
    print(f"  blocked kernel, 1 thread:  {rate['blocked_1'] / 1e6:8.1f} M body-steps/s  "
          f"(scaling x{rate['blocked'] / rate['blocked_1']:.2f})")  # fmt: skip
    print(f"  general engine (simulate_batch, standard model), {threads} threads: "
          f"{rate['general'] / 1e6:6.1f} M body-steps/s "
          f"(blocked is x{rate['blocked'] / rate['general']:.1f}; "
          f"final states agree to {diff:.1e})")  # fmt: skip
    print(f"  general engine, 1 thread: {rate['general_1'] / 1e6:6.1f} M body-steps/s "
          f"(scaling x{rate['general'] / rate['general_1']:.2f})")  # fmt: skip
    print(f"  NumPy-vectorized RK4 (reference): {rate['numpy'] / 1e6:6.1f} M body-steps/s "
          f"(general engine / NumPy = {rate['general'] / rate['numpy']:.2f}, target >= 2)")  # fmt: skip


if __name__ == "__main__":
    main()
