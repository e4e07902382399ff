"""Live reconfiguration in PyBullet or MuJoCo: modules join and leave a walking robot.

Physics: the *full* robot of a scenario (every module that ever takes part) is built
once, as one URDF multibody. A module that is not part of the robot at the moment is a
**ghost**: its two bodies keep their place on the multibody but weigh a thousandth of
their mass (inertia scaled alike) and collide with nothing (collision group and mask 0),
so they neither touch the ground nor load the robot. Attaching restores the mass,
inertia and collisions: the limb is "plugged in" where the full robot has it. We chose
this over re-creating ``p.createConstraint`` links between separate bodies because one
multibody keeps PyBullet's exact fixed joints and needs no re-posing at attach time; the
cost is that a detached limb vanishes instead of falling off. Measured in
``docs/reconfigure.md``: the ghost-limbed quad walks the tripod gait at the tripod's speed.
MuJoCo (:class:`MujocoReconfigurableRobot`) does the same on a model with one body per
half: the bolted halves are welded (no joint), so ghosting one module changes only its
own two bodies.

Which modules are the robot: the largest connected group of modules over the links
mated now (ties: the group with the lowest module index); every other module is a ghost.

Controller: one ``ModularRobot`` over all modules of the full robot; an event calls its
``attach``/``detach`` at the same controller step as the physics change, so hormones
stop or start crossing that link. The detection latency of an event is the time from
the event to the last change of the ID, role or configuration of a module of the robot
(ghosts left out) before the next event (``ModularRobot.changes``); the run also checks
that the modules of the robot end with the gait choice that offline discovery of the
new robot gives.
"""

from __future__ import annotations

import itertools
import logging
import math
from collections.abc import Iterable
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from hormodular.controller import (
    CONFIGURATION_NAMES,
    FrequencyTable,
    ModularRobot,
    bundled_frequency_table,
    bundled_gait_tables,
    discover,
)
from hormodular.controller.role_table import bundled_role_library, known_configurations
from hormodular.robots import Link, ModuleSpec, Robot
from hormodular.sim.bullet import body_links
from hormodular.sim.errors import SimError
from hormodular.sim.imu import ImuMujocoRobot, ImuSimulatedRobot
from hormodular.sim.recorder import xy_distance
from hormodular.sim.scenario import Scenario, link_text
from hormodular.sim.settings import SimSettings

if TYPE_CHECKING:
    from hormodular.controller.network import ProtocolName
    from hormodular.controller.role_table import GaitTables
    from hormodular.sim.geometry import ServoChoice


log = logging.getLogger("hormodular.sim")

#: A ghost body keeps this fraction of its mass and inertia (not 0: PyBullet treats a
#: zero-mass link as fixed to the world).
GHOST_MASS_FACTOR = 1e-3
#: Collision group and mask of a real body (PyBullet's defaults for a dynamic body).
_REAL_COLLISION = (1, -1)
#: Thesis 7.3: detection within 4 periods (tripod, quad) or 6 (MultiDof-11-2) of 100 ms.
THESIS_BOUND_S = {0: 0.6, 1: 0.4, 2: 0.4}
#: Seconds after an event that the speed of the next phase leaves out (gait switch).
TRANSIENT_S = 1.0
#: A phase's gait choice counts as recognised when no module changed it this long (s).
STABLE_S = 1.0


def components(module_count: int, links: Iterable[Link]) -> list[list[int]]:
    """Connected groups of modules over ``links``, largest first (ties: lowest index)."""
    parent = list(range(module_count))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for link in links:
        parent[root(link.module)] = root(link.remote_module)
    groups: dict[int, list[int]] = {}
    for i in range(module_count):
        groups.setdefault(root(i), []).append(i)
    return sorted(groups.values(), key=lambda g: (-len(g), g[0]))


def sub_robot(robot: Robot, modules: list[int], links: Iterable[Link], *, name: str) -> Robot:
    """The robot made of ``modules`` (renumbered 0.. in index order) and their ``links``."""
    number = {old: new for new, old in enumerate(sorted(modules))}
    specs = tuple(
        ModuleSpec(number[m.index], m.roll_deg, m.pitch_deg, m.yaw_deg)
        for m in robot.modules
        if m.index in number
    )
    kept = tuple(
        Link(number[k.module], k.connector, number[k.remote_module], k.remote_connector)
        for k in links
        if k.module in number and k.remote_module in number
    )
    return Robot(name, specs, kept, {}, robot.source)


