"""The ``rigidmotion montecarlo SCENARIO --runs N`` sub-command.

Exit codes: 0 success (also when some runs failed or drew an invalid scenario:
they are counted in the summary), 2 bad input, 130 interrupted (Ctrl-C; the
finished runs are saved and the message gives the command that resumes).
"""

from __future__ import annotations

import argparse
import json
import shlex
import sys
import tomllib
from pathlib import Path
from typing import Any

from ..errors import RigidMotionError

__all__ = ["DESCRIPTION", "EPILOG", "add_parser", "configure_parser", "load_dispersions", "run_from_args"]

EXIT_OK = 0
EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130

DESCRIPTION = """\
Run a Monte Carlo ensemble of a scenario: each run draws the dispersed values
from its own seed, runs the scenario and records one row (apogee and impact from
the located events) in a Parquet file. Finished runs are saved as they come;
rerun the same command to resume an interrupted ensemble, or to check a finished
one. Changing the scenario, its data files, the dispersions, the seed or the run
count before the ensemble is finished is refused (the message says what changed)."""

EPILOG = """\
dispersions file:
  A TOML file with one table per dispersed value, named by its dotted path in
  the scenario (table keys, and list indices counted from 0). Each table has a
  kind and its parameters; "mean" defaults to the value in the scenario:
    kind = "normal"            std, mean
    kind = "uniform"           low, high
    kind = "truncated_normal"  std, low, high, mean
  Example:
    ["body.mass"]
    kind = "normal"
    std = 0.2

    ["initial.euler_deg.1"]
    kind = "uniform"
    low = 3.0
    high = 5.0

  A draw that makes the scenario invalid (a negative mass, a value out of its
  allowed range) is recorded as an "invalid" run with the reason; the ensemble
  goes on.

output:
  The results file (default montecarlo.parquet) and beside it
  <file>.manifest.json (its SHA-256 and settings); while the ensemble runs,
  <file>.parts/ holds the finished runs and a lock against a second writer.
  The JSON summary goes to standard output, progress to standard error."""


