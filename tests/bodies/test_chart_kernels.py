"""The attitude chart's kernels against the closed forms in 40-digit arithmetic (mpmath).

``chart_attitude`` (``q0 exp(theta)``) and ``chart_rate`` (``Jr(theta)^-1 w``) use their
Taylor series in ``a^2 = |theta|^2`` below ``a^2 = 4e-3`` and the closed forms above
(``bodies.kernels._SERIES_ANGLE2``, whose docstring bounds the truncation below half
an ulp). Angles are taken on both sides of the switch and up to 1 rad.

Rounding bounds (``u = eps/2``; Higham, *Accuracy and Stability of Numerical
Algorithms*, Sect. 3.1):

- attitude, per component: ``exp(theta)``'s components carry at most ``4u`` (the
  truncation, below ``u``; the Horner step ``1 - a^2 X`` or ``1/2 - a^2 X``, whose
  inner roundings are damped by ``a^2 < 4e-3``, ``u``; ``theta k``, ``u``; above the
  switch, libm's sin and cos (below 1 ulp) and the angle's ``sqrt`` and ``a/2``
  (``2.5u`` relative, times ``a/2 <= 1/2``)); the product with the unit ``q0`` adds
  ``gamma_4 <= 4u`` of ``sum |q0_i||e_j| <= |q0||e| = 1``: ``8u`` in all.
- rate, relative to ``|w|``: with ``|theta x w| <= a|w|``, ``|theta x (theta x w)| <= a^2|w|``
  and ``c <= 0.085`` for ``a <= 1``: the two additions and products of the result
  ``2u (1 + 0.5 + 0.1)``, the cross products ``0.5 * 2u a + 0.1 * 4u a^2``, and ``c``
  itself: ``u c`` from the series, or in the closed form the cancellation in
  ``1 - (a/2) cot(a/2)`` (``3u`` absolute, divided by ``a^2``, times ``|v| <= a^2 |w|``):
  ``3u``; ``7.6u |w|``, so ``8u |w|``.
"""

from __future__ import annotations

import random

import pytest

from rigidmotion.bodies.kernels import _SERIES_ANGLE2, chart_attitude, chart_rate, exp_rotation

mp = pytest.importorskip("mpmath").mp

U = 2.0**-53  # unit roundoff
ANGLE_SWITCH = _SERIES_ANGLE2**0.5  # 0.0632...
ANGLES = [1e-9, 1e-6, 1e-3, 0.03, 0.99 * ANGLE_SWITCH, ANGLE_SWITCH, 1.01 * ANGLE_SWITCH, 0.3, 1.0]


def cases(angle, count=100, seed=7):
    """``(q0, theta, w)``: unit attitudes, rotation vectors of norm ``angle``, rates up to 3 rad/s."""
    rng = random.Random(f"{seed}-{angle}")
    for _ in range(count):
        d = [rng.gauss(0.0, 1.0) for _ in range(3)]
        n = sum(x * x for x in d) ** 0.5
        q = [rng.gauss(0.0, 1.0) for _ in range(4)]
        m = sum(x * x for x in q) ** 0.5
        yield [x / m for x in q], [angle * x / n for x in d], [rng.uniform(-3.0, 3.0) for _ in range(3)]


def exact_attitude(q, theta):
    with mp.workdps(40):
        t = [mp.mpf(x) for x in theta]
        a = mp.sqrt(sum(x * x for x in t))
        c, k = mp.cos(a / 2), mp.sin(a / 2) / a
        ew, ex, ey, ez = c, t[0] * k, t[1] * k, t[2] * k
        qw, qx, qy, qz = (mp.mpf(x) for x in q)
        return [qw * ew - qx * ex - qy * ey - qz * ez, qw * ex + qx * ew + qy * ez - qz * ey,
                qw * ey - qx * ez + qy * ew + qz * ex, qw * ez + qx * ey - qy * ex + qz * ew]  # fmt: skip


def exact_rate(theta, w):
    with mp.workdps(40):
        t, v = [mp.mpf(x) for x in theta], [mp.mpf(x) for x in w]

        def cross(p, r):
            return [p[1] * r[2] - p[2] * r[1], p[2] * r[0] - p[0] * r[2], p[0] * r[1] - p[1] * r[0]]

        a2 = sum(x * x for x in t)
        half = mp.sqrt(a2) / 2
        c = (1 - half * mp.cot(half)) / a2
        u, vv = cross(t, v), cross(t, cross(t, v))
        return [v[i] + u[i] / 2 + c * vv[i] for i in range(3)]


@pytest.mark.parametrize("angle", ANGLES)
def test_chart_attitude_is_the_closed_form_to_rounding(angle):
    for q, theta, _ in cases(angle):
        got = chart_attitude(*q, *theta)
        for g, e in zip(got, exact_attitude(q, theta), strict=True):
            assert abs(g - float(e)) <= 8 * U, (angle, q, theta)


@pytest.mark.parametrize("angle", ANGLES)
def test_chart_rate_is_the_closed_form_to_rounding(angle):
    for _, theta, w in cases(angle):
        scale = sum(x * x for x in w) ** 0.5
        got = chart_rate(*theta, *w)
        for g, e in zip(got, exact_rate(theta, w), strict=True):
            assert abs(g - float(e)) <= 8 * U * scale, (angle, theta, w)


@pytest.mark.parametrize("scale", [2.0**-12, 2.0**-2])  # |theta| = 6.9e-4 (series) and 0.70 (closed form)
def test_a_rate_parallel_to_theta_is_the_rate_itself(scale):
    """theta x w = 0 exactly (theta a power-of-two multiple of w): the chart rate is w, exactly."""
    w = (0.75, -1.5, 2.25)
    theta = tuple(x * scale for x in w)
    assert chart_rate(*theta, *w) == w


def test_exp_rotation_is_chart_attitude_at_the_identity():
    for _, theta, _ in cases(0.5, count=20):
        assert exp_rotation(*theta) == chart_attitude(1.0, 0.0, 0.0, 0.0, *theta)
    assert exp_rotation(0.0, 0.0, 0.0) == (1.0, 0.0, 0.0, 0.0)
