"""Benchmark: the simulator's speed targets and fidelity check, in one run.

Runs ``hormodular sim bench`` for the tripod and MultiDof-11-2 (PyBullet: bare stepping,
open-loop oscillators, hormone controller, fidelity of the fast settings) and the planar
engine against PyBullet on Kusanagi-8, then prints a Markdown summary (the tables of
``docs/performance.md``) and writes the JSON::

    python -m hormodular.bench.sim --out build/bench/sim.json
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

BULLET_ROBOTS: tuple[str, ...] = ("MultiDof-7-tripod", "MultiDof-11-2")
PLANAR_ROBOTS: tuple[str, ...] = ("Kusanagi-8",)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the benchmarks and write ``--out``; return the exit status."""
    from hormodular.fileio import write_json_atomic
    from hormodular.robots import load_robot
    from hormodular.sim.benchmark import bench_bullet, bench_planar

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--time", type=float, default=30.0, dest="time_s")
    parser.add_argument("--no-fidelity", action="store_true")
    parser.add_argument("--out", type=Path, default=Path("build/bench/sim.json"))
    args = parser.parse_args(argv)

    results: dict[str, list[dict[str, Any]]] = {"bullet": [], "planar": []}
    print("| robot | bare RTF | oscillators RTF | controller RTF | controller / bare |")
    print("|---|---|---|---|---|")
    for name in BULLET_ROBOTS:
        result = bench_bullet(load_robot(name), time_s=args.time_s, fidelity=not args.no_fidelity)
        results["bullet"].append(result)
        print(
            f"| {name} | {result['bare']['real_time_factor']} | "
            f"{result['oscillators']['real_time_factor']} | "
            f"{result['controller']['real_time_factor']} | {result['controller_overhead']} |",
            flush=True,
        )
        write_json_atomic(args.out, results)
    for name in PLANAR_ROBOTS:
        result = bench_planar(load_robot(name), time_s=args.time_s)
        results["planar"].append(result)
        print(
            f"\n{name}: planar {result['planar']['real_time_factor']}x, "
            f"bullet {result['bullet']['real_time_factor']}x real time, "
            f"speedup {result['speedup']}",
            flush=True,
        )
        write_json_atomic(args.out, results)
    for result in results["bullet"]:
        for row in result["fidelity"]:
            print(f"fidelity {result['robot']} {row}")
    print(f"wrote {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
