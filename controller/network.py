"""All modules of a robot wired together, run in lock step, and ``discover()``.

The sequential scheme of the thesis (3.3.1): in every communication period all modules
process their inputs, then all modules send their outputs, so a hormone crosses exactly
one link per period. Processing order and buffer order can be shuffled (``rng``) to
show the result does not depend on them.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, Literal, get_args

import numpy as np

from hormodular.controller.errors import ControllerError
from hormodular.controller.orientation import Orientation
from hormodular.controller.thesis_module import ROLE_HEAD, Module, ModuleState
from hormodular.robots import Link, Robot

#: The hormone protocols: the thesis' (configuration IDs) and the general one (signatures).
ProtocolName = Literal["thesis", "general"]
PROTOCOLS: tuple[ProtocolName, ...] = get_args(ProtocolName)
#: The protocol of every function and command that does not say otherwise (issue 11).
DEFAULT_PROTOCOL: ProtocolName = "general"


def _module_factory(protocol: ProtocolName) -> Callable[..., Any]:
    if protocol == "thesis":
        return Module
    if protocol == "general":
        from hormodular.importable import module_exists

        if not module_exists("hormodular.controller.general_module"):
            raise ControllerError("the general protocol is not available yet", field="protocol")
        from hormodular.controller.general_module import GeneralModule

        return GeneralModule
    raise ControllerError(
        f"unknown protocol {protocol!r}; use one of {', '.join(PROTOCOLS)}", field="protocol"
    )


class HormoneNetwork:
    """The robot's module controllers with their connectors mated as the links say.

    Args:
        robot: the robot.
        protocol: ``"general"`` (default) or ``"thesis"``.
        orientations: per-module IMU readings; default: the robot file's orientations.
        lifetime_periods: how long received information stays valid in each module.
        rng: when given, shuffles the processing order and every input buffer each period.
        module_options: extra keyword arguments for every module (e.g. ``settle_periods``).
    """

    def __init__(
        self,
        robot: Robot,
        *,
        protocol: ProtocolName = DEFAULT_PROTOCOL,
        orientations: Mapping[int, Orientation] | None = None,
        lifetime_periods: int = 1,
        rng: np.random.Generator | None = None,
        module_options: Mapping[str, Any] | None = None,
    ):
        factory = _module_factory(protocol)
        self.robot = robot
        self.protocol = protocol
        self.rng = rng
        if orientations is None:
            orientations = {m.index: Orientation(*m.orientation_deg) for m in robot.modules}
        self.modules = [
            factory(
                orientations[m.index],
                lifetime_periods=lifetime_periods,
                label=f"{robot.name}: module {m.index}",
                **dict(module_options or {}),
            )
            for m in robot.modules
        ]
        for link in robot.links:
            self.modules[link.module].connectors[link.connector].connect(
                self.modules[link.remote_module].connectors[link.remote_connector]
            )
        self.period = 0

    def attach(self, link: Link) -> None:
        """Mate two connectors while running (live reconfiguration).

        Raises:
            ControllerError: a connector that is already mated.
        """
        local = self.modules[link.module].connectors[link.connector]
        remote = self.modules[link.remote_module].connectors[link.remote_connector]
        if local.remote is not None or remote.remote is not None:
            raise ControllerError(f"connector already mated: {link}", field="link")
        local.connect(remote)

    def detach(self, module: int, connector: int) -> None:
        """Unmate a connector (and its partner) while running; hormones in flight are lost."""
        self.modules[module].connectors[connector].disconnect()

    def reset(self) -> None:
        """Every module back to its power-on state."""
        for module in self.modules:
            module.reset()
        self.period = 0

    def process_all(self) -> list[ModuleState]:
        """Every module processes its inputs (in shuffled order when ``rng`` is set)."""
        order = list(range(len(self.modules)))
        if self.rng is not None:
            self.rng.shuffle(order)
            for module in self.modules:
                for connector in module.connectors:
                    self.rng.shuffle(connector.inputs)
        for index in order:
            self.modules[index].process_hormones()
        return self.states()

    def send_all(self) -> None:
        """Every module sends its output buffers over its links."""
        for module in self.modules:
            for connector in module.connectors:
                connector.send()
        self.period += 1

    def exchange(self) -> list[ModuleState]:
        """One full communication period: process, then send. Returns the states."""
        states = self.process_all()
        self.send_all()
        return states

    def states(self) -> list[ModuleState]:
        """Each module's current state, by module index."""
        return [module.state for module in self.modules]


@dataclass(frozen=True)
class ModuleRole:
    """One module's discovery result."""

    index: int
    topology_id: int
    id: int
    role: str
    role_id: str | None = None


