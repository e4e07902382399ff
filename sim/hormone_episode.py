"""Hormone-controller episodes with a choice of protocol and a simulated IMU.

:func:`evaluate_hormone` runs the general protocol by default (role-keyed gait tables:
any robot whose table exists walks, others report their signature and keep every joint
at 0 degrees) or the thesis protocol (a gait table keyed by final module ID), with
orientations from the robot file or read from the simulated IMU (``sim/imu.py``).
:func:`hormone_tables` gives the controller's tables for either protocol; it also serves
``evaluate_gait(controller="hormone")`` and ``render_episode``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

from hormodular.controller.network import DEFAULT_PROTOCOL, PROTOCOLS, ProtocolName
from hormodular.sim.episode import Episode, _check_time, _episode, simulated_robot
from hormodular.sim.errors import SimError
from hormodular.sim.settings import SimSettings

if TYPE_CHECKING:
    from hormodular.controller import FrequencyTable, RobotInterface
    from hormodular.controller.role_table import GaitTables, RoleGaitTable
    from hormodular.robots import Robot
    from hormodular.sim.episode import EngineName, SimEngine
    from hormodular.sim.geometry import ServoChoice


def hormone_tables(
    robot: Robot,
    gait_table: GaitTables | None,
    frequency_hz: float,
    *,
    protocol: ProtocolName = DEFAULT_PROTOCOL,
    role_tables: Mapping[str, RoleGaitTable] | None = None,
) -> tuple[GaitTables, FrequencyTable]:
    """``(gait tables, frequency table)`` for ``ModularRobot`` under ``protocol``.

    General: the bundled role tables, then ``role_tables``, then ``gait_table`` (keyed by
    final module ID) re-keyed by role for this robot's signature, later ones winning.
    Thesis: ``gait_table`` with ``frequency_hz`` for the configuration the robot discovers.

    Raises:
        SimError: unknown protocol; the thesis protocol without a gait table; role tables
            with the thesis protocol. GaitTableError: ``gait_table`` without one of the
            robot's IDs (general protocol, when re-keying it).
    """
    from hormodular.controller import FrequencyTable, GaitTable, discover
    from hormodular.controller.role_table import bundled_role_library, role_table_from_gait_table

    if protocol not in PROTOCOLS:
        raise SimError(
            f"unknown protocol {protocol!r}; choose one of {', '.join(PROTOCOLS)}",
            field="protocol",
        )
    if protocol == "general":
        tables: dict[str, RoleGaitTable] = {**bundled_role_library(), **dict(role_tables or {})}
        if isinstance(gait_table, GaitTable):
            own = role_table_from_gait_table(robot, gait_table, frequency_hz)
            tables[own.signature] = own
        elif gait_table is not None:
            raise SimError(
                "the general protocol re-keys one gait table by final module ID; "
                f"got {type(gait_table).__name__}",
                field="gait_table",
            )
        return tables, FrequencyTable({})
    if role_tables:
        raise SimError("role tables need the general protocol", field="role_tables")
    if gait_table is None:
        raise SimError("the thesis protocol needs a gait table", field="gait_table")
    configuration = discover(robot, protocol="thesis").configuration_id
    frequencies = FrequencyTable(
        {configuration if configuration is not None else 0: float(frequency_hz)}
    )
    return gait_table, frequencies


def evaluate_hormone(
    robot: Robot,
    gait_table: GaitTables | None,
    frequency_hz: float,
    *,
    protocol: ProtocolName = DEFAULT_PROTOCOL,
    imu_noise_deg: float | None = None,
    imu_seed: int = 0,
    role_tables: Mapping[str, RoleGaitTable] | None = None,
    time_s: float = 30.0,
    servo: ServoChoice = "futaba3003s",
    settings: SimSettings | None = None,
    engine: EngineName = "bullet",
    record_fps: float | None = None,
) -> Episode:
    """Simulate ``robot`` under the hormone controller for ``time_s`` seconds.

    Args:
        robot: a ``hormodular.robots.Robot``.
        gait_table: a final-ID ``GaitTable``. General protocol: re-keyed by role for this
            robot's signature and added to the bundled role tables; None = the bundled
            role tables only. Thesis protocol: the table the modules use.
        frequency_hz: oscillation frequency of ``gait_table``.
        protocol: ``"general"`` (default) or ``"thesis"``.
        imu_noise_deg: None = orientations from the robot file; else read from the
            simulated IMU in the rest pose with this noise (degrees, seeded by ``imu_seed``).
        role_tables: general protocol: more role tables (signature -> ``RoleGaitTable``,
            e.g. ``load_role_library(folder)`` of evolved tables), over the bundled ones.
        time_s, servo, settings, engine: as :func:`hormodular.sim.evaluate_gait`; the
            simulated IMU needs ``engine="bullet"``.
        record_fps: also record the episode for the 3-D viewer (``Episode.recording``).

    Returns:
        The :class:`Episode`; ``extra`` holds ``protocol``, ``signature`` and
        ``safe_gait`` (modules left without gait parameters, joint at 0).

    Raises:
        SimError: unknown protocol, bad time or noise, role tables with the thesis
            protocol. GaitTableError: a table without one of the robot's IDs (general
            protocol, when re-keying ``gait_table``).
    """
    from hormodular.controller import ModularRobot
    from hormodular.sim.imu import ImuSimulatedRobot

    tables, frequencies = hormone_tables(
        robot, gait_table, frequency_hz, protocol=protocol, role_tables=role_tables
    )
    _check_time(time_s)
    if engine == "bullet":
        sim: SimEngine = ImuSimulatedRobot(
            robot,
            imu_noise_deg=imu_noise_deg or 0.0,
            imu_seed=imu_seed,
            servo=servo,
            settings=settings,
        )
    elif imu_noise_deg is not None:
        raise SimError("the simulated IMU needs the bullet engine", field="imu_noise_deg")
    else:
        sim = simulated_robot(robot, engine=engine, servo=servo, settings=settings)
    outcome: dict[str, Any] = {}

    def drive(interface: RobotInterface) -> tuple[dict[int, int] | None, int | None]:
        controller = ModularRobot(
            robot,
            interface,
            tables,
            frequencies,
            protocol=protocol,
            use_imu=imu_noise_deg is not None,
        )
        run = controller.run(time_s)
        outcome.update(signature=run.signature, safe_gait=sorted(run.missing))
        return {int(k): int(v) for k, v in run.ids.items()}, run.configuration_id

    try:
        episode = _episode(sim, drive, record_fps)
    finally:
        sim.close()
    episode.extra.update(protocol=protocol, imu_noise_deg=imu_noise_deg, **outcome)
    return episode
