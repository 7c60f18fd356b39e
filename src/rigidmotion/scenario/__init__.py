"""Scenario files (TOML): a declarative description of a simulation, without code.

:func:`load_scenario` reads and validates a file, collecting every mistake (unknown
keys with a "did you mean", wrong types, missing values, non-physical values,
unknown names) into one :class:`~rigidmotion.errors.ScenarioError`; a valid
:class:`Scenario` builds and runs the simulation it describes. The keys are listed
in ``docs/scenarios.md``.

>>> text = '[body]\\nkind = "3dof"\\nmass = 2.0\\n[initial]\\nposition = [0, 0, 100]\\n[end]\\nt_end = 5.0'
>>> scenario = parse_scenario(text, "drop.toml")
>>> scenario.kind, scenario.data["integrator"]["method"]
('3dof', 'RK45')
"""

from .build import ScenarioRun
from .checks import Source
from .core import Scenario, load_scenario, parse_scenario, scenario_from_dict
from .validate import Problem

__all__ = [
    "Problem",
    "Scenario",
    "ScenarioRun",
    "Source",
    "load_scenario",
    "parse_scenario",
    "scenario_from_dict",
]
