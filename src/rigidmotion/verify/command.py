"""``rigidmotion verify [CASE ...]``: fly NASA's check-cases and compare with the published data.

For each requested case (default: :func:`default_cases`, every case with published data: the
atmospheric cases 1-10, the F-16's trimmed flight, 11, and its autopilot steps 13.1-13.4) the
command flies the case (any built-in one can be named: 1-11, 13.1-13.4, 15, 16), writes
the trajectory with the study's column names and units (``Atmos_NN_rigidmotion.csv``,
every 0.1 s) into the output folder, and, for the cases with shipped reference values
(1-11, 13.1-13.4), judges it against every published simulator of the case at every
tabulated time (:func:`~rigidmotion.verify.compare.compare_with_reference`): it prints,
per quantity, the worst deviation from the simulators' median next to the allowed one,
then a summary of the judged cases and the state of every case at its end.

Exit status: 0 when every judged case passes, 1 when one fails or when a case named on
the command line has no reference data (unless ``--no-compare``), 2 for a usage error, a
case that cannot be run or an output folder that cannot be written.

Hooking it into a larger command line::

    subparsers = parser.add_subparsers(dest="command")
    verify_parser = rigidmotion.verify.add_parser(subparsers)   # adds "verify"
    ...
    args = parser.parse_args(argv)
    if args.command == "verify":
        return rigidmotion.verify.run_from_args(args)           # an int exit status
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from ..earth.nesc_reference import nesc_file_label
from ..errors import RigidMotionError
from ..simulation.trajectory import Trajectory
from .cases import CheckCase, check_case, check_case_numbers
from .columns import study_columns, write_study_csv
from .compare import CaseComparison, compare_with_reference
from .f16cases import F16_CASE_LABELS
from .flight import DAMPING_RATES
from .report import format_comparison, format_final_states, format_summary

__all__ = [
    "DEFAULT_F16_CASES",
    "SAMPLE_INTERVAL",
    "CaseRun",
    "add_parser",
    "configure_parser",
    "default_cases",
    "main",
    "output_file_name",
    "run_check_case",
    "run_from_args",
]

SAMPLE_INTERVAL = 0.1
"""Output sampling of the trajectories, s (that of the published data)."""
DEFAULT_OUTPUT_DIR = "rigidmotion-verify"
DEFAULT_F16_CASES: tuple[str, ...] = ("11", "13.1", "13.2", "13.3", "13.4")
"""The F-16 cases flown by ``verify`` without arguments: every one with published data (15 and
16 have none; they fly when named, with ``--no-compare``)."""


def default_cases() -> tuple[int | str, ...]:
    """The cases ``verify`` flies without arguments: 1-10 and :data:`DEFAULT_F16_CASES`."""
    return (*check_case_numbers(), *DEFAULT_F16_CASES)


def _built_in() -> dict[str, int | str]:
    return {**{str(n): n for n in check_case_numbers()}, **{label: label for label in F16_CASE_LABELS}}

_DESCRIPTION = (
    "Fly NASA's atmospheric 6-DoF check-cases (NASA/TM-2015-218675) and judge them against every "
    "published simulator. Writes each trajectory in the study's columns and units; for each case with "
    "reference data prints |ours - median| against the simulators' spread (every 1 s). Exit status 0 "
    "when every judged case passes, 1 otherwise."
)


@dataclass(frozen=True)
class CaseRun:
    """One check-case flown: its trajectory, its study columns and the comparison."""

    case: CheckCase
    trajectory: Trajectory
    columns: dict[str, np.ndarray]
    comparison: CaseComparison | None
    """None for cases without shipped reference values."""
    path: Path | None
    """The CSV file written (None when none was)."""


def output_file_name(number: int | str) -> str:
    """The CSV name of a case's trajectory, after the study's ``Atmos_NN_sim_KK.csv``.

    >>> output_file_name(3), output_file_name("13.1")
    ('Atmos_03_rigidmotion.csv', 'Atmos_13p1_rigidmotion.csv')
    """
    return f"Atmos_{nesc_file_label(number)}_rigidmotion.csv"


def run_check_case(number: int | str, damping_rates: str = "air", output_dir: str | Path | None = None, *,
                   judge: bool = True) -> CaseRun:  # fmt: skip
    """Fly check-case ``number``, judge it (cases with reference data, unless not ``judge``) and
    write it (when ``output_dir``).

    The judgement compares every quantity the reference table and our study columns share
    at every tabulated time; quantities we do not produce are listed in
    ``comparison.missing``.

    Examples
    --------
    >>> run = run_check_case(1)
    >>> run.comparison.passed, round(float(run.columns["altitudeMsl_ft"][-1]), 3)
    (True, 15598.904)
    """
    case = check_case(number)
    flight = case.flight(damping_rates=damping_rates)
    trajectory = flight.run(case.duration, SAMPLE_INTERVAL)
    columns = study_columns(flight, trajectory)
    judged = judge and case.has_reference
    comparison = compare_with_reference(number, columns, require_all=False) if judged else None
    path = None
    if output_dir is not None:
        path = write_study_csv(Path(output_dir) / output_file_name(number), columns)
    return CaseRun(case, trajectory, columns, comparison, path)


def _case_number(text: str) -> int | str:
    """The built-in case number spelled ``text`` (``"4"``, ``"13.1"``)."""
    numbers = _built_in()
    choices = ", ".join(numbers)
    label = text.strip()
    if label in numbers:
        return numbers[label]
    try:
        float(label)
    except ValueError:
        raise argparse.ArgumentTypeError(f"a check-case is a number ({choices}), got {text!r}") from None
    raise argparse.ArgumentTypeError(f"there is no check-case {label}; choose from {choices}")


def configure_parser(parser: argparse.ArgumentParser) -> argparse.ArgumentParser:
    """Add the ``verify`` arguments to ``parser`` (returned)."""
    parser.add_argument("cases", nargs="*", type=_case_number, metavar="CASE",
                        help="check-case numbers: 1-11, 13.1-13.4, 15, 16 (default: 1-11 and 13.1-13.4, "
                             "every case with published data)")  # fmt: skip
    parser.add_argument(
        "-o",
        "--output-dir",
        default=DEFAULT_OUTPUT_DIR,
        help=f"folder for the trajectories, created if needed (default: {DEFAULT_OUTPUT_DIR})",
    )
    parser.add_argument("--no-output", action="store_true", help="do not write trajectory files")
    parser.add_argument("--no-compare", action="store_true",
                        help="fly the cases and print their states without judging them (needed to name a "
                             "case that has no reference data)")  # fmt: skip
    parser.add_argument("--damping-rates", choices=DAMPING_RATES, default="air",
                        help="body rates of the damping moments (case 3): relative to the air mass, as the "
                             "study's brick model defines them (default), or inertial")  # fmt: skip
    return parser


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add the ``verify`` sub-command to an ``argparse`` sub-parsers object; returns its parser.

    Dispatch with :func:`run_from_args` (the parser also sets ``verify_handler`` to it).
    """
    parser = subparsers.add_parser("verify", help="fly NASA's 6-DoF check-cases and compare with them",
                                   description=_DESCRIPTION)  # fmt: skip
    configure_parser(parser)
    parser.set_defaults(verify_handler=run_from_args)
    return parser


