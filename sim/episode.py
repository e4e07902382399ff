"""Episodes: run a gait (open loop or under the hormone controller) and measure it.

``evaluate_gait`` is the fitness function of evolution: it never raises because the
physics exploded; such an episode comes back with ``failed=True`` and a NaN speed.
Simulated robots are cached per process (one per robot/servo/settings/engine), so
repeated evaluations reuse the loaded and settled world.
"""

from __future__ import annotations

import logging
import math
import time
from collections import OrderedDict
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal, TypeAlias, get_args

import numpy as np

from hormodular.sim.errors import SimError
from hormodular.sim.perturb import PerturbedInterface, World
from hormodular.sim.recording import Recording, RecordingRobot
from hormodular.sim.settings import SimSettings

if TYPE_CHECKING:
    from hormodular.controller import Oscillator, RobotInterface
    from hormodular.controller.network import ProtocolName
    from hormodular.controller.role_table import GaitTables
    from hormodular.robots import Robot
    from hormodular.sim.bullet import SimulatedRobot
    from hormodular.sim.geometry import ServoChoice
    from hormodular.sim.mujoco_engine import MujocoRobot
    from hormodular.sim.planar import PlanarRobot

    #: A simulated robot of any engine.
    SimEngine: TypeAlias = SimulatedRobot | MujocoRobot | PlanarRobot

log = logging.getLogger("hormodular.sim")

#: The physics engines: PyBullet, pymunk (planar robots) and MuJoCo.
EngineName = Literal["bullet", "planar", "mujoco"]
ENGINES: tuple[EngineName, ...] = get_args(EngineName)
#: Open-loop oscillators from the discovered IDs, or the hormone controller at run time.
ControllerName = Literal["open-loop", "hormone"]
CONTROLLERS: tuple[ControllerName, ...] = get_args(ControllerName)
#: Faster than this (m/s) a modular robot is not walking: the physics exploded.
_MAX_PLAUSIBLE_SPEED_M_S = 5.0
_CACHE_SIZE = 2
_SIMULATORS: OrderedDict[str, SimEngine] = OrderedDict()


@dataclass
class Episode:
    """What one simulated run measured. SI units except the speed (cm/s, as the thesis).

    Attributes:
        distance_m: XY distance of the centre of mass from start to end.
        speed_cm_s: ``distance / sim time`` in cm/s (NaN when failed).
        sim_time_s: simulated seconds.
        wall_s: wall-clock seconds the run took (after the world was rebuilt and settled).
        trajectory: (n, 4) float ``[t, x, y, z]`` of the centre of mass.
        ids: final module IDs (module index -> ID) when the hormone controller ran.
        failed: the physics blew up (NaN, robot flung away); the numbers are meaningless.
        configuration_id: configuration the controller discovered (hormone only).
        recording: base pose and joint angles per frame, when asked for (``record_fps``).
    """

    distance_m: float
    speed_cm_s: float
    sim_time_s: float
    wall_s: float
    trajectory: np.ndarray
    ids: dict[int, int] | None
    failed: bool
    configuration_id: int | None = None
    extra: dict[str, Any] = field(default_factory=dict)
    recording: Recording | None = None

    @property
    def real_time_factor(self) -> float:
        """Simulated seconds per wall second."""
        return self.sim_time_s / self.wall_s if self.wall_s > 0 else math.inf


def simulated_robot(
    robot: Robot,
    *,
    engine: EngineName = "bullet",
    servo: ServoChoice = "futaba3003s",
    settings: SimSettings | None = None,
    with_visuals: bool = False,
    world: World | None = None,
) -> SimEngine:
    """A new simulated robot on ``engine`` (``"bullet"``, ``"planar"`` or ``"mujoco"``) in
    ``world`` (perturbed worlds: PyBullet only)."""
    if engine == "bullet":
        from hormodular.sim.bullet import SimulatedRobot

        return SimulatedRobot(
            robot, servo=servo, settings=settings, with_visuals=with_visuals, world=world
        )
    if world is not None and world != World():
        raise SimError(f"engine {engine!r} cannot simulate perturbed worlds", field="engine")
    if engine == "planar":
        from hormodular.sim.planar import PlanarRobot

        return PlanarRobot(robot, servo=servo, settings=settings)
    if engine == "mujoco":
        from hormodular.sim.mujoco_engine import MujocoRobot

        return MujocoRobot(robot, servo=servo, settings=settings, with_visuals=with_visuals)
    raise SimError(f"unknown engine {engine!r}; choose one of {', '.join(ENGINES)}", field="engine")


