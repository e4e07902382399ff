"""Controller commands: ``hormodular id``, ``discover`` and ``hormone-bench``."""

from __future__ import annotations

import argparse
import json
import logging
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from hormodular import argtypes

if TYPE_CHECKING:
    from hormodular.controller.role_table import RoleGaitTable
    from hormodular.robots import Robot

log = logging.getLogger("hormodular.controller")


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``id``, ``discover`` and ``hormone-bench`` to the command line."""
    id_parser = subparsers.add_parser(
        "id",
        help="module ID from the IDcalculator notation (or the notation of an ID)",
        description='Compute a module ID (thesis eq. 5.1) from the notation "((L,90), X, '
        '(R, 270), X)" (entries for connectors F, R, B, L; X = free), or decode an ID '
        "(a leg's final ID, 83521 + limb, gives its limb).",
    )
    id_parser.add_argument("notation", help='e.g. "((L,90), X, (R, 270), X)" or 82644')
    id_parser.add_argument("--json", action="store_true", help="JSON on stdout")
    id_parser.set_defaults(func=run_id)

    discover_parser = subparsers.add_parser(
        "discover",
        help="run the hormone protocol (no physics) and report IDs, roles, configuration",
        description="Run the hormone protocol without physics. General protocol (default): "
        "configuration signature, each module's role ID and depth-first rank (id), and the "
        "thesis configuration when a shipped role table has the signature. Thesis protocol: "
        "the thesis' final module IDs and configuration.",
    )
    discover_parser.add_argument("robot", help="bundled robot name or a .yaml/.xml robot file")
    discover_parser.add_argument("--json", action="store_true", help="JSON on stdout")
    discover_parser.add_argument(
        "--protocol",
        choices=("general", "thesis"),
        default="general",
        help="hormone protocol (default general)",
    )
    discover_parser.add_argument(
        "--trace",
        action="store_true",
        help="also print, period by period, the hormones each module received and sent",
    )
    discover_parser.set_defaults(func=run_discover)

    bench_parser = subparsers.add_parser(
        "hormone-bench",
        help="concurrent modules on lossy links: convergence and wrong-gait time (bench)",
    )
    bench_parser.add_argument("--seeds", type=argtypes.integer(maximum=10_000), default=10)
    bench_parser.add_argument("--duration", type=float, default=10.0, help="simulated s per run")
    bench_parser.add_argument("--lifetimes", type=int, nargs="+", default=[1, 4, 8])
    bench_parser.add_argument("--json", action="store_true", help="JSON lines on stdout")
    bench_parser.set_defaults(func=run_bench)


def run_id(args: argparse.Namespace) -> int:
    """Print the ID of a notation, the notation of an ID, or the limb of a leg's final ID."""
    from hormodular.controller.module_id import (
        LEG_ID_BASE,
        LEG_ID_MAX,
        decode_module_id,
        id_from_notation,
        id_to_notation,
    )

    text = args.notation.strip()
    if text.isdigit() and LEG_ID_BASE <= int(text) <= LEG_ID_MAX:
        limb = int(text) - LEG_ID_BASE
        if args.json:
            print(json.dumps({"id": int(text), "notation": None, "leg_limb": limb}))
        else:
            print(
                f"leg of limb {limb} (a leg's final ID is {LEG_ID_BASE} + limb, thesis 6.3.3; "
                "its topology ID is in 'discover --protocol thesis')"
            )
        return 0
    if text.isdigit():
        value = int(text)
        decode_module_id(value)  # validates
        notation = id_to_notation(value)
    else:
        value = id_from_notation(text)
        notation = id_to_notation(value)
    if args.json:
        print(json.dumps({"id": value, "notation": notation}))
    elif text.isdigit():
        print(notation)
    else:
        print(value)
    return 0


def run_discover(args: argparse.Namespace) -> int:
    """Run discovery and print the per-module table (or JSON)."""
    from hormodular.controller.network import discover
    from hormodular.robots import load_robot

    robot = load_robot(args.robot)
    result = discover(robot, protocol=args.protocol)
    if not result.converged:
        log.warning(
            "%s: the %s protocol does not settle on this robot (states still change at period %d)",
            robot.name,
            args.protocol,
            result.periods,
        )
    if args.json:
        print(json.dumps(result.to_json()))
        return 0
    if args.trace:
        from hormodular.controller.trace import format_trace, trace_discovery

        print(format_trace(trace_discovery(robot, result.periods + 1, protocol=args.protocol)))
    print(
        f"{result.robot}: protocol {result.protocol}, configuration "
        f"{result.configuration_id if result.configuration_id is not None else '-'}, "
        f"final after {result.periods} periods"
    )
    if result.signature is not None:
        shipped = result.configuration_id is not None
        print(f"signature {result.signature}" + ("" if shipped else " (no shipped role table)"))
    header = f"{'module':>6}  {'topology':>8}  {'id':>6}  role"
    print(header + ("  role_id" if result.signature is not None else ""))
    for m in result.modules:
        line = f"{m.index:>6}  {m.topology_id:>8}  {m.id:>6}  {m.role:<4}"
        if m.role_id is not None:
            line += f"  {m.role_id}"
        print(line.rstrip())
    return 0


def run_bench(args: argparse.Namespace) -> int:
    """Run ``bench/hormones.py`` with the given options.

    Raises:
        ControllerError: fewer than one seed or lifetime period, or a duration <= 0.
    """
    import math

    from hormodular.bench.hormones import main
    from hormodular.controller.errors import ControllerError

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
    return main([*options, *(["--json"] if args.json else [])])


def add_protocol_options(parser: argparse.ArgumentParser) -> None:
    """``--protocol`` (default general) and ``--role-table`` of ``--controller hormone``."""
    parser.add_argument(
        "--protocol",
        choices=("general", "thesis"),
        default=None,
        help="hormone protocol of --controller hormone (default general: role-keyed gait "
        "tables; thesis: gait tables keyed by final module ID)",
    )
    parser.add_argument(
        "--role-table",
        type=Path,
        action="append",
        default=[],
        metavar="PATH",
        help="general protocol: a role gait table file or a folder of them (repeatable)",
    )


def check_role_tables(
    robot: Robot, tables: Mapping[str, RoleGaitTable], paths: Sequence[Path]
) -> None:
    """Refuse ``--role-table`` files none of which is for ``robot``'s configuration.

    Without the check the robot silently runs the bundled table (or stands still).

    Raises:
        ControllerError: ``tables`` is not empty and holds no table with the signature
            the general protocol finds for ``robot``; both signatures are named.
    """
    from hormodular.controller.errors import ControllerError
    from hormodular.controller.network import discover

    if not tables:
        return
    signature = discover(robot, protocol="general").signature
    if signature in tables:
        return
    given = ", ".join(
        f"{key}" + (f" ({table.robot})" if table.robot else "")
        for key, table in sorted(tables.items())
    )
    raise ControllerError(
        f"no role table for this robot: {robot.name} has signature {signature}, the "
        f"files hold {given} (an 'evolve run' of this robot writes one, role-gait-table.txt; "
        "or drop --role-table)",
        source=", ".join(map(str, paths)),
        field="--role-table",
    )
