"""NASA's atmospheric 6-DoF check-cases, flown in ECI, and the ``verify`` command.

* :mod:`~rigidmotion.verify.flight` -- a 6-DoF body flown in Earth-centred inertial
  axes over a chosen Earth model: :class:`GeodeticInitialState` (initial conditions as
  flight engineers give them), :class:`AirMassVelocity` (the air turning with the Earth
  plus a wind in NED), :class:`EciAerodynamics` (drag and damping moments),
  :class:`EciVehicle`, :class:`EciFlight`;
* :mod:`~rigidmotion.verify.cases` -- check-cases 1 to 10 of NASA/TM-2015-218675
  (:func:`check_case`);
* :mod:`~rigidmotion.verify.f16cases`, :mod:`~rigidmotion.verify.aircraft`,
  :mod:`~rigidmotion.verify.trim`, :mod:`~rigidmotion.verify.autopilot` -- NASA's F-16 check-cases
  11, 13.1-13.4, 15 and 16: the aircraft, its trim and its control laws;
  :mod:`~rigidmotion.verify.compiled_f16` flies them on the compiled engine;
* :mod:`~rigidmotion.verify.columns` -- trajectories in the study's column names and
  English units, read and written as CSV;
* :mod:`~rigidmotion.verify.compare` -- deviations from the published simulators'
  median against their spread (every case with a reference table: 1-11, 13.1-13.4);
* :mod:`~rigidmotion.verify.report` -- the text tables;
* :mod:`~rigidmotion.verify.command` -- ``rigidmotion verify [CASE ...]``
  (:func:`main`, :func:`add_parser`, :func:`run_from_args`).

See ``docs/verification.md``.

>>> from rigidmotion.verify import run_check_case
>>> run = run_check_case(2)
>>> run.comparison.passed
True
"""

from __future__ import annotations

from .._lazy import lazy_exports

#: Where each public name lives, imported on first access (see :mod:`rigidmotion._lazy`).
_EXPORTS = {
    ".cases": (
        "BRICK", "CASE_DURATION", "DAMPED_BRICK", "DRAG_SPHERE", "SPHERE", "CheckCase", "check_case",
        "check_case_numbers",
    ),
    ".columns": ("STUDY_COLUMNS", "read_study_csv", "study_columns", "write_study_csv"),
    ".command": (
        "DEFAULT_F16_CASES", "SAMPLE_INTERVAL", "CaseRun", "add_parser", "configure_parser", "default_cases",
        "main", "output_file_name", "run_check_case", "run_from_args",
    ),
    ".compare": (
        "ATTITUDE", "COMPARED_QUANTITIES", "FLOORS", "GAS_CONSTANT_SPREAD", "RELATIVE_FLOORS",
        "VECTOR_QUANTITIES", "CaseComparison", "Deviation", "QuantityComparison", "compare_with_reference",
    ),
    ".flight": (
        "DAMPING_RATES", "AirMassVelocity", "EciAerodynamics", "EciFlight", "EciVehicle",
        "GeodeticInitialState", "sample_times",
    ),
    ".report": ("format_comparison", "format_final_states", "format_summary"),
}  # fmt: skip
#: Its modules, read as attributes on first access.
_SUBMODULES = (
    "aircraft", "autopilot", "cases", "columns", "command", "compare", "compiled_f16", "f16cases", "flight",
    "report", "trim",
)  # fmt: skip

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, _SUBMODULES)
__all__ = [
    "ATTITUDE",
    "BRICK",
    "CASE_DURATION",
    "COMPARED_QUANTITIES",
    "DAMPED_BRICK",
    "DAMPING_RATES",
    "DEFAULT_F16_CASES",
    "DRAG_SPHERE",
    "FLOORS",
    "GAS_CONSTANT_SPREAD",
    "RELATIVE_FLOORS",
    "SAMPLE_INTERVAL",
    "SPHERE",
    "STUDY_COLUMNS",
    "VECTOR_QUANTITIES",
    "AirMassVelocity",
    "CaseComparison",
    "CaseRun",
    "CheckCase",
    "Deviation",
    "EciAerodynamics",
    "EciFlight",
    "EciVehicle",
    "GeodeticInitialState",
    "QuantityComparison",
    "add_parser",
    "check_case",
    "check_case_numbers",
    "compare_with_reference",
    "configure_parser",
    "default_cases",
    "format_comparison",
    "format_final_states",
    "format_summary",
    "main",
    "output_file_name",
    "read_study_csv",
    "run_check_case",
    "run_from_args",
    "sample_times",
    "study_columns",
    "write_study_csv",
]