def cached_simulated_robot(
    robot: Robot,
    *,
    engine: EngineName,
    servo: ServoChoice,
    settings: SimSettings | None,
    world: World | None = None,
) -> SimEngine:
    """A simulated robot reused across calls with the same inputs (small LRU)."""
    key = repr((engine, robot, servo, settings, world))
    sim = _SIMULATORS.pop(key, None)
    if sim is None:
        sim = simulated_robot(robot, engine=engine, servo=servo, settings=settings, world=world)
        while len(_SIMULATORS) >= _CACHE_SIZE:
            _, old = _SIMULATORS.popitem(last=False)
            old.close()
    _SIMULATORS[key] = sim
    return sim


def evaluate_gait(
    robot: Robot,
    gait_table: GaitTables | None,
    frequency_hz: float,
    *,
    time_s: float = 30.0,
    engine: EngineName = "bullet",
    servo: ServoChoice = "futaba3003s",
    controller: ControllerName = "open-loop",
    settings: SimSettings | None = None,
    protocol: ProtocolName = "general",
    record_fps: float | None = None,
    world: World | None = None,
) -> Episode:
    """Simulate ``robot`` walking with the gait in ``gait_table`` for ``time_s`` seconds.

    Args:
        robot: a ``hormodular.robots.Robot``.
        gait_table: a ``hormodular.controller.GaitTable`` keyed by final module ID.
        frequency_hz: oscillation frequency (for the hormone controller: of the
            configuration it discovers).
        time_s: simulated time (the thesis evaluates 30 s).
        engine: ``"bullet"`` (3-D, PyBullet), ``"mujoco"`` (3-D, MuJoCo) or
            ``"planar"`` (pitch-pitch chains only).
        servo: built-in servo name or a ``hormodular.cad.Servo``.
        controller: ``"open-loop"`` oscillators from the final IDs, or ``"hormone"``:
            the modules discover the configuration while walking, as in the thesis.
        settings: physics settings (fast defaults).
        protocol: hormone controller only: ``"general"`` (default; the bundled role
            tables plus ``gait_table`` re-keyed by role for this robot) or ``"thesis"``
            (``gait_table`` looked up by the thesis' final IDs).
        record_fps: also record the episode at this rate (``Episode.recording``), for
            the 3-D viewer; any engine.
        world: simulate this perturbed world (``hormodular.sim.perturb``; PyBullet
            only); the hormone controller then reads the (noisy) IMU orientations.

    Returns:
        The :class:`Episode`; ``failed=True`` (speed NaN) when the physics exploded.

    Raises:
        SimError / GaitTableError: bad inputs (unknown engine, robot the engine cannot
            model, gait table without a module's ID), never a physics failure.
    """
    if controller not in CONTROLLERS:
        raise SimError(
            f"unknown controller {controller!r}; choose one of {', '.join(CONTROLLERS)}",
            field="controller",
        )
    _check_time(time_s)
    sim = cached_simulated_robot(robot, engine=engine, servo=servo, settings=settings, world=world)
    if controller == "open-loop":
        from hormodular.controller import oscillators_for, run_open_loop

        if gait_table is None:
            raise SimError("an open-loop episode needs a gait table", field="gait_table")
        oscillators = oscillators_for(robot, gait_table, frequency_hz)

        def drive(interface: RobotInterface) -> tuple[dict[int, int] | None, int | None]:
            run_open_loop(interface, oscillators, time_s)
            return None, None

    else:
        from hormodular.sim.hormone_episode import hormone_tables

        tables = hormone_tables(robot, gait_table, frequency_hz, protocol=protocol)

        def drive(interface: RobotInterface) -> tuple[dict[int, int] | None, int | None]:
            return _run_hormone(robot, interface, *tables, time_s, protocol, world is not None)

    return _episode(sim, drive, record_fps, world)


