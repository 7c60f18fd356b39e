"""Monte Carlo ensembles of scenarios: dispersions, reproducible seeds, executors, Parquet results.

See ``docs/montecarlo.md``. Results need pyarrow (the ``montecarlo`` extra); Dask
executors need ``dask[distributed]``; plots need matplotlib.
"""

from __future__ import annotations

from ._lock import EnsembleLockedError
from ._storage import read_results
from .chunks import ChunkTask, run_chunk, run_scenarios, validated_scenario
from .cli import add_parser, run_from_args
from .dispersions import (
    Dispersion,
    Normal,
    TruncatedNormal,
    Uniform,
    UserSampler,
    apply_dispersions,
    dispersion_from_dict,
)
from .ensemble import COLUMNS, run_ensemble, run_one
from .executors import DaskExecutor, Executor, InProcessExecutor, ProcessExecutor, get_executor
from .fingerprint import describe_changes, ensemble_fingerprint
from .plan import DispersionPlan, dispersion_plan
from .progress import EnsembleProgress
from .statistics import dispersion_ellipse, plot_ensemble, summarize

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
    "run_chunk",
    "run_ensemble",
    "run_from_args",
    "run_one",
    "run_scenarios",
    "summarize",
    "validated_scenario",
]
