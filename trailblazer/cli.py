"""Command line: ``python -m trailblazer {build, claims, simulate, aero, study, compare}``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

# Each command imports what it needs when it runs, so that ``--help`` and the parser start
# at once (no Numba, SciPy, matplotlib or pandas before a command needs them).

__all__ = ["main", "claims_command"]


def _build(args) -> int:
    from trailblazer.publish.pipeline import BuildError, BuildInterrupted, build

    try:
        index = build(fast=args.fast, only=args.only, book=not args.no_book,
                      notebook_dir=args.notebook_dir, build_dir=args.build_dir,
                      book_dir=args.book_dir, jobs=args.jobs,
                      parameters=[tuple(pair) for pair in args.parameter or []],
                      force=args.force)
    except BuildInterrupted as exc:
        print(exc.describe(), file=sys.stderr)
        return 128 + exc.signum
    except BuildError as exc:
        print(f"build failed: {exc}", file=sys.stderr)
        return 1
    except OSError as exc:   # a read-only checkout, a full disk, a file in a folder's place
        where = f": {exc.filename}" if exc.filename else ""
        print(f"build failed: {_os_error(exc)}{where}", file=sys.stderr)
        return 1
    if index is not None:
        print(f"HTML book: {index}")
    return 0


def _claims(args) -> int:
    return claims_command(build_dir=args.build_dir, register=args.register)


def _positive_int(text: str) -> int:
    """argparse type: an integer >= 1 (``--jobs 0`` is an error, not 'the default')."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid int value: {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {value}")
    return value


def _simulate(args) -> int:
    from trailblazer.motion.scenario import simulate_command

    return simulate_command(args.scenario, args.output, progress=not args.quiet)


def _aero(args) -> int:
    from trailblazer.aerotable.command import aero_command

    return aero_command(args.body, args.output, args.scenario, workers=args.workers,
                        scheduler=args.scheduler)


def _study(args) -> int:
    from trailblazer.note.study.command import study_command

    return study_command(runs=args.runs, workers=args.workers, scheduler=args.scheduler,
                         seed=args.seed, build_dir=args.build_dir, progress=not args.quiet)


def _compare(args) -> int:
    from trailblazer.publish.compare import compare_command

    return compare_command(args.build_a, args.build_b, rtol=args.rtol, atol=args.atol)


def claims_command(build_dir: Path | None = None, register: Path | None = None) -> int:
    """``python -m trailblazer claims``: score the last build against the note.

    Checks that the build is fit to be scored (:func:`trailblazer.note.claims.build_problems`:
    it succeeded and is not older than the register), reads ``<build>/results/*.json``
    (build directory: ``build_dir`` or :func:`trailblazer.publish.export.build_dir`),
    evaluates every claim of ``register`` (default ``data/claims.csv``), prints the scorecard
    and its headline and writes ``<build>/results/scorecard.json``.

    Returns
    -------
    int
        0 when every verdict is as the register expects or better; 1 when the build is
        missing, failed or older than the register (nothing is scored), or a claim regressed,
        or a result is invalid (missing, null, NaN, infinite or of the wrong type), each named
        on stderr; 2 when the register is invalid or the build directory is not a directory.
    """
    from trailblazer.note.claims import (
        REGISTER,
        build_problems,
        format_table,
        load_claims,
        scorecard,
        write_scorecard,
    )
    from trailblazer.note.data import DataFileError
    from trailblazer.publish.export import build_dir as default_build_dir

    build = Path(build_dir) if build_dir is not None else default_build_dir()
    if build.exists() and not build.is_dir():
        print(f"claims: build directory {build} is not a directory", file=sys.stderr)
        return 2
    register_path = Path(register) if register is not None else REGISTER
    try:
        load_claims(register_path)
    except DataFileError as exc:
        print(f"claims register invalid: {exc}", file=sys.stderr)
        return 2
    refusals = build_problems(build, register_path)
    if refusals:
        for problem in refusals:
            print(f"claims: not scored: {problem}", file=sys.stderr)
        return 1
    card = scorecard(build / "results", register_path)
    print(format_table(card))
    try:
        write_scorecard(card, build)
    except OSError as exc:   # a directory or an immutable file in its place, a full disk
        print(f"claims: cannot write the scorecard {build / 'results' / 'scorecard.json'}: "
              f"{_os_error(exc)}", file=sys.stderr)
        return 1
    problems = []
    problems += [f"regression: {i} (expected {_expected(card, i)}, got {_verdict(card, i)})"
                 for i in card["regressions"]]
    problems += [f"invalid result: {m}" for m in card["invalid"]]
    problems += [f"unreadable results file: {u}" for u in card["unreadable"]]
    for item in card["improvements"]:
        print(f"improvement: {item} (expected {_expected(card, item)}, got "
              f"{_verdict(card, item)}): re-judge the register")
    for problem in card["sensitivity_problems"]:
        print(f"sensitivity entry ignored: {problem}", file=sys.stderr)
    for problem in problems:
        print(problem, file=sys.stderr)
    return 1 if problems else 0


def _os_error(exc: OSError) -> str:
    """``ENOSPC No space left on device`` and the like: the errno's name and its text."""
    import errno

    name = errno.errorcode.get(exc.errno, "") if exc.errno else ""
    return f"{name} {exc.strerror}".strip() if exc.strerror else str(exc)


def _expected(card: dict, claim_id: str) -> str:
    return next(r["expected_verdict"] for r in card["claims"] if r["id"] == claim_id)