class ReconfigurableRobot(ImuSimulatedRobot):
    """A :class:`SimulatedRobot` of the full robot whose modules can be made ghosts.

    Args:
        robot: the full robot.
        ghosts: modules that are ghosts from the start (applied before the rest pose
            settles, and again after every :meth:`reset`).
        **options: as :class:`~hormodular.sim.imu.ImuSimulatedRobot`.
    """

    def __init__(self, robot: Robot, *, ghosts: Iterable[int] = (), **options: Any):
        self._initial_ghosts = frozenset(int(g) for g in ghosts)
        self._ghosts: frozenset[int] = frozenset()
        # Ghosting changes one module's halves: they must be links of their own.
        settings = options.pop("settings", None) or SimSettings()
        options["settings"] = replace(settings, merge_fixed_links=False)
        super().__init__(robot, **options)

    def _load(self) -> None:
        super()._load()
        p, cid = self._p, self._client
        self._body_links = body_links(self)
        self._original_dynamics = {
            link: p.getDynamicsInfo(self._body, link, physicsClientId=cid)
            for link in self._body_links.values()
        }
        self._ghosts = frozenset()
        if self._initial_ghosts:
            self.set_ghosts(self._initial_ghosts)
            self._step(round(self.settings.settle_s / self.settings.time_step_s))

    @property
    def ghosts(self) -> frozenset[int]:
        """The modules that are ghosts now."""
        return self._ghosts

    def set_ghosts(self, modules: Iterable[int]) -> None:
        """Make exactly ``modules`` ghosts; every other module real (mass, collisions)."""
        p, cid = self._p, self._client
        wanted = frozenset(int(m) for m in modules)
        for module in wanted ^ self._ghosts:
            ghost = module in wanted
            factor = GHOST_MASS_FACTOR if ghost else 1.0
            group, mask = (0, 0) if ghost else _REAL_COLLISION
            for half in ("lower", "upper"):
                link = self._body_links[(module, half)]
                mass, _, inertia = self._original_dynamics[link][:3]
                p.changeDynamics(
                    self._body,
                    link,
                    mass=mass * factor,
                    localInertiaDiagonal=[value * factor for value in inertia],
                    physicsClientId=cid,
                )
                p.setCollisionFilterGroupMask(self._body, link, group, mask, physicsClientId=cid)
        self._ghosts = wanted
        # The centre of mass (distance, trajectory) weighs the bodies as they are now.
        self._masses = np.array(
            [p.getDynamicsInfo(self._body, i, physicsClientId=cid)[0] for i in [-1, *self._links]]
        )


