"""Microseconds per RK4 step of a 6-DoF body with a trivial Python force callback.

Measured in the same run, as medians of interleaved repeats (so that every variant
sees the same machine load):

- ``rigidmotion.RigidBody`` (fixed-step RK4, Lie-group attitude chart), which takes its
  fixed steps on Python floats (``rigidmotion.integrate.unrolled``: code generated from
  the tableau), and the same body on the generic NumPy stepper (``float_steps=False``);
- the floor: a hand-written pure-Python RK4 of the same equations with inlined
  floats (13 local variables, every stage sum written out), quaternion kinematics
  and renormalization, calling the force callback once per stage with a
  ``RigidBodyState`` (as the body does); the issue-12 target is ``RigidBody.step``
  at most 2x this floor. The run prints how far the two final states differ (both
  are fourth-order solutions of one motion; the body integrates the attitude on its
  chart, the floor the quaternion itself);
- ``RigidBody`` with RK45 (adaptive; at this step every attempt is accepted: 6
  evaluations a step), per evaluation against the floor's;
- a plain-NumPy RK4 loop of the same equations (13-element arrays);
- MAPLEAF's ``RigidBody.timeStep`` with RK4 beside ours, if MAPLEAF is importable
  (otherwise the run says that it is not installed; no figure is quoted from
  elsewhere).

Times are CPU time of this process (``time.process_time``) by default: on a shared
machine it leaves out the time spent waiting for a core, which wall time charges to
whichever variant was running (``--clock wall`` measures wall time instead).

Run: ``python benchmarks/bench_body_step.py [--steps N] [--repeats R] [--clock cpu|wall]``.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import time

import numpy as np

from rigidmotion import (
    AngularVelocity,
    ForceMomentSystem,
    Inertia,
    Quaternion,
    RigidBody,
    RigidBodyState,
    Vector,
)
from rigidmotion.bodies.kernels import chart_attitude, chart_rate, rotate

LOAD = ForceMomentSystem(Vector(0.0, 0.0, -9.81), moment=Vector(0.01, 0.0, 0.0))
INERTIA_DIAG = (1.0, 2.0, 3.0)
_new = tuple.__new__
_clock = time.process_time  # set by main() from --clock


def trivial_forces(t, state):
    return LOAD


def initial_state() -> RigidBodyState:
    return RigidBodyState(Vector(0, 0, 100), Vector(10, 0, 5), Quaternion.from_euler(0.1, 0.2, 0.3),
                          AngularVelocity(0.3, -0.2, 1.0))  # fmt: skip


def time_rigidmotion(steps: int, dt: float, method: str = "RK4", **options) -> tuple[float, RigidBodyState]:
    body = RigidBody(
        initial_state(), trivial_forces, Inertia(1.0, Vector(0, 0, 0), INERTIA_DIAG), method=method, **options
    )
    start = _clock()
    for _ in range(steps):
        body.step(dt)
    elapsed = _clock() - start
    return elapsed / steps, body.state


def _rates(t, rx, ry, rz, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz, forces, jx, jy, jz):
    """Derivative of the state (r, v, q, w) given as 13 floats: one callback with a state object."""
    load = forces(t, _new(RigidBodyState, (rx, ry, rz, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz)))
    (fx, fy, fz), _, (mx, my, mz) = load
    cx, cy, cz = qy * fz - qz * fy, qz * fx - qx * fz, qx * fy - qy * fx  # rotate F to global
    return (
        vx, vy, vz,
        fx + 2.0 * (qw * cx + qy * cz - qz * cy),
        fy + 2.0 * (qw * cy + qz * cx - qx * cz),
        fz + 2.0 * (qw * cz + qx * cy - qy * cx),
        0.5 * (-qx * wx - qy * wy - qz * wz), 0.5 * (qw * wx + qy * wz - qz * wy),
        0.5 * (qw * wy + qz * wx - qx * wz), 0.5 * (qw * wz + qx * wy - qy * wx),
        (mx - (wy * jz * wz - wz * jy * wy)) / jx, (my - (wz * jx * wx - wx * jz * wz)) / jy,
        (mz - (wx * jy * wy - wy * jx * wx)) / jz,
    )  # fmt: skip


def time_floor(steps: int, dt: float) -> tuple[float, RigidBodyState]:
    """The floor: RK4 on 13 local floats, every stage sum written out (no lists, no loops).

    It is the fastest plain-Python form measured: a loop over a tuple state with
    list-comprehension stage sums (this benchmark's floor before) is ~1.6x slower (1.4x
    in instructions), and
    writing ``_rates`` out four times in the loop (no call) only ~5% faster.
    """
    rx, ry, rz, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz = initial_state()
    jx, jy, jz = INERTIA_DIAG
    forces = trivial_forces
    rates = _rates
    half = 0.5 * dt
    sixth = dt / 6.0
    t = 0.0
    start = _clock()
    for _ in range(steps):
        a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11, a12, a13 = rates(
            t, rx, ry, rz, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz, forces, jx, jy, jz)
        b1, b2, b3, b4, b5, b6, b7, b8, b9, b10, b11, b12, b13 = rates(
            t + half, rx + half * a1, ry + half * a2, rz + half * a3, vx + half * a4, vy + half * a5,
            vz + half * a6, qw + half * a7, qx + half * a8, qy + half * a9, qz + half * a10,
            wx + half * a11, wy + half * a12, wz + half * a13, forces, jx, jy, jz)
        c1, c2, c3, c4, c5, c6, c7, c8, c9, c10, c11, c12, c13 = rates(
            t + half, rx + half * b1, ry + half * b2, rz + half * b3, vx + half * b4, vy + half * b5,
            vz + half * b6, qw + half * b7, qx + half * b8, qy + half * b9, qz + half * b10,
            wx + half * b11, wy + half * b12, wz + half * b13, forces, jx, jy, jz)
        d1, d2, d3, d4, d5, d6, d7, d8, d9, d10, d11, d12, d13 = rates(
            t + dt, rx + dt * c1, ry + dt * c2, rz + dt * c3, vx + dt * c4, vy + dt * c5,
            vz + dt * c6, qw + dt * c7, qx + dt * c8, qy + dt * c9, qz + dt * c10,
            wx + dt * c11, wy + dt * c12, wz + dt * c13, forces, jx, jy, jz)
        rx += sixth * (a1 + 2.0 * (b1 + c1) + d1)
        ry += sixth * (a2 + 2.0 * (b2 + c2) + d2)
        rz += sixth * (a3 + 2.0 * (b3 + c3) + d3)
        vx += sixth * (a4 + 2.0 * (b4 + c4) + d4)
        vy += sixth * (a5 + 2.0 * (b5 + c5) + d5)
        vz += sixth * (a6 + 2.0 * (b6 + c6) + d6)
        qw += sixth * (a7 + 2.0 * (b7 + c7) + d7)
        qx += sixth * (a8 + 2.0 * (b8 + c8) + d8)
        qy += sixth * (a9 + 2.0 * (b9 + c9) + d9)
        qz += sixth * (a10 + 2.0 * (b10 + c10) + d10)
        wx += sixth * (a11 + 2.0 * (b11 + c11) + d11)
        wy += sixth * (a12 + 2.0 * (b12 + c12) + d12)
        wz += sixth * (a13 + 2.0 * (b13 + c13) + d13)
        norm = 1.0 / math.sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
        qw, qx, qy, qz = qw * norm, qx * norm, qy * norm, qz * norm
        t += dt
    elapsed = _clock() - start
    return elapsed / steps, _new(RigidBodyState, (rx, ry, rz, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz))


def _chart_rates(t, rx, ry, rz, vx, vy, vz, tx, ty, tz, wx, wy, wz, q0, forces, jx, jy, jz):
    """Derivative of (r, v, theta, w) on the attitude chart ``q = q0 exp(theta)``: the body's chart
    and rotation kernels (at ``theta = 0``, a step's first stage, ``q = q0`` and the chart rate is
    ``w``, as in the body), Euler's equations written out as in :func:`_rates`."""
    if tx == 0.0 and ty == 0.0 and tz == 0.0:
        qw, qx, qy, qz = q0
        dtx, dty, dtz = wx, wy, wz
    else:
        qw, qx, qy, qz = chart_attitude(*q0, tx, ty, tz)
        dtx, dty, dtz = chart_rate(tx, ty, tz, wx, wy, wz)
    load = forces(t, _new(RigidBodyState, (rx, ry, rz, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz)))
    (fx, fy, fz), _, (mx, my, mz) = load
    ax, ay, az = rotate(qw, qx, qy, qz, fx, fy, fz)
    return (
        vx, vy, vz, ax, ay, az, dtx, dty, dtz,
        (mx - (wy * jz * wz - wz * jy * wy)) / jx, (my - (wz * jx * wx - wx * jz * wz)) / jy,
        (mz - (wx * jy * wy - wy * jx * wx)) / jz,
    )  # fmt: skip