def _prepare_output(args: argparse.Namespace, err: TextIO) -> Path | None:
    if args.no_output:
        return None
    folder = Path(args.output_dir)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        print(f"rigidmotion verify: cannot create the output folder {str(folder)!r}: {exc}", file=err)
        raise
    return folder


def run_from_args(args: argparse.Namespace, out: TextIO | None = None, err: TextIO | None = None) -> int:
    """Run ``verify`` with parsed arguments; returns the exit status (0, 1 or 2)."""
    out = sys.stdout if out is None else out
    err = sys.stderr if err is None else err
    numbers = list(dict.fromkeys(args.cases)) or list(default_cases())
    no_compare = bool(getattr(args, "no_compare", False))
    try:
        folder = _prepare_output(args, err)
    except OSError:
        return 2
    runs: list[CaseRun] = []
    for number in numbers:
        try:
            run = run_check_case(number, args.damping_rates, folder, judge=not no_compare)
        except (RigidMotionError, OSError) as exc:
            print(f"rigidmotion verify: check-case {number} could not be run: {exc}", file=err)
            return 2
        runs.append(run)
        if run.comparison is not None:
            print(format_comparison(run.comparison, run.case.title), file=out)
            print(file=out)
    verdicts = {
        r.case.number: ("not judged" if no_compare else "no reference" if r.comparison is None
                        else "pass" if r.comparison.passed else "FAIL")
        for r in runs
    }  # fmt: skip
    compared = [r for r in runs if r.comparison is not None]
    if compared:
        print(format_summary([r.comparison for r in compared]), file=out)
        print(file=out)
    print(format_final_states([(r.case.number, r.columns) for r in runs], None, verdicts), file=out)
    if folder is not None:
        print(f"\ntrajectories (study columns, every {SAMPLE_INTERVAL:g} s) written to {folder}", file=out)
    if no_compare:
        print(f"verify: flew {len(runs)} check-cases (not judged: --no-compare)", file=out)
        return 0
    failed = [str(r.case.number) for r in compared if not r.comparison.passed]
    summary = f"{len(compared) - len(failed)} of {len(compared)} compared check-cases pass"
    print(f"verify: {summary}" + (f"; failed: {', '.join(failed)}" if failed else ""), file=out)
    unjudged = [str(r.case.number) for r in runs if r.comparison is None] if args.cases else []
    if unjudged:
        names = ", ".join(unjudged)
        print(f"rigidmotion verify: check-case {names} has no reference data to judge it against; add "
              "--no-compare to fly it without a verdict", file=err)  # fmt: skip
        return 1
    return 1 if failed else 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``rigidmotion verify`` / ``python -m rigidmotion.verify``; returns the exit status."""
    parser = configure_parser(argparse.ArgumentParser(prog="rigidmotion verify", description=_DESCRIPTION))
    try:
        args = parser.parse_args(None if argv is None else list(argv))
    except SystemExit as exc:  # argparse exits on --help (0) and on usage errors (2)
        return exc.code if isinstance(exc.code, int) else 2
    return run_from_args(args)
