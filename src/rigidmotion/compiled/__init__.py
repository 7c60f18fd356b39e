"""The compiled engine (numba): the Python path's tableaus, step-control core, layout,
chart and equations of motion, jitted together with compiled force models.

See ``docs/compiled.md``. Needs numba (the ``compiled`` extra).
"""

from __future__ import annotations

from ._jit import njit
from ._loop import ALL_FEATURES, Features
from .api import GROUND_IMPACT, CompiledResult, apogee, engine_for, engine_of_run, simulate_compiled
from .batch import BatchResult, pad_parameters, simulate_batch
from .engine import MODEL_OUTPUTS, make_engine
from .models import StandardModel, no_probes, standard_model

__all__ = [
    "ALL_FEATURES",
    "GROUND_IMPACT",
    "MODEL_OUTPUTS",
    "BatchResult",
    "CompiledResult",
    "Features",
    "StandardModel",
    "apogee",
    "engine_for",
    "engine_of_run",
    "make_engine",
    "njit",
    "no_probes",
    "pad_parameters",
    "simulate_batch",
    "simulate_compiled",
    "standard_model",
]
