"""Options the controller lends to other packages' commands (``sim run``, ``robot run``...).

``--protocol``/``--role-table`` for the hormone controller, and the check that a given
role table fits the robot.
"""

from __future__ import annotations

import argparse
from collections.abc import Mapping, Sequence
from pathlib import Path

from hormodular.controller.errors import ControllerError
from hormodular.controller.network import discover
from hormodular.controller.role_table import RoleGaitTable
from hormodular.robots import Robot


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
