"""The compiled engine: ns per step against minimal numba loops, fixed cost, cold compile, start.

1. One 6-DoF body (uniform gravity, constant-Cd drag in body axes, damping
   moments), fixed-step RK4, through ``simulate_compiled`` with the standard
   model, against a hand-written minimal numba RK4 loop of the same equations (the
   same attitude chart, no generality, no recording, the state in scalar locals that
   the compiler keeps in registers: the strongest such loop) compiled in this run; the
   same body with adaptive RK45 (ns per derivative evaluation against the minimal
   loop's, a proxy: the minimal loop has no step control).
2. The same for a 3-DoF point mass (uniform gravity, constant-Cd drag).
3. The same 6-DoF body through the Python path (``RigidBody`` with a Python force
   callback written with the same formulas), per step, as a ratio.
4. The fixed cost of a warm 1-step ``simulate_compiled`` run.
5. Cold compile: each of the standard model's two engines for the fixed-step RK4 runs
   above (6-DoF, 3-DoF: the engines of just those features, no step control, events or
   output times), the 6-DoF engine of every feature (an RK45 run with an event and an
   output time), the engine of the first ``rigidmotion run`` of the built-in example (the
   scenario model, loaded as the command line loads it) and the two minimal loops, each in a
   fresh process with fresh, empty cache folders, in wall time and in the child's
   CPU time (the machines are shared: CPU time is the steadier figure); then
   the warm start of a fresh process (``import + first runs``) on the filled caches,
   against numba's own floor: the first call, in a fresh process, of a trivial
   ``cache=True`` function already in its disk cache (numba initializes its compiler
   target on the first call of any dispatcher, even one loaded from the cache).

6. With ``--cold-profile``: where a cold compile's time goes, from numba's compile
   events (:mod:`numba.core.event`): CPU seconds per phase (type inference, lowering
   to LLVM IR, LLVM optimization and machine code, ...) and per compiled function,
   each exclusive of the functions it compiles in turn.

Timings are medians of interleaved repeats (the machines are shared and loaded), in CPU
time of this thread by default: time the process spent waiting for a core is not counted
against whichever variant was running (``--clock wall`` measures wall time instead).
Run: ``python benchmarks/bench_compiled.py [--steps N] [--repeats R] [--no-start | --start-only]
[--cold-profile] [--cold-rounds N] [--clock cpu|wall]``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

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


@njit(inline="always")
def _axpy(y, a, k):
    """``y + a k`` of two 12-tuples."""
    return (y[0] + a * k[0], y[1] + a * k[1], y[2] + a * k[2], y[3] + a * k[3], y[4] + a * k[4],
            y[5] + a * k[5], y[6] + a * k[6], y[7] + a * k[7], y[8] + a * k[8], y[9] + a * k[9],
            y[10] + a * k[10], y[11] + a * k[11])  # fmt: skip


@njit(inline="always")
def _rk4_sum(y, s, k1, k2, k3, k4):
    """``y + s (k1 + 2 k2 + 2 k3 + k4)`` of 12-tuples."""
    return (
        y[0] + s * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
        y[1] + s * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
        y[2] + s * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2]),
        y[3] + s * (k1[3] + 2.0 * k2[3] + 2.0 * k3[3] + k4[3]),
        y[4] + s * (k1[4] + 2.0 * k2[4] + 2.0 * k3[4] + k4[4]),
        y[5] + s * (k1[5] + 2.0 * k2[5] + 2.0 * k3[5] + k4[5]),
        y[6] + s * (k1[6] + 2.0 * k2[6] + 2.0 * k3[6] + k4[6]),
        y[7] + s * (k1[7] + 2.0 * k2[7] + 2.0 * k3[7] + k4[7]),
        y[8] + s * (k1[8] + 2.0 * k2[8] + 2.0 * k3[8] + k4[8]),
        y[9] + s * (k1[9] + 2.0 * k2[9] + 2.0 * k3[9] + k4[9]),
        y[10] + s * (k1[10] + 2.0 * k2[10] + 2.0 * k3[10] + k4[10]),
        y[11] + s * (k1[11] + 2.0 * k2[11] + 2.0 * k3[11] + k4[11]),
    )


@njit(inline="always")
def _minimal_rhs(q0, y, j_inv):
    """The 6-DoF derivative of the integration state ``y`` (12-tuple) in the chart of ``q0``."""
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
    return (y[3], y[4], y[5], gx / MASS + G[0], gy / MASS + G[1], gz / MASS + G[2], tx, ty, tz, ax, ay, az)


@njit(cache=True)
def minimal_rk4(state, dt, steps):
    """A minimal fixed-step RK4 loop of the same equations, returning the final 13-state.

    The state lives in scalar locals (tuples), so the compiler keeps it in registers: no
    array, no generality, no recording; the strongest loop of these equations (faster than
    the same loop on arrays, and bit-identical to it).
    """
    j_inv = inverse_symmetric(J6[0], J6[1], J6[2], J6[3], J6[4], J6[5])
    y = (state[0], state[1], state[2], state[3], state[4], state[5], 0.0, 0.0, 0.0,
         state[10], state[11], state[12])  # fmt: skip
    q0 = (state[6], state[7], state[8], state[9])
    for _ in range(steps):
        q0 = chart_attitude(q0[0], q0[1], q0[2], q0[3], y[6], y[7], y[8])
        y = (y[0], y[1], y[2], y[3], y[4], y[5], 0.0, 0.0, 0.0, y[9], y[10], y[11])
        k1 = _minimal_rhs(q0, y, j_inv)
        k2 = _minimal_rhs(q0, _axpy(y, 0.5 * dt, k1), j_inv)
        k3 = _minimal_rhs(q0, _axpy(y, 0.5 * dt, k2), j_inv)
        k4 = _minimal_rhs(q0, _axpy(y, dt, k3), j_inv)
        y = _rk4_sum(y, dt / 6.0, k1, k2, k3, k4)
    qw, qx, qy, qz = chart_attitude(q0[0], q0[1], q0[2], q0[3], y[6], y[7], y[8])
    return np.array([y[0], y[1], y[2], y[3], y[4], y[5], qw, qx, qy, qz, y[9], y[10], y[11]])


@njit(inline="always")
def _minimal_rhs3(vx, vy, vz):
    """The 3-DoF acceleration at velocity ``v`` (still air)."""
    fx, fy, fz = drag_force(RHO, -vx, -vy, -vz, CD * AREA)
    return fx / MASS + G[0], fy / MASS + G[1], fz / MASS + G[2]


@njit(cache=True)
def minimal_rk4_3dof(state, dt, steps):
    """A minimal fixed-step RK4 loop of the 3-DoF point mass in scalar locals, returning the final 6-state."""
    x, y, z, vx, vy, vz = state[0], state[1], state[2], state[3], state[4], state[5]
    half, sixth = 0.5 * dt, dt / 6.0
    for _ in range(steps):
        a1x, a1y, a1z = _minimal_rhs3(vx, vy, vz)
        ux, uy, uz = vx + half * a1x, vy + half * a1y, vz + half * a1z
        a2x, a2y, a2z = _minimal_rhs3(ux, uy, uz)
        wx, wy, wz = vx + half * a2x, vy + half * a2y, vz + half * a2z
        a3x, a3y, a3z = _minimal_rhs3(wx, wy, wz)
        sx, sy, sz = vx + dt * a3x, vy + dt * a3y, vz + dt * a3z
        a4x, a4y, a4z = _minimal_rhs3(sx, sy, sz)
        x += sixth * (vx + 2.0 * ux + 2.0 * wx + sx)
        y += sixth * (vy + 2.0 * uy + 2.0 * wy + sy)
        z += sixth * (vz + 2.0 * uz + 2.0 * wz + sz)
        vx += sixth * (a1x + 2.0 * a2x + 2.0 * a3x + a4x)
        vy += sixth * (a1y + 2.0 * a2y + 2.0 * a3y + a4y)
        vz += sixth * (a1z + 2.0 * a2z + 2.0 * a3z + a4z)
    return np.array([x, y, z, vx, vy, vz])


def _params() -> np.ndarray:
    return StandardModel(mass=MASS, inertia=J6, gravity_values=G, density=RHO, cd=CD, area=AREA,
                         length=LENGTH, damping=DAMPING).vector()  # fmt: skip


def _python_forces(t: float, s: tuple) -> ForceMomentSystem:
    bx, by, bz = rotate_inverse(s[6], s[7], s[8], s[9], -s[3], -s[4], -s[5])
    fx, fy, fz = drag_force(RHO, bx, by, bz, CD * AREA)
    speed = math.sqrt(bx * bx + by * by + bz * bz)
    m = [damping_moment(RHO, speed, AREA, LENGTH, c, w) for c, w in zip(DAMPING, s[10:13], strict=True)]
    return ForceMomentSystem(Vector(fx, fy, fz), moment=Vector(*m))


_clock = time.thread_time  # set by main() from --clock


def interleaved(variants: dict, repeats: int) -> dict:
    """Median time (s) of each variant, the variants timed in turn ``repeats`` times."""
    times: dict = {name: [] for name in variants}
    for _ in range(repeats):
        for name, function in variants.items():
            start = _clock()
            function()
            times[name].append(_clock() - start)
    return {name: statistics.median(values) for name, values in times.items()}


def _relative(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1.0)))


def single_body(steps: int, repeats: int) -> None:
    dt = 1e-4
    p, s0 = _params(), np.array(list(STATE))
    s3 = s0[0:6].copy()
    opts = {"record_steps": False, "max_steps": steps + 1, "progress": False}
    rk4 = lambda: simulate_compiled(standard_model, s0, p, steps * dt, method="RK4", dt=dt, **opts)  # noqa: E731
    rk45 = lambda: simulate_compiled(standard_model, s0, p, steps * dt, method="RK45", rtol=1e-10,  # noqa: E731
                                     atol=1e-10, max_step=10 * dt, **opts)  # fmt: skip
    rk4_3 = lambda: simulate_compiled(standard_model, s3, p, steps * dt, six_dof=False, method="RK4",  # noqa: E731
                                      dt=dt, **opts)  # fmt: skip
    res, res45, res3 = rk4(), rk45(), rk4_3()  # compile or load from the cache
    diff6 = _relative(res.states[-1], minimal_rk4(s0, dt, steps))
    diff3 = _relative(res3.states[-1], minimal_rk4_3dof(s3, dt, steps))
    t = interleaved({"rk4": rk4, "min6": lambda: minimal_rk4(s0, dt, steps), "rk45": rk45,
                     "rk4_3": rk4_3, "min3": lambda: minimal_rk4_3dof(s3, dt, steps)}, repeats)  # fmt: skip
    ns = {name: value / steps * 1e9 for name, value in t.items()}
    per_fev = t["rk45"] / res45.nfev * 1e9
    clock = "wall" if _clock is time.perf_counter else "thread CPU"
    print(f"single body, {steps} steps of {dt} s (medians of {repeats} interleaved repeats, {clock} time; "
          f"load average {os.getloadavg()[0]:.2f}):")  # fmt: skip
    print(f"  6-DoF RK4, compiled engine (standard model): {ns['rk4']:8.1f} ns/step")
    print(f"  6-DoF RK4, minimal hand-written numba loop:  {ns['min6']:8.1f} ns/step")
    print(f"  6-DoF RK4, engine / minimal:                 {ns['rk4'] / ns['min6']:8.2f}  (target <= 2; "
          f"final states differ by {diff6:.1e})")  # fmt: skip
    per_step = t["rk45"] / res45.n_accepted * 1e9
    ratio = per_fev / (ns["min6"] / 4)
    print(f"  6-DoF RK45 (max_step 10 dt, {res45.n_accepted} steps): {per_step:8.1f} ns/step, "
          f"{per_fev:.1f} ns per evaluation = {ratio:.2f}x the minimal RK4 loop's")  # fmt: skip
    print(f"  3-DoF RK4, compiled engine (standard model): {ns['rk4_3']:8.1f} ns/step")
    print(f"  3-DoF RK4, minimal hand-written numba loop:  {ns['min3']:8.1f} ns/step")
    print(f"  3-DoF RK4, engine / minimal:                 {ns['rk4_3'] / ns['min3']:8.2f}  (target <= 2; "
          f"final states differ by {diff3:.1e})")  # fmt: skip
    inertia = Inertia(MASS, Vector(0, 0, 0), ((J6[0], 0, 0), (0, J6[3], 0), (0, 0, J6[5])))
    n_py = max(steps // 100, 200)
    body = RigidBody(STATE, _python_forces, inertia, method="RK4", gravity=Vector(*G), first_step=dt)
    start = _clock()
    body.advance_to(n_py * dt)
    python = (_clock() - start) / n_py * 1e9
    print(f"  6-DoF RK4, Python-callback path (RigidBody): {python:8.1f} ns/step  -> compiled is "
          f"{python / ns['rk4']:.0f}x faster")  # fmt: skip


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


# -- cold and warm start (the cold-start section; the per-step sections are above) -------------

_IMPORTS = ("import json, sys, time; sys.path.insert(0, {here!r}); import numpy as np;"
            "from rigidmotion.compiled import StandardModel, simulate_compiled, standard_model;"
            "import bench_compiled as b; p = b._params(); s = np.array(list(b.STATE));")  # fmt: skip
_RUN_SETUP = ("from rigidmotion.examples import DEFAULT_EXAMPLE, load_example;"
              "from rigidmotion.simulation.engines import load_engine;"
              "run = load_example(DEFAULT_EXAMPLE).build();"
              "plan = run.simulation.choose_engine()[1];")  # fmt: skip
# name: (set-up, timed code); the timed code is the first call after the imports.
_COMPILE = {
    "engine, 6-DoF": ("", "simulate_compiled(standard_model, s, p, 1e-3, method='RK4', dt=1e-4, "
                          "progress=False)"),
    "engine, 3-DoF": ("", "simulate_compiled(standard_model, s[:6], p, 1e-3, six_dof=False, method='RK4', "
                          "dt=1e-4, progress=False)"),
    # A run that needs every feature (step control, events, output times) compiles the full engine.
    "engine, 6-DoF, every feature": ("from rigidmotion.compiled import GROUND_IMPACT;",
                                     "simulate_compiled(standard_model, s, p, 1e-3, method='RK45', "
                                     "events=[GROUND_IMPACT], output_times=[5e-4], progress=False)"),
    # What the first `rigidmotion run` compiles: the CLI's load_engine, then the run itself.
    "rigidmotion run": (_RUN_SETUP, "load_engine(plan, run.simulation); run.run()"),
    "minimal loop, 6-DoF": ("", "b.minimal_rk4(s, 1e-4, 10)"),
    "minimal loop, 3-DoF": ("", "b.minimal_rk4_3dof(s[:6].copy(), 1e-4, 10)"),
}  # fmt: skip
_START = ("", "simulate_compiled(standard_model, s, p, 1.0, method='RK45');"
              "simulate_compiled(standard_model, s[:6], p, 1.0, six_dof=False, method='RK4',"
              " dt=0.01)")  # fmt: skip


class CompileProfile:
    """CPU seconds of numba's compile work by phase and by compiled function (``--cold-profile``).

    Listens to numba's compile events (:mod:`numba.core.event`): ``numba:compile``
    (one dispatcher's compile, nested when compiling a caller compiles a callee),
    ``numba:run_pass`` (one compiler pass) and ``numba:llvm_lock`` (any LLVM work:
    parsing IR, optimizing, emitting machine code). Each frame's time excludes the
    frames nested in it, so the figures add up to the compile time.
    """

    def __init__(self) -> None:
        from numba.core import event

        self.stack: list = []
        self.phase: dict = {}
        self.function: dict = {}
        profile = self

        class Frame(event.Listener):
            def __init__(self, kind: str) -> None:
                self.kind = kind

            def on_start(self, ev: object) -> None:
                data = ev.data or {}
                if self.kind == "compile":
                    func = getattr(data.get("dispatcher"), "py_func", None)
                    name = f"{getattr(func, '__module__', '?')}.{getattr(func, '__qualname__', '?')}"
                else:
                    name = "LLVM" if self.kind == "llvm" else data.get("name", "?").split(" [")[0]
                profile.stack.append([self.kind, name, time.process_time(), 0.0])

            def on_end(self, ev: object) -> None:
                profile._close()

        events = {"compile": "numba:compile", "pass": "numba:run_pass", "llvm": "numba:llvm_lock"}
        for kind, name in events.items():
            event.register(name, Frame(kind))

    def _close(self) -> None:
        kind, name, start, nested = self.stack.pop()
        spent = time.process_time() - start
        if self.stack:
            self.stack[-1][3] += spent
        own = spent - nested
        owner = next((f[1] for f in reversed(self.stack) if f[0] == "compile"), name)
        if kind == "compile":
            owner, name = name, "numba (other)"
        self.phase[name] = self.phase.get(name, 0.0) + own
        self.function[owner] = self.function.get(owner, 0.0) + own

    def summary(self, top: int = 12) -> dict:
        """The phases and the ``top`` functions, largest first, and the number of functions compiled."""
        largest = lambda d: sorted(d.items(), key=lambda kv: -kv[1])  # noqa: E731
        return {"phases": largest(self.phase)[:top], "functions": largest(self.function)[:top],
                "compiled": len(self.function)}  # fmt: skip


def _in_fresh_process(code: tuple, folder: str, profile: bool = False) -> dict:
    """``{"wall", "cpu"[, "profile"]}`` of ``code`` (set-up, timed) run in a fresh process with the
    caches in ``folder``."""
    env = dict(os.environ, NUMBA_CACHE_DIR=folder, RIGIDMOTION_CACHE_DIR=folder)
    here = str(Path(__file__).resolve().parent)
    setup, timed = code
    script = (_IMPORTS.format(here=here) + setup + ("prof = b.CompileProfile();" if profile else "")
              + "t = time.perf_counter(); c = time.process_time();" + timed
              + "; out = {'wall': time.perf_counter() - t, 'cpu': time.process_time() - c}"
              + ("; out['profile'] = prof.summary()" if profile else "")
              + "; print(json.dumps(out))")  # fmt: skip
    done = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, check=True)
    return json.loads(done.stdout.splitlines()[-1])


# The order of one round of cold compiles: each engine right after the minimal loop it is compared
# with, so that the two see about the same load of the machine.
_ROUND = ("minimal loop, 6-DoF", "engine, 6-DoF", "minimal loop, 3-DoF", "engine, 3-DoF",
          "engine, 6-DoF, every feature", "rigidmotion run")  # fmt: skip


def start_times(profile: bool = False, rounds: int = 1) -> None:
    """Cold compile of each engine and minimal loop in its own fresh cache (``rounds`` interleaved
    rounds, medians); then a warm start."""
    runs: dict = {name: [] for name in _ROUND}
    for _ in range(rounds):
        for name in _ROUND:
            with tempfile.TemporaryDirectory() as folder:
                runs[name].append(_in_fresh_process(_COMPILE[name], folder, profile=profile))
    cold = {name: {"wall": statistics.median(r["wall"] for r in results),
                   "cpu": statistics.median(r["cpu"] for r in results), "profile": results[-1].get("profile")}
            for name, results in runs.items()}  # fmt: skip
    print(f"cold compile, each in a fresh process with empty caches (first call after the imports; "
          f"medians of {rounds} interleaved round(s); load {os.getloadavg()[0]:.1f}):")  # fmt: skip
    for name, seconds in cold.items():
        print(f"  {name:29s} {seconds['wall']:7.2f} s wall {seconds['cpu']:7.2f} s CPU")
    pairs = {"engine, 6-DoF": "minimal loop, 6-DoF", "engine, 3-DoF": "minimal loop, 3-DoF",
             "engine, 6-DoF, every feature": "minimal loop, 6-DoF",
             "rigidmotion run": "minimal loop, 6-DoF"}  # fmt: skip
    for engine, minimal in pairs.items():
        wall, cpu = (cold[engine][k] / cold[minimal][k] for k in ("wall", "cpu"))
        print(f"  {engine} / {minimal}: {wall:6.1f} wall, {cpu:6.1f} CPU  (target <= 2)")
    if profile:
        for name, seconds in cold.items():
            summary = seconds["profile"]
            print(f"  where the CPU time of '{name}' goes ({summary['compiled']} functions compiled):")
            print("    phases:    " + ", ".join(f"{k} {v:.2f}" for k, v in summary["phases"][:6]))
            functions = ", ".join(f"{k.split('.')[-1]} {v:.2f}" for k, v in summary["functions"][:6])
            print(f"    functions: {functions}")
    with tempfile.TemporaryDirectory() as folder:
        first = _in_fresh_process(_START, folder)["wall"]
        warm, floor = [], []
        _numba_floor(folder)  # fills the trivial function's cache
        for _ in range(3):  # interleaved: the load of the machine changes between processes
            warm.append(_in_fresh_process(_START, folder)["wall"])
            floor.append(_numba_floor(folder))
    warm_s, floor_s = statistics.median(warm), statistics.median(floor)
    print("start of a fresh process (first 6-DoF RK45 and 3-DoF RK4 runs, after the imports):")
    print(f"  cold (empty caches): {first:6.2f} s")
    print(f"  warm (cached):       {warm_s:6.2f} s   (target < 1 s; median of 3)")
    print(f"  numba's floor:       {floor_s:6.2f} s   (first call of a cached trivial function; "
          f"warm / floor = {warm_s / floor_s:.2f})")  # fmt: skip


_FLOOR = ("import sys, time, numba\n"
          "@numba.njit(cache=True)\n"
          "def trivial(x):\n"
          "    return x + 1.0\n"
          "t = time.perf_counter(); trivial(1.0); print(time.perf_counter() - t)\n")  # fmt: skip


def _numba_floor(folder: str) -> float:
    """Seconds of the first call of a cached trivial ``njit`` function in a fresh process."""
    script = Path(folder) / "numba_floor.py"
    script.write_text(_FLOOR)
    env = dict(os.environ, NUMBA_CACHE_DIR=folder)
    done = subprocess.run([sys.executable, str(script)], env=env, capture_output=True, text=True, check=True)
    return float(done.stdout.split()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=50_000)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--no-start", action="store_true", help="skip the cold/warm start measurement")
    parser.add_argument(
        "--clock", choices=("cpu", "wall"), default="cpu", help="thread CPU time or wall time"
    )
    parser.add_argument("--cold-profile", action="store_true",
                        help="say where each cold compile's CPU time goes (numba's events)")  # fmt: skip
    parser.add_argument("--start-only", action="store_true", help="only the cold/warm start measurement")
    parser.add_argument("--cold-rounds", type=int, default=1,
                        help="interleaved rounds of cold compiles (medians; minutes each)")  # fmt: skip
    args = parser.parse_args()
    global _clock
    _clock = time.thread_time if args.clock == "cpu" else time.perf_counter
    if not args.start_only:
        single_body(args.steps, args.repeats)
        fixed_cost(args.repeats)
    if not args.no_start:
        start_times(profile=args.cold_profile, rounds=max(args.cold_rounds, 1))


if __name__ == "__main__":
    main()
