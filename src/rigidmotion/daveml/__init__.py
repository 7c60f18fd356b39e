"""DAVE-ML (AIAA S-119) models: read them safely, evaluate them, run their check cases.

:func:`load_model` reads one ``.dml`` file into a :class:`DaveModel`;
:meth:`DaveModel.evaluate` computes every variable from the inputs (floats or NumPy
arrays) in the file's units; :meth:`DaveModel.verify` runs the file's ``checkData``.
:class:`GriddedTable` and the kernels :func:`grid_lookup` / :func:`grid_lookup_many`
are the N-D multilinear tables (numba-compilable). :class:`F16` bundles the NASA
F-16 aero, propulsion and inertia models. See docs/daveml.md.

Examples
--------
>>> model = parse_model('''<DAVEfunc>
...   <variableDef name="x" varID="x" units="ft"><isInput/></variableDef>
...   <variableDef name="y" varID="y" units="ft2">
...     <calculation><math><apply><times/><ci>x</ci><ci>x</ci></apply></math></calculation>
...   </variableDef>
... </DAVEfunc>''')
>>> model.evaluate({"x": 3.0})["y"], model.units("y")
(9.0, 'ft2')
"""

from __future__ import annotations

from .errors import DaveMLError
from .f16 import F16, F16Loads
from .model import CheckResult, DaveModel, SignalCheck, load_model, parse_model
from .tables import GriddedTable, grid_lookup, grid_lookup_many
from .ungridded import UngriddedTable

__all__ = [
    "F16",
    "CheckResult",
    "DaveMLError",
    "DaveModel",
    "F16Loads",
    "GriddedTable",
    "SignalCheck",
    "UngriddedTable",
    "grid_lookup",
    "grid_lookup_many",
    "load_model",
    "parse_model",
]
