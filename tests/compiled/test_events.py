"""Events, output times, probes and backwards runs of the compiled engine, against closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("numba")

from rigidmotion import RigidBody3DoF, RigidBodyState3DoF, Vector
from rigidmotion.compiled import GROUND_IMPACT, StandardModel, apogee, simulate_compiled, standard_model
from rigidmotion.simulation.runner import Simulation

from .user_models import speed_and_energy, spring

_EPS = float(np.finfo(np.float64).eps)
G = 9.80665
Z0, VX, VZ = 10.0, 30.0, 40.0
STATE = [0.0, 0.0, Z0, VX, 0.0, VZ]
P = StandardModel(mass=1.0).vector()  # uniform gravity, no drag: a parabola, which every method of
# order >= 2 and its dense output (order >= 3) reproduce exactly up to round-off.
T_APOGEE = VZ / G
T_IMPACT = (VZ + math.sqrt(VZ * VZ + 2.0 * G * Z0)) / G


def _time_tolerance(t: float, steps: int, slope: float, scale: float) -> float:
    """Brent stops within 4 eps |t|; the quantity itself carries <= 16 eps of its scale per step of
    round-off (see test_agreement), which moves its zero by that over its slope."""
    return 4.0 * _EPS * abs(t) + steps * 16.0 * _EPS * scale / abs(slope) + 4.0 * _EPS * abs(t)


def _run(events: list, method: str = "RK45", **options: object) -> object:
    return simulate_compiled(standard_model, STATE, P, 20.0, six_dof=False, method=method, events=events,
                             progress=False, **options)  # fmt: skip


@pytest.mark.parametrize("method", ["RK45", "RK4", "DOP853", "RK23"])
def test_apogee_and_ground_impact(method: str) -> None:
    dt = 0.05 if method == "RK4" else None
    res = _run([apogee(), GROUND_IMPACT], method, dt=dt)
    assert res.reason == "event"
    assert [index for index, _ in res.events] == [0, 1]
    steps = res.n_accepted
    (_, t_apo), (_, t_imp) = res.events
    assert abs(t_apo - T_APOGEE) <= _time_tolerance(T_APOGEE, steps, G, VZ)
    assert abs(t_imp - T_IMPACT) <= _time_tolerance(T_IMPACT, steps, math.sqrt(VZ**2 + 2 * G * Z0), 100.0)
    apex = res.event_states[0]
    z_scale = steps * 16.0 * _EPS * 100.0
    assert abs(apex[2] - (Z0 + VZ * VZ / (2.0 * G))) <= z_scale and abs(apex[5]) <= steps * 16.0 * _EPS * VZ
    assert res.t[-1] == t_imp and abs(res.states[-1, 2]) <= z_scale
    np.testing.assert_array_equal(res.states[-1], res.event_states[1])


def test_time_event_is_recorded_without_stopping() -> None:
    res = _run([(0.0, 0.0, 1.5, 0.0, 0.0), GROUND_IMPACT])
    assert [i for i, _ in res.events] == [0, 1]
    t_event = res.events[0][1]
    assert abs(t_event - 1.5) <= 8.0 * _EPS * 1.5
    z = Z0 + VZ * t_event - 0.5 * G * t_event**2
    assert abs(res.event_states[0, 2] - z) <= res.n_accepted * 16.0 * _EPS * 100.0


@pytest.mark.parametrize(("direction", "expected"), [(1.0, [0]), (-1.0, [0]), (0.0, [0, 0])])
def test_direction_filter(direction: float, expected: list[int]) -> None:
    level = 50.0  # crossed upwards, then downwards
    res = _run([(1.0, 2.0, level, direction, 0.0), GROUND_IMPACT])
    assert [i for i, _ in res.events][:-1] == expected
    t_up = (VZ - math.sqrt(VZ * VZ - 2.0 * G * (level - Z0))) / G
    t_down = (VZ + math.sqrt(VZ * VZ - 2.0 * G * (level - Z0))) / G
    times = {1.0: [t_up], -1.0: [t_down], 0.0: [t_up, t_down]}[direction]
    found = [t for i, t in res.events if i == 0]
    np.testing.assert_allclose(
        found, times, rtol=0.0, atol=_time_tolerance(t_down, res.n_accepted, 10.0, 100.0)
    )


def test_terminal_count_two_stops_at_the_second_crossing() -> None:
    res = _run([(1.0, 2.0, 50.0, 0.0, 2.0)])
    assert res.reason == "event" and len(res.events) == 2
    t_down = (VZ + math.sqrt(VZ * VZ - 2.0 * G * 40.0)) / G
    assert abs(res.t[-1] - t_down) <= _time_tolerance(t_down, res.n_accepted, 10.0, 100.0)


def test_probes_are_recorded_and_probe_events_located() -> None:
    # Signs are compared at step ends (as on the Python path): max_step keeps one step from
    # spanning both crossings of speed 35 (down before apogee, up after it).
    res = simulate_compiled(standard_model, STATE, P, 20.0, six_dof=False, probes=speed_and_energy,
                            n_probes=2, events=[(2.0, 0.0, 35.0, -1.0, 0.0), GROUND_IMPACT], max_step=0.5,
                            progress=False)  # fmt: skip
    assert res.probes.shape == (len(res.t), 2)
    np.testing.assert_allclose(res.probes[:, 0], np.linalg.norm(res.states[:, 3:6], axis=1), rtol=4 * _EPS)
    energy = 0.5 * (VX * VX + VZ * VZ) + G * Z0  # conserved along the parabola
    np.testing.assert_allclose(res.probes[:, 1], energy, rtol=res.n_accepted * 16 * _EPS)
    t_35 = (VZ - math.sqrt(35.0**2 - VX**2)) / G
    assert res.events[0][0] == 0
    assert abs(res.events[0][1] - t_35) <= _time_tolerance(t_35, res.n_accepted, 5.0, 100.0)
    assert abs(res.event_probes[0, 0] - 35.0) <= res.n_accepted * 16 * _EPS * 100.0


def test_output_times_match_the_python_path() -> None:
    times = np.linspace(0.0, 5.0, 11)
    res = simulate_compiled(standard_model, STATE, P, 5.0, six_dof=False, output_times=times[::-1],
                            record_steps=False, rtol=1e-8, atol=1e-8, progress=False)  # fmt: skip
    initial = RigidBodyState3DoF(Vector(*STATE[:3]), Vector(*STATE[3:]))
    body = RigidBody3DoF(initial, lambda t, s: Vector(0, 0, 0),
                         1.0, method="RK45", gravity=Vector(0, 0, -G), rtol=1e-8, atol=1e-8)  # fmt: skip
    traj = Simulation(body, 5.0, output_times=times, record_steps=False).run()
    np.testing.assert_array_equal(res.t, times)
    np.testing.assert_array_equal(traj.t, times)
    exact = np.array([[VX * t, 0.0, Z0 + VZ * t - 0.5 * G * t * t] for t in times])
    bound = res.n_accepted * 16.0 * _EPS * 200.0  # round-off only (exact method), see test_agreement
    assert np.all(np.abs(res.states[:, 0:3] - exact) <= bound)
    assert np.all(np.abs(traj.position - exact) <= bound)


def test_backwards_integration_returns_to_the_start() -> None:
    rtol = atol = 1e-10
    start = [1.0, 0.0, 0.0, 0.0, 2.0, 0.0]
    forward = simulate_compiled(spring, start, [4.0, 1.0], 3.0, six_dof=False, rtol=rtol, atol=atol,
                                progress=False)  # fmt: skip
    back = simulate_compiled(spring, forward.states[-1], [4.0, 1.0], 0.0, six_dof=False, t0=3.0, rtol=rtol,
                             atol=atol, output_times=[1.0], progress=False)  # fmt: skip
    assert back.t[0] == 3.0 and back.t[-1] == 0.0 and np.all(np.diff(back.t) < 0.0)
    assert 1.0 in back.t.tolist()
    # Each run: every accepted step's local error <= sqrt(6) (atol + rtol |y|) per component,
    # |y| <= 2; the harmonic flow does not grow errors (its growth factor is 1), so the
    # round trip is within the sum over both runs' steps.
    steps = forward.n_accepted + back.n_accepted
    bound = steps * math.sqrt(6.0) * (atol + rtol * 2.0)
    assert np.all(np.abs(back.states[-1] - np.array(start)) <= bound)