def time_chart_floor(steps: int, dt: float) -> tuple[float, RigidBodyState]:
    """RK4 written out as :func:`time_floor`, but of the body's own method: the attitude on its
    chart, re-centred every step, with the body's kernels (what the library costs beyond them)."""
    rx, ry, rz, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz = initial_state()
    jx, jy, jz = INERTIA_DIAG
    forces = trivial_forces
    rates = _chart_rates
    q0 = (qw, qx, qy, qz)
    tx = ty = tz = 0.0
    half = 0.5 * dt
    sixth = dt / 6.0
    t = 0.0
    start = _clock()
    for _ in range(steps):
        a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11, a12 = rates(
            t, rx, ry, rz, vx, vy, vz, 0.0, 0.0, 0.0, wx, wy, wz, q0, forces, jx, jy, jz)
        b1, b2, b3, b4, b5, b6, b7, b8, b9, b10, b11, b12 = rates(
            t + half, rx + half * a1, ry + half * a2, rz + half * a3, vx + half * a4, vy + half * a5,
            vz + half * a6, half * a7, half * a8, half * a9, wx + half * a10, wy + half * a11,
            wz + half * a12, q0, forces, jx, jy, jz)
        c1, c2, c3, c4, c5, c6, c7, c8, c9, c10, c11, c12 = rates(
            t + half, rx + half * b1, ry + half * b2, rz + half * b3, vx + half * b4, vy + half * b5,
            vz + half * b6, half * b7, half * b8, half * b9, wx + half * b10, wy + half * b11,
            wz + half * b12, q0, forces, jx, jy, jz)
        d1, d2, d3, d4, d5, d6, d7, d8, d9, d10, d11, d12 = rates(
            t + dt, rx + dt * c1, ry + dt * c2, rz + dt * c3, vx + dt * c4, vy + dt * c5,
            vz + dt * c6, dt * c7, dt * c8, dt * c9, wx + dt * c10, wy + dt * c11,
            wz + dt * c12, q0, forces, jx, jy, jz)
        rx += sixth * (a1 + 2.0 * (b1 + c1) + d1)
        ry += sixth * (a2 + 2.0 * (b2 + c2) + d2)
        rz += sixth * (a3 + 2.0 * (b3 + c3) + d3)
        vx += sixth * (a4 + 2.0 * (b4 + c4) + d4)
        vy += sixth * (a5 + 2.0 * (b5 + c5) + d5)
        vz += sixth * (a6 + 2.0 * (b6 + c6) + d6)
        tx = sixth * (a7 + 2.0 * (b7 + c7) + d7)
        ty = sixth * (a8 + 2.0 * (b8 + c8) + d8)
        tz = sixth * (a9 + 2.0 * (b9 + c9) + d9)
        wx += sixth * (a10 + 2.0 * (b10 + c10) + d10)
        wy += sixth * (a11 + 2.0 * (b11 + c11) + d11)
        wz += sixth * (a12 + 2.0 * (b12 + c12) + d12)
        q0 = chart_attitude(*q0, tx, ty, tz)  # re-centre: theta back to 0
        t += dt
    elapsed = _clock() - start
    return elapsed / steps, _new(RigidBodyState, (rx, ry, rz, vx, vy, vz, *q0, wx, wy, wz))