class MujocoReconfigurableRobot(ImuMujocoRobot):
    """The MuJoCo counterpart of :class:`ReconfigurableRobot`: the full robot, one MuJoCo
    body per half (bolted halves welded), a ghost's two bodies at
    :data:`GHOST_MASS_FACTOR` of their mass and inertia and without contacts.

    Args:
        robot: the full robot.
        ghosts: modules that are ghosts from the start (applied before the drop and
            settle of every :meth:`reset`).
        **options: as :class:`~hormodular.sim.imu.ImuMujocoRobot`.
    """

    def __init__(self, robot: Robot, *, ghosts: Iterable[int] = (), **options: Any):
        self._initial_ghosts = frozenset(int(g) for g in ghosts)
        self._ghosts: frozenset[int] = frozenset()
        self._original: tuple[np.ndarray, ...] | None = None
        settings = options.pop("settings", None) or SimSettings()
        options["settings"] = replace(settings, merge_fixed_links=False)
        super().__init__(robot, **options)

    @property
    def ghosts(self) -> frozenset[int]:
        """The modules that are ghosts now."""
        return self._ghosts

    def reset(self) -> None:
        """The initial ghosts, then the drop and settle of :class:`MujocoRobot`."""
        model = self.model
        if self._original is None:
            self._original = (
                model.body_mass.copy(),
                model.body_inertia.copy(),
                model.geom_contype.copy(),
                model.geom_conaffinity.copy(),
                model.pair_margin.copy(),
            )
        self.set_ghosts(self._initial_ghosts)
        super().reset()

    def set_ghosts(self, modules: Iterable[int]) -> None:
        """Make exactly ``modules`` ghosts; every other module real (mass, collisions)."""
        wanted = frozenset(int(m) for m in modules)
        if wanted == self._ghosts:
            return
        mj, model, data = self._mj, self.model, self.data
        assert self._original is not None, "reset() records the originals first"
        mass, inertia, contype, conaffinity, margin = self._original
        ghost_bodies = {self.half_bodies[(m, h)] for m in wanted for h in ("lower", "upper")}
        for body in {
            self.half_bodies[(m, h)] for m in wanted ^ self._ghosts for h in ("lower", "upper")
        }:
            factor = GHOST_MASS_FACTOR if body in ghost_bodies else 1.0
            model.body_mass[body] = mass[body] * factor
            model.body_inertia[body] = inertia[body] * factor
        geoms = np.isin(model.geom_bodyid, sorted(ghost_bodies))
        model.geom_contype[:] = np.where(geoms, 0, contype)
        model.geom_conaffinity[:] = np.where(geoms, 0, conaffinity)
        # Explicit pairs ignore contype/conaffinity: a pair with a ghost never comes
        # within a margin of minus one metre.
        if model.npair:
            ghost_pair = geoms[model.pair_geom1] | geoms[model.pair_geom2]
            model.pair_margin[:] = np.where(ghost_pair, -1.0, margin)
        # The masses of the subtrees (centre of mass) and the constants derived from the
        # masses; mj_setConst works on ``data``, so the state is kept around it.
        spec = mj.mjtState.mjSTATE_FULLPHYSICS
        state = np.empty(mj.mj_stateSize(model, spec))
        mj.mj_getState(model, data, state, spec)
        mj.mj_setConst(model, data)
        mj.mj_setState(model, data, state, spec)
        mj.mj_forward(model, data)
        self._ghosts = wanted
        self._settled = None  # the settled state belongs to the other ghosts


def reconfigurable_robot(
    robot: Robot, *, engine: str = "bullet", ghosts: Iterable[int] = (), **options: Any
) -> ReconfigurableRobot | MujocoReconfigurableRobot:
    """The full robot of a scenario on ``engine`` (``"bullet"`` or ``"mujoco"``).

    Raises:
        SimError: another engine.
    """
    if engine == "bullet":
        return ReconfigurableRobot(robot, ghosts=ghosts, **options)
    if engine == "mujoco":
        return MujocoReconfigurableRobot(robot, ghosts=ghosts, **options)
    raise SimError(
        f"live reconfiguration needs the bullet or mujoco engine, not {engine!r}", field="engine"
    )


@dataclass(frozen=True)
class PhaseReport:
    """One stretch of time between events.

    Attributes:
        start_s, end_s: the phase (s).
        modules: module indices of the robot (not ghosts).
        configuration: thesis configuration name the new robot is (None: another one).
        signature: general-protocol signature of the robot (offline discovery).
        speed_cm_s: XY speed of the centre of mass from ``start_s + TRANSIENT_S`` to
            ``end_s`` (NaN when the phase is shorter than that).
        recognised: every module of the robot ended the phase with the gait choice
            offline discovery gives (thesis: configuration and ID; general: signature
            and role ID) and held it for the last ``STABLE_S`` of the phase (the last
            half of a shorter phase).
        safe_gait: modules of the robot that ended without gait parameters (joint at 0).
    """

    start_s: float
    end_s: float
    modules: tuple[int, ...]
    configuration: str | None
    signature: str | None
    speed_cm_s: float
    recognised: bool
    safe_gait: tuple[int, ...]


@dataclass(frozen=True)
class EventReport:
    """What one attach/detach did.

    Attributes:
        time_s, action, link: the event.
        latency_s: event to the last change of the state of a module of the robot
            (ghosts left out) before the next event (0 when nothing changed).
        bound_s: the thesis' detection bound for the new configuration (None: not one
            of the three).
        speed_before_cm_s, speed_after_cm_s: speeds of the phases before and after.
        before, after: configuration names (None: not a thesis configuration).
        recognised: the modules ended the next phase with offline discovery's gait
            choice (else the latency only says when they last changed their minds).
    """

    time_s: float
    action: str
    link: str
    latency_s: float
    bound_s: float | None
    speed_before_cm_s: float
    speed_after_cm_s: float
    before: str | None
    after: str | None
    recognised: bool = True

    @property
    def within_bound(self) -> bool | None:
        """Recognised within the thesis bound (None when there is no bound)."""
        if self.bound_s is None:
            return None
        return self.recognised and self.latency_s <= self.bound_s + 1e-9


