"""The compiled engine: ns per 6-DoF RK4 step, Python-callback path ratio, cold and warm start.

1. One 6-DoF body (uniform gravity, constant-Cd drag in body axes, damping
   moments), fixed-step RK4, through ``simulate_compiled`` with the standard
   model, against a hand-written minimal numba RK4 loop of the same equations (the
   same attitude chart, no generality, no recording) compiled in this run.
2. The same body through the Python path (``RigidBody`` with a Python force
   callback written with the same formulas), per step, as a ratio.
3. Cold start (empty numba and engine caches, in a fresh process) and warm start
   (the caches of the cold run) of ``import + first simulate_compiled``.

Run: ``python benchmarks/bench_compiled.py [--steps N] [--repeats R] [--no-start]``.
"""

from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from numba import njit

from rigidmotion import ForceMomentSystem, Inertia, Quaternion, RigidBody, RigidBodyState, Vector
from rigidmotion.bodies.kernels import (
    angular_acceleration,
    chart_attitude,
    chart_rate,
    inverse_symmetric,
    rotate,
    rotate_inverse,
)
from rigidmotion.compiled import StandardModel, simulate_compiled, standard_model
from rigidmotion.forcemodels.formulas import damping_moment, drag_force

G = (0.0, 0.0, -9.80665)
J6 = (0.05, 0.0, 0.0, 2.0, 0.0, 2.0)
MASS, CD, AREA, LENGTH, DAMPING, RHO = 1.6, 0.45, 0.0081, 0.1, (-0.5, -8.0, -8.0), 1.225
STATE = RigidBodyState(Vector(0, 0, 10.0), Vector(50.0, 1.0, 200.0),
                       Quaternion.from_axis_angle(Vector(0.2, -1.0, 0.1), 1.2),
                       Vector(2.0, 0.3, -0.4))  # fmt: skip


@njit(cache=True)
def _minimal_rhs(y, q0, j_inv, dy):
    qw, qx, qy, qz = chart_attitude(q0[0], q0[1], q0[2], q0[3], y[6], y[7], y[8])
    bx, by, bz = rotate_inverse(qw, qx, qy, qz, -y[3], -y[4], -y[5])
    fx, fy, fz = drag_force(RHO, bx, by, bz, CD * AREA)
    speed = math.sqrt(bx * bx + by * by + bz * bz)
    wx, wy, wz = y[9], y[10], y[11]
    mx = damping_moment(RHO, speed, AREA, LENGTH, DAMPING[0], wx)
    my = damping_moment(RHO, speed, AREA, LENGTH, DAMPING[1], wy)
    mz = damping_moment(RHO, speed, AREA, LENGTH, DAMPING[2], wz)
    gx, gy, gz = rotate(qw, qx, qy, qz, fx, fy, fz)
    ax, ay, az = angular_acceleration(J6, j_inv, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0), wx, wy, wz, mx, my, mz)
    tx, ty, tz = chart_rate(y[6], y[7], y[8], wx, wy, wz)
    dy[0], dy[1], dy[2] = y[3], y[4], y[5]
    dy[3], dy[4], dy[5] = gx / MASS + G[0], gy / MASS + G[1], gz / MASS + G[2]
    dy[6], dy[7], dy[8] = tx, ty, tz
    dy[9], dy[10], dy[11] = ax, ay, az


@njit(cache=True)
def minimal_rk4(state, dt, steps):
    """A minimal fixed-step RK4 loop of the same equations, returning the final 13-state."""
    j_inv = inverse_symmetric(J6[0], J6[1], J6[2], J6[3], J6[4], J6[5])
    y = np.zeros(12)
    y[0:6] = state[0:6]
    y[9:12] = state[10:13]
    q0 = state[6:10].copy()
    k = np.zeros((4, 12))
    tmp = np.zeros(12)
    for _ in range(steps):
        q0[0], q0[1], q0[2], q0[3] = chart_attitude(q0[0], q0[1], q0[2], q0[3], y[6], y[7], y[8])
        y[6] = y[7] = y[8] = 0.0
        _minimal_rhs(y, q0, j_inv, k[0])
        for i in range(12):
            tmp[i] = y[i] + 0.5 * dt * k[0, i]
        _minimal_rhs(tmp, q0, j_inv, k[1])
        for i in range(12):
            tmp[i] = y[i] + 0.5 * dt * k[1, i]
        _minimal_rhs(tmp, q0, j_inv, k[2])
        for i in range(12):
            tmp[i] = y[i] + dt * k[2, i]
        _minimal_rhs(tmp, q0, j_inv, k[3])
        for i in range(12):
            y[i] += dt / 6.0 * (k[0, i] + 2.0 * k[1, i] + 2.0 * k[2, i] + k[3, i])
    qw, qx, qy, qz = chart_attitude(q0[0], q0[1], q0[2], q0[3], y[6], y[7], y[8])
    out = np.zeros(13)
    out[0:6] = y[0:6]
    out[6], out[7], out[8], out[9] = qw, qx, qy, qz
    out[10:13] = y[9:12]
    return out