def evaluate_oscillators(
    robot: Robot,
    oscillators: Sequence[Oscillator],
    *,
    time_s: float = 30.0,
    engine: EngineName = "bullet",
    servo: ServoChoice = "futaba3003s",
    settings: SimSettings | None = None,
    record_fps: float | None = None,
    world: World | None = None,
) -> Episode:
    """Like :func:`evaluate_gait`, open loop, with one given oscillator per module.

    For gaits a gait table cannot hold: modules that share a final ID (the middle of a
    snake) get different phases here. ``oscillators[i]`` drives joint ``i``.
    """
    from hormodular.controller import run_open_loop

    _check_time(time_s)
    sim = cached_simulated_robot(robot, engine=engine, servo=servo, settings=settings, world=world)

    def drive(interface) -> tuple[None, None]:
        run_open_loop(interface, list(oscillators), time_s)
        return None, None

    return _episode(sim, drive, record_fps, world)


def _check_time(time_s: float) -> None:
    if not (time_s > 0 and math.isfinite(time_s)):
        raise SimError(f"episode time must be positive, got {time_s!r}", field="time_s")


def _episode(
    sim: SimEngine,
    drive: Callable[[RobotInterface], tuple[dict[int, int] | None, int | None]],
    record_fps: float | None = None,
    world: World | None = None,
):
    """Reset ``sim``, run ``drive(interface)`` and measure; physics failures become ``failed``.

    With ``record_fps`` the interface is a :class:`RecordingRobot` around ``sim``; with
    ``world`` a :class:`PerturbedInterface` around that.
    """
    recorder = None
    if record_fps is not None:
        assembly = getattr(sim, "assembly", None)
        root = assembly.root[0] if assembly is not None else 0
        recorder = RecordingRobot(sim, fps=record_fps, root_module=root)
    sim.reset()
    if recorder is not None:
        recorder.begin()
    start = time.perf_counter()
    ids: dict[int, int] | None = None
    configuration_id: int | None = None
    failed = False
    try:
        interface: RobotInterface = sim if recorder is None else recorder
        if world is not None:
            interface = PerturbedInterface(interface, world)
        ids, configuration_id = drive(interface)
        distance = float(sim.travelled_distance())
    except Exception as error:  # engine errors (pybullet.error, NaN maths) are failures
        if _is_bad_input(error):
            raise
        log.warning("physics failed: %s: %s", type(error).__name__, error)
        failed, distance = True, math.nan
    wall = time.perf_counter() - start
    sim_time = float(sim.time())
    failed = failed or bool(sim.failed) or not math.isfinite(distance)
    if not failed and sim_time > 0 and distance / sim_time > _MAX_PLAUSIBLE_SPEED_M_S:
        failed = True
    return Episode(
        distance_m=distance if not failed else math.nan,
        speed_cm_s=100.0 * distance / sim_time if not failed and sim_time > 0 else math.nan,
        sim_time_s=sim_time,
        wall_s=wall,
        trajectory=sim.trajectory(),
        ids=ids,
        failed=failed,
        configuration_id=configuration_id,
        recording=None if recorder is None else _finished(recorder, sim),
    )


def _finished(recorder: RecordingRobot, sim: SimEngine) -> Recording:
    return recorder.finish(
        robot=str(sim.robot.name),
        engine=str(getattr(sim, "engine", type(sim).__name__)),
        com=sim.trajectory(),
    )


def _run_hormone(robot, sim, tables, frequencies, time_s, protocol, use_imu=False):
    from hormodular.controller import ModularRobot

    run = ModularRobot(robot, sim, tables, frequencies, protocol=protocol, use_imu=use_imu).run(
        time_s
    )
    ids = {int(k): int(v) for k, v in dict(run.ids).items()} if run.ids is not None else None
    return ids, run.configuration_id


def _is_bad_input(error: Exception) -> bool:
    from hormodular.errors import HormodularError

    return isinstance(error, HormodularError | TypeError | KeyError | AttributeError)
