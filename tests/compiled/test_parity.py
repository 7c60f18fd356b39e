"""Per-group tolerances and a variable inertia tensor: the compiled engine against RigidBody + Simulation."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("numba")

from rigidmotion import ForceMomentSystem, Inertia, InertiaRate, RigidBody, Vector
from rigidmotion.compiled import simulate_compiled, standard_model
from rigidmotion.simulation.runner import Simulation

from .reference import G, SixDoFReference
from .test_agreement import SIX, STATE6, _compare_fixed, _six_params
from .user_models import burning_body

LOOSE = {"rtol": 1e-6, "atol": 1e-6}
# Attitude is an angle (rad) in the error norm: 1e-11 rad is far below the 1e-6 the other
# groups get, so the attitude error alone decides the step size.
TIGHT = {"rtol": 1e-6, "atol": {"attitude": 1e-11, "default": 1e-6}}


def _python_run(tolerances: dict, t_end: float) -> tuple[np.ndarray, np.ndarray, int]:
    ref = SixDoFReference(**SIX, thrust=True)
    body = RigidBody(STATE6, ref.forces, ref.inertia, method="RK45", gravity=Vector(*G), **tolerances)
    result = Simulation(body, t_end, dt=0.01).run_detailed()
    traj = result.trajectory
    states = np.hstack((traj.position, traj.velocity, traj.quaternion, traj.angular_velocity))
    return traj.t, states, result.steps


def _tolerance_scale(tolerances: dict, states: np.ndarray) -> np.ndarray:
    """``atol + rtol |y|`` per physical component; the quaternion's 4 entries get the attitude atol."""
    atol = tolerances["atol"]
    groups = [("position", 3), ("velocity", 3), ("attitude", 4), ("angular_velocity", 3)]
    if isinstance(atol, dict):
        atol = np.concatenate([np.full(n, atol.get(g, atol["default"])) for g, n in groups])
    return atol + tolerances["rtol"] * np.abs(states).max(axis=0)


@pytest.mark.parametrize("tolerances", [LOOSE, TIGHT], ids=["loose", "tight_attitude"])
def test_per_group_tolerance_drives_the_steps_as_on_the_python_path(tolerances: dict) -> None:
    t_end = 3.0
    t_ref, s_ref, steps_ref = _python_run(tolerances, t_end)
    res = simulate_compiled(standard_model, list(STATE6), _six_params(True), t_end, method="RK45", dt=0.01,
                            progress=False, **tolerances)  # fmt: skip
    loose = simulate_compiled(standard_model, list(STATE6), _six_params(True), t_end, method="RK45", dt=0.01,
                              progress=False, **LOOSE)  # fmt: skip
    if tolerances is TIGHT:  # the attitude group really reaches the error norm (27 -> 47 steps) ...
        assert res.n_accepted > loose.n_accepted + 10
    # ... and the step control is the core's on both paths: the two runs see the same error
    # estimates up to summation-order round-off (a relative 1e-15 of each err), so they accept
    # and reject alike unless an err lies within round-off of 1; allow a few such flips (each
    # changes the count by one step) and 1% of the steps for the step sizes drifting apart.
    assert abs(res.n_accepted - steps_ref) <= 3 + 0.01 * steps_ref
    assert res.t[-1] == t_ref[-1] == t_end
    # Each accepted step's local error is <= sqrt(12) (atol + rtol |y|) per component (weighted
    # RMS <= 1 over 12 components); the flow's growth factor over 3 s is O(1), so each path's
    # global error is <= n_steps sqrt(12) (atol + rtol |y|) and the two agree to twice that.
    # The quaternion's entries move by at most the attitude angle error (|dq| <= |dtheta| / 2).
    bound = 2.0 * max(len(res.t), len(t_ref)) * math.sqrt(12.0) * _tolerance_scale(tolerances, s_ref)
    assert np.all(np.abs(res.states[-1] - s_ref[-1]) <= bound)


# burning_body's parameters: body moment (3), mass m0 and its rate, diagonal tensor, shrink rate.
BURN = [0.02, -0.01, 0.005, 2.0, 0.2, 0.05, 0.8, 0.81, 0.1]


def _burning_python(p: list, method: str, dt: float, t_end: float, with_rate: bool) -> tuple:
    moment = Vector(p[0], p[1], p[2])

    def forces(t: float, s: object) -> ForceMomentSystem:
        return ForceMomentSystem(Vector(0.0, 0.0, 0.0), moment=moment)

    def inertia(t: float, s: object) -> tuple[Inertia, InertiaRate]:
        shrink = 1.0 - p[8] * t
        tensor = (p[5] * shrink, p[6] * shrink, p[7] * shrink)
        rates = (-p[8] * p[5], -p[8] * p[6], -p[8] * p[7]) if with_rate else (0.0, 0.0, 0.0)
        return Inertia(p[3] - p[4] * t, Vector(0, 0, 0), tensor), InertiaRate(-p[4], tensor_rate=rates)

    body = RigidBody(STATE6, forces, inertia, method=method, first_step=dt, rtol=1e-8, atol=1e-8)
    ts, states = [0.0], [list(body.state)]
    while body.time < t_end:
        body.step(None, t_bound=t_end)
        ts.append(body.time)
        states.append(list(body.state))
    return np.array(ts), np.array(states)


@pytest.mark.parametrize("method", ["RK4", "RK45"])
def test_variable_inertia_matches_an_inertia_callback(method: str) -> None:
    t_end, dt = 4.0, 0.01
    t_ref, s_ref = _burning_python(BURN, method, dt, t_end, with_rate=True)
    res = simulate_compiled(burning_body, list(STATE6), BURN, t_end, method=method, dt=dt, rtol=1e-8,
                            atol=1e-8, progress=False)  # fmt: skip
    if method == "RK4":
        _compare_fixed(res, t_ref, s_ref)  # the same steps: round-off only (see test_agreement)
    else:  # two solutions at rtol = atol = 1e-8 (bound derived as in the per-group test above)
        scale = 1e-8 + 1e-8 * np.abs(s_ref).max(axis=0)
        bound = 2.0 * max(len(res.t), len(t_ref)) * math.sqrt(12.0) * scale
        assert np.all(np.abs(res.states[-1] - s_ref[-1]) <= bound)
        assert abs(res.n_accepted - (len(t_ref) - 1)) <= 3 + 0.01 * len(t_ref)
    # The tensor rate really enters J w' = M - w x (J w) - J' w: without it the body rates
    # differ by far more than the agreement bound (J' w ~ 0.1 J w over 4 s).
    _, s_no_rate = _burning_python(BURN, "RK4", dt, t_end, with_rate=False)
    assert np.max(np.abs(s_no_rate[-1, 10:13] - res.states[-1, 10:13])) > 1e-3
