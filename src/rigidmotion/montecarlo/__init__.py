"""Monte Carlo ensembles of scenarios: dispersions, reproducible seeds, executors, Parquet results.

See ``docs/montecarlo.md``. Results need pyarrow (the ``montecarlo`` extra); Dask
executors need ``dask[distributed]``; plots need matplotlib.
"""

from __future__ import annotations

from .._lazy import lazy_exports

#: Where each public name lives, imported on first access (see :mod:`rigidmotion._lazy`).
_EXPORTS = {
    "._lock": ("EnsembleLockedError",),
    "._storage": ("read_results", "read_table"),
    ".chunks": ("ChunkTask", "run_chunk", "run_scenarios", "validated_scenario"),
    ".cli": ("add_parser", "run_from_args"),
    ".dispersions": (
        "Dispersion", "Normal", "TruncatedNormal", "Uniform", "UserSampler", "apply_dispersions",
        "dispersion_from_dict",
    ),
    ".ensemble": ("COLUMNS", "run_ensemble", "run_one"),
    ".executors": ("DaskExecutor", "Executor", "InProcessExecutor", "ProcessExecutor", "get_executor"),
    ".fingerprint": ("describe_changes", "ensemble_fingerprint"),
    ".plan": ("DispersionPlan", "dispersion_plan"),
    ".progress": ("EnsembleProgress",),
    ".statistics": ("dispersion_ellipse", "plot_ensemble", "summarize"),
}  # fmt: skip
#: Its modules, read as attributes on first access.
_SUBMODULES = (
    "_lock", "_storage", "batching", "chunks", "cli", "dispersions", "ensemble", "executors", "fingerprint",
    "frozen", "plan", "planned", "progress", "statistics",
)  # fmt: skip

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, _SUBMODULES)
__all__ = [
    "COLUMNS",
    "ChunkTask",
    "DaskExecutor",
    "Dispersion",
    "DispersionPlan",
    "EnsembleLockedError",
    "EnsembleProgress",
    "Executor",
    "InProcessExecutor",
    "Normal",
    "ProcessExecutor",
    "TruncatedNormal",
    "Uniform",
    "UserSampler",
    "add_parser",
    "apply_dispersions",
    "describe_changes",
    "dispersion_ellipse",
    "dispersion_from_dict",
    "dispersion_plan",
    "ensemble_fingerprint",
    "get_executor",
    "plot_ensemble",
    "read_results",
    "read_table",
    "run_chunk",
    "run_ensemble",
    "run_from_args",
    "run_one",
    "run_scenarios",
    "summarize",
    "validated_scenario",
]
