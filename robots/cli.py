"""``hormodular robots``: list the bundled robots, or check and convert a robot file."""

from __future__ import annotations

import argparse
import json
import logging
import sys
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from hormodular.robots.model import Robot

log = logging.getLogger("hormodular.robots")


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``robots`` to the command line."""
    parser = subparsers.add_parser(
        "robots",
        help="list bundled robots (or check/convert a robot file)",
        description="List the bundled robots with their module counts. With --check FILE, "
        "validate a robot (name, .yaml or .xml) and print it as native YAML.",
    )
    parser.add_argument("--json", action="store_true", help="JSON on stdout")
    parser.add_argument(
        "--check",
        metavar="ROBOT",
        help="validate a bundled name or robot file and print it in the native YAML format",
    )
    parser.add_argument(
        "--sweep",
        action="store_true",
        help="with --check: turn each joint alone (the others at zero) in the simulator's "
        "collision shapes and print its collision-free range",
    )
    parser.add_argument(
        "--servo",
        default="futaba3003s",
        help="servo the modules are built with for --sweep (default: futaba3003s)",
    )
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """List bundled robots, or validate and print one."""
    from hormodular.robots import bundled_robot_names, load_robot, robot_to_yaml

    if args.check:
        from hormodular.robots.layout import facing_problems

        robot = load_robot(args.check)
        for problem in facing_problems(robot):
            log.warning("%s: connector faces do not face each other: %s", robot.name, problem)
        if args.sweep:
            return _sweep(robot, args)
        if args.json:
            print(json.dumps({"name": robot.name, "modules": robot.module_count}))
        else:
            sys.stdout.write(robot_to_yaml(robot))
        return 0
    rows: list[dict[str, str | int]] = [
        {"name": name, "modules": load_robot(name).module_count} for name in bundled_robot_names()
    ]
    if args.json:
        print(json.dumps(rows))
        return 0
    width = max(len(str(row["name"])) for row in rows)
    print(f"{'robot':<{width}}  modules")
    for row in rows:
        print(f"{row['name']:<{width}}  {row['modules']:>7}")
    return 0


def _sweep(robot: Robot, args: argparse.Namespace) -> int:
    """Print each joint's collision-free range (``--check ROBOT --sweep``)."""
    from hormodular.cad import load_servo
    from hormodular.sim.joint_ranges import joint_ranges

    ranges = joint_ranges(robot, load_servo(args.servo))
    ranges.sort(key=lambda r: r.module)
    if args.json:
        rows = [
            {
                "joint": r.joint,
                "module": r.module,
                "lower_deg": r.lower_deg,
                "upper_deg": r.upper_deg,
                "stopped_by": [list(s) if s else None for s in r.stopped_by],
            }
            for r in ranges
        ]
        print(json.dumps({"name": robot.name, "servo": args.servo, "joints": rows}))
        return 0
    print(f"{robot.name} ({args.servo}): collision-free range of each joint, others at zero")
    for r in ranges:
        stops = [f"{a}/{b}" for a, b in (s for s in r.stopped_by if s)]
        note = f"  stopped by {', '.join(stops)}" if stops else ""
        print(f"{r.joint:<8} {r.lower_deg:+6.0f} .. {r.upper_deg:+4.0f} deg{note}")
    return 0
