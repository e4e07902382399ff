"""Benchmark commands: ``hormodular hormone-bench`` and ``hormodular bench [NAME ...]``."""

from __future__ import annotations

import argparse
import math
import sys

from hormodular import argtypes, registry
from hormodular.bench import hormones
from hormodular.controller.errors import ControllerError
from hormodular.errors import HormodularError


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``hormone-bench`` and ``bench`` to the command line."""
    bench_parser = subparsers.add_parser(
        "hormone-bench",
        help="concurrent modules on lossy links: convergence and wrong-gait time (bench)",
    )
    bench_parser.add_argument("--seeds", type=argtypes.integer(maximum=10_000), default=10)
    bench_parser.add_argument("--duration", type=float, default=10.0, help="simulated s per run")
    bench_parser.add_argument("--lifetimes", type=int, nargs="+", default=[1, 4, 8])
    bench_parser.add_argument("--json", action="store_true", help="JSON lines on stdout")
    bench_parser.set_defaults(func=run_hormone_bench)

    names = ", ".join(b.name for b in registry.benches())
    run = subparsers.add_parser(
        "bench",
        help="list the benchmarks, or run one",
        description=f"Without NAME, list the benchmarks; with NAME ({names}), run it with "
        "ARGS (`hormodular bench NAME --help` shows them).",
    )
    run.add_argument("name", nargs="?", metavar="NAME", help="benchmark to run")
    run.add_argument("arguments", nargs=argparse.REMAINDER, metavar="ARGS")
    run.set_defaults(func=run_bench)


def run_hormone_bench(args: argparse.Namespace) -> int:
    """Run ``bench/hormones.py`` with the given options.

    Raises:
        ControllerError: fewer than one seed or lifetime period, or a duration <= 0.
    """
    if args.seeds < 1:
        raise ControllerError(f"need at least 1 seed, got {args.seeds}", field="--seeds")
    if not (math.isfinite(args.duration) and args.duration > 0):
        raise ControllerError(f"must be > 0 s, got {args.duration}", field="--duration")
    if any(n < 1 for n in args.lifetimes):
        raise ControllerError(
            f"lifetimes must be >= 1 period, got {args.lifetimes}", field="--lifetimes"
        )

    options = ["--seeds", str(args.seeds), "--duration", str(args.duration), "--lifetimes"]
    options += [str(n) for n in args.lifetimes]
    return hormones.main([*options, *(["--json"] if args.json else [])])


def run_bench(args: argparse.Namespace) -> int:
    """List the registered benchmarks, or run the one named with its arguments.

    Raises:
        HormodularError: no benchmark has that name.
        MissingExtraError: the benchmark needs an extra that is not installed.
    """
    benches = {b.name: b for b in registry.benches()}
    if args.name is None:
        width = max(len(name) for name in benches)
        for bench in benches.values():
            extra = f" [{bench.extra}]" if bench.extra else ""
            print(f"{bench.name:<{width}}  {bench.help}{extra}")
        return 0
    if args.name not in benches:
        raise HormodularError(
            f"unknown benchmark {args.name!r}; known: {', '.join(benches)}", field="bench"
        )
    module = registry.load(benches[args.name])
    sys.argv[0] = f"hormodular bench {args.name}"
    return int(module.main(args.arguments) or 0)
