"""User-written compiled models and probes, as docs/compiled.md shows (module level, importable)."""

from __future__ import annotations

import math

import numba


@numba.njit(cache=True)
def spring(t, s, p, out):
    """3-DoF linear spring ``F = -k r`` with ``k = p[0]`` and mass ``p[1]``; no gravity."""
    for i in range(3):
        out[i] = -p[0] * s[i]
        out[6 + i] = 0.0
    out[9] = p[1]


@numba.njit(cache=True)
def speed_and_energy(t, s, p, values):
    """Probes of a 3-DoF body in uniform gravity ``p[8:11]`` (StandardModel): speed, energy per kg."""
    v2 = s[3] * s[3] + s[4] * s[4] + s[5] * s[5]
    values[0] = math.sqrt(v2)
    values[1] = 0.5 * v2 - p[10] * s[2]


@numba.njit(cache=True)
def burning_body(t, s, p, out):
    """6-DoF body with a constant body moment ``p[0:3]``, mass ``p[3] - p[4] t`` and tensor
    ``diag(p[5:8]) * (1 - p[8] t)`` (rate ``-p[8] diag(p[5:8])``); no force, no gravity."""
    shrink = 1.0 - p[8] * t
    for i in range(3):
        out[i] = 0.0
        out[3 + i] = p[i]
        out[6 + i] = 0.0
    out[9] = p[3] - p[4] * t
    out[10], out[11], out[12] = p[5] * shrink, 0.0, 0.0
    out[13], out[14], out[15] = p[6] * shrink, 0.0, p[7] * shrink
    out[16], out[17], out[18] = -p[8] * p[5], 0.0, 0.0
    out[19], out[20], out[21] = -p[8] * p[6], 0.0, -p[8] * p[7]
    out[22] = 0.0


@numba.njit(cache=True)
def faulty(t, s, p, out):
    """3-DoF free fall that reports fault code ``p[0]`` once ``t > p[1]``."""
    for i in range(3):
        out[i] = 0.0
    out[6], out[7], out[8] = 0.0, 0.0, -9.80665
    out[9] = 1.0
    out[22] = p[0] if t > p[1] else 0.0
