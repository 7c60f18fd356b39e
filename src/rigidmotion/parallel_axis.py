"""The parallel-axis theorem in plain floats (one definition, for every caller).

:class:`~rigidmotion.inertia.Inertia` (``about``, ``from_point_masses``), the mass models
of :mod:`rigidmotion.forcemodels` (and their compiled twins, which numba compiles from this
very source: see :mod:`rigidmotion.compiled._jit`) and :mod:`rigidmotion.mapleaf` call these;
:mod:`rigidmotion.forcemodels.formulas` re-exports them. The module imports nothing of the
library, so that the inertia module, which the force models import, can import it.

>>> parallel_axis(2.0, 0.0, 0.0, 3.0)  # a point mass 3 m along z: m d^2 about x and y
(18.0, -0.0, -0.0, 18.0, -0.0, 0.0)
"""

from __future__ import annotations

__all__ = ["parallel_axis", "parallel_axis_rate"]


def parallel_axis(mass: float, dx: float, dy: float, dz: float) -> tuple[float, ...]:
    """``m (|d|^2 I - d d^T)`` as 6 unique entries ``(xx, xy, xz, yy, yz, zz)``."""
    return (
        mass * (dy * dy + dz * dz),
        -mass * dx * dy,
        -mass * dx * dz,
        mass * (dx * dx + dz * dz),
        -mass * dy * dz,
        mass * (dx * dx + dy * dy),
    )


def parallel_axis_rate(
    mass: float, mass_rate: float, dx: float, dy: float, dz: float, vx: float, vy: float, vz: float
) -> tuple[float, ...]:
    """Time derivative of :func:`parallel_axis` for ``d' = v`` and ``m' = mass_rate``.

    ``d/dt [m (|d|^2 I - d d^T)] = m' (|d|^2 I - d d^T) + m (2 (d.v) I - v d^T - d v^T)``.
    """
    dot2 = 2.0 * (dx * vx + dy * vy + dz * vz)
    return (
        mass_rate * (dy * dy + dz * dz) + mass * (dot2 - 2.0 * dx * vx),
        -mass_rate * dx * dy - mass * (vx * dy + dx * vy),
        -mass_rate * dx * dz - mass * (vx * dz + dx * vz),
        mass_rate * (dx * dx + dz * dz) + mass * (dot2 - 2.0 * dy * vy),
        -mass_rate * dy * dz - mass * (vy * dz + dy * vz),
        mass_rate * (dx * dx + dy * dy) + mass * (dot2 - 2.0 * dz * vz),
    )
