"""The compiled engine agrees with the Python path (RigidBody + Integrator) on the same model."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("numba")

from rigidmotion import Quaternion, RigidBody, RigidBody3DoF, RigidBodyState, RigidBodyState3DoF, Vector
from rigidmotion.compiled import StandardModel, simulate_compiled, standard_model

from .reference import J6, THRUST, G, SixDoFReference, ThreeDoFReference

_EPS = float(np.finfo(np.float64).eps)
# Fixed steps: both paths take the same steps and evaluate the same float expressions;
# they differ only in the summation order of the stage sums (NumPy dot versus a
# scalar loop): at most one rounding per term, s = 4 terms per stage sum and 4 stage
# sums per step, so <= 16 eps of the state scale per step, accumulated linearly over
# the steps of a well-conditioned flight (the flow's growth factor over these few
# seconds is O(1)): the bound is n_steps * 16 * eps of the per-component scale.
ROUNDING_PER_STEP = 16.0 * _EPS
TOLERANCES = {"rtol": 1e-6, "atol": 1e-6}

SIX = {"mass": 1.6, "propellant": 0.3, "cd": 0.45, "area": 0.0081, "length": 0.1,
       "damping": (-0.5, -8.0, -8.0),
           "wind": (3.0, -1.0, 0.0)}  # fmt: skip
STATE6 = RigidBodyState(
    Vector(0.0, 0.0, 10.0), Vector(5.0, 1.0, 40.0),
    Quaternion.from_axis_angle(Vector(0.2, -1.0, 0.1), 1.2), Vector(2.0, 0.3, -0.4),
)  # fmt: skip


def _six_params(thrust: bool) -> np.ndarray:
    return StandardModel(
        mass=SIX["mass"], inertia=J6, gravity_values=G, cd=SIX["cd"], area=SIX["area"], length=SIX["length"],
        damping=SIX["damping"], wind=SIX["wind"], thrust=THRUST if thrust else None,
        propellant=SIX["propellant"],
    ).vector()  # fmt: skip


def _python_six(method: str, t_end: float, dt: float, thrust: bool) -> tuple[np.ndarray, np.ndarray]:
    ref = SixDoFReference(**SIX, thrust=thrust)
    body = RigidBody(STATE6, ref.forces, ref.inertia, method=method, gravity=Vector(*G), first_step=dt,
                     **TOLERANCES)  # fmt: skip
    ts, states = [0.0], [list(body.state)]
    while body.time < t_end:
        body.step(None, t_bound=t_end)
        ts.append(body.time)
        states.append(list(body.state))
    return np.array(ts), np.array(states)


def _compare_fixed(res: object, t_ref: np.ndarray, s_ref: np.ndarray) -> None:
    assert res.t.shape == t_ref.shape  # the same accepted steps ...
    tol = ROUNDING_PER_STEP * len(t_ref)
    np.testing.assert_allclose(res.t, t_ref, rtol=tol, atol=0.0)
    scale = np.maximum(np.abs(s_ref).max(axis=0), 1.0)  # ... and the same states, per component scale
    np.testing.assert_allclose(res.states / scale, s_ref / scale, rtol=0.0, atol=tol)


def _compare_adaptive(res: object, t_ref: np.ndarray, s_ref: np.ndarray, n: int) -> None:
    """Adaptive runs choose their steps from error estimates that summation-order round-off
    perturbs, so the two paths are two solutions at the same tolerance, not the same steps.
    Each accepted step has a weighted RMS error <= 1, so every component's local error is
    <= sqrt(n) (atol + rtol |y|); summed over the steps (growth factor O(1)), each global
    error is <= n_steps sqrt(n) (atol + rtol |y|), and the two paths agree to twice that."""
    assert res.t[-1] == t_ref[-1]
    steps = max(len(res.t), len(t_ref))
    scale = TOLERANCES["atol"] + TOLERANCES["rtol"] * np.abs(s_ref).max(axis=0)
    bound = 2.0 * steps * np.sqrt(n) * scale
    assert np.all(np.abs(res.states[-1] - s_ref[-1]) <= bound)
    assert abs(len(res.t) - len(t_ref)) <= 0.1 * len(t_ref)  # the same step-size control


@pytest.mark.parametrize(("method", "thrust"), [("RK4", True), ("RK45", True), ("RK23", False)])
def test_six_dof_matches_python_path(method: str, thrust: bool) -> None:
    t_ref, s_ref = _python_six(method, 3.0, 0.01, thrust)
    res = simulate_compiled(standard_model, list(STATE6), _six_params(thrust), 3.0, method=method, dt=0.01,
                            **TOLERANCES)  # fmt: skip
    assert res.reason == "t_end"
    if method == "RK4":
        _compare_fixed(res, t_ref, s_ref)
    else:
        _compare_adaptive(res, t_ref, s_ref, 12)


THREE = {"mass": 0.5, "area": 0.002, "mach": [0.0, 0.8, 1.2, 3.0], "cd": [0.3, 0.35, 0.6, 0.4],
             "wind": ([0.0, 1000.0, 5000.0], [0.0, 5.0, 20.0], [0.0, -2.0, 4.0])}  # fmt: skip
STATE3 = RigidBodyState3DoF(Vector(0.0, 0.0, 100.0), Vector(200.0, 50.0, 400.0))


@pytest.mark.parametrize("method", ["RK4", "RK3", "RK45", "RK23", "DOP853"])
def test_three_dof_matches_python_path(method: str) -> None:
    ref = ThreeDoFReference(**THREE)
    body = RigidBody3DoF(STATE3, ref.forces, THREE["mass"], method=method, gravity=Vector(*G),
                         first_step=0.05,
                         **TOLERANCES)  # fmt: skip
    ts, states = [0.0], [list(body.state)]
    while body.time < 20.0:
        body.step(None, t_bound=20.0)
        ts.append(body.time)
        states.append(list(body.state))
    p = StandardModel(mass=THREE["mass"], gravity_values=G, atmosphere="ussa76",
                      cd=(THREE["mach"], THREE["cd"]),
                      area=THREE["area"], wind=THREE["wind"]).vector()  # fmt: skip
    res = simulate_compiled(standard_model, list(STATE3), p, 20.0, six_dof=False, method=method, dt=0.05,
                            **TOLERANCES)  # fmt: skip
    if method in ("RK4", "RK3"):
        _compare_fixed(res, np.array(ts), np.array(states))
    else:
        _compare_adaptive(res, np.array(ts), np.array(states), 6)


@pytest.mark.parametrize("kind", ["point_mass", "j2"])
def test_central_gravity_matches_python_models(kind: str) -> None:
    from rigidmotion.environment import J2Gravity, PointMassGravity

    model = PointMassGravity() if kind == "point_mass" else J2Gravity()
    values = (model.mu, 0.0, 0.0) if kind == "point_mass" else (model.mu, model.radius, model.j2)
    state = RigidBodyState3DoF(Vector(7.0e6, 0.0, 1.0e6), Vector(0.0, 7.5e3, 1.0e3))
    body = RigidBody3DoF(state, lambda t, s: Vector(0.0, 0.0, 0.0), 100.0, method="RK4", gravity=model)
    body.advance_to(600.0, dt=10.0)
    p = StandardModel(mass=100.0, gravity=kind, gravity_values=values).vector()
    res = simulate_compiled(standard_model, list(state), p, 600.0, six_dof=False, method="RK4", dt=10.0)
    # The gravity formulas differ from the Python models' only in association order
    # (a few ulp per evaluation, see test_blocks); over 60 RK4 steps of a bounded
    # orbit that stays at ~1e-13 of the state scale.
    scale = np.array([7e6] * 3 + [7.5e3] * 3)
    np.testing.assert_allclose(
        res.states[-1] / scale, np.array(list(body.state)) / scale, rtol=0.0, atol=1e-12
    )
