"""Batch integration throughput: body-steps per second for 10,000 bodies with gravity and drag, RK4.

1. The blocked kernel (``rigidmotion.compiled.blocked``: blocks of 64 point masses,
   body index innermost, SIMD over a block, blocks in parallel) on all cores and on
   one core, as a ratio (parallel scaling).
2. The general batch engine (``simulate_batch``: any compiled model, events, output
   times) with the standard model, fixed-step RK4, same bodies: it advances blocks of
   ``LANES`` bodies in lockstep, with the standard model specialised to the bodies' block
   kinds (``rigidmotion.compiled.kinds``: the batch's default); the same engine with the
   generic standard model (every kind read from the parameters and switched on at each
   evaluation), which shows what the specialisation gains; with a lean model of the same equations
   (``batch_models.drag_gravity``: the same formula and operations, so bit-identical
   results, without the standard model's switches), which splits the engine's cost between
   its loop and the model; and the same engine one body per thread (its entry
   ``integrate_batch``, the path of adaptive runs), which shows what the lockstep gains.
   ``--lanes 1,4,8,16`` also times the lockstep path with other block widths.

References measured in the same run: a NumPy-vectorized RK4 of the same problem (all
bodies per array operation), and a hand-written minimal numba loop (one body per
``prange`` iteration, the RK4 step written out in scalar locals: the floor of any engine
that integrates one body at a time).

Targets (issue 12): blocked kernel >= 150 million body-steps per second on 2 cores; the
general engine >= 2x the NumPy RK4. Rates are medians of interleaved repeats (the machines
are shared and loaded): wall-clock rates, and rates per CPU-second of this process (what
each core it got did, whatever else the machine ran); the load average is printed with them.

``--cold`` measures instead what the batches compile: the first ``simulate_batch`` call
(CPU and wall time), each in a fresh process with empty caches, of the general engine with
the standard model (these bodies) and with the built-in sounding rocket's scenario model
(the batch a Monte Carlo ensemble runs), each with the model specialised to the bodies'
kinds and generic (two bodies whose kinds differ, which run the generic model).

Run: ``python benchmarks/bench_batch.py [--bodies N] [--steps S] [--repeats R] [--cold]``.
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
from typing import Any

import numba
import numpy as np

from batch_models import drag_gravity  # benchmarks/, on the path when run as a script
from rigidmotion.compiled import (
    Features,
    StandardModel,
    make_engine,
    pad_parameters,
    simulate_batch,
    standard_model,
)
from rigidmotion.compiled.batch import LANES
from rigidmotion.compiled.blocked import rk4_point_mass_drag
from rigidmotion.compiled.kinds import specialised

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


@numba.njit(parallel=True, cache=True, error_model="numpy")
def _minimal_loop(states, k_drag, g, dt, steps, out):
    gx, gy, gz = g[0], g[1], g[2]
    half, sixth = 0.5 * dt, dt / 6.0
    for b in numba.prange(states.shape[0]):
        x, y, z = states[b, 0], states[b, 1], states[b, 2]
        vx, vy, vz = states[b, 3], states[b, 4], states[b, 5]
        k = k_drag[b]
        for _ in range(steps):
            c = -k * math.sqrt(vx * vx + vy * vy + vz * vz)
            a1x, a1y, a1z = c * vx + gx, c * vy + gy, c * vz + gz
            ux, uy, uz = vx + half * a1x, vy + half * a1y, vz + half * a1z
            c = -k * math.sqrt(ux * ux + uy * uy + uz * uz)
            a2x, a2y, a2z = c * ux + gx, c * uy + gy, c * uz + gz
            wx, wy, wz = vx + half * a2x, vy + half * a2y, vz + half * a2z
            c = -k * math.sqrt(wx * wx + wy * wy + wz * wz)
            a3x, a3y, a3z = c * wx + gx, c * wy + gy, c * wz + gz
            sx, sy, sz = vx + dt * a3x, vy + dt * a3y, vz + dt * a3z
            c = -k * math.sqrt(sx * sx + sy * sy + sz * sz)
            a4x, a4y, a4z = c * sx + gx, c * sy + gy, c * sz + gz
            x += sixth * (vx + 2.0 * ux + 2.0 * wx + sx)
            y += sixth * (vy + 2.0 * uy + 2.0 * wy + sy)
            z += sixth * (vz + 2.0 * uz + 2.0 * wz + sz)
            vx += sixth * (a1x + 2.0 * a2x + 2.0 * a3x + a4x)
            vy += sixth * (a1y + 2.0 * a2y + 2.0 * a3y + a4y)
            vz += sixth * (a1z + 2.0 * a2z + 2.0 * a3z + a4z)
        out[b, 0], out[b, 1], out[b, 2], out[b, 3], out[b, 4], out[b, 5] = x, y, z, vx, vy, vz


def minimal_rk4(states: np.ndarray, mass: np.ndarray, cd_area: np.ndarray, dt: float, steps: int) -> Any:
    """A hand-written minimal numba RK4 of the same problem, one body per ``prange`` iteration."""
    out = np.empty_like(states)
    _minimal_loop(states, 0.5 * RHO * cd_area / mass, np.array(G), dt, steps, out)
    return out


def interleaved(variants: dict, repeats: int) -> tuple[dict, dict]:
    """Median wall and process CPU times (s) of each variant, the variants timed in turn ``repeats`` times."""
    wall: dict = {name: [] for name in variants}
    cpu: dict = {name: [] for name in variants}
    for _ in range(repeats):
        for name, function in variants.items():
            start, start_cpu = time.perf_counter(), time.process_time()
            function()
            wall[name].append(time.perf_counter() - start)
            cpu[name].append(time.process_time() - start_cpu)
    return ({name: statistics.median(v) for name, v in wall.items()},
            {name: statistics.median(v) for name, v in cpu.items()})  # fmt: skip


def _with_threads(function, threads: int):
    def run() -> None:
        previous = numba.get_num_threads()
        numba.set_num_threads(threads)
        try:
            function()
        finally:
            numba.set_num_threads(previous)

    return run


# The first simulate_batch call of each batch, timed in a fresh process (see cold_compiles).
_COLD_SETUP = ("import json, sys, time; sys.path.insert(0, {here!r}); import numpy as np;"
               "from rigidmotion.compiled import simulate_batch;")  # fmt: skip
_COLD_STANDARD = ("import bench_batch as b; from rigidmotion.compiled import StandardModel, standard_model;"
                  "states, mass, cd_area = b._bodies(2);"
                  "params = np.array([StandardModel(mass=m, gravity_values=b.G, density=b.RHO, cd=c,"
                  " area=1.0).vector() for m, c in zip(mass, cd_area)]);"
                  "{kinds}"
                  "go = lambda: simulate_batch(standard_model, states, params, 0.01, six_dof=False,"
                  " method='RK4', dt=1e-3, record_steps=False, progress=False);")  # fmt: skip
# Kinds that differ: the second body gets no gravity (kind 0), so the batch runs the generic model.
_GENERIC_STANDARD = "params[1, 7] = 0.0;"
_COLD_SCENARIO = ("from rigidmotion.examples import load_example;"
                  "from rigidmotion.simulation.engines import compiled_arguments;"
                  "from rigidmotion.compiled.scenario_model import H_CG_KIND;"
                  "sim = load_example('sounding-rocket').build().simulation; sim.record_steps = False;"
                  "plan = sim.choose_engine()[1]; arguments = compiled_arguments(sim, plan);"
                  "arguments['progress'] = False;"
                  "states, params = np.array([plan.state] * 2), np.array([plan.params] * 2);"
                  "{kinds}"
                  "go = lambda: simulate_batch(plan.model, states, params, 1.0, **arguments);")  # fmt: skip
# Kinds that differ: the second body's CG is read another way (constant), so the batch runs the generic model.
_GENERIC_SCENARIO = "params[1, H_CG_KIND] = 1.0 - params[1, H_CG_KIND];"


def cold_compiles() -> None:
    """CPU and wall seconds of the first simulate_batch call of each batch (fresh processes, empty caches)."""
    here = str(Path(__file__).resolve().parent)
    cases = {"standard model, specialised": _COLD_STANDARD.format(kinds=""),
             "standard model, generic": _COLD_STANDARD.format(kinds=_GENERIC_STANDARD),
             "sounding rocket, specialised": _COLD_SCENARIO.format(kinds=""),
             "sounding rocket, generic": _COLD_SCENARIO.format(kinds=_GENERIC_SCENARIO)}  # fmt: skip
    seconds = {}
    print(f"cold compile of the batch engine (first simulate_batch call, fresh process, empty caches; "
          f"load {os.getloadavg()[0]:.1f} before):")  # fmt: skip
    for name, setup in cases.items():
        script = (_COLD_SETUP.format(here=here) + setup
                  + "t, c = time.perf_counter(), time.process_time(); go();"
                  "print(json.dumps({'wall': time.perf_counter() - t, 'cpu': time.process_time() - c}))")
        with tempfile.TemporaryDirectory() as folder:
            env = dict(os.environ, NUMBA_CACHE_DIR=folder, RIGIDMOTION_CACHE_DIR=folder)
            done = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True,
                                  check=True)  # fmt: skip
        seconds[name] = json.loads(done.stdout.splitlines()[-1])
        cpu, wall = seconds[name]["cpu"], seconds[name]["wall"]
        print(f"  {name:30s} {cpu:7.2f} s CPU {wall:7.2f} s wall", flush=True)
    print(f"  (load {os.getloadavg()[0]:.1f} after)")
    for what in ("standard model", "sounding rocket"):
        fixed, generic = seconds[f"{what}, specialised"], seconds[f"{what}, generic"]
        print(f"  {what}: specialised / generic = {fixed['cpu'] / generic['cpu']:.2f} CPU, "
              f"{fixed['wall'] / generic['wall']:.2f} wall")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--bodies", type=int, default=10_000)
    parser.add_argument("--steps", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--lanes", default="", help="block widths of the lockstep path to time, e.g. 1,4,16")
    parser.add_argument("--cold", action="store_true", help="only the cold compile of the batch engines")
    args = parser.parse_args()
    if args.cold:
        cold_compiles()
        return
    n, steps, dt = args.bodies, args.steps, 1e-3
    states, mass, cd_area = _bodies(n)
    blocked = lambda: rk4_point_mass_drag(states, mass, cd_area, G, RHO, dt, steps)  # noqa: E731
    rk4_point_mass_drag(states[:64], mass[:64], cd_area[:64], G, RHO, dt, 1)  # compile or load
    params = pad_parameters([StandardModel(mass=m, gravity_values=G, density=RHO, cd=c, area=1.0).vector()
                             for m, c in zip(mass, cd_area, strict=True)])  # fmt: skip
    general = lambda: simulate_batch(standard_model, states, params, steps * dt, six_dof=False,  # noqa: E731
                                     method="RK4", dt=dt, record_steps=False)  # fmt: skip
    res = general()  # compile or load
    o = res.options  # the run as the engine receives it
    model = specialised(standard_model, params, False)  # the model simulate_batch ran
    needs = Features.of(o.spec)  # the engine of the run's features, as simulate_batch takes
    engine = make_engine(model, False, entry="integrate_batch", needs=needs)
    run = (o.state, params, o.spec, o.config, o.tableau)
    per_body = lambda: engine.integrate_batch(*run)  # noqa: E731
    per_body_rows = per_body()[0]  # compile or load
    generic_engine = make_engine(standard_model, False, entry="integrate_lanes", needs=needs)
    generic = lambda: generic_engine.integrate_lanes(*run, LANES)  # noqa: E731
    generic_rows = generic()[0]  # compile or load
    widths = [int(w) for w in args.lanes.split(",") if w]
    by_width = {f"width_{w}": lambda w=w: engine.integrate_lanes(*run, w) for w in widths}
    lean = lambda: simulate_batch(drag_gravity, states, params, steps * dt, six_dof=False,  # noqa: E731
                                  method="RK4", dt=dt, record_steps=False)  # fmt: skip
    lean_final = lean().final_states  # compile or load
    minimal = lambda: minimal_rk4(states, mass, cd_area, dt, steps)  # noqa: E731
    minimal_rk4(states[:2], mass[:2], cd_area[:2], dt, 1)  # compile or load
    threads = numba.get_num_threads()
    reference = lambda: numpy_rk4(states, mass, cd_area, dt, steps)  # noqa: E731
    load_before = os.getloadavg()
    variants = {"blocked": blocked, "general": general, "generic": generic, "lean": lean}
    variants["per_body"] = per_body
    variants["minimal"] = minimal
    variants |= {f"{name}_1": _with_threads(function, 1) for name, function in list(variants.items())}
    t, cpu = interleaved(variants | by_width | {"numpy": reference}, args.repeats)
    load_after = os.getloadavg()
    rate = {name: n * steps / seconds / 1e6 for name, seconds in t.items()}
    per_cpu = {name: n * steps / seconds / 1e6 for name, seconds in cpu.items()}
    final = res.final_states
    diff = {name: np.max(np.abs(final - other) / np.maximum(np.abs(final), 1.0))
            for name, other in (("blocked", blocked()), ("minimal", minimal()),
                                ("numpy", reference()))}  # fmt: skip
    print(f"{n} point masses, gravity + drag, RK4, {steps} steps of {dt} s, {threads} threads "
          f"(medians of {args.repeats} interleaved repeats; M body-steps/s):")  # fmt: skip
    print(f"  load average (1, 5, 15 min): before {', '.join(f'{x:.2f}' for x in load_before)}; "
          f"after {', '.join(f'{x:.2f}' for x in load_after)}")  # fmt: skip

    def line(label: str, name: str, extra: str = "") -> None:
        scaling = rate[name] / rate[f"{name}_1"]
        print(f"  {label:<44} {rate[name]:7.1f} M/s (1 thread {rate[name + '_1']:6.1f}, "
              f"scaling x{scaling:.2f}; per CPU-second {per_cpu[name]:6.1f}){extra}")  # fmt: skip

    line("blocked kernel (rk4_point_mass_drag)", "blocked")
    line(f"general engine (simulate_batch, {LANES} lanes)", "general")
    same = "bit-identical" if np.array_equal(generic_rows, res.rows) else "NOT bit-identical"
    line("general engine, generic standard model", "generic", f"; {same} to the specialised model's")
    same = "bit-identical" if np.array_equal(lean_final, final) else "NOT bit-identical"
    line("general engine, lean model of the same", "lean", f"; {same} to the standard model's")
    same = "bit-identical" if np.array_equal(per_body_rows, res.rows) else "NOT bit-identical"
    line("general engine, one body per thread", "per_body", f"; {same} to the lanes'")
    for w in widths:
        print(f"  {'general engine, lockstep blocks of ' + str(w):<44} {rate[f'width_{w}']:7.1f} M/s")
    line("minimal hand-written numba loop (reference)", "minimal")
    print(f"  {'NumPy-vectorized RK4 (reference)':<44} {rate['numpy']:7.1f} M/s "
          f"(per CPU-second {per_cpu['numpy']:6.1f})")  # fmt: skip
    print(f"  final states agree with the general engine's to (relative): blocked {diff['blocked']:.1e}, "
          f"minimal {diff['minimal']:.1e}, NumPy {diff['numpy']:.1e}")  # fmt: skip
    ns = {name: 1e3 / value for name, value in per_cpu.items()}  # CPU time: what a core did, load aside
    print(f"  CPU ns per body-step, 1 thread: general {ns['general_1']:.0f} "
          f"(generic model {ns['generic_1']:.0f}, lean model {ns['lean_1']:.0f}, "
          f"one body per thread {ns['per_body_1']:.0f}), minimal loop {ns['minimal_1']:.0f}, "
          f"blocked {ns['blocked_1']:.1f}; NumPy {ns['numpy']:.0f}")  # fmt: skip
    print("ratios (wall clock, same run):")
    print(f"  general engine / NumPy RK4      = {rate['general'] / rate['numpy']:6.2f}  (target >= 2)")
    print(f"  the same per CPU-second, 1 thread = {per_cpu['general_1'] / per_cpu['numpy']:6.2f}  "
          f"(what a core does, whatever the load; x{threads} cores for the wall clock on a free machine)")
    print(f"  general engine / generic model  = {rate['general'] / rate['generic']:6.2f}  "
          f"(the specialisation's gain; generic model / NumPy = {rate['generic'] / rate['numpy']:.2f}; "
          f"per CPU-second, 1 thread: {per_cpu['general_1'] / per_cpu['generic_1']:.2f})")  # fmt: skip
    print(f"  general engine / one body per thread = {rate['general'] / rate['per_body']:6.2f}  "
          f"(the lockstep's gain; one body per thread / NumPy = {rate['per_body'] / rate['numpy']:.2f})")
    print(f"  general engine / minimal loop   = {rate['general'] / rate['minimal']:6.2f}  "
          f"(lean model: {rate['lean'] / rate['minimal']:.2f})")  # fmt: skip
    print(f"  minimal loop / NumPy RK4        = {rate['minimal'] / rate['numpy']:6.2f}  "
          "(what one-body-at-a-time integration reaches at best)")  # fmt: skip
    print(f"  blocked kernel / minimal loop   = {rate['blocked'] / rate['minimal']:6.2f}")
    print(f"  blocked kernel / NumPy RK4      = {rate['blocked'] / rate['numpy']:6.2f}")
    print(f"  blocked kernel: {rate['blocked']:.1f} M/s wall on {threads} threads (target >= 150); "
          f"{per_cpu['blocked_1']:.1f} M/s per CPU-second on 1 thread, so {threads} free cores would give "
          f"about {threads * per_cpu['blocked_1']:.0f} M/s")  # fmt: skip


if __name__ == "__main__":
    main()