def _verdict(card: dict, claim_id: str) -> str:
    return next(r["verdict"] for r in card["claims"] if r["id"] == claim_id)


def main(argv: list[str] | None = None) -> int:
    """Parse ``argv`` and run the chosen command; return the exit code."""
    parser = argparse.ArgumentParser(prog="python -m trailblazer", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)

    build = commands.add_parser("build", help="execute every notebook once, then build the book")
    build.add_argument("--fast", action="store_true", help="run notebooks with fast parameters")
    build.add_argument("--only", nargs="+", metavar="NAME",
                       help="execute the notebooks NAME names (a number such as 07, or a stem), "
                            "then build the book from them and the executed copies of the "
                            "others")
    build.add_argument("-p", "--parameter", nargs=2, action="append", metavar=("NAME", "VALUE"),
                       help="set a notebook parameter (papermill semantics), typed by the "
                            "notebooks' parameters cells, e.g. -p law_spread false (repeatable)")
    build.add_argument("--force", action="store_true",
                       help="execute every notebook, even those whose inputs did not change")
    build.add_argument("--no-book", action="store_true", help="run the notebooks only")
    build.add_argument("--jobs", type=_positive_int, default=None,
                       help="notebooks run at once, >= 1 (default: 2 or the number of cores)")
    build.add_argument("--notebook-dir", type=Path, default=None, help=argparse.SUPPRESS)
    build.add_argument("--book-dir", type=Path, default=None, help=argparse.SUPPRESS)
    build.add_argument("--build-dir", type=Path, default=None,
                       help="build directory (default: build/)")
    build.set_defaults(run=_build)

    claims = commands.add_parser(
        "claims", help="score the last build against the note (refuses a failed or stale build)")
    claims.add_argument("--build-dir", type=Path, default=None,
                        help="build directory (default: build/)")
    claims.add_argument("--register", type=Path, default=None,
                        help="claims register (default: data/claims.csv)")
    claims.set_defaults(run=_claims)

    simulate = commands.add_parser(
        "simulate", help="run a 6-DOF scenario file",
        description="Run a 6-DOF scenario (TOML) and write its NESC-named time history (CSV).",
        epilog="exit codes: 0 the run ended (duration, ground or floor) and the CSV is "
               "written; 2 bad scenario or output path, nothing run; 3 a guard stopped the "
               "run (the history up to the stop is written when known); 4 the CSV could not "
               "be written; 130 interrupted")
    simulate.add_argument("scenario", type=Path, help="scenario TOML file")
    simulate.add_argument("-o", "--output", type=Path, required=True, help="time-history CSV")
    simulate.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    simulate.set_defaults(run=_simulate)

    aero = commands.add_parser(
        "aero", help="coefficient table of a body file (any body of revolution or closed mesh)",
        description="Newtonian coefficients of a body file (TOML): exact shadow and panel "
                    "with its error estimate for a body of revolution, six coefficients for "
                    "a mesh; --scenario writes the [aero] table of a scenario for simulate.",
        epilog="exit codes: 0 table written; 2 bad body file, output or scenario, nothing "
               "written; 4 the table or scenario could not be written; 130 interrupted")
    aero.add_argument("body", type=Path, help="body TOML file")
    aero.add_argument("-o", "--output", type=Path, required=True, help="coefficient table CSV")
    aero.add_argument("--scenario", type=Path, default=None, metavar="SCENARIO.toml",
                      help="existing scenario file whose [aero] table is replaced")
    aero.add_argument("--workers", type=_positive_int, default=1,
                      help="local worker processes sharing the angles (default 1)")
    aero.add_argument("--scheduler", default=None, metavar="ADDR",
                      help="Dask scheduler address (tcp://host:8786); default "
                           "$TRAILBLAZER_DASK_SCHEDULER, else local workers")
    aero.set_defaults(run=_aero)

    study = commands.add_parser(
        "study", help="reconstruction study: which reading of the lost inputs reproduces the note")
    study.add_argument("--runs", type=int, default=1000,
                       help="budget of motion runs (three per new design point; a run shared "
                            "by several points is integrated once)")
    study.add_argument("--workers", type=int, default=2, help="local worker processes")
    study.add_argument("--scheduler", default=None, metavar="ADDR",
                       help="Dask scheduler address (tcp://host:8786); default "
                            "$TRAILBLAZER_DASK_SCHEDULER, else local workers")
    study.add_argument("--seed", type=int, default=13, help="seed of the Morris/Sobol designs")
    study.add_argument("--build-dir", type=Path, default=None,
                       help="build directory (default: build/); results in <build>/study")
    study.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    study.set_defaults(run=_study)

    compare = commands.add_parser(
        "compare", help="every number and verdict that differs between two builds",
        description="Compare two builds' results/*.json and figures/*.csv number by number, "
                    "and their scorecards verdict by verdict.",
        epilog="exit codes: 0 nothing differs beyond the tolerance; 1 a number or a verdict "
               "differs (each printed); 2 bad input")
    compare.add_argument("build_a", type=Path, help="first build directory (e.g. before)")
    compare.add_argument("build_b", type=Path, help="second build directory (e.g. after)")
    compare.add_argument("--rtol", type=float, default=1e-9,
                         help="relative tolerance, in [0, 1] (default 1e-9)")
    compare.add_argument("--atol", type=float, default=0.0,
                         help="absolute tolerance, >= 0 (default 0)")
    compare.set_defaults(run=_compare)

    args = parser.parse_args(argv)
    return args.run(args)