@dataclass
class ScenarioRun:
    """The outcome of :func:`run_scenario`."""

    scenario: str
    protocol: ProtocolName
    sim_time_s: float
    wall_s: float
    phases: list[PhaseReport]
    events: list[EventReport]
    trajectory: np.ndarray = field(repr=False)
    failed: bool = False
    engine: str = "bullet"

    def to_json(self) -> dict[str, Any]:
        """JSON-able summary (NaN becomes None)."""

        def clean(value: object) -> object:
            if isinstance(value, float) and not math.isfinite(value):
                return None
            return value

        return {
            "scenario": self.scenario,
            "engine": self.engine,
            "protocol": self.protocol,
            "sim_time_s": self.sim_time_s,
            "wall_s": self.wall_s,
            "failed": self.failed,
            "phases": [
                {k: clean(v) if not isinstance(v, tuple) else list(v) for k, v in vars(p).items()}
                for p in self.phases
            ],
            "events": [
                {**{k: clean(v) for k, v in vars(e).items()}, "within_bound": e.within_bound}
                for e in self.events
            ],
        }


def run_scenario(
    scenario: Scenario,
    *,
    protocol: ProtocolName | None = None,
    imu_noise_deg: float | None = None,
    seed: int = 0,
    settings: SimSettings | None = None,
    servo: ServoChoice = "futaba3003s",
    time_s: float | None = None,
    engine: str = "bullet",
) -> ScenarioRun:
    """Simulate ``scenario``: the robot walks, modules join and leave, the gait follows.

    Args:
        scenario: a loaded scenario.
        protocol: overrides the scenario's (``"general"`` or ``"thesis"``).
        imu_noise_deg: overrides the scenario's; not None = orientations from the
            simulated IMU with this noise (seeded with ``seed``).
        seed: IMU noise seed.
        settings: physics settings (fast defaults).
        servo: built-in servo name or a ``hormodular.cad.Servo``.
        time_s: run only this long (events after it are left out).
        engine: ``"bullet"`` (PyBullet, default) or ``"mujoco"``.

    Returns:
        The :class:`ScenarioRun` with one phase per stretch between events.
    """
    import time as wallclock

    protocol = protocol or scenario.protocol
    noise = imu_noise_deg if imu_noise_deg is not None else scenario.imu_noise_deg
    end_s = float(time_s) if time_s is not None else scenario.time_s
    events = [e for e in scenario.events if e.time_s < end_s]
    robot = scenario.robot
    mated = [k for k in robot.links if k not in scenario.detached_at_start]
    ghosts = [m for group in components(len(robot.modules), mated)[1:] for m in group]
    sim = reconfigurable_robot(
        robot,
        engine=engine,
        ghosts=ghosts,
        servo=servo,
        settings=settings,
        imu_noise_deg=noise or 0.0,
        imu_seed=seed,
    )
    try:
        if protocol == "general":
            tables: GaitTables = bundled_role_library()
            frequencies = FrequencyTable({})
        else:
            tables, frequencies = bundled_gait_tables(), bundled_frequency_table()
        controller = ModularRobot(
            robot,
            sim,
            tables,
            frequencies,
            protocol=protocol,
            lifetime_periods=scenario.lifetime_periods,
            use_imu=noise is not None,
        )
        for link in scenario.detached_at_start:
            controller.detach(link.module, link.connector)
        start = wallclock.perf_counter()
        # The ghost modules form robots of their own without a gait table, and the
        # controller would warn about them at every phase; phases report safe gaits.
        quiet = logging.getLogger("hormodular.controller")
        level = quiet.level
        quiet.setLevel(logging.ERROR)
        try:
            phases, failed = _run_phases(sim, controller, robot, mated, events, end_s, protocol)
        finally:
            quiet.setLevel(level)
        wall = wallclock.perf_counter() - start
        failed = failed or sim.failed
        trajectory = sim.trajectory()
    finally:
        sim.close()
    reports = _event_reports(events, phases, controller.changes)
    return ScenarioRun(
        scenario.name, protocol, end_s, wall, phases, reports, trajectory, failed, engine
    )


