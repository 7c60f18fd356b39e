"""Tests of rigidmotion.simulation.Trajectory: construction, validation, derived
quantities and interpolation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rigidmotion import (
    AngularVelocity,
    InvalidTypeError,
    InvalidValueError,
    NonFiniteError,
    Quaternion,
    RigidBodyState,
    RigidBodyState3DoF,
    RigidBodyStateDerivative3DoF,
    StateList,
    UnknownNameError,
    Vector,
    interpolate_states,
)
from rigidmotion.simulation import Trajectory


def random_quaternion(rng: np.random.Generator) -> Quaternion:
    return Quaternion(*rng.normal(size=4).tolist()).normalized()


def six_dof_states(n: int, seed: int = 0) -> tuple[list[float], list[RigidBodyState]]:
    rng = np.random.default_rng(seed)
    times = np.cumsum(rng.uniform(0.01, 0.2, size=n)).tolist()
    states = [
        RigidBodyState(
            Vector(*rng.normal(size=3).tolist()),
            Vector(*rng.normal(size=3).tolist()),
            random_quaternion(rng),
            AngularVelocity(*rng.normal(size=3).tolist()),
        )
        for _ in range(n)
    ]
    return times, states


def stateful_states(n: int, seed: int = 1) -> tuple[list[float], list[StateList]]:
    rng = np.random.default_rng(seed)
    times = np.cumsum(rng.uniform(0.01, 0.2, size=n)).tolist()
    states = [
        StateList(
            RigidBodyState3DoF(Vector(*rng.normal(size=3).tolist()), Vector(*rng.normal(size=3).tolist())),
            fuel_kg=float(rng.uniform(0, 10)),
            spin=AngularVelocity(*rng.normal(size=3).tolist()),
            wind=Vector(*rng.normal(size=3).tolist()),
            gimbal=random_quaternion(rng),
        )
        for _ in range(n)
    ]
    return times, states


# ---------------------------------------------------------------------- construction
def test_from_states_6dof_arrays_hold_the_state_components_exactly():
    times, states = six_dof_states(20)
    traj = Trajectory.from_states(times, states)
    assert traj.kind == "6dof" and not traj.stateful and len(traj) == 20
    assert traj.t.tolist() == times
    assert traj.position.tolist() == [list(s.position) for s in states]
    assert traj.velocity.tolist() == [list(s.velocity) for s in states]
    assert traj.quaternion.tolist() == [list(s.orientation) for s in states]
    assert traj.angular_velocity.tolist() == [list(s.angular_velocity) for s in states]


def test_state_at_6dof_is_the_state_rebuilt_from_the_recorded_layout():
    times, states = six_dof_states(20)
    traj = Trajectory.from_states(times, states)
    for i, state in enumerate(states):
        assert traj.state_at(i) == RigidBodyState.from_array(state.to_array())
    assert traj.state_at(-1) == traj.state_at(19)


def test_state_at_6dof_returns_the_recorded_state():
    times, states = six_dof_states(50)
    traj = Trajectory.from_states(times, states)
    assert traj.states() == states


def test_state_at_returns_recorded_3dof_and_stateful_states_exactly():
    rng = np.random.default_rng(3)
    plain = [RigidBodyState3DoF(Vector(*rng.normal(size=3).tolist()), Vector(1, 2, 3)) for _ in range(5)]
    traj = Trajectory.from_states([0, 1, 2, 3, 4], plain)
    assert traj.kind == "3dof" and traj.states() == plain
    assert traj.quaternion is None and traj.angular_velocity is None and traj.euler_angles is None
    times, states = stateful_states(10)
    traj = Trajectory.from_states(times, states)
    assert traj.stateful and traj.states() == states
    assert traj.variable_kinds == {
        "fuel_kg": "float",
        "spin": "angular_velocity",
        "wind": "vector",
        "gimbal": "quaternion",
    }
    assert type(traj.state_at(3).spin) is AngularVelocity and type(traj.state_at(3).wind) is Vector
    assert traj.variables["fuel_kg"].tolist() == [s.fuel_kg for s in states]


def test_a_statelist_without_variables_stays_a_statelist():
    states = [StateList(RigidBodyState3DoF(Vector(i, 0, 0))) for i in range(3)]
    traj = Trajectory.from_states([0, 1, 2], states)
    assert traj.stateful and traj.states() == states


def test_direct_construction_with_probes_and_kinds():
    traj = Trajectory(
        [0.0, 1.0],
        [[0, 0, 0], [1, 0, 0]],
        [[1, 0, 0], [1, 0, 0]],
        variables={"w": [[0, 0, 1], [0, 0, 2]]},
        variable_kinds={"w": "angular_velocity"},
        probes={"mach": [0.5, float("nan")], "force": [Vector(1, 2, 3), (4, 5, 6)]},
    )
    assert traj.state_at(1).w == AngularVelocity(0, 0, 2) and type(traj.state_at(1).w) is AngularVelocity
    assert traj.probe_kinds == {"mach": "float", "force": "vector"}
    assert traj.probes["force"].tolist() == [[1, 2, 3], [4, 5, 6]]
    assert math.isnan(traj.probes["mach"][1])


def test_arrays_are_copied_and_read_only():
    position = np.zeros((2, 3))
    traj = Trajectory([0.0, 1.0], position, np.zeros((2, 3)), probes={"p": [1.0, 2.0]})
    position[0, 0] = 5.0
    assert traj.position[0, 0] == 0.0
    for array in (traj.t, traj.position, traj.velocity, traj.speed, traj.probes["p"]):
        with pytest.raises(ValueError, match="read-only"):
            array[0] = 1.0
    with pytest.raises(AttributeError):
        traj.extra = 1
    meta = traj.metadata
    meta["x"] = 1
    assert traj.metadata == {}


def test_metadata_is_stored_in_json_form():
    traj = Trajectory([0.0], [[0, 0, 0]], [[0, 0, 0]], metadata={"rtol": 1e-6, "events": ({"name": "a"},)})
    assert traj.metadata == {"rtol": 1e-6, "events": [{"name": "a"}]}


# ---------------------------------------------------------------------- validation
@pytest.mark.parametrize(
    ("kwargs", "error", "message"),
    [
        ({"t": [0.0, 2.0, 1.0]}, InvalidValueError, r"non-decreasing, but t\[2\] = 1.0 < t\[1\] = 2.0"),
        ({"t": [0.0, math.nan, 1.0]}, NonFiniteError, r"t must be finite"),
        ({"t": []}, InvalidValueError, r"non-empty 1-D array"),
        ({"t": [[0.0, 1.0, 2.0]]}, InvalidValueError, r"non-empty 1-D array"),
        ({"position": np.zeros((3, 2))}, InvalidValueError, r"position must have shape \(3, 3\)"),
        ({"velocity": [[0, 0, math.inf]] * 3}, NonFiniteError, r"velocity must be finite"),
        ({"quaternion": [[1, 0, 0, 0]] * 3}, InvalidValueError, r"quaternion and angular_velocity together"),
        (
            {"quaternion": [[1, 0, 0, 0]] * 2 + [[1, 1, 0, 0]], "angular_velocity": np.zeros((3, 3))},
            InvalidValueError,
            r"row 2 \[1.0, 1.0, 0.0, 0.0\] has \|q\| = 1.414",
        ),
        ({"variables": {"m": np.zeros((3, 2))}}, UnknownNameError, r"state variable 'm' has shape \(3, 2\)"),
        (
            {"variables": {"m": [1, 2, 3]}, "variable_kinds": {"m": "matrix"}},
            UnknownNameError,
            r"kind 'matrix'; expected kind one of",
        ),
        (
            {"variables": {"m": [1, 2, 3]}, "variable_kinds": {"n": "float"}},
            InvalidValueError,
            r"variable_kinds names \['n'\]",
        ),
        (
            {"variables": {"m": [1, 2, 3]}, "variable_kinds": {"m": "vector"}},
            InvalidValueError,
            r"state variable 'm' must have shape \(3, 3\)",
        ),
        ({"variables": {"m": [1, 2, math.nan]}}, NonFiniteError, r"state variable 'm' must be finite"),
        ({"variables": {"position": [1, 2, 3]}}, InvalidValueError, r"'position' is reserved"),
        ({"variables": {"a,b": [1, 2, 3]}}, InvalidValueError, r"'a,b' cannot be a column name"),
        ({"variables": {"m": [1, 2, 3]}, "stateful": False}, InvalidValueError, r"stateful=False"),
        ({"probes": {"p": [1, 2]}}, InvalidValueError, r"probe 'p' must have shape \(3,\) or \(3, 3\)"),
        ({"probes": {"p": ["a", "b", "c"]}}, InvalidTypeError, r"probe 'p' must hold real numbers"),
        ({"probes": {"": [1, 2, 3]}}, InvalidValueError, r"probe names must be non-empty strings"),
        (
            {"probes": {"x": [1, 2, 3]}, "metadata": {"units": {"x": "m"}}},
            InvalidValueError,
            r"column name 'x_m' would be used twice",
        ),
        (
            {"variables": {"a": np.zeros((3, 3))}, "probes": {"a_y": [1, 2, 3]}},
            InvalidValueError,
            r"column name 'a_y_-' would be used twice",
        ),
        ({"metadata": {"f": object()}}, InvalidTypeError, r"metadata must be JSON-serialisable"),
        ({"metadata": {"rtol": math.nan}}, InvalidTypeError, r"no NaN or infinity"),
        ({"metadata": [1, 2]}, InvalidTypeError, r"metadata must be a mapping, got list"),
    ],
)
def test_constructor_rejects_bad_input(kwargs, error, message):
    args = {"t": [0.0, 1.0, 2.0], "position": np.zeros((3, 3)), "velocity": np.zeros((3, 3))}
    args.update(kwargs)
    t, position, velocity = args.pop("t"), args.pop("position"), args.pop("velocity")
    quaternion, rates = args.pop("quaternion", None), args.pop("angular_velocity", None)
    with pytest.raises(error, match=message):
        Trajectory(t, position, velocity, quaternion, rates, **args)


def test_from_states_rejects_inconsistent_input():
    s = RigidBodyState3DoF()
    with pytest.raises(InvalidValueError, match="at least one state"):
        Trajectory.from_states([], [])
    with pytest.raises(InvalidValueError, match="got 1 times for 2 states"):
        Trajectory.from_states([0.0], [s, s])
    with pytest.raises(InvalidValueError, match=r"states\[1\] has structure"):
        Trajectory.from_states([0.0, 1.0], [s, RigidBodyState()])
    with pytest.raises(InvalidValueError, match=r"states\[1\] has structure"):
        Trajectory.from_states([0.0, 1.0], [StateList(s, a=1.0), StateList(s, b=1.0)])
    with pytest.raises(InvalidValueError, match=r"states\[1\] has structure"):
        Trajectory.from_states([0.0, 1.0], [StateList(s, a=1.0), StateList(s, a=Vector(1, 0, 0))])
    with pytest.raises(InvalidTypeError, match=r"states\[0\] must be a RigidBodyState"):
        Trajectory.from_states([0.0], [RigidBodyStateDerivative3DoF(Vector(), Vector())])
    with pytest.raises(InvalidTypeError, match="state variable 'inner' is a RigidBodyState3DoF"):
        Trajectory.from_states([0.0], [StateList(s, inner=RigidBodyState3DoF())])
    with pytest.raises(InvalidValueError, match=r"non-decreasing"):
        Trajectory.from_states([1.0, 0.0], [s, s])


def test_state_at_rejects_bad_indices():
    traj = Trajectory([0.0, 1.0], np.zeros((2, 3)), np.zeros((2, 3)))
    with pytest.raises(IndexError, match="sample index 2 is out of range for a trajectory of 2 samples"):
        traj.state_at(2)
    with pytest.raises(IndexError, match="sample index -3"):
        traj.state_at(-3)
    with pytest.raises(InvalidTypeError, match=r"index must be an integer, got 1\.0"):
        traj.state_at(1.0)


# ---------------------------------------------------------------------- derived quantities
def test_euler_angles_recover_the_angles_the_attitudes_were_built_from():
    rng = np.random.default_rng(7)
    # Pitch kept 0.1 rad away from +-pi/2, where yaw and roll are not separately defined.
    angles = np.column_stack(
        [rng.uniform(-3.1, 3.1, 40), rng.uniform(-1.47, 1.47, 40), rng.uniform(-3.1, 3.1, 40)]
    )
    quats = [list(Quaternion.from_euler(*row)) for row in angles.tolist()]
    traj = Trajectory(np.arange(40.0), np.zeros((40, 3)), np.zeros((40, 3)), quats, np.zeros((40, 3)))
    # from_euler then to_euler: ~10 rounded operations of unit-size values each way; away
    # from gimbal lock the atan2 conditioning is <= 1/cos(1.47) ~ 10, so 1e-13 rad holds.
    np.testing.assert_allclose(traj.euler_angles, angles, rtol=0, atol=1e-13)
    assert traj.euler_angles.tolist() == [list(Quaternion(*q).to_euler()) for q in quats]


def test_speed_altitude_and_downrange_from_known_geometry():
    traj = Trajectory(
        [0.0, 1.0, 2.0],
        [[10, 20, 0], [13, 24, 50], [10, 20, 7]],
        [[3, 4, 12], [0, 0, -2], [0, 0, 0]],
    )
    assert traj.speed.tolist() == [13.0, 2.0, 0.0]  # 3-4-12-13 Pythagorean quadruple
    assert traj.altitude.tolist() == [0.0, 50.0, 7.0]
    assert traj.downrange.tolist() == [0.0, 5.0, 0.0]  # (3, 4) offset from the start


# ---------------------------------------------------------------------- interpolation
def test_at_is_exact_for_uniform_motion_with_constant_rotation():
    axis = Vector(1.0, 2.0, 2.0) / 3.0
    rate = 0.7  # rad/s
    v = Vector(3.0, -1.0, 2.0)
    t = np.linspace(0.0, 4.0, 9)
    states = [
        RigidBodyState(
            v * ti, v, Quaternion.from_axis_angle(axis, rate * ti), AngularVelocity(*(axis * rate))
        )
        for ti in t.tolist()
    ]
    traj = Trajectory.from_states(t, states)
    for query in (0.1, 1.37, 2.5, 3.999):
        state = traj.at(query)
        # Linear motion: linear interpolation is exact up to rounding of values of size ~10.
        np.testing.assert_allclose(state.position, v * query, rtol=0, atol=1e-14 * 10)
        expected = Quaternion.from_axis_angle(axis, rate * query)
        # Slerp follows the geodesic at constant rate, so a rotation about a fixed axis is
        # reproduced; the residue is rounding in ~20 operations on unit values (< 1e-14 rad).
        assert (expected.conjugate() * state.orientation).angle() < 1e-14


def test_at_on_a_sample_returns_that_state_and_at_between_uses_interpolate_states():
    times, states = six_dof_states(12)
    traj = Trajectory.from_states(times, states)
    assert traj.at(times[4]) == traj.state_at(4)
    assert traj.at(times[-1]) == traj.state_at(-1)
    middle = 0.3 * times[4] + 0.7 * times[5]
    fraction = (middle - times[4]) / (times[5] - times[4])
    assert traj.at(middle) == interpolate_states(traj.state_at(4), traj.state_at(5), fraction)


def test_at_array_equals_at_scalar_row_by_row():
    times, states = six_dof_states(15, seed=4)
    probes = {"mach": np.linspace(0, 1, 15), "f": np.arange(45.0).reshape(15, 3)}
    traj = Trajectory.from_states(times, states, probes=probes, metadata={"method": "rk4"})
    queries = np.sort(np.concatenate([np.random.default_rng(5).uniform(times[0], times[-1], 40), times[:3]]))
    resampled = traj.at(queries)
    assert resampled.t.tolist() == queries.tolist() and resampled.metadata == {"method": "rk4"}
    for k, query in enumerate(queries.tolist()):
        state = traj.at(query)
        assert resampled.position[k].tolist() == list(state.position)
        assert resampled.velocity[k].tolist() == list(state.velocity)
        assert resampled.quaternion[k].tolist() == list(state.orientation)
        assert resampled.angular_velocity[k].tolist() == list(state.angular_velocity)
    # Probes are linear in the sample index; interpolated values lie on the chords.
    low = np.searchsorted(traj.t, queries, side="right") - 1
    high = np.minimum(low + 1, 14)
    f = np.where(high > low, (queries - traj.t[low]) / (traj.t[high] - traj.t[low]), 0.0)
    np.testing.assert_allclose(resampled.probes["mach"], (low + f) / 14, rtol=0, atol=1e-15)


def test_at_array_equals_at_scalar_for_stateful_variables():
    times, states = stateful_states(10)
    traj = Trajectory.from_states(times, states)
    queries = np.linspace(times[0], times[-1], 23)
    resampled = traj.at(queries)
    for k, query in enumerate(queries.tolist()):
        state = traj.at(query)
        assert resampled.state_at(k) == state


def test_at_rejects_times_outside_the_range_and_bad_shapes():
    traj = Trajectory([1.0, 2.0], np.zeros((2, 3)), np.zeros((2, 3)))
    with pytest.raises(
        InvalidValueError, match=r"t = 0.5 s is outside the trajectory's time range \[1.0, 2.0\]"
    ):
        traj.at(0.5)
    with pytest.raises(InvalidValueError, match=r"t = 2.5 s is outside"):
        traj.at([1.0, 2.5])
    with pytest.raises(NonFiniteError, match="t must be finite"):
        traj.at(math.nan)
    with pytest.raises(InvalidValueError, match="1-D array of times"):
        traj.at([[1.0]])
    with pytest.raises(InvalidValueError, match="non-decreasing"):
        traj.at([1.5, 1.2])


def test_repeated_times_give_a_right_continuous_history():
    before = RigidBodyState3DoF(Vector(1, 0, 0), Vector(10, 0, 0))
    after = RigidBodyState3DoF(Vector(1, 0, 0), Vector(-5, 0, 0))
    start = RigidBodyState3DoF(Vector(0, 0, 0), Vector(10, 0, 0))
    end = RigidBodyState3DoF(Vector(0.5, 0, 0), Vector(-5, 0, 0))
    traj = Trajectory.from_states([0.0, 0.1, 0.1, 0.2], [start, before, after, end])
    assert traj.at(0.1) == after
    assert traj.at(0.05).velocity == Vector(10, 0, 0)
    assert traj.at(0.15).velocity == Vector(-5, 0, 0)
    assert traj.at([0.1, 0.1]).velocity.tolist() == [[-5, 0, 0], [-5, 0, 0]]


def test_single_sample_trajectory():
    traj = Trajectory([3.0], [[1, 2, 3]], [[0, 0, 0]])
    assert traj.at(3.0) == traj.state_at(0)
    with pytest.raises(InvalidValueError, match="outside"):
        traj.at(3.1)


# ---------------------------------------------------------------------- protocol
def test_equality():
    times, states = stateful_states(4)
    a = Trajectory.from_states(times, states, probes={"p": [1.0, math.nan, 2.0, 3.0]})
    b = Trajectory.from_states(times, states, probes={"p": [1.0, math.nan, 2.0, 3.0]})
    assert a == b  # NaN probe samples compare equal
    assert a != Trajectory.from_states(times, states, probes={"p": [1.0, 0.0, 2.0, 3.0]})
    assert a != Trajectory.from_states(
        times, states, probes={"p": [1.0, math.nan, 2.0, 3.0]}, metadata={"a": 1}
    )
    assert a != Trajectory.from_states(times, states)
    assert (a == "trajectory") is False
    with pytest.raises(TypeError):
        hash(a)


def test_repr_summarises():
    traj = Trajectory([0.0, 2.5], np.zeros((2, 3)), np.zeros((2, 3)), probes={"mach": [0, 0]})
    assert repr(traj) == "<Trajectory 3dof: 2 samples, t = 0.0 .. 2.5 s, variables [], probes ['mach']>"


def test_to_dataframe_columns_and_values():
    pd = pytest.importorskip("pandas")
    times, states = six_dof_states(5)
    traj = Trajectory.from_states(times, states, probes={"f": np.ones((5, 3))}, metadata={"scenario": "s"})
    frame = traj.to_dataframe()
    assert isinstance(frame, pd.DataFrame)
    assert frame.columns.tolist() == [
        "t_s",
        "x_m",
        "y_m",
        "z_m",
        "vx_m_s",
        "vy_m_s",
        "vz_m_s",
        "speed_m_s",
        "qw_-",
        "qx_-",
        "qy_-",
        "qz_-",
        "p_rad_s",
        "q_rad_s",
        "r_rad_s",
        "roll_rad",
        "pitch_rad",
        "yaw_rad",
        "f_x_-",
        "f_y_-",
        "f_z_-",
    ]
    assert frame["z_m"].tolist() == traj.position[:, 2].tolist()
    assert frame["r_rad_s"].tolist() == traj.angular_velocity[:, 2].tolist()
    assert frame["yaw_rad"].tolist() == traj.euler_angles[:, 2].tolist()
    assert frame.attrs["metadata"] == {"scenario": "s"}
    times, sl = stateful_states(3)
    columns = Trajectory.from_states(times, sl).to_dataframe().columns.tolist()
    assert columns[8:] == [
        "fuel_kg_-",
        "spin_x_-",
        "spin_y_-",
        "spin_z_-",
        "wind_x_-",
        "wind_y_-",
        "wind_z_-",
        "gimbal_w_-",
        "gimbal_x_-",
        "gimbal_y_-",
        "gimbal_z_-",
    ]
