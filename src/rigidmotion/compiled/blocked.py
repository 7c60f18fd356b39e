"""Vectorised fixed-step batches: point masses with gravity and drag, in blocks of bodies.

The bodies are laid out as blocks of :data:`BLOCK` bodies with the body index
innermost (``y[block, component, body]``), so that the compiler turns every line of
the RK4 step into SIMD instructions over a block; blocks run in parallel over the
cores. Use it when many bodies share one fixed step and this simple model (the general
:func:`~rigidmotion.compiled.simulate_batch` takes any compiled model, events and
output times, and adaptive steps per body; it too advances fixed-step bodies in blocks,
but evaluates the model one body at a time, so its stage sums are vector loops and its
model evaluations are not).

Equations: ``r' = v``, ``v' = g + 1/(2m) rho |u| u CdS`` with ``u = -v`` (still
air, constant density), the drag of :func:`rigidmotion.forcemodels.formulas.drag_force`.

>>> import numpy as np
>>> y = rk4_point_mass_drag(np.array([[0, 0, 0, 10.0, 0, 0]]), np.array([1.0]), np.array([0.0]),
...                         (0.0, 0.0, -9.80665), 1.225, 0.1, 10)
>>> round(float(y[0, 2]), 9)  # drag-free: z = -g t^2 / 2 exactly (RK4 is exact for it)
-4.903325
"""

from __future__ import annotations

import math

import numpy as np
from numba import prange

from .._validation import finite_array, finite_float, positive_float
from ..errors import InvalidValueError
from ._jit import njit

__all__ = ["BLOCK", "rk4_point_mass_drag", "to_blocks"]

#: Bodies per block (a multiple of every SIMD width; 64 * 6 * 8 bytes stays in L1).
BLOCK = 64


@njit(inline="always")
def _acceleration(kd, vx, vy, vz, gx, gy, gz):
    """``v' = g - k |v| v`` with ``k = rho CdS / (2 m)``: the drag of ``drag_force`` over the mass."""
    c = -kd * math.sqrt(vx * vx + vy * vy + vz * vz)
    return c * vx + gx, c * vy + gy, c * vz + gz


@njit(parallel=True)
def _rk4_blocks(y, k_drag, g, dt, steps):
    """``y[b, 0:6, i]`` states, ``k_drag[b, i] = rho CdS / (2 m)``; ``steps`` RK4 steps of ``dt`` in place.

    Each stage is one loop over the block's bodies that evaluates the acceleration at the
    stage velocity, adds the stage's terms to the step sums and forms the next stage
    velocity: the bodies are independent, so the compiler runs the loop four bodies per
    SIMD instruction with no dependence between iterations. The stage *positions* are
    never formed: the acceleration depends on the velocity only (uniform gravity, still
    air), and the position's stage derivatives are the stage velocities. The sums are
    ``((k1 + 2 k2) + 2 k3) + k4`` in this order, the textbook RK4 combination.
    """
    gx, gy, gz = g[0], g[1], g[2]
    half = 0.5 * dt
    sixth = dt / 6.0
    for b in prange(y.shape[0]):
        yb = y[b]
        kd = k_drag[b]
        v = np.empty((3, BLOCK))  # the stage velocity
        acc = np.empty((6, BLOCK))  # the step sums k1 + 2 k2 + 2 k3 (+ k4 at the end)
        for _ in range(steps):
            for i in range(BLOCK):  # stage 1, at y
                vx, vy, vz = yb[3, i], yb[4, i], yb[5, i]
                ax, ay, az = _acceleration(kd[i], vx, vy, vz, gx, gy, gz)
                acc[0, i], acc[1, i], acc[2, i] = vx, vy, vz
                acc[3, i], acc[4, i], acc[5, i] = ax, ay, az
                v[0, i], v[1, i], v[2, i] = vx + half * ax, vy + half * ay, vz + half * az
            for stage in range(1, 3):  # stages 2 and 3
                h = dt if stage == 2 else half
                for i in range(BLOCK):
                    vx, vy, vz = v[0, i], v[1, i], v[2, i]
                    ax, ay, az = _acceleration(kd[i], vx, vy, vz, gx, gy, gz)
                    acc[0, i] += 2.0 * vx
                    acc[1, i] += 2.0 * vy
                    acc[2, i] += 2.0 * vz
                    acc[3, i] += 2.0 * ax
                    acc[4, i] += 2.0 * ay
                    acc[5, i] += 2.0 * az
                    v[0, i], v[1, i], v[2, i] = yb[3, i] + h * ax, yb[4, i] + h * ay, yb[5, i] + h * az
            for i in range(BLOCK):  # stage 4 and the new state
                vx, vy, vz = v[0, i], v[1, i], v[2, i]
                ax, ay, az = _acceleration(kd[i], vx, vy, vz, gx, gy, gz)
                yb[0, i] += sixth * (acc[0, i] + vx)
                yb[1, i] += sixth * (acc[1, i] + vy)
                yb[2, i] += sixth * (acc[2, i] + vz)
                yb[3, i] += sixth * (acc[3, i] + ax)
                yb[4, i] += sixth * (acc[4, i] + ay)
                yb[5, i] += sixth * (acc[5, i] + az)


def to_blocks(values: np.ndarray, fill: float = 0.0) -> np.ndarray:
    """(N, C) rows to (ceil(N / BLOCK), C, BLOCK) blocks, padded with ``fill``.

    >>> to_blocks(np.ones((3, 2))).shape
    (1, 2, 64)
    """
    n, c = values.shape
    nb = -(-n // BLOCK)
    out = np.full((nb * BLOCK, c), fill, dtype=np.float64)
    out[:n] = values
    return np.ascontiguousarray(out.reshape(nb, BLOCK, c).transpose(0, 2, 1))


def rk4_point_mass_drag(states: np.ndarray, mass: np.ndarray, cd_area: np.ndarray,
                        gravity: tuple[float, float, float], density: float, dt: float,
                        steps: int) -> np.ndarray:  # fmt: skip
    """Take ``steps`` RK4 steps of ``dt`` for N point masses; returns the (N, 6) final states.

    Parameters
    ----------
    states : array, shape (N, 6)
        Position and velocity, global frame.
    mass, cd_area : arrays, shape (N,)
        Mass (kg) and drag area ``Cd S`` (m^2) of every body.
    gravity : 3 floats
        Uniform gravitational acceleration, m/s^2.
    density : float
        Air density, kg/m^3 (still air).
    """
    y0 = finite_array(states, "states")
    if y0.ndim != 2 or y0.shape[1] != 6:
        raise InvalidValueError(f"states must have shape (N, 6), got shape {y0.shape}")
    n = y0.shape[0]
    m = finite_array(mass, "mass", shape=(n,))
    if np.any(m <= 0.0):
        raise InvalidValueError("every mass must be positive")
    k = 0.5 * finite_float(density, "density") * finite_array(cd_area, "cd_area", shape=(n,)) / m
    blocks = to_blocks(y0)
    k_blocks = to_blocks(k[:, None])[:, 0, :].copy()
    g = finite_array(gravity, "gravity", shape=(3,))
    _rk4_blocks(blocks, k_blocks, g, positive_float(dt, "dt"), int(steps))
    return blocks.transpose(0, 2, 1).reshape(-1, 6)[:n].copy()