def numpy_derivative(y: np.ndarray, inertia: np.ndarray, inertia_inv: np.ndarray) -> np.ndarray:
    q = y[6:10]
    w = y[10:13]
    force = np.array(LOAD.force)
    moment = np.array(LOAD.moment)
    qv = q[1:]
    accel = force + 2.0 * np.cross(qv, np.cross(qv, force) + q[0] * force)
    q_dot = 0.5 * np.array(
        [-qv @ w, q[0] * w[0] + qv[1] * w[2] - qv[2] * w[1], q[0] * w[1] + qv[2] * w[0] - qv[0] * w[2],
         q[0] * w[2] + qv[0] * w[1] - qv[1] * w[0]]
    )  # fmt: skip
    w_dot = inertia_inv @ (moment - np.cross(w, inertia @ w))
    return np.concatenate([y[3:6], accel, q_dot, w_dot])


def time_numpy(steps: int, dt: float) -> float:
    y = initial_state().to_array()
    inertia = np.diag(INERTIA_DIAG)
    inertia_inv = np.linalg.inv(inertia)
    start = _clock()
    for _ in range(steps):
        k1 = numpy_derivative(y, inertia, inertia_inv)
        k2 = numpy_derivative(y + 0.5 * dt * k1, inertia, inertia_inv)
        k3 = numpy_derivative(y + 0.5 * dt * k2, inertia, inertia_inv)
        k4 = numpy_derivative(y + dt * k3, inertia, inertia_inv)
        y = y + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        y[6:10] /= np.linalg.norm(y[6:10])
    return (_clock() - start) / steps


