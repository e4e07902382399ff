"""Open-loop gaits: oscillators chosen once from the final IDs or roles, no hormones at run time."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import cast

from hormodular.controller.errors import ControllerError
from hormodular.controller.gait_table import GaitParameters, GaitTable
from hormodular.controller.interface import RobotInterface
from hormodular.controller.network import Discovery, ProtocolName, discover
from hormodular.controller.oscillator import Oscillator, SinusoidalOscillator
from hormodular.controller.role_table import GaitTables, RoleGaitTable, table_protocol
from hormodular.robots import Robot


def oscillators_for(
    robot: Robot,
    gait_table: GaitTables,
    frequency_hz: float,
    *,
    protocol: ProtocolName | None = None,
) -> list[SinusoidalOscillator]:
    """One oscillator per module, from the gait-table row of the module's FINAL ID or role.

    The IDs come from :func:`discover`. A table keyed by module ID may also be a mapping
    configuration ID -> table (the discovered configuration picks it); a role table may be
    a library, signature -> :class:`RoleGaitTable` (the discovered signature picks it).
    ``protocol`` None (default) is the table's own
    (:func:`~hormodular.controller.role_table.table_protocol`): thesis final IDs for
    ID-keyed tables, general role IDs for role tables.

    Raises:
        GaitTableError: an ID or role that is not in the table (named in the message).
        ControllerError: a table mapping without the discovered configuration or signature.
    """
    keyed_for = table_protocol(gait_table)
    discovery = discover(robot, protocol=protocol if protocol is not None else keyed_for)
    # table_protocol tells the two kinds of table apart by their values
    if keyed_for == "general":
        rows = _role_rows(
            robot, discovery, cast("RoleGaitTable | Mapping[str, RoleGaitTable]", gait_table)
        )
    else:
        rows = _id_rows(robot, discovery, cast("GaitTable | Mapping[int, GaitTable]", gait_table))
    return [
        SinusoidalOscillator(p.amplitude_deg, p.offset_deg, p.phase_deg, frequency_hz) for p in rows
    ]


def _id_rows(
    robot: Robot, discovery: Discovery, gait_table: GaitTable | Mapping[int, GaitTable]
) -> list[GaitParameters]:
    if isinstance(gait_table, GaitTable):
        table = gait_table
    else:
        configuration = discovery.configuration_id
        if configuration is None or configuration not in gait_table:
            raise ControllerError(
                f"no gait table for configuration {configuration} of {robot.name}",
                field="gait_table",
            )
        table = gait_table[configuration]
    return [table.lookup(discovery.ids[index]) for index in range(robot.module_count)]


def _role_rows(
    robot: Robot, discovery: Discovery, gait_table: RoleGaitTable | Mapping[str, RoleGaitTable]
) -> list[GaitParameters]:
    if discovery.signature is None:
        raise ControllerError(
            f"role tables need the general protocol, not {discovery.protocol}", field="protocol"
        )
    if isinstance(gait_table, RoleGaitTable):
        table: RoleGaitTable | None = gait_table
    else:
        table = gait_table.get(discovery.signature)
    if table is None or table.signature != discovery.signature:
        raise ControllerError(
            f"no role table for signature {discovery.signature} of {robot.name}",
            field="gait_table",
        )
    return [table.lookup(m.role_id) for m in discovery.modules]


def run_open_loop(
    interface: RobotInterface,
    oscillators: Sequence[Oscillator],
    seconds: float,
    *,
    t_step: float = 0.02,
) -> None:
    """Drive joint ``i`` with ``oscillators[i]`` for ``seconds``, ``t_step`` at a time.

    At step ``k`` the targets are the oscillator values at ``t = k · t_step`` (controller
    time starting at 0), then the interface advances ``t_step``. The caller starts and
    stops the interface.

    Raises:
        ControllerError: oscillator count differs from the joint count, bad times.
    """
    if len(oscillators) != interface.joint_count:
        raise ControllerError(
            f"{len(oscillators)} oscillators for {interface.joint_count} joints",
            field="oscillators",
        )
    if t_step <= 0 or seconds < 0:
        raise ControllerError("t_step must be positive and seconds non-negative", field="t_step")
    for k in range(round(seconds / t_step)):
        t = k * t_step
        interface.set_joint_angles([o.value(t) for o in oscillators])
        interface.advance(t_step)