def _params() -> np.ndarray:
    return StandardModel(mass=MASS, inertia=J6, gravity_values=G, density=RHO, cd=CD, area=AREA,
                         length=LENGTH,
                         damping=DAMPING).vector()  # fmt: skip


def _python_forces(t: float, s: tuple) -> ForceMomentSystem:
    bx, by, bz = rotate_inverse(s[6], s[7], s[8], s[9], -s[3], -s[4], -s[5])
    fx, fy, fz = drag_force(RHO, bx, by, bz, CD * AREA)
    speed = math.sqrt(bx * bx + by * by + bz * bz)
    m = [damping_moment(RHO, speed, AREA, LENGTH, c, w) for c, w in zip(DAMPING, s[10:13], strict=True)]
    return ForceMomentSystem(Vector(fx, fy, fz), moment=Vector(*m))


def _best(function, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def single_body(steps: int, repeats: int) -> None:
    dt = 1e-4
    p, s0 = _params(), np.array(list(STATE))
    run = lambda: simulate_compiled(standard_model, s0, p, steps * dt, method="RK4", dt=dt,  # noqa: E731
                                    record_steps=False, max_steps=steps + 1)  # fmt: skip
    res = run()  # compile or load from the cache
    minimal = minimal_rk4(s0, dt, steps)
    diff = float(np.max(np.abs(res.states[-1] - minimal) / np.maximum(np.abs(minimal), 1.0)))
    engine = _best(run, repeats) / steps * 1e9
    hand = _best(lambda: minimal_rk4(s0, dt, steps), repeats) / steps * 1e9
    print(f"single 6-DoF body, RK4, {steps} steps (best of {repeats}):")
    print(f"  compiled engine (standard model): {engine:8.1f} ns/step")
    print(f"  minimal hand-written numba loop:  {hand:8.1f} ns/step")
    print(
        f"  ratio engine / minimal:           {engine / hand:8.2f}  "
        f"(target <= 2; final states differ by {diff:.1e})"
    )
    inertia = Inertia(MASS, Vector(0, 0, 0), ((J6[0], 0, 0), (0, J6[3], 0), (0, 0, J6[5])))
    n_py = max(steps // 50, 200)
    body = RigidBody(STATE, _python_forces, inertia, method="RK4", gravity=Vector(*G), first_step=dt)
    start = time.perf_counter()
    body.advance_to(n_py * dt)
    python = (time.perf_counter() - start) / n_py * 1e9
    print(
        f"  Python-callback path (RigidBody): {python:8.1f} ns/step"
        f"  -> compiled is {python / engine:.0f}x faster"
    )


_START = (
    "import time; t = time.perf_counter(); import numpy as np;"
    "from rigidmotion.compiled import StandardModel, simulate_compiled, standard_model;"
    "p = StandardModel(mass=1.0, cd=0.5, area=0.01).vector();"
    "simulate_compiled(standard_model, [0,0,0,10,0,50,1,0,0,0,0.1,0,0], p, 1.0, method='RK45');"
    "simulate_compiled(standard_model, [0,0,0,10,0,50], p, 1.0, six_dof=False, method='RK4', dt=0.01);"
    "print(time.perf_counter() - t)"
)


def start_times() -> None:
    with tempfile.TemporaryDirectory() as folder:
        env = dict(os.environ, NUMBA_CACHE_DIR=folder, RIGIDMOTION_CACHE_DIR=folder)
        times = [float(subprocess.run([sys.executable, "-c", _START], env=env, capture_output=True, text=True,
                                      check=True).stdout) for _ in range(2)]  # fmt: skip
    print("start of a fresh process (import + first 6-DoF RK45 and 3-DoF RK4 runs):")
    print(f"  cold (empty caches): {times[0]:6.2f} s")
    print(f"  warm (cached):       {times[1]:6.2f} s   (cold / warm = {times[0] / times[1]:.0f})")


def fixed_cost(repeats: int) -> None:
    """Median wall time of a 1-step warm run through ``simulate_compiled``."""
    p, s0 = _params(), np.array(list(STATE))
    simulate_compiled(standard_model, s0, p, 1e-4, method="RK4", dt=1e-4)
    times = []
    for _ in range(max(repeats, 1) * 200):
        start = time.perf_counter()
        simulate_compiled(standard_model, s0, p, 1e-4, method="RK4", dt=1e-4)
        times.append(time.perf_counter() - start)
    print(f"fixed cost of a warm 1-step simulate_compiled run: {np.median(times) * 1e6:8.1f} us (median; "
          "target <= 50 us)")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=200_000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--no-start", action="store_true", help="skip the cold/warm start measurement")
    args = parser.parse_args()
    single_body(args.steps, args.repeats)
    fixed_cost(args.repeats)
    if not args.no_start:
        start_times()


if __name__ == "__main__":
    main()
