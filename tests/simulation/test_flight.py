"""Launch rails, parachutes, phases and separations, against closed forms, on both engines.

Tolerances (derived):

* RK45 and its dense output are exact for motion that is polynomial of degree <= 4 in
  time (constant acceleration on a rail), so only round-off remains: a few ulps per
  step over fewer than 100 steps, below ``1e-12`` relative; located events are
  bracketed by Brent's method to ``4 eps |t|`` (``integrate/events.py``).
* Where the motion is not polynomial (the parachute's ``tanh`` descent, the kink where
  thrust first exceeds weight), each accepted step's local error is at most
  ``atol + rtol |y|`` (the acceptance test) and the problem does not amplify it, so
  the global error is at most ``2 n_steps (atol + rtol max|y|)`` (as in
  ``test_engines.py``).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rigidmotion import (
    AngularVelocity,
    Inertia,
    RigidBody,
    RigidBody3DoF,
    RigidBodyState,
    RigidBodyState3DoF,
    Vector,
)
from rigidmotion.bodies import LaunchRail
from rigidmotion.bodies.kernels import rail_acceleration
from rigidmotion.environment import ConstantAtmosphere, ConstantWind, Environment, UniformGravity
from rigidmotion.errors import InvalidValueError
from rigidmotion.forcemodels import (
    CompositeForces,
    ConstantForce,
    NormalForce,
    Parachute,
    Thrust,
    ThrustCurve,
)
from rigidmotion.forcemodels.formulas import parachute_drag_area
from rigidmotion.launch import launch_orientation
from rigidmotion.quaternion import Quaternion
from rigidmotion.simulation.engines import compiled_unavailable
from rigidmotion.simulation.events import RailExit, Threshold
from rigidmotion.simulation.flight import Flight, Phase, Transition
from rigidmotion.simulation.runner import Simulation

G = 9.80665
EPS = np.finfo(float).eps
ENGINES = [
    "python",
    pytest.param(
        "compiled",
        marks=pytest.mark.skipif(
            compiled_unavailable() is not None, reason="the compiled engine needs numba"
        ),
    ),
]
GRAVITY = Vector(0.0, 0.0, -G)


def _env(wind: Vector | None = None, density: float = 1.225) -> Environment:
    return Environment(
        ConstantAtmosphere(density=density),
        UniformGravity(GRAVITY),
        None if wind is None else ConstantWind(wind),
    )


def _rail_body(rail: LaunchRail, q: Quaternion, blocks: list, mass: float, env: Environment) -> RigidBody:
    inertia = Inertia(mass, Vector(0.0, 0.0, 0.0), (1.0, 1.0, 0.1))
    forces = CompositeForces(blocks, env, inertia)
    return RigidBody(
        RigidBodyState(Vector(0.0, 0.0, 1.0), Vector(), q),
        forces,
        inertia,
        "RK45",
        0.0,
        GRAVITY,
        constraint=rail,
    )


def _bound(result, values: np.ndarray, rtol: float, atol: float) -> np.ndarray:
    return 2.0 * result.steps * (atol + rtol * np.max(np.abs(values), axis=0))


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize(("friction", "wind"), [(0.0, Vector(-7.0, 4.0, 0.0)), (0.3, None)])
def test_inclined_rail_under_constant_thrust_is_the_closed_form(engine, friction, wind):
    # s(t) = a t^2 / 2 along the rail, a = F/m - g sin(el) - mu g cos(el): the rail takes the
    # weight's normal component (and the friction is mu times it). Without friction, a cross wind
    # on a normal force behind the CG pushes across the rail and turns the body: the rail takes
    # both. (In still air the normal force is zero: the air meets the body along its axis.)
    el, az, mass, thrust, length = 60.0, 30.0, 2.0, 100.0, 3.0
    q = launch_orientation(el, az)
    u = q.rotate(Vector(0.0, 0.0, 1.0))
    rail = LaunchRail(u, length, Vector(0.0, 0.0, 1.0), friction)
    blocks = [ConstantForce(Vector(0.0, 0.0, thrust)), NormalForce(10.0, 0.01, Vector(0.0, 0.0, -0.5))]
    body = _rail_body(rail, q, blocks, mass, _env(wind))
    result = Simulation(body, 10.0, events=[RailExit(rail)], engine=engine).run_detailed()
    assert (result.engine, result.reason) == (engine, "rail_exit")
    a = thrust / mass - G * math.sin(math.radians(el)) - friction * G * math.cos(math.radians(el))
    t_exit = math.sqrt(2.0 * length / a)
    assert result.events[-1]["time"] == pytest.approx(t_exit, rel=1e-12, abs=0.0)
    traj = result.trajectory
    expected = np.array([0.0, 0.0, 1.0]) + np.outer(0.5 * a * traj.t**2, list(u))
    np.testing.assert_allclose(traj.position, expected, rtol=0.0, atol=1e-12 * length)
    np.testing.assert_allclose(
        traj.velocity, np.outer(a * traj.t, list(u)), rtol=0.0, atol=1e-12 * a * t_exit
    )
    # No rotation on the rail: the body rates stay exactly zero, the attitude to round-off.
    assert np.all(traj.angular_velocity == 0.0)
    np.testing.assert_allclose(traj.quaternion, np.tile(list(q), (len(traj), 1)), rtol=0.0, atol=8 * EPS)


@pytest.mark.parametrize("engine", ENGINES)
def test_rail_friction_takes_the_cross_flow_force_into_the_normal_reaction(engine):
    # A constant side force F_c across the rail (horizontal, normal to the rail's vertical
    # plane: a steady cross-flow load) adds to the weight's normal component, at right angles
    # to it, so the lugs press with m |a_n| = m sqrt((g cos el)^2 + (F_c / m)^2) and
    # s(t) = a t^2 / 2 with a = F/m - g sin(el) - mu sqrt((g cos el)^2 + (F_c/m)^2).
    # Friction computed from the weight alone (the old shortcut) would give a larger a.
    el, az, mass, thrust, side, mu, length = 70.0, 120.0, 2.0, 100.0, 30.0, 0.4, 3.0
    q = launch_orientation(el, az)
    u = q.rotate(Vector(0.0, 0.0, 1.0))
    across = u.cross(Vector(0.0, 0.0, 1.0)).normalized()
    rail = LaunchRail(u, length, Vector(0.0, 0.0, 1.0), mu)
    blocks = [ConstantForce(Vector(0.0, 0.0, thrust)), ConstantForce(across * side, frame="global")]
    body = _rail_body(rail, q, blocks, mass, _env())
    result = Simulation(body, 10.0, events=[RailExit(rail)], engine=engine).run_detailed()
    assert (result.engine, result.reason) == (engine, "rail_exit")
    sin_el, cos_el = math.sin(math.radians(el)), math.cos(math.radians(el))
    a = thrust / mass - G * sin_el - mu * math.hypot(G * cos_el, side / mass)
    t_exit = math.sqrt(2.0 * length / a)
    # Polynomial motion: RK45 and its dense output are exact up to round-off (module docstring).
    assert result.events[-1]["time"] == pytest.approx(t_exit, rel=1e-12, abs=0.0)
    traj = result.trajectory
    expected = np.array([0.0, 0.0, 1.0]) + np.outer(0.5 * a * traj.t**2, list(u))
    np.testing.assert_allclose(traj.position, expected, rtol=0.0, atol=1e-12 * length)


@pytest.mark.parametrize("engine", ENGINES)
def test_no_sinking_into_the_pad_before_thrust_exceeds_weight(engine):
    # Thrust ramps from 0 to 2 m g over 1 s on a vertical rail: the stop holds the body until
    # t* = 0.5 s (thrust = weight), then a = g (2t - 1), so s = g (t - 1/2)^3 / 3 until 1 s.
    mass, length, rtol, atol = 1.0, 2.0, 1e-11, 1e-11
    curve = ThrustCurve([0.0, 1.0, 10.0], [0.0, 2.0 * mass * G, 2.0 * mass * G])
    rail = LaunchRail(Vector(0.0, 0.0, 1.0), length, Vector(0.0, 0.0, 1.0))
    env = _env()
    inertia = Inertia(mass, Vector(0.0, 0.0, 0.0), (1.0, 1.0, 0.1))
    body = RigidBody(
        RigidBodyState(Vector(0.0, 0.0, 1.0)),
        CompositeForces([Thrust(curve)], env, inertia),
        inertia,
        "RK45",
        0.0,
        GRAVITY,
        constraint=rail,
        rtol=rtol,
        atol=atol,
    )
    result = Simulation(body, 10.0, events=[RailExit(rail)], engine=engine).run_detailed()
    traj = result.trajectory
    before = traj.t <= 0.5
    assert before.sum() >= 2 and np.all(traj.position[before] == [0.0, 0.0, 1.0])
    assert np.all(traj.velocity[before] == 0.0) and np.all(traj.position[:, 2] >= 1.0)
    # From t = 1 s the thrust is 2 m g: s = g/24 + (g/4) tau + (g/2) tau^2 with tau = t - 1.
    tau = (-G / 4.0 + math.sqrt(G * G / 16.0 - 2.0 * G * (G / 24.0 - length))) / G
    t_exit = 1.0 + tau
    dz = _bound(result, traj.position, rtol, atol)[2]
    assert abs(result.events[-1]["time"] - t_exit) <= dz / traj.velocity[-1, 2] + 4 * EPS * t_exit


def test_rail_kernel_friction_and_stop():
    # At rest the friction holds up to mu |a_n|; moving, it opposes the motion.
    assert rail_acceleration(0.0, 3.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.5, 0.5) == (0.0, 0.0, 0.0)
    assert rail_acceleration(0.0, 3.0, 2.0, 0.0, 0.0, 1.0, 0.0, 0.5, 0.5) == (0.0, 0.0, 0.5)
    assert rail_acceleration(0.0, 3.0, 1.0, 0.0, 0.0, 1.0, 2.0, 0.5, 0.5) == (0.0, 0.0, -0.5)
    assert rail_acceleration(0.0, 0.0, -1.0, 0.0, 0.0, 1.0, -2.0, 0.5, 0.0) == (0.0, 0.0, -1.0)
    with pytest.raises(InvalidValueError, match="cannot rotate"):
        RigidBody(
            RigidBodyState(angular_velocity=AngularVelocity(0.0, 0.1, 0.0)),
            lambda t, s: None,
            Inertia(1.0, Vector(), (1, 1, 1)),
            constraint=LaunchRail(Vector(0, 0, 1), 1.0),
        )
    with pytest.raises(InvalidValueError, match="across the rail"):
        RigidBody3DoF(
            RigidBodyState3DoF(velocity=Vector(1.0, 0.0, 0.0)),
            lambda t, s: Vector(),
            1.0,
            constraint=LaunchRail(Vector(0, 0, 1), 1.0),
        )


@pytest.mark.parametrize("engine", ENGINES)
def test_terminal_descent_under_a_parachute(engine):
    # From rest under an open canopy: v(t) = -vt tanh(g t / vt), z = z0 - vt^2/g ln cosh(g t / vt),
    # vt = sqrt(2 m g / (rho CdS)).
    mass, rho, cd_area, z0, rtol, atol = 5.0, 1.1, 2.0, 2000.0, 1e-10, 1e-10
    vt = math.sqrt(2.0 * mass * G / (rho * cd_area))
    forces = CompositeForces([Parachute(cd_area, deploy_time=0.0)], _env(density=rho))
    body = RigidBody3DoF(
        RigidBodyState3DoF(Vector(0.0, 0.0, z0)), forces, mass, "RK45", 0.0, GRAVITY, rtol=rtol, atol=atol
    )
    t_end = 12.0 * vt / G  # tanh(12) = 1 - 7.6e-11
    result = Simulation(body, t_end, engine=engine).run_detailed()
    traj = result.trajectory
    x = G * traj.t / vt
    z = z0 - vt * vt / G * np.log(np.cosh(x))
    vz = -vt * np.tanh(x)
    assert np.max(np.abs(traj.position[:, 2] - z)) <= _bound(result, traj.position, rtol, atol)[2]
    assert np.max(np.abs(traj.velocity[:, 2] - vz)) <= _bound(result, traj.velocity, rtol, atol)[2]
    assert abs(-traj.velocity[-1, 2] - vt) <= 1e-9 * vt


def test_inflation_law():
    assert parachute_drag_area(2.0, -0.1, 1.0, 2.0) == 0.0
    assert parachute_drag_area(2.0, 0.5, 1.0, 2.0) == 0.5  # 2 (1/2)^2
    assert parachute_drag_area(2.0, 0.25, 0.5, 1.0) == 1.0  # linear law, half way
    assert parachute_drag_area(2.0, 0.0, 0.0, 2.0) == 2.0  # no inflation time: open at once
    chute = Parachute(3.0, deploy_time=10.0, inflation_time=2.0, exponent=3.0)
    assert chute.drag_area(11.0) == 3.0 / 8.0 and chute.deployed(0.0).drag_area(11.0) == 3.0
    with pytest.raises(InvalidValueError, match="cd_area"):
        Parachute(0.0)


def _free(mass: float, cg: float, inertia: tuple, t_end_state=None):
    """A phase model: a body without forces (gravity only) with the given mass properties."""

    def build(t0, state):
        props = Inertia(mass, Vector(0.0, 0.0, cg), inertia)
        return RigidBody(state, CompositeForces([], _env(), props), props, "RK45", t0, GRAVITY)

    return build


@pytest.mark.parametrize("engine", ENGINES)
def test_momentum_is_conserved_at_separation(engine):
    # A rotating 8 kg stack with its CG at z = 1 splits into 2 kg (CG 0.25) and 6 kg (CG 1.25):
    # sum m_i c_i = M c, so the parts' momentum m_i (v + R (w x d_i)) adds to M v and their
    # mass-weighted positions to M r (binary fractions: exact up to the rotations' round-off).
    stack_inertia = (2.0, 2.0, 0.5)
    start = RigidBodyState(
        Vector(0.0, 0.0, 100.0),
        Vector(10.0, -3.0, 50.0),
        Quaternion.from_euler(0.1, 0.4, -0.3),
        AngularVelocity(0.3, -0.2, 0.1),
    )
    phases = [
        Phase(
            "stack",
            _free(8.0, 1.0, stack_inertia),
            [Transition(Threshold("time", 1.0), {"lower": "lower", "upper": "upper"})],
        ),
        Phase("lower", _free(2.0, 0.25, (0.2, 0.2, 0.05))),
        Phase("upper", _free(6.0, 1.25, (1.0, 1.0, 0.3))),
    ]
    flight = Flight(phases, "stack", start, 0.0, 2.0, name="stack", engine=engine)
    result = flight.run()
    assert set(result.trajectories) == {"stack", "lower", "upper"}
    stack, lower, upper = (result.trajectories[n] for n in ("stack", "lower", "upper"))
    assert stack.t[-1] == lower.t[0] == upper.t[0] == 1.0
    momentum = 8.0 * stack.velocity[-1]
    parts = 2.0 * lower.velocity[0] + 6.0 * upper.velocity[0]
    np.testing.assert_allclose(parts, momentum, rtol=0.0, atol=16 * EPS * np.abs(momentum).max())
    centre = 8.0 * stack.position[-1]
    np.testing.assert_allclose(
        2.0 * lower.position[0] + 6.0 * upper.position[0],
        centre,
        rtol=0.0,
        atol=16 * EPS * np.abs(centre).max(),
    )
    # The parts do move apart where the stack rotates: the offsets are R d_i, |d_i| = 0.75 and 0.25 m.
    assert np.linalg.norm(lower.position[0] - stack.position[-1]) == pytest.approx(0.75, rel=1e-14)
    # Each part's own state, r + R d and v + R (w x d), with R the rotation matrix of the stack's
    # quaternion written out here (independent of the library's rotate): conservation alone cannot
    # see a wrong transfer, whose terms cancel in the mass-weighted sums.
    qw, qx, qy, qz = stack.quaternion[-1]
    rotation = np.array([
        [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qw * qz), 2 * (qx * qz + qw * qy)],
        [2 * (qx * qy + qw * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qw * qx)],
        [2 * (qx * qz - qw * qy), 2 * (qy * qz + qw * qx), 1 - 2 * (qx * qx + qy * qy)],
    ])  # fmt: skip
    rates = stack.angular_velocity[-1]
    for part, d in ((lower, np.array([0.0, 0.0, -0.75])), (upper, np.array([0.0, 0.0, 0.25]))):
        # a few roundings of O(|r|, |v|) in each product and sum: 16 eps of the largest term
        np.testing.assert_allclose(part.position[0], stack.position[-1] + rotation @ d, rtol=0.0,
                                   atol=16 * EPS * np.abs(stack.position[-1]).max())  # fmt: skip
        np.testing.assert_allclose(part.velocity[0], stack.velocity[-1] + rotation @ np.cross(rates, d),
                                   rtol=0.0, atol=16 * EPS * np.abs(stack.velocity[-1]).max())  # fmt: skip
    assert [e["name"] for e in lower.metadata["events"]] == ["phase:lower"]
    assert lower.metadata["events"][0]["trigger"] == "time_threshold"


def test_a_separation_whose_parts_do_not_add_up_is_refused():
    start = RigidBodyState(Vector(0.0, 0.0, 100.0))
    phases = [
        Phase(
            "stack", _free(8.0, 1.0, (2, 2, 0.5)), [Transition(Threshold("time", 1.0), {"a": "a", "b": "b"})]
        ),
        Phase("a", _free(2.0, 0.25, (1, 1, 0.1))),
        Phase("b", _free(5.0, 1.25, (1, 1, 0.1))),
    ]
    with pytest.raises(InvalidValueError, match=r"parts 'a', 'b' weigh 7.0 kg but 'rocket' weighs 8.0 kg"):
        Flight(phases, "stack", start, 0.0, 2.0, engine="python").run()
    phases[2] = Phase("b", _free(6.0, 1.5, (1, 1, 0.1)))
    with pytest.raises(InvalidValueError, match="joint CG"):
        Flight(phases, "stack", start, 0.0, 2.0, engine="python").run()


def test_a_delay_after_the_event_and_the_phase_column():
    def falling(drag: float):
        def build(t0, state):
            env = _env()
            return RigidBody3DoF(
                state, CompositeForces([Parachute(drag, t0)] if drag else [], env), 1.0, "RK4", t0, GRAVITY
            )

        return build

    from rigidmotion.simulation.events import Apogee

    phases = [
        Phase("up", falling(0.0), [Transition(Apogee(), "chute", delay=2.0)]),
        Phase("chute", falling(1.0)),
    ]
    start = RigidBodyState3DoF(Vector(0.0, 0.0, 0.0), Vector(0.0, 0.0, 20.0))
    traj = Flight(phases, "up", start, 0.0, 5.0, dt=0.01, engine="python").run().trajectory
    events = {e["name"]: e for e in traj.metadata["events"]}
    apogee = 20.0 / G  # RK4 is exact for constant gravity
    assert events["apogee"]["time"] == pytest.approx(apogee, rel=1e-12)
    assert events["phase:chute"]["time"] == pytest.approx(apogee + 2.0, rel=1e-12)
    assert events["phase:chute"]["trigger"] == "apogee+2s" and traj.metadata["phases"] == ["up", "chute"]
    switch = int(np.argmax(traj.probes["phase"] == 1.0))
    assert traj.t[switch - 1] == traj.t[switch]  # both samples at the switch are kept
    assert np.all(traj.probes["phase"][:switch] == 0.0) and np.all(traj.probes["phase"][switch:] == 1.0)
