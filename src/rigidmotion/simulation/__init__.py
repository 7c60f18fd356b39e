"""Simulation results: the :class:`Trajectory` type, its files and its plots.

:class:`Trajectory` holds the time histories of a run; ``to_csv``/``to_parquet``
write them atomically and :meth:`Trajectory.load` reads them back exactly. The
plotting functions live in :mod:`rigidmotion.simulation.plots` (matplotlib, the
``plot`` extra); DataFrames and Parquet files need the ``data`` extra.

>>> from rigidmotion.simulation import Trajectory
>>> Trajectory([0.0], [[0.0, 0.0, 100.0]], [[0.0, 0.0, 0.0]]).altitude.tolist()
[100.0]
"""

from __future__ import annotations

from .._lazy import lazy_exports

#: Where each public name lives, imported on first access (see :mod:`rigidmotion._lazy`).
_EXPORTS = {
    "._files": ("MissingDependencyError", "TrajectoryFileError", "atomic_write"),
    ".plots": ("plot_trajectory",),
    ".trajectory": ("PROBE_KINDS", "VARIABLE_KINDS", "Trajectory"),
}  # fmt: skip
#: Its modules, read as attributes on first access.
_SUBMODULES = (
    "_files", "_formats", "_interpolate", "_validate", "engines", "events", "flight", "flightpath", "plots",
    "probes", "runner", "summary", "trajectory",
)  # fmt: skip

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, _SUBMODULES)
__all__ = [
    "PROBE_KINDS",
    "VARIABLE_KINDS",
    "MissingDependencyError",
    "Trajectory",
    "TrajectoryFileError",
    "atomic_write",
    "plot_trajectory",
]
