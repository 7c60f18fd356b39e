"""Error norms for adaptive step control.

The local error estimate ``e`` of a step from ``y_n`` to ``y_{n+1}`` is measured
component by component against the tolerance scale

    ``sc_i = atol_i + rtol_i * max(|y_n,i|, |y_{n+1},i|)``

and the step is accepted when the norm of ``e / sc`` is at most 1. The functions
here are the public face of the step-control core's
:func:`~rigidmotion.integrate.control.error_scale` and
:func:`~rigidmotion.integrate.control.weighted_norm` (the one definition).

Why this choice: it is the norm of Hairer, Norsett & Wanner (*Solving ODEs I*,
Sect. II.4), used by DOPRI5/DOP853 and SciPy, so tolerances mean the same
as there. ``rtol`` bounds the error relative to the size of each component and
``atol`` takes over where a component passes through zero; per-component ``atol``
lets states that mix units (metres, radians, m/s) state a meaningful floor for each.
The root-mean-square (``"rms"``, the default) averages over components, so the
tolerance does not tighten as the state grows; the maximum norm (``"max"``) bounds
every component separately and is the stricter choice.

>>> import numpy as np
>>> rms_norm(np.array([3e-6, 4e-6]), np.array([1e-6, 1e-6]))
3.5355339059327378
>>> max_norm(np.array([3e-6, -4e-6]), np.array([1e-6, 1e-6]))
4.0
"""

from __future__ import annotations

import numpy as np

from ..errors import InvalidTypeError, UnknownNameError
from .control import NORM_MAX, NORM_RMS, make_config, weighted_norm
from .control import error_scale as _core_error_scale

__all__ = ["NORMS", "error_scale", "get_norm", "max_norm", "rms_norm", "weighted_errors"]


def error_scale(
    y_old: np.ndarray, y_new: np.ndarray, rtol: float | np.ndarray, atol: float | np.ndarray
) -> np.ndarray:
    """Tolerance scale ``atol + rtol * max(|y_old|, |y_new|)`` per component.

    >>> error_scale(np.array([1.0, -2.0]), np.array([3.0, 0.0]), 0.1, 1e-3).round(12).tolist()
    [0.301, 0.201]
    """
    y_old = np.asarray(y_old, dtype=np.float64)
    return _core_error_scale(y_old, np.asarray(y_new, dtype=np.float64), make_config(y_old.size, rtol, atol))


def rms_norm(error: np.ndarray, scale: np.ndarray) -> float:
    """Weighted root-mean-square norm ``sqrt(mean((error / scale)**2))``."""
    return weighted_norm(error, scale, NORM_RMS)


def max_norm(error: np.ndarray, scale: np.ndarray) -> float:
    """Weighted maximum norm ``max(|error / scale|)``."""
    return weighted_norm(error, scale, NORM_MAX)


def weighted_errors(error: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """The per-component weighted errors ``|error / scale|`` (for diagnostics)."""
    return np.abs(error / scale)


NORMS = {"rms": rms_norm, "max": max_norm}


def get_norm(norm: str):
    """The norm function registered as ``norm`` (``"rms"`` or ``"max"``).

    >>> get_norm("max") is max_norm
    True
    """
    if not isinstance(norm, str):
        raise InvalidTypeError(f"norm must be one of {sorted(NORMS)}, got {norm!r}")
    try:
        return NORMS[norm]
    except KeyError:
        valid = ", ".join(sorted(NORMS))
        raise UnknownNameError(f"unknown error norm {norm!r}; valid names are {valid}") from None
