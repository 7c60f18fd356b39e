"""A copied or unpickled integrator continues exactly as the original does.

The stepper keeps views of its stage buffers (the rows each stage reads); a copy must
share its buffers with its own views, or it computes its stages from stale rows. The
copy and the original run the same arithmetic on the same numbers, so they must agree
bit for bit (no tolerance).
"""

from __future__ import annotations

import copy
import pickle

import numpy as np
import pytest

import rigidmotion.integrate as ri
from rigidmotion import AngularVelocity, ForceMomentSystem, Inertia, RigidBody, RigidBodyState, Vector


def _forces(t, state):
    return ForceMomentSystem(Vector(0.1, 0.0, 2.0), Vector(0.0, 0.01 * t, 0.0))


def _decay(t, y):
    return np.array([-y[0] + np.sin(t), y[0] - 2.0 * y[1]])


@pytest.mark.parametrize("method", ["RK4", "RK45", "DOP853"])
@pytest.mark.parametrize("how", ["deepcopy", "pickle"])
def test_a_copy_taken_mid_run_steps_as_the_original(method, how):
    integ = ri.Integrator(_decay, 0.0, [1.0, 0.5], method)
    for _ in range(3):
        integ.step(0.05) if method == "RK4" else integ.step()
    twin = copy.deepcopy(integ) if how == "deepcopy" else pickle.loads(pickle.dumps(integ))
    for _ in range(5):
        a = integ.step(0.05) if method == "RK4" else integ.step()
        b = twin.step(0.05) if method == "RK4" else twin.step()
        assert a.t == b.t
        np.testing.assert_array_equal(integ.y, twin.y)
    # Each has its own buffers: stepping one leaves the other where it was.
    t, y = twin.t, twin.y.copy()
    integ.step(0.05) if method == "RK4" else integ.step()
    assert twin.t == t and np.array_equal(twin.y, y)


@pytest.mark.parametrize("how", ["deepcopy", "pickle"])
def test_a_copied_body_flies_as_the_original(how):
    body = RigidBody(
        RigidBodyState(angular_velocity=AngularVelocity(0.1, 0.2, 0.3)),
        _forces,
        Inertia(2.0, Vector(), (1.0, 2.0, 3.0)),
        method="RK45",
    )
    body.step(0.01)
    twin = copy.deepcopy(body) if how == "deepcopy" else pickle.loads(pickle.dumps(body))
    for _ in range(5):
        body.step(0.01)
        twin.step(0.01)
    assert twin.time == body.time
    assert twin.state == body.state
