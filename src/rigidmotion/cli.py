"""The ``rigidmotion`` command line (also ``python -m rigidmotion``).

Commands::

    rigidmotion run [SCENARIO] [--output DIR] [--no-plots] [--overwrite]
                                                             run a scenario (default: the built-in example)
    rigidmotion validate SCENARIO                            check a scenario without running it
    rigidmotion methods                                      list the integration methods
    rigidmotion example [NAME] [--output DIR] [--force]      write an example scenario to start from

Exit codes: 0 success, 2 bad input (every problem is printed to standard error, one
per line), 1 failure during a run (or while writing its files).

>>> main(["example"])  # doctest: +ELLIPSIS
examples (write one with: rigidmotion example NAME):
  sounding-rocket ...
0
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from .aero import AIRCRAFT_AXES, MAPLEAF_AXES
from .errors import RigidMotionError, ScenarioError
from .examples import DEFAULT_EXAMPLE, example_names, example_text, load_example, write_example
from .integrate.registry import methods
from .launch import nose_angles
from .scenario import Scenario, load_scenario
from .scenario.folder import OutputFolderError, check_output_folder, replace_output_folder
from .scenario.outputs import write_body_trajectories, write_outputs
from .scenario.summary import format_summary, summarize
from .simulation.engines import load_engine

__all__ = ["EXIT_BAD_INPUT", "EXIT_OK", "EXIT_RUN_FAILED", "build_parser", "main"]

EXIT_OK = 0
EXIT_RUN_FAILED = 1
EXIT_BAD_INPUT = 2
DEFAULT_OUTPUT = "rigidmotion-output"


def _error(message: str) -> None:
    for line in str(message).splitlines() or [""]:
        print(line, file=sys.stderr)


def _load(path: str | None) -> Scenario:
    """The scenario at ``path`` (default: the built-in example); ScenarioError if it is bad.

    The TOML parser recurses once per nesting level: a file nested thousands of levels
    deep exhausts Python's stack, which is reported as a problem of the file.
    """
    if path is None:
        return load_example(DEFAULT_EXAMPLE)
    try:
        return load_scenario(path)
    except RecursionError:
        raise ScenarioError(
            f"{path}: not a usable scenario: its tables or arrays are nested too deeply to read"
        ) from None


def _run(args: argparse.Namespace) -> int:
    try:
        scenario = _load(args.scenario)
        run = scenario.build()
    except ScenarioError as exc:
        _error(str(exc))
        return EXIT_BAD_INPUT
    except RigidMotionError as exc:
        _error(f"{args.scenario or '<built-in example>'}: {exc}")
        return EXIT_BAD_INPUT
    try:
        output = check_output_folder(args.output, overwrite=args.overwrite)
        output.parent.mkdir(parents=True, exist_ok=True)
    except OutputFolderError as exc:
        _error(f"--output: {exc}")
        return EXIT_BAD_INPUT
    except OSError as exc:
        _error(f"--output {args.output!r}: cannot create the output folder: {exc.strerror or exc}")
        return EXIT_BAD_INPUT
    label = "built-in example" if args.scenario is None else args.scenario
    if args.engine is not None:
        run.simulation.engine = args.engine
    try:
        choice, plan = run.simulation.choose_engine()
    except RigidMotionError as exc:  # --engine compiled on a model that does not compile, or no numba
        _error(f"{label}: {exc}")
        return EXIT_BAD_INPUT
    print(f"running {scenario.name} ({label}) on the {choice.describe()} engine ...", file=sys.stderr)
    if plan is not None:
        load_engine(plan, run.simulation)  # the first run ever compiles it (says so); not timed below
    _import_what_runs_need()
    start = time.perf_counter()
    try:
        result = run.run()
    except Exception as exc:  # any failure inside the run: report it, exit 1
        reached = getattr(run.simulation, "time", None) if run.flight is not None else run.body.time
        _error(f"{label}: the run failed at t = {reached!r} s: {type(exc).__name__}: {exc}")
        return EXIT_RUN_FAILED
    elapsed = time.perf_counter() - start
    try:
        summary = summarize(result, run, scenario)
        summary["run_time_s"] = elapsed
        notes: list[str] = []

        def write(folder: Path) -> list[Path]:
            files, more = write_outputs(
                scenario.data["output"], result.trajectory, summary, folder, plots=not args.no_plots
            )
            notes.extend(more)
            bodies = getattr(result, "trajectories", None)
            if bodies:  # a flight with separations: every other body's trajectory too
                extra, more = write_body_trajectories(scenario.data["output"], bodies, result.main, folder)
                files += extra
                notes.extend(more)
            return files

        described = {"scenario": scenario.name, "source": label, "reason": result.reason}
        written = replace_output_folder(output, write, described)
    except Exception as exc:  # writing the results failed (disk full, permissions, ...)
        _error(f"{label}: writing the results to {str(output)!r} failed: {type(exc).__name__}: {exc}")
        return EXIT_RUN_FAILED
    print(format_summary(summary))
    print(f"wrote {len(written)} files to {output}:")
    for path in written:
        print(f"  {path.name}")
    for note in notes:
        print(f"note: {note}", file=sys.stderr)
    return EXIT_OK


def _import_what_runs_need() -> None:
    """Import, before the clock starts, what a run imports on first use.

    Event location imports ``scipy.optimize`` on its first call (about 0.5 s, once per
    process); the printed run time measures the run, not that import.
    """
    with contextlib.suppress(ImportError):
        importlib.import_module("scipy.optimize")


def _validate(args: argparse.Namespace) -> int:
    try:
        scenario = _load(args.scenario)
    except ScenarioError as exc:
        _error(str(exc))
        return EXIT_BAD_INPUT
    print(f"{args.scenario}: valid ({scenario.name}, {scenario.kind})")
    if scenario.kind == "6dof":  # says where the nose points: "euler_deg pitch 85" flies almost flat
        axes_name = scenario.data["body"]["axes"]
        axes = AIRCRAFT_AXES if axes_name == "aircraft" else MAPLEAF_AXES
        elevation, azimuth = nose_angles(scenario.build().body.state.orientation, axes)
        print(f"  initial nose: elevation {elevation:.2f} deg above the horizontal, "
              f"azimuth {azimuth:.2f} deg clockwise from north ({axes_name} axes)")  # fmt: skip
    return EXIT_OK


def _methods(args: argparse.Namespace) -> int:
    rows = [("name", "order", "embedded", "stages", "adaptive", "aliases")]
    for m in methods():
        rows.append((m.name, str(m.order), str(m.embedded_order or "-"), str(m.stages),
                     "yes" if m.adaptive else "no", ", ".join(m.aliases)))  # fmt: skip
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    for row in rows:
        print("  ".join(cell.ljust(width) for cell, width in zip(row, widths, strict=True)).rstrip())
    return EXIT_OK


def _describe_examples(stream: Any) -> None:
    print("examples (write one with: rigidmotion example NAME):", file=stream)
    width = max(len(name) for name in example_names())
    for name in example_names():
        description = load_example(name).data["scenario"]["description"] or ""
        print(f"  {name:<{width}}  {description}", file=stream)


def _example(args: argparse.Namespace) -> int:
    if args.name is None:
        _describe_examples(sys.stdout)
        return EXIT_OK
    if args.name not in example_names():
        _error(f"unknown example {args.name!r}")
        _describe_examples(sys.stderr)
        return EXIT_BAD_INPUT
    if args.print:
        print(example_text(args.name), end="")
        return EXIT_OK
    try:
        written = write_example(args.name, args.output, overwrite=args.force)
    except RigidMotionError as exc:
        _error(f"{exc} (use --force to overwrite)")
        return EXIT_BAD_INPUT
    except OSError as exc:
        _error(f"cannot write the example into {args.output!r}: {exc.strerror or exc}")
        return EXIT_BAD_INPUT
    for path in written:
        print(f"wrote {path}")
    print(f"run it with: rigidmotion run {written[0]}")
    return EXIT_OK


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The argument parser of the command line.

    ``command`` names the sub-command about to run: of the sub-commands defined in other
    packages (``verify``, ``montecarlo``), only that one is then added (none for ``run``
    and the others of this module), so that a command does not import another's modules
    (``montecarlo`` does not import the NASA check-cases). None (the top-level help), or a
    name that is not a sub-command (whose error lists them), adds every sub-command.
    """
    from . import __version__

    parser = argparse.ArgumentParser(
        prog="rigidmotion", description="Rigid-body motion simulations from TOML scenario files."
    )
    parser.add_argument("--version", action="version", version=f"rigidmotion {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    run = commands.add_parser("run", help="run a scenario (default: the built-in sounding-rocket example)")
    run.add_argument("scenario", nargs="?", help="scenario TOML file (default: the built-in example)")
    run.add_argument("-o", "--output", default=DEFAULT_OUTPUT,
                     help=f"output folder (default: ./{DEFAULT_OUTPUT})")  # fmt: skip
    run.add_argument("--no-plots", action="store_true", help="do not draw the PNG plots")
    run.add_argument("--engine", choices=("auto", "python", "compiled"),
                     help="auto: the compiled engine when numba is installed and the scenario compiles, "
                          "else the Python path; python or compiled to choose one (default: the "
                          "scenario's integrator.engine, itself auto by default)")  # fmt: skip
    run.add_argument("--overwrite", action="store_true",
                     help="replace the output folder even if it holds files other than a run's "
                          "results (the whole folder is replaced)")  # fmt: skip
    run.set_defaults(handler=_run)
    validate = commands.add_parser("validate", help="check a scenario file without running it")
    validate.add_argument("scenario", help="scenario TOML file")
    validate.set_defaults(handler=_validate)
    listing = commands.add_parser("methods", help="list the integration methods")
    listing.set_defaults(handler=_methods)
    example = commands.add_parser("example", help="write an example scenario file to start from")
    example.add_argument("name", nargs="?", help="example name (omit to list them)")
    example.add_argument("-o", "--output", default=".", help="folder to write into (default: .)")
    example.add_argument("--force", action="store_true", help="overwrite existing files")
    example.add_argument("--print", action="store_true", help="print the scenario instead of writing it")
    example.set_defaults(handler=_example)
    packaged = {"verify": _add_verify, "montecarlo": _add_montecarlo}
    every = command not in (*commands.choices, *packaged)  # None, or not a command: argparse lists all
    for name, add in packaged.items():
        if every or command == name:
            add(commands)
    return parser


def _add_montecarlo(commands: Any) -> None:
    """The ``montecarlo`` sub-command (dispersed ensembles), from :mod:`rigidmotion.montecarlo`."""
    from .montecarlo.cli import add_parser, run_from_args

    add_parser(commands).set_defaults(handler=run_from_args)


def _add_verify(commands: Any) -> None:
    """The ``verify`` sub-command (NASA check-cases), from :mod:`rigidmotion.verify`."""
    from .verify.command import add_parser, run_from_args

    add_parser(commands).set_defaults(handler=run_from_args)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line with ``argv`` (default: ``sys.argv[1:]``); returns the exit code."""
    words = list(sys.argv[1:] if argv is None else argv)
    command = next((word for word in words if not word.startswith("-")), None)
    args = build_parser(command).parse_args(words)
    return args.handler(args)
