"""``hormodular evolve run|resume|plot|compare``: learn gaits from the command line."""

from __future__ import annotations

import argparse
import contextlib
import json
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from hormodular import argtypes
from hormodular.evolve.errors import EvolveError
from hormodular.evolve.fitness import ENGINES
from hormodular.importable import module_exists


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``evolve`` command group."""
    parser = subparsers.add_parser("evolve", help="learn gaits with DE or CMA-ES")
    commands = parser.add_subparsers(dest="evolve_command", metavar="COMMAND")

    run = commands.add_parser("run", help="start an evolution run")
    run.add_argument("robot", help="bundled robot name or robot file")
    run.add_argument("--optimizer", choices=("de", "cmaes"), default="de")
    _add_budget(run)
    run.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    run.add_argument("--out", type=Path, required=True, help="run folder")
    run.add_argument("--amplitude-max", type=float, help="A_max in degrees (Table 7.1 default)")
    run.add_argument("--offset-max", type=float, help="|O|_max in degrees (Table 7.1 default)")
    run.add_argument("--frequency-max", type=float, help="f_max in Hz (default 1.5)")
    run.add_argument("--de-f", type=float, default=1.0, help="DE differential weight F (1)")
    run.add_argument("--de-cr", type=float, default=0.9, help="DE crossover rate CR (0.9)")
    run.add_argument("--sigma0", type=float, default=0.5, help="CMA-ES initial step size (0.5)")
    servo = run.add_mutually_exclusive_group()
    servo.add_argument("--servo", default="futaba3003s", help="built-in servo (futaba3003s)")
    servo.add_argument("--servo-file", type=Path, help="servo description file")
    board = run.add_mutually_exclusive_group()
    board.add_argument("--pcb", help="built-in board (default: the servo's default_pcb)")
    board.add_argument("--pcb-file", type=Path, help="board description file")
    _add_execution(run)
    run.set_defaults(func=_run)

    resume = commands.add_parser("resume", help="continue an interrupted run")
    resume.add_argument("dir", type=Path, help="run folder")
    _add_execution(resume)
    resume.set_defaults(func=_resume)

    plot = commands.add_parser("plot", help="plot fitness per generation and the best trajectory")
    plot.add_argument("dir", type=Path, help="run folder")
    plot.add_argument("--out", type=Path, required=True, help="PNG file to write")
    plot.add_argument(
        "--no-trajectory", action="store_true", help="skip re-simulating the best gait"
    )
    plot.set_defaults(func=_plot)

    compare = commands.add_parser(
        "compare", help="DE vs CMA-ES vs scipy differential_evolution on one robot"
    )
    compare.add_argument("robot", help="bundled robot name or robot file")
    _add_budget(compare)
    compare.add_argument(
        "--seeds", type=argtypes.seed, nargs="+", default=[1, 2, 3], help="seeds (default 1 2 3)"
    )
    compare.add_argument(
        "--optimizers",
        nargs="+",
        choices=("de", "cmaes", "scipy"),
        default=["de", "cmaes", "scipy"],
        help="which optimisers to compare",
    )
    _add_execution(compare)
    compare.set_defaults(func=_compare)

    if module_exists("hormodular.evolve.service.cli"):  # the HTTP service's ``serve`` command
        from hormodular.evolve.service.cli import register_service

        register_service(commands)

    parser.set_defaults(func=lambda args: _usage(parser))


def _usage(parser: argparse.ArgumentParser) -> int:
    parser.print_help(sys.stderr)
    return 2


def _add_budget(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--population",
        type=argtypes.integer(maximum=10_000),
        default=40,
        help="individuals (default 40)",
    )
    parser.add_argument(
        "--generations",
        type=argtypes.integer(maximum=100_000),
        default=16,
        help="generations (default 16)",
    )
    parser.add_argument(
        "--time",
        type=argtypes.number(maximum=argtypes.MAX_SIM_SECONDS),
        default=30.0,
        dest="time_s",
        help="seconds per evaluation (30)",
    )
    parser.add_argument("--engine", choices=ENGINES, default="bullet")


def _add_execution(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--workers", type=int, default=None, help="worker processes (cores)")
    parser.add_argument("--json", action="store_true", help="JSON lines on stdout")


def _check_workers(args: argparse.Namespace) -> None:
    if args.workers is not None and args.workers < 1:
        raise EvolveError(f"must be at least 1, got {args.workers}", field="--workers")


def _executor(args: argparse.Namespace) -> Any:
    from hormodular.evolve.executor import LocalExecutor

    return LocalExecutor(args.workers)


def _drive(args: argparse.Namespace, start: Any, total: int, done: int) -> int:
    from hormodular.progress import progress

    with (
        _executor(args) as executor,
        progress(total=total, description="evolve", json_lines=args.json) as bar,
    ):
        if done:
            bar.update(done, event="resumed", generation=done)

        def report(record: Any) -> None:
            if args.json:
                bar.update(1, event="generation", **record.to_dict())
            else:  # a short bar label: the full record is in history.jsonl
                best = "-" if record.best_cm_s is None else f"{record.best_cm_s:.2f}"
                bar.update(1, best_cm_s=best)

        evolution = start(executor, report)
    _summary(args, evolution)
    return 0


def _run(args: argparse.Namespace) -> int:
    from hormodular.evolve.rundir import run_evolution

    _check_workers(args)
    with _flag_names():
        spec = _spec_from_args(args)
    args.out = Path(args.out)
    return _drive(
        args,
        lambda executor, report: run_evolution(spec, args.out, executor=executor, progress=report),
        spec.generations,
        0,
    )


#: RunSpec/GaitBounds field -> the command-line flag that sets it.
_FLAGS = {
    "robot": "ROBOT",
    "optimizer": "--optimizer",
    "population": "--population",
    "generations": "--generations",
    "time_s": "--time",
    "seed": "--seed",
    "engine": "--engine",
    "de_f": "--de-f",
    "de_cr": "--de-cr",
    "cmaes_sigma0": "--sigma0",
    "amplitude_max_deg": "--amplitude-max",
    "offset_max_deg": "--offset-max",
    "frequency_max_hz": "--frequency-max",
    "servo": "--servo",
    "pcb": "--pcb",
}


@contextlib.contextmanager
def _flag_names() -> Iterator[None]:
    """Report errors by the flag the user typed (``--time``) rather than the field name."""
    try:
        yield
    except EvolveError as error:
        if error.field in _FLAGS:
            raise EvolveError(
                error.problem, source=error.source, field=_FLAGS[error.field]
            ) from error
        raise


def _spec_from_args(args: argparse.Namespace) -> Any:
    from hormodular.evolve.genome import thesis_bounds
    from hormodular.evolve.runner import RunSpec

    overrides = {
        "amplitude_max_deg": args.amplitude_max,
        "offset_max_deg": args.offset_max,
        "frequency_max_hz": args.frequency_max,
    }
    bounds = None
    if any(v is not None for v in overrides.values()):
        bounds = thesis_bounds(Path(args.robot).stem).replace(**overrides)
    return RunSpec(
        robot=args.robot,
        optimizer=args.optimizer,
        population=args.population,
        generations=args.generations,
        time_s=args.time_s,
        seed=args.seed,
        engine=args.engine,
        bounds=bounds,
        de_f=args.de_f,
        de_cr=args.de_cr,
        cmaes_sigma0=args.sigma0,
        servo=str(args.servo_file.resolve()) if args.servo_file else args.servo,
        pcb=str(args.pcb_file.resolve()) if args.pcb_file else args.pcb,
    )


def _resume(args: argparse.Namespace) -> int:
    from hormodular.evolve.rundir import read_state, resume_evolution
    from hormodular.evolve.runner import check_state_header

    _check_workers(args)

    state = read_state(args.dir)
    check_state_header(state, source=str(Path(args.dir) / "state.json"))
    try:
        total, done = int(state["spec"]["generations"]), len(state["history"])
    except (KeyError, TypeError, ValueError) as error:
        raise EvolveError("malformed state.json", source=str(args.dir)) from error
    args.out = Path(args.dir)
    return _drive(
        args,
        lambda executor, report: resume_evolution(args.dir, executor=executor, progress=report),
        total,
        done,
    )


def _summary(args: argparse.Namespace, evolution: Any) -> None:
    best = evolution.best
    summary = {
        "event": "done",
        "out": str(args.out),
        "robot": evolution.spec.robot,
        "optimizer": evolution.spec.optimizer,
        "generations": evolution.generation,
        "evaluations": evolution.evaluations,
        "wall_s": round(evolution.wall_s, 3),
        "best": None if best is None else best.to_dict(),
    }
    if args.json:
        print(json.dumps(summary), flush=True)
    elif best is None:
        print(f"no successful evaluation in {evolution.evaluations}; see {args.out}")
    else:
        print(
            f"best {best.speed_cm_s:.2f} cm/s at {best.frequency_hz:.3f} Hz (generation "
            f"{best.generation} of {evolution.generation}, {evolution.evaluations} evaluations, "
            f"{evolution.wall_s:.1f} s); gait table in {args.out / 'gait-table.txt'}"
        )


def _plot(args: argparse.Namespace) -> int:
    from hormodular.evolve.plot import plot_run

    path = plot_run(args.dir, args.out, trajectory=not args.no_trajectory)
    print(path)
    return 0


def _compare(args: argparse.Namespace) -> int:
    from hormodular.evolve.compare import compare, format_table

    _check_workers(args)

    with _flag_names(), _executor(args) as executor:
        result = compare(
            args.robot,
            optimizers=args.optimizers,
            seeds=args.seeds,
            population=args.population,
            generations=args.generations,
            time_s=args.time_s,
            engine=args.engine,
            executor=executor,
        )
    if args.json:
        print(json.dumps(result))
    else:
        print(format_table(result))
    return 0
