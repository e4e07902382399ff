"""Bench: hormone discovery with concurrent modules on lossy links.

For each protocol, configuration and loss rate, 10 seeded runs of
:func:`hormodular.controller.concurrent.run_concurrent` (own clocks with 5 % drift and
10 ms jitter, 5 ms + up to 10 ms link delay, 5 % duplication, lifetimes of 1, 4 and 8
periods). Reports periods to first convergence, runs that converged and stayed converged,
and wrong-gait time (module-seconds with a gait choice other than the lock-step
reference), in total and after convergence.

    .venv/bin/python -m hormodular.bench.hormones [--json] [--seeds 10] [--duration 10]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from typing import TYPE_CHECKING, Any

from hormodular.controller.concurrent import (
    ClockConditions,
    ConcurrentSettings,
    LinkConditions,
    run_concurrent,
)
from hormodular.robots import load_robot

if TYPE_CHECKING:
    from hormodular.controller import ProtocolName

ROBOTS = ("MultiDof-7-tripod", "MultiDof-9-quad", "MultiDof-11-2")
LOSSES = (0.0, 0.1, 0.3)
PROTOCOLS: tuple[ProtocolName, ...] = ("thesis", "general")


def bench_case(
    robot_name: str,
    protocol: ProtocolName,
    loss: float,
    *,
    seeds: int,
    duration_s: float,
    lifetime_periods: int = 8,
) -> dict[str, Any]:
    """Run ``seeds`` seeded runs of one case; return its summary row."""
    robot = load_robot(robot_name)
    periods, wrong, wrong_after = [], [], []
    converged = stable = 0
    for seed in range(seeds):
        settings = ConcurrentSettings(
            duration_s=duration_s,
            lifetime_periods=lifetime_periods,
            link=LinkConditions(loss=loss, duplication=0.05, delay_s=0.005, delay_jitter_s=0.01),
            clock=ClockConditions(drift=0.05, jitter_s=0.01),
            seed=seed,
        )
        result = run_concurrent(robot, protocol=protocol, settings=settings)
        if result.converged_periods is not None:
            converged += 1
            periods.append(result.converged_periods)
        stable += result.stable
        wrong.append(result.wrong_gait_s)
        wrong_after.append(result.wrong_gait_after_s)
    return {
        "robot": robot_name,
        "protocol": protocol,
        "loss": loss,
        "lifetime_periods": lifetime_periods,
        "seeds": seeds,
        "converged": converged,
        "stable": stable,
        "periods_median": statistics.median(periods) if periods else None,
        "periods_max": max(periods) if periods else None,
        "wrong_gait_s_mean": statistics.fmean(wrong),
        "wrong_gait_after_s_mean": statistics.fmean(wrong_after),
    }


def main(argv: list[str] | None = None) -> int:
    """Run the bench and print a table (or JSON lines with ``--json``)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--duration", type=float, default=10.0, help="simulated seconds per run")
    parser.add_argument("--json", action="store_true", help="one JSON object per case on stdout")
    parser.add_argument(
        "--lifetimes", type=int, nargs="+", default=[1, 4, 8], help="lifetimes (periods) to sweep"
    )
    args = parser.parse_args(argv)
    start = time.perf_counter()
    if not args.json:
        print(
            f"{'protocol':<8} {'robot':<18} {'loss':>4} {'life':>4} {'conv':>5} {'stable':>6} "
            f"{'periods med/max':>15} {'wrong s':>8} {'after s':>8}"
        )
    for lifetime in args.lifetimes:
        for protocol in PROTOCOLS:
            for robot in ROBOTS:
                for loss in LOSSES:
                    row = bench_case(
                        robot,
                        protocol,
                        loss,
                        seeds=args.seeds,
                        duration_s=args.duration,
                        lifetime_periods=lifetime,
                    )
                    if args.json:
                        print(json.dumps(row), flush=True)
                        continue
                    med, top = row["periods_median"], row["periods_max"]
                    periods = "-" if med is None else f"{med:.1f}/{top:.1f}"
                    print(
                        f"{protocol:<8} {robot:<18} {loss:>4.0%} {lifetime:>4} "
                        f"{row['converged']:>2}/{row['seeds']:<2} "
                        f"{row['stable']:>3}/{row['seeds']:<2} "
                        f"{periods:>15} {row['wrong_gait_s_mean']:>8.2f} "
                        f"{row['wrong_gait_after_s_mean']:>8.2f}",
                        flush=True,
                    )
    print(f"bench took {time.perf_counter() - start:.1f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