@dataclass(frozen=True)
class Discovery:
    """Result of running a protocol to a fixed point without physics.

    Attributes:
        periods: the last communication period in which any module's ID, role or
            configuration changed (the first exchange is period 0 at t = 0), i.e. the
            time of the last final ID divided by T_comm.
        signature: general protocol only: the configuration signature.
    """

    robot: str
    protocol: ProtocolName
    configuration_id: int | None
    periods: int
    modules: list[ModuleRole] = field(default_factory=list)
    signature: str | None = None
    converged: bool = True

    @property
    def ids(self) -> dict[int, int]:
        """Module index -> final ID."""
        return {m.index: m.id for m in self.modules}

    @property
    def heads(self) -> list[int]:
        """Indices of the modules whose role is head."""
        return [m.index for m in self.modules if m.role == ROLE_HEAD]

    def to_json(self) -> dict[str, Any]:
        """The ``hormodular discover --json`` object."""
        result: dict[str, Any] = {
            "robot": self.robot,
            "protocol": self.protocol,
            "configuration_id": self.configuration_id,
            "periods": self.periods,
        }
        if self.signature is not None:
            result["signature"] = self.signature
        modules = []
        for m in self.modules:
            entry: dict[str, Any] = {
                "index": m.index,
                "topology_id": m.topology_id,
                "id": m.id,
                "role": m.role,
            }
            if m.role_id is not None:
                entry["role_id"] = m.role_id
            modules.append(entry)
        result["modules"] = modules
        return result


def _agreed_configuration(states: list[ModuleState]) -> int | None:
    heads = {s.configuration_id for s in states if s.role == ROLE_HEAD}
    return heads.pop() if len(heads) == 1 else None


def discover(
    robot: Robot,
    *,
    protocol: ProtocolName = DEFAULT_PROTOCOL,
    orientations: Mapping[int, Orientation] | None = None,
    rng: np.random.Generator | None = None,
    max_periods: int | None = None,
) -> Discovery:
    """Run the hormone protocol on ``robot`` without physics until nothing changes.

    ``protocol`` is ``"general"`` (default: signature, role IDs, and the thesis
    configuration ID when the signature is one of the shipped role tables) or ``"thesis"``
    (the thesis' final module IDs, the keys of ID-keyed gait tables).
    The network runs ``max_periods`` periods and reports the final state. The default is
    beyond any path a hormone can take: ``4 · modules + 8`` for the thesis protocol,
    ``2 · (diameter + 2) + 2`` for the general one (proved to settle by diameter + 2).

    Raises:
        OrientationError: a link whose orientations no quarter turn relates.
        ControllerError: unknown protocol.
    """
    network = HormoneNetwork(robot, protocol=protocol, orientations=orientations, rng=rng)
    if max_periods is not None:
        total = max_periods
    elif protocol == "general":
        total = 2 * (robot_diameter(robot) + 2) + 2
    else:
        total = 4 * robot.module_count + 8
    last_change = 0
    previous: list[Any] | None = None
    for period in range(total):
        snapshot = [_comparable(s) for s in network.exchange()]
        if previous is not None and snapshot != previous:
            last_change = period
        previous = snapshot
    # Settled means unchanged for the last half of the run (longer than any hormone path).
    converged = last_change < total // 2
    return _discovery(robot, network, last_change, converged)


def robot_diameter(robot: Robot) -> int:
    """Longest path between two modules, in links (breadth-first search from each module)."""
    longest = 0
    for start in range(robot.module_count):
        distance = {start: 0}
        frontier = [start]
        while frontier:
            following = []
            for index in frontier:
                for remote, _ in robot.neighbours(index).values():
                    if remote not in distance:
                        distance[remote] = distance[index] + 1
                        following.append(remote)
            frontier = following
        longest = max(longest, max(distance.values()))
    return longest


def _comparable(state: Any) -> tuple[object, ...]:
    return (
        state.topology_id,
        state.id,
        state.configuration_id,
        state.role,
        getattr(state, "role_id", None),
        getattr(state, "signature", None),
    )


def _discovery(robot: Robot, network: HormoneNetwork, periods: int, converged: bool) -> Discovery:
    states = network.states()
    signatures = {getattr(s, "signature", None) for s in states}
    return Discovery(
        robot=robot.name,
        protocol=network.protocol,
        configuration_id=_agreed_configuration(states),
        periods=periods,
        modules=[
            ModuleRole(
                index=i,
                topology_id=s.topology_id,
                id=s.id,
                role=s.role,
                role_id=getattr(s, "role_id", None),
            )
            for i, s in enumerate(states)
        ],
        signature=signatures.pop() if len(signatures) == 1 else None,
        converged=converged,
    )