def mapleaf_timer():
    """A function timing MAPLEAF's RK4 step, or None if MAPLEAF is not importable."""
    try:
        from MAPLEAF.Motion import AngularVelocity as MAngularVelocity
        from MAPLEAF.Motion import ForceMomentSystem as MForce
        from MAPLEAF.Motion import Inertia as MInertia
        from MAPLEAF.Motion import Quaternion as MQuaternion
        from MAPLEAF.Motion import RigidBody as MRigidBody
        from MAPLEAF.Motion import RigidBodyState as MState
        from MAPLEAF.Motion import Vector as MVector
    except ImportError:
        return None
    load = MForce(MVector(0.0, 0.0, -9.81), MVector(0, 0, 0), MVector(0.01, 0.0, 0.0))
    inertia = MInertia(MVector(*INERTIA_DIAG), MVector(0, 0, 0), 1.0)

    def run(steps: int, dt: float) -> float:
        q = initial_state().orientation
        state = MState(MVector(0, 0, 100), MVector(10, 0, 5), MQuaternion(q.w, q.x, q.y, q.z),
                       MAngularVelocity(0.3, -0.2, 1.0))  # fmt: skip
        body = MRigidBody(state, lambda t, s: load, lambda t, s: inertia, integrationMethod="RK4")
        start = _clock()
        for _ in range(steps):
            body.timeStep(dt)
        return (_clock() - start) / steps

    return run


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20000)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--clock", choices=("cpu", "wall"), default="cpu")
    args = parser.parse_args()
    global _clock
    _clock = time.process_time if args.clock == "cpu" else time.perf_counter
    mapleaf = mapleaf_timer()
    load_before = os.getloadavg()[0] if hasattr(os, "getloadavg") else math.nan
    ours, floor, chart, rows, adaptive, plain, theirs = [], [], [], [], [], [], []
    for _ in range(args.repeats):  # interleaved, so that every variant sees the same machine load
        ours_s, ours_state = time_rigidmotion(args.steps, 0.001)
        floor_s, floor_state = time_floor(args.steps, 0.001)
        ours.append(ours_s * 1e6)
        floor.append(floor_s * 1e6)
        chart.append(time_chart_floor(args.steps, 0.001)[0] * 1e6)
        rows.append(time_rigidmotion(args.steps, 0.001, float_steps=False)[0] * 1e6)
        adaptive.append(time_rigidmotion(args.steps, 0.001, "RK45")[0] * 1e6)
        plain.append(time_numpy(max(args.steps // 5, 100), 0.001) * 1e6)
        if mapleaf is not None:
            theirs.append(mapleaf(max(args.steps // 10, 100), 0.001) * 1e6)
    ours_us, floor_us, chart_us, rows_us, adaptive_us, plain_us = (
        statistics.median(v) for v in (ours, floor, chart, rows, adaptive, plain)
    )
    ratios = sorted(a / b for a, b in zip(ours, floor, strict=True))  # each repeat's pair saw the same load
    gap = max(abs(a - b) for a, b in zip(ours_state, floor_state, strict=True))
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else math.nan
    print(
        f"RK4 step, 6-DoF body, trivial Python force callback ({args.clock} time, medians of "
        f"{args.repeats} interleaved repeats; load average {load_before:.1f} before, {load:.1f} after)"
    )
    print(f"  rigidmotion.RigidBody          {ours_us:8.2f} us/step")
    print(f"  pure-Python floor (inlined)    {floor_us:8.2f} us/step   ratio ours/floor = "
          f"{statistics.median(ratios):5.2f}  (repeats {ratios[0]:.2f}-{ratios[-1]:.2f}; "
          "target <= 2)")  # fmt: skip
    print(f"    both after {args.steps} steps: largest state difference {gap:.1e} (the same motion)")
    print(f"  the same, on the body's chart  {chart_us:8.2f} us/step   ratio ours/chart floor = "
          f"{ours_us / chart_us:5.2f}  (chart floor / floor = {chart_us / floor_us:4.2f})")  # fmt: skip
    print(f"  RigidBody on the NumPy stepper {rows_us:8.2f} us/step   ratio / floor = "
          f"{rows_us / floor_us:5.2f}  (float_steps=False)")  # fmt: skip
    # RK45 steps adaptively; with dt = 1 ms every step is accepted (6 evaluations, FSAL).
    print(f"  RigidBody, RK45 (adaptive)     {adaptive_us:8.2f} us/step   per evaluation / floor's = "
          f"{(adaptive_us / 6) / (floor_us / 4):5.2f}")  # fmt: skip
    print(f"  plain NumPy RK4 loop           {plain_us:8.2f} us/step   ratio numpy/ours = "
          f"{plain_us / ours_us:5.2f}")  # fmt: skip
    if mapleaf is None:
        print("  MAPLEAF                        not installed (install MAPLEAF to measure it beside ours)")
    else:
        theirs_us = statistics.median(theirs)
        print(f"  MAPLEAF RigidBody.timeStep     {theirs_us:8.2f} us/step   ratio mapleaf/ours = "
              f"{theirs_us / ours_us:5.2f}")  # fmt: skip


if __name__ == "__main__":
    main()