def configure_parser(parser: argparse.ArgumentParser) -> None:
    """Add the options of the sub-command to ``parser``."""
    parser.add_argument("scenario", help="scenario TOML file")
    parser.add_argument("--runs", type=int, required=True, help="number of runs in the ensemble")
    parser.add_argument("--seed", type=int, default=0, help="master seed of the draws (default 0)")
    parser.add_argument(
        "--dispersions", metavar="FILE", help="TOML file of dispersions (format below; default: none)"
    )
    parser.add_argument("-o", "--output", default="montecarlo.parquet", metavar="FILE",
                        help="results file (default montecarlo.parquet); rerun to resume")  # fmt: skip
    parser.add_argument("--executor", choices=("processes", "inprocess", "dask"), default="processes",
                        help="where runs execute: local worker processes (default), this process only, "
                             "or a Dask cluster (needs --scheduler)")  # fmt: skip
    parser.add_argument("--workers", type=int, help="local worker processes (default: the CPU count)")
    parser.add_argument("--chunk-size", type=int, metavar="N",
                        help="runs per task sent to a worker (default: up to 8, or 64 when the draws map "
                             "to the compiled parameters); results do not depend on it")  # fmt: skip
    parser.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="Dask scheduler address, e.g. tcp://host:8786 (with --executor dask)",
    )
    parser.add_argument("--plot", metavar="FILE", help="write the impact and apogee plot to this PNG file")
    parser.add_argument("-q", "--quiet", action="store_true", help="no progress output")


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add the ``montecarlo`` sub-command to an ``argparse`` sub-parsers object; returns its parser.

    Dispatch with :func:`run_from_args` (the parser also sets ``montecarlo_handler`` to it).

    >>> root = argparse.ArgumentParser(prog="rigidmotion")
    >>> _ = add_parser(root.add_subparsers(dest="command"))
    >>> root.parse_args(["montecarlo", "s.toml", "--runs", "3"]).runs
    3
    """
    parser = subparsers.add_parser("montecarlo", help="run a Monte Carlo ensemble of a scenario",
                                   description=DESCRIPTION, epilog=EPILOG,
                                   formatter_class=argparse.RawDescriptionHelpFormatter)  # fmt: skip
    configure_parser(parser)
    parser.set_defaults(montecarlo_handler=run_from_args)
    return parser


def load_dispersions(path: str | None) -> dict[str, Any]:
    """The dispersions of a TOML file (see :data:`EPILOG`)."""
    from .dispersions import dispersion_from_dict

    if path is None:
        return {}
    try:
        data = tomllib.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise RigidMotionError(f"--dispersions {path!r}: cannot read it: {exc}") from None
    out = {}
    for key, spec in data.items():
        if not isinstance(spec, dict):
            raise RigidMotionError(
                f"--dispersions {path!r}: {key!r} must be a table with a kind, got {spec!r}"
            )
        try:
            out[key] = dispersion_from_dict(spec)
        except RigidMotionError as exc:
            raise RigidMotionError(f"--dispersions {path!r}: [{key!r}]: {exc}") from None
    return out


def _executor(args: argparse.Namespace) -> Any:
    if args.executor != "dask":
        return args.executor
    if not args.scheduler:
        raise RigidMotionError("--executor dask needs --scheduler ADDRESS (e.g. tcp://host:8786)")
    from .executors import DaskExecutor

    try:
        return DaskExecutor(args.scheduler)
    except ImportError:
        raise RigidMotionError(
            "--executor dask needs dask.distributed: pip install 'dask[distributed]'"
        ) from None
    except (OSError, TimeoutError, ValueError) as exc:
        raise RigidMotionError(f"--scheduler {args.scheduler!r}: cannot connect: {exc}") from None


def resume_command(args: argparse.Namespace) -> str:
    """The command line that resumes the ensemble of ``args`` (shell-quoted)."""
    words = ["rigidmotion", "montecarlo", args.scenario, "--runs", str(args.runs), "--seed", str(args.seed)]
    if args.dispersions:
        words += ["--dispersions", args.dispersions]
    words += ["-o", args.output, "--executor", args.executor]
    for option, value in (("--workers", args.workers), ("--chunk-size", args.chunk_size),
                          ("--scheduler", args.scheduler)):  # fmt: skip
        if value is not None:
            words += [option, str(value)]
    return shlex.join(words)


def _run(args: argparse.Namespace) -> Path:
    from ..scenario import load_scenario
    from .ensemble import run_ensemble

    scenario = load_scenario(args.scenario)
    dispersions = load_dispersions(args.dispersions)
    executor = _executor(args)
    try:
        return run_ensemble(scenario, dispersions, args.runs, args.seed, args.output, executor=executor,
                            workers=args.workers, chunk_size=args.chunk_size,
                            progress=not args.quiet)  # fmt: skip
    finally:
        if hasattr(executor, "close"):
            executor.close()


def run_from_args(args: argparse.Namespace) -> int:
    """Run the sub-command for parsed ``args``; prints a JSON summary; returns the exit code."""
    from ._storage import read_results, read_table, saved_runs
    from .statistics import plot_ensemble, summarize

    try:
        output = _run(args)
        results = read_table(output)  # a pyarrow Table: pandas only for a plot
    except KeyboardInterrupt:
        saved = saved_runs(args.output)
        print(f"\nrigidmotion montecarlo: interrupted; {saved} of {args.runs} runs are saved "
              f"(in {args.output}.parts). Resume with:\n  {resume_command(args)}",
              file=sys.stderr)  # fmt: skip
        return EXIT_INTERRUPTED
    except (RigidMotionError, ValueError, TypeError, OSError) as exc:
        print(f"rigidmotion montecarlo: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    print(f"complete: {len(results)} runs in {output}", file=sys.stderr)
    summary = summarize(results)
    print(json.dumps({"output": str(output), **summary}, indent=2))
    if args.plot:
        plot_ensemble(read_results(output), path=args.plot)
    return EXIT_OK
