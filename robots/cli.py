"""``hormodular robots``: list the bundled robots, or check and convert a robot file."""

from __future__ import annotations

import argparse
import json
import logging
import sys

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
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """List bundled robots, or validate and print one."""
    from hormodular.robots import bundled_robot_names, load_robot, robot_to_yaml

    if args.check:
        from hormodular.robots.layout import facing_problems

        robot = load_robot(args.check)
        for problem in facing_problems(robot):
            log.warning("%s: connector faces do not face each other: %s", robot.name, problem)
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