def _run_phases(sim, controller, robot, mated, events, end_s, protocol):
    """Run phase by phase, applying each event to physics and controller at its time."""
    mated = list(mated)
    phases: list[PhaseReport] = []
    boundaries = [0.0, *(e.time_s for e in events), end_s]
    failed = False
    for k, (start, stop) in enumerate(itertools.pairwise(boundaries)):
        if k > 0:
            event = events[k - 1]
            if event.action == "attach":
                mated.append(event.link)
                controller.attach(event.link)
            else:
                mated.remove(event.link)
                controller.detach(event.link.module, event.link.connector)
            groups = components(len(robot.modules), mated)
            sim.set_ghosts(m for group in groups[1:] for m in group)
            log.info("t = %.2f s: %s", start, event.describe())
        members = components(len(robot.modules), mated)[0]
        measure_from = min(stop, start + TRANSIENT_S)
        controller.run(measure_from - controller.time)
        com_start = sim.centre_of_mass()
        outcome = controller.run(stop - controller.time)
        com_end = sim.centre_of_mass()
        duration = stop - measure_from
        speed = 100.0 * xy_distance(com_start, com_end) / duration if duration > 0 else math.nan
        if not np.all(np.isfinite(com_end)):
            failed, speed = True, math.nan
        phases.append(
            _phase_report(
                controller, outcome.missing, robot, members, mated, (start, stop), speed, protocol
            )
        )
    return phases, failed


def _phase_report(controller, missing, robot, members, mated, span, speed, protocol) -> PhaseReport:
    """Compare the live states of the robot's modules with offline discovery."""
    start, stop = span
    alone = sub_robot(robot, members, mated, name=f"{robot.name}@{start:g}s")
    expected = discover(alone, protocol=protocol)
    reference = discover(alone, protocol="general")
    states = controller.network.states()
    recognised = True
    for new, old in enumerate(sorted(members)):
        state = states[old]
        if protocol == "general":
            role = expected.modules[new].role_id
            recognised &= (state.signature, state.role_id) == (expected.signature, role)
        else:
            wanted = (expected.configuration_id, expected.modules[new].id)
            recognised &= (state.configuration_id, state.id) == wanted
    # Held, not just passing through: a protocol that oscillates can end a phase on the
    # right state by parity.
    held_from = stop - min(STABLE_S, (stop - start) / 2)
    recognised &= not any(
        c.index in members and held_from - 1e-9 <= c.time_s < stop for c in controller.changes
    )
    configuration = _known_configuration(reference.signature)
    return PhaseReport(
        start_s=start,
        end_s=stop,
        modules=tuple(sorted(members)),
        configuration=CONFIGURATION_NAMES.get(configuration) if configuration is not None else None,
        signature=reference.signature,
        speed_cm_s=speed,
        recognised=bool(recognised),
        safe_gait=tuple(sorted(i for i in missing if i in members)),
    )


def _known_configuration(signature: str | None) -> int | None:

    return known_configurations().get(signature) if signature is not None else None


def _event_reports(events, phases, changes) -> list[EventReport]:

    by_name = {name: configuration for configuration, name in CONFIGURATION_NAMES.items()}
    reports = []
    for k, event in enumerate(events):
        before, after = phases[k], phases[k + 1]
        times = [
            c.time_s
            for c in changes
            if event.time_s - 1e-9 <= c.time_s < after.end_s - 1e-9 and c.index in after.modules
        ]
        latency = max(times) - event.time_s if times else 0.0
        configuration = by_name.get(after.configuration) if after.configuration else None
        reports.append(
            EventReport(
                time_s=event.time_s,
                action=event.action,
                link=link_text(event.link),
                latency_s=round(latency, 6),
                bound_s=THESIS_BOUND_S.get(configuration) if configuration is not None else None,
                speed_before_cm_s=before.speed_cm_s,
                speed_after_cm_s=after.speed_cm_s,
                before=before.configuration,
                after=after.configuration,
                recognised=after.recognised,
            )
        )
    return reports
