"""Benchmark: DE vs CMA-ES vs scipy's differential_evolution on the thesis' three robots.

Runs :func:`hormodular.evolve.compare.compare` for MultiDof-7-tripod, MultiDof-9-quad and
MultiDof-11-2 (one robot at a time, sharing one worker pool), prints a Markdown table per robot
and writes the full JSON. The thesis budget (population 40 × 16 generations × 30 s, 3 seeds) is
the default; reduce it with the flags on a busy machine::

    python -m hormodular.bench.evolve --population 12 --generations 4 --time 5 --seeds 1 \
        --out build/bench/evolve.json
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from hormodular.evolve.compare import COMPARED, compare, format_table
from hormodular.evolve.executor import LocalExecutor
from hormodular.evolve.fitness import ENGINES
from hormodular.fileio import write_json_atomic

THESIS_ROBOTS: tuple[str, ...] = ("MultiDof-7-tripod", "MultiDof-9-quad", "MultiDof-11-2")


def main(argv: Sequence[str] | None = None) -> int:
    """Run the comparison and write ``--out``; return the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", nargs="+", default=list(THESIS_ROBOTS))
    parser.add_argument("--optimizers", nargs="+", choices=COMPARED, default=list(COMPARED))
    parser.add_argument("--population", type=int, default=40)
    parser.add_argument("--generations", type=int, default=16)
    parser.add_argument("--time", type=float, default=30.0, dest="time_s")
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    parser.add_argument("--engine", choices=ENGINES, default="bullet")
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--out", type=Path, default=Path("build/bench/evolve.json"))
    args = parser.parse_args(argv)

    results = []
    with LocalExecutor(args.workers) as executor:
        for robot in args.robots:
            result = compare(
                robot,
                optimizers=args.optimizers,
                seeds=args.seeds,
                population=args.population,
                generations=args.generations,
                time_s=args.time_s,
                engine=args.engine,
                executor=executor,
            )
            results.append(result)
            print(format_table(result), end="\n\n", flush=True)
            write_json_atomic(args.out, {"results": results})  # keep what is done so far
    print(f"wrote {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
