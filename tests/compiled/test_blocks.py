"""Compiled building blocks against the Python models, and user-written models."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("numba")

from rigidmotion import Vector
from rigidmotion.compiled import StandardModel, simulate_compiled, standard_model
from rigidmotion.compiled.blocks import atmosphere_table, gravity_j2, gravity_point_mass, thrust_and_mass
from rigidmotion.environment import J2Gravity, PointMassGravity, StandardAtmosphere1976
from rigidmotion.errors import InvalidValueError
from rigidmotion.forcemodels import ThrustCurve

from .user_models import spring

POINTS = [(6378137.0, 0.0, 0.0), (4e6, -3e6, 5e6), (-1e6, 2e6, -6.5e6)]


@pytest.mark.parametrize("r", POINTS)
def test_gravity_blocks_match_python_models(r: tuple[float, float, float]) -> None:
    # Same formula evaluated in another association order: a few ulp (4e-16 relative).
    point = PointMassGravity()
    np.testing.assert_allclose(gravity_point_mass(point.mu, *r), point.acceleration(Vector(*r)),
                               rtol=4e-16)  # fmt: skip
    j2 = J2Gravity()
    np.testing.assert_allclose(
        gravity_j2(j2.mu, j2.radius, j2.j2, *r), j2.acceleration(Vector(*r)), rtol=1e-15
    )


def test_atmosphere_table_interpolates_ussa76() -> None:
    z, rho, _a = atmosphere_table()
    mid = 0.5 * (z[:-1] + z[1:])
    exact = StandardAtmosphere1976().properties(mid)
    # Linear interpolation over <= 100 m of an exponential with scale height >= 5.5 km
    # (T >= 186.9 K below 84 km, H = R T / g): error <= (dz / H)^2 / 8 = 4.2e-5 relative.
    assert np.all(np.diff(z) <= 100.0)
    np.testing.assert_allclose(0.5 * (rho[:-1] + rho[1:]), exact.density, rtol=4.2e-5)


def test_thrust_block_matches_thrust_model() -> None:
    times, thrusts = np.array([0.0, 0.5, 2.0, 2.5]), np.array([0.0, 100.0, 80.0, 0.0])
    python = ThrustCurve(times.tolist(), thrusts.tolist())
    cumulative = np.concatenate(([0.0], np.cumsum(0.5 * np.diff(times) * (thrusts[1:] + thrusts[:-1]))))
    for tau in (-1.0, 0.0, 0.25, 1.3, 2.5, 3.0):
        thrust, mass = thrust_and_mass(times, thrusts, cumulative, tau, 10.0, 2.0)
        assert thrust == python.thrust(tau)  # the same formula: bit-identical
        assert mass == 10.0 - 2.0 * python.impulse(tau) / python.total_impulse


def test_user_model_harmonic_oscillator() -> None:
    # x'' = -(k/m) x, x(0) = 1: x(t) = cos(w t).
    k, m = 4.0, 1.0
    res = simulate_compiled(spring, [1.0, 0, 0, 0, 0, 0], [k, m], 2.0, six_dof=False, method="RK45",
                            rtol=1e-10, atol=1e-12)  # fmt: skip
    w = math.sqrt(k / m)
    # Local tolerance 1e-10 over ~0.6 periods: global error ~1e-9.
    np.testing.assert_allclose(res.states[-1, 0], math.cos(w * 2.0), atol=1e-8)
    np.testing.assert_allclose(res.states[-1, 3], -w * math.sin(w * 2.0), atol=1e-8)


def test_standard_model_rejects_bad_parameters() -> None:
    with pytest.raises(InvalidValueError, match="gravity must be one of"):
        StandardModel(mass=1.0, gravity="flat").vector()


def test_standard_model_thrusts_along_body_z() -> None:
    # A rocket standing on the pad (identity attitude: body +z up), thrust 300 N for 0.1 s
    # after a ramp, no gravity: it climbs along +z only.
    p = StandardModel(mass=1.0, gravity="none", thrust=([0.0, 0.1], [300.0, 300.0])).vector()
    res = simulate_compiled(standard_model, [0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0], p, 0.1, method="RK4",
                            dt=0.01, progress=False)  # fmt: skip
    assert res.states[-1, 2] > 1.0 and res.states[-1, 0] == 0.0 and res.states[-1, 1] == 0.0
