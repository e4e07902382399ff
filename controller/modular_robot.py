"""``ModularRobot``: every module's controller driving a :class:`RobotInterface`.

The loop of thesis figure 3.4. Every ``t_comm`` all modules process their hormones and
pick their oscillator parameters from the gait table; every ``t_step`` each oscillator
gives its joint target, which goes to the interface, and the interface advances
``t_step``; at the end of a communication step all modules send their hormones.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import cast

from hormodular.controller.errors import ControllerError
from hormodular.controller.gait_table import FrequencyTable, GaitParameters, GaitTable
from hormodular.controller.interface import RobotInterface
from hormodular.controller.network import HormoneNetwork, ProtocolName
from hormodular.controller.orientation import Orientation
from hormodular.controller.oscillator import SinusoidalOscillator
from hormodular.controller.role_table import GaitTables, RoleGaitTable, table_protocol
from hormodular.controller.thesis_module import ModuleState
from hormodular.robots import Link, Robot

log = logging.getLogger("hormodular.controller")


@dataclass(frozen=True)
class ControllerRun:
    """What a :meth:`ModularRobot.run` did.

    Attributes:
        ids: module index -> final ID at the end of the run.
        configuration_id: the configuration the head found (None: none or ambiguous).
        distance_m: the interface's travelled distance (None: unknown, e.g. hardware).
        discovery_periods: the last communication period in which a module's ID, role or
            configuration changed, counted from the first exchange at t = 0.
        missing: module index -> ID that had no gait parameters at the end (joint held at 0).
        duration_s: controller time at the end of the run.
        signature: general protocol: the configuration signature the modules agreed on.
    """

    ids: dict[int, int]
    configuration_id: int | None
    distance_m: float | None
    discovery_periods: int
    missing: dict[int, int] = field(default_factory=dict)
    duration_s: float = 0.0
    signature: str | None = None


@dataclass(frozen=True)
class StateChange:
    """A module's ID, role or configuration changed at controller time ``time_s``.

    ``ModularRobot.changes`` lists them, e.g. to measure the detection latency of a
    reconfiguration: the last change after the event minus the event time.
    """

    time_s: float
    index: int
    state: ModuleState


class ModularRobot:
    """All module controllers of ``robot`` in lock step, against ``interface``.

    Args:
        robot: the robot description (links and IMU orientations).
        interface: the robot to drive; its life cycle (start/stop) belongs to the caller.
        gait_table: one :class:`GaitTable`, or configuration ID -> table (the thesis' three
            tables; a module then uses the table of the configuration it learnt). With the
            general protocol: a role library, signature -> :class:`RoleGaitTable` (e.g.
            ``bundled_role_library()``), or one :class:`RoleGaitTable`.
        frequency_table: configuration ID -> Hz. When the configuration is unknown and the
            table has one entry, that entry is used. Role tables carry their own frequency
            and ignore it.
        t_comm: communication period, s (thesis: 100 ms).
        t_step: joint update period, s; ``t_comm`` must be a multiple of it.
        protocol: ``"general"`` or ``"thesis"``. None (default): the protocol the gait
            table is keyed for (:func:`~hormodular.controller.role_table.table_protocol`):
            general for role tables, thesis for tables keyed by module ID, which only the
            thesis protocol's final IDs can look up.
        lifetime_periods: periods received hormone information stays valid (1 = only the
            last period's, as in the thesis). Links can change while running through
            ``self.network.attach(link)`` / ``detach(module, connector)``; the modules
            re-discover within the protocol's period bound plus the lifetime.
        use_imu: take each module's orientation from ``interface.module_orientations()``
            (a simulated or real IMU, read once here) instead of the robot file; readings
            within 30 degrees of a quarter turn give the same IDs.

    A module whose ID is not (yet) in its table holds its joint at 0 degrees (the safe
    gait); the IDs still missing at the end are reported in :attr:`ControllerRun.missing`.
    """

    def __init__(
        self,
        robot: Robot,
        interface: RobotInterface,
        gait_table: GaitTables,
        frequency_table: FrequencyTable,
        *,
        t_comm: float = 0.1,
        t_step: float = 0.02,
        protocol: ProtocolName | None = None,
        lifetime_periods: int = 1,
        use_imu: bool = False,
    ):
        if t_step <= 0 or t_comm <= 0:
            raise ControllerError("t_comm and t_step must be positive", field="t_step")
        ratio = t_comm / t_step
        if abs(ratio - round(ratio)) > 1e-6:
            raise ControllerError(
                f"t_comm {t_comm} s must be a multiple of t_step {t_step} s", field="t_comm"
            )
        if interface.joint_count != robot.joint_count:
            raise ControllerError(
                f"interface has {interface.joint_count} joints, robot {robot.name} has "
                f"{robot.joint_count}",
                field="interface",
            )
        self.robot = robot
        self.interface = interface
        self.gait_table = gait_table
        self.frequency_table = frequency_table
        self.t_comm = t_comm
        self.t_step = t_step
        self.protocol = protocol if protocol is not None else table_protocol(gait_table)
        orientations = None
        if use_imu:
            readings = interface.module_orientations()
            if readings is None or len(readings) != robot.module_count:
                raise ControllerError(
                    "use_imu needs one (roll, pitch, yaw) per module from the interface",
                    field="use_imu",
                )
            orientations = {i: Orientation(*r) for i, r in enumerate(readings)}
        self.network = HormoneNetwork(
            robot,
            protocol=self.protocol,
            lifetime_periods=lifetime_periods,
            orientations=orientations,
        )
        self._steps_per_comm = round(ratio)
        self.reset()

    def reset(self) -> None:
        """Controllers to power-on state and controller time to 0 (not the interface)."""
        self.network.reset()
        self._step = 0
        self._last_change = 0
        self._snapshot: list[tuple[int, int | None, str, str | None]] | None = None
        self._oscillators: list[SinusoidalOscillator | None] = [None] * self.robot.module_count
        self._missing: dict[int, int] = {}
        self.changes: list[StateChange] = []

    def attach(self, link: Link) -> None:
        """Mate two connectors now (live reconfiguration); the modules re-discover."""
        self.network.attach(link)

    def detach(self, module: int, connector: int) -> None:
        """Unmate a connector now (live reconfiguration); the modules re-discover."""
        self.network.detach(module, connector)

    @property
    def time(self) -> float:
        """Controller time, s, since the last reset."""
        return self._step * self.t_step

    def run(self, seconds: float) -> ControllerRun:
        """Run the controllers and the interface for ``seconds``; return the outcome."""
        if seconds < 0 or not math.isfinite(seconds):
            raise ControllerError(f"cannot run for {seconds} s", field="seconds")
        for _ in range(round(seconds / self.t_step)):
            communicating = self._step % self._steps_per_comm == 0
            if communicating:
                self._after_processing(self.network.process_all())
            t = self.time
            angles = [osc.value(t) if osc is not None else 0.0 for osc in self._oscillators]
            self.interface.set_joint_angles(angles)
            self.interface.advance(self.t_step)
            if communicating:
                self.network.send_all()
            self._step += 1
        states = self.network.states()
        signatures = {s.signature for s in states}
        signature = signatures.pop() if len(signatures) == 1 else None
        if self._missing and self.protocol == "general" and not self._has_role_table(signature):
            log.warning(
                "%s: no gait table for signature %s; every joint holds 0 deg (safe gait)",
                self.robot.name,
                signature,
            )
        elif self._missing:
            log.warning(
                "%s: no gait parameters for %s; those joints hold 0 deg",
                self.robot.name,
                ", ".join(f"module {i} (ID {m})" for i, m in sorted(self._missing.items())),
            )
        configurations = {s.configuration_id for s in states if s.role == "head"}
        return ControllerRun(
            ids={i: s.id for i, s in enumerate(states)},
            configuration_id=configurations.pop() if len(configurations) == 1 else None,
            distance_m=self.interface.travelled_distance(),
            discovery_periods=self._last_change,
            missing=dict(self._missing),
            duration_s=self.time,
            signature=signature,
        )

    def _after_processing(self, states: list[ModuleState]) -> None:
        snapshot = [(s.id, s.configuration_id, s.role, s.role_id) for s in states]
        if self._snapshot is not None and snapshot != self._snapshot:
            self._last_change = self._step // self._steps_per_comm
            for index, (old, new) in enumerate(zip(self._snapshot, snapshot, strict=True)):
                if old != new:
                    self.changes.append(StateChange(self.time, index, states[index]))
        self._snapshot = snapshot
        self._missing = {}
        for index, state in enumerate(states):
            parameters, frequency = self._parameters_for(state)
            if parameters is None or frequency is None:
                self._missing[index] = state.id
                self._oscillators[index] = None
                continue
            current = self._oscillators[index]
            wanted = (
                parameters.amplitude_deg,
                parameters.offset_deg,
                parameters.phase_deg,
                frequency,
            )
            if (
                current is None
                or (
                    current.amplitude_deg,
                    current.offset_deg,
                    current.phase_deg,
                    current.frequency_hz,
                )
                != wanted
            ):
                self._oscillators[index] = SinusoidalOscillator(*wanted)

    def _role_table(self, signature: str | None) -> RoleGaitTable | None:
        if isinstance(self.gait_table, RoleGaitTable):
            return self.gait_table if self.gait_table.signature == signature else None
        if isinstance(self.gait_table, Mapping) and signature is not None:
            table = _entry(self.gait_table, signature)
            return table if isinstance(table, RoleGaitTable) else None
        return None

    def _has_role_table(self, signature: str | None) -> bool:
        return self._role_table(signature) is not None

    def _parameters_for(self, state: ModuleState) -> tuple[GaitParameters | None, float | None]:
        if self.protocol == "general" and not isinstance(self.gait_table, GaitTable):
            role_table = self._role_table(state.signature)
            if role_table is None or state.role_id not in role_table:
                return None, None
            return role_table.lookup(state.role_id), role_table.frequency_hz
        configuration = state.configuration_id
        if isinstance(self.gait_table, GaitTable):
            table: GaitTable | None = self.gait_table
        elif isinstance(self.gait_table, Mapping) and configuration is not None:
            found = _entry(self.gait_table, configuration)
            table = found if isinstance(found, GaitTable) else None
        else:
            table = None
        if table is None or state.id not in table:
            return None, None
        if configuration is not None and configuration in self.frequency_table:
            return table.lookup(state.id), self.frequency_table.lookup(configuration)
        if len(self.frequency_table.entries) == 1:
            return table.lookup(state.id), next(iter(self.frequency_table.entries.values()))
        return None, None


def _entry(tables: Mapping[int, GaitTable] | Mapping[str, RoleGaitTable], key: object) -> object:
    """``tables[key]`` or None; the key's type tells which kind of mapping was meant."""
    return cast("Mapping[object, object]", tables).get(key)
