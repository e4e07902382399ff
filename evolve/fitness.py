"""Fitness of a gait: average speed of the robot in the simulator, in cm/s.

Runs inside the worker processes of an :class:`~hormodular.evolve.executor.Executor`; what crosses
the process boundary is a small picklable :class:`EvaluationTask`.
"""

from __future__ import annotations

import functools
import logging
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from hormodular.errors import HormodularError

if TYPE_CHECKING:
    from hormodular.cad import Servo
    from hormodular.controller import GaitTable
    from hormodular.robots import Robot
    from hormodular.sim import Episode
    from hormodular.sim.episode import EngineName

log = logging.getLogger("hormodular.evolve")

#: Simulator engines an evolution may use.
ENGINES: tuple[EngineName, ...] = ("bullet", "planar", "mujoco")
#: The servo of a run that names none (the thesis' Futaba S3003).
DEFAULT_SERVO = "futaba3003s"


@dataclass(frozen=True)
class EvaluationTask:
    """One individual to evaluate: everything a worker needs, as plain values.

    ``rows`` are ``(module_id, amplitude_deg, offset_deg, phase_deg)``; ``genes`` is the raw
    genome (for fitness functions that score genes directly, e.g. analytic test functions).
    """

    robot: str
    genes: tuple[float, ...]
    rows: tuple[tuple[int, float, float, float], ...]
    frequency_hz: float
    time_s: float
    engine: EngineName
    servo: str = DEFAULT_SERVO
    pcb: str | None = None


@functools.lru_cache(maxsize=16)
def load_run_servo(servo: str = DEFAULT_SERVO, pcb: str | None = None) -> Servo:
    """The ``hormodular.cad.Servo`` of a run: a built-in name or a servo file, and its board.

    ``pcb`` (a built-in board name or a board file) replaces the servo's ``default_pcb``,
    so every module geometry of the run is built around it.
    """
    import dataclasses

    from hormodular.cad import load_pcb, load_servo

    loaded = load_servo(servo)
    if pcb is None:
        return loaded
    load_pcb(pcb)  # a bad board is named here, not in the middle of a simulation
    return dataclasses.replace(loaded, default_pcb=pcb)


@functools.lru_cache(maxsize=16)
def _load_robot(name_or_path: str) -> Robot:
    from hormodular.robots import load_robot

    return load_robot(name_or_path)


def simulate_individual(
    robot: str | Robot,
    gait_table: GaitTable,
    frequency_hz: float,
    time_s: float,
    engine: EngineName,
    *,
    record_fps: float | None = None,
    servo: str = DEFAULT_SERVO,
    pcb: str | None = None,
) -> Episode:
    """Simulate one open-loop episode of ``gait_table``.

    Every episode is a pure function of its arguments: the simulator rebuilds its world on
    ``reset()``, so results do not depend on what the worker process simulated before (which
    makes results independent of the worker count and of where a run was resumed).

    Args:
        robot: a bundled robot name, a robot file path, or a loaded robot.
        gait_table: parameters keyed by final module ID.
        frequency_hz: oscillator frequency of the configuration.
        time_s: simulated evaluation time.
        engine: ``"bullet"``, ``"planar"`` or ``"mujoco"``.
        record_fps: also record the episode for the 3-D viewer (``Episode.recording``).
        servo, pcb: the modules' servo and board (see :func:`load_run_servo`).
    """
    from hormodular.sim import evaluate_gait

    loaded = _load_robot(robot) if isinstance(robot, str) else robot
    return evaluate_gait(
        loaded,
        gait_table,
        frequency_hz,
        time_s=time_s,
        engine=engine,
        controller="open-loop",
        record_fps=record_fps,
        servo=load_run_servo(servo, pcb),
    )


def evaluate_individual(
    robot: str | Robot,
    gait_table: GaitTable,
    frequency_hz: float,
    time_s: float,
    engine: EngineName,
    *,
    servo: str = DEFAULT_SERVO,
    pcb: str | None = None,
) -> float:
    """Average speed in cm/s of ``robot`` walking ``gait_table`` open loop for ``time_s``.

    Speed = XY distance of the centre of mass from start to end / ``time_s`` (thesis fitness),
    as computed by :func:`hormodular.sim.evaluate_gait` (arguments as in
    :func:`simulate_individual`). A simulation that fails (explodes, NaN) returns ``nan``,
    which every optimiser treats as the worst fitness.
    """
    episode = simulate_individual(
        robot, gait_table, frequency_hz, time_s, engine, servo=servo, pcb=pcb
    )
    return _scored(episode, robot, frequency_hz)


def _scored(episode: Episode, robot: str | Robot, frequency_hz: float) -> float:
    """The episode's speed in cm/s, or ``nan`` (logged) when its simulation failed."""
    speed = float(episode.speed_cm_s)
    if episode.failed or not math.isfinite(speed):
        log.warning("simulation of %s failed (%s Hz); scored as worst", robot, frequency_hz)
        return math.nan
    return speed


def simulate_task(task: EvaluationTask, *, record_fps: float | None = None) -> Episode:
    """Simulate the episode of ``task``: its gait rows on its robot, servo and board
    (recorded for the 3-D viewer at ``record_fps`` when given)."""
    from hormodular.controller import GaitParameters, GaitTable

    table = GaitTable(
        entries={
            module_id: GaitParameters(amplitude_deg=a, offset_deg=o, phase_deg=p)
            for module_id, a, o, p in task.rows
        }
    )
    return simulate_individual(
        task.robot,
        table,
        task.frequency_hz,
        task.time_s,
        task.engine,
        record_fps=record_fps,
        servo=task.servo,
        pcb=task.pcb,
    )


def evaluate_task(task: EvaluationTask) -> float:
    """Worker entry point: :func:`simulate_task` scored as :func:`evaluate_individual` does.

    An unexpected exception inside the simulator is logged and scored as a failed evaluation
    (``nan``) so one bad individual cannot stop a run; bad input (a
    :class:`~hormodular.errors.HormodularError`) and a missing simulator still propagate.
    """
    try:
        return _scored(simulate_task(task), task.robot, task.frequency_hz)
    except (HormodularError, ImportError):
        raise
    except Exception:
        log.exception("evaluation of %s crashed; scored as worst", task.robot)
        return math.nan
