"""``sim bench``: how fast an episode runs, and whether the fast settings are right.

Each figure is measured in this process on one core (PyBullet and pymunk are single
threaded). Three ways to run the same episode: bare stepping with constant motor
targets (the floor), open-loop oscillators, the hormone controller. The fidelity
check runs reference gaits under the fast defaults and a high-accuracy setting.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace
from typing import TYPE_CHECKING, Any

from hormodular.controller import (
    FrequencyTable,
    ModularRobot,
    discover,
    oscillators_for,
    run_open_loop,
)
from hormodular.sim.gaits import default_gait
from hormodular.sim.settings import SimSettings

if TYPE_CHECKING:
    from hormodular.controller import SinusoidalOscillator
    from hormodular.robots import Robot
    from hormodular.sim.episode import EngineName
    from hormodular.sim.geometry import ServoChoice

#: Reference gaits of the fidelity check besides the robot's benchmark gait (the thesis
#: gait, see :func:`bench_oscillators`; a 40/0/90 wave for robots without one):
#: travelling waves (A, O, Δφ) in degrees, 1 Hz. The 40/0/90 wave is not used for the
#: thesis robots: on MultiDof-11-2 it barely moves and is chaotic (10 s
#: speeds of 0.9-2.4 cm/s across 1 mm drop jitters under every setting, the accurate
#: one included; docs/performance.md), so it measured noise, not fidelity.
REFERENCE_WAVES: tuple[tuple[float, float, float], ...] = (
    (60.0, 0.0, 120.0),
    (30.0, 10.0, 60.0),
)
#: Simulated seconds per fidelity episode (the accurate setting is slow).
FIDELITY_TIME_S = 10.0
#: Starts each fidelity speed is averaged over: (drop-jitter seed, point of the gait's
#: cycle it starts at, as a fraction of the first joint's period). One 10 s episode of
#: a many-legged robot varies by up to +-25 % with a 1 mm / 1 degree change of the drop
#: (measured, docs/performance.md), more than the 15 % the check allows. The cycle
#: point is what varies in MuJoCo: its elliptic friction cone is the same in every
#: direction, and the robot settles to the same rest pose from any drop, so a shifted
#: or turned drop gives the same speed to 1e-13 (a higher one to 1e-6).
FIDELITY_STARTS: tuple[tuple[int, float], ...] = ((1, 0.0), (2, 1.0 / 3.0), (3, 2.0 / 3.0))


def bench_oscillators(robot: Robot) -> list[SinusoidalOscillator]:
    """The open-loop gait a benchmark drives: the thesis gait, else a 60/0/120 wave."""
    from hormodular.sim.gaits import wave_oscillators

    name, gait, frequency_hz = default_gait(robot)
    if name.startswith("thesis:"):
        return list(oscillators_for(robot, gait, frequency_hz))
    return wave_oscillators(robot, 60.0, 0.0, 120.0, 1.0)


def _timed(function, prepare, *, repeats: int = 1) -> tuple[float, float]:
    """``(wall_s, cpu_s)`` of ``function()``, after an untimed ``prepare()``.

    With ``repeats`` > 1 the fastest of that many runs (wall and CPU each), as
    ``timeit`` does: the other runs measure the machine's load, not the code.
    """
    best_wall = best_cpu = math.inf
    for _ in range(repeats):
        prepare()
        wall, cpu = time.perf_counter(), time.process_time()
        function()
        best_wall = min(best_wall, time.perf_counter() - wall)
        best_cpu = min(best_cpu, time.process_time() - cpu)
    return best_wall, best_cpu


def _entry(times: tuple[float, float], sim_s: float) -> dict[str, float | None]:
    wall, cpu = times
    return {
        "wall_s": round(wall, 6),
        "real_time_factor": round(sim_s / wall, 2),
        # CPU time is what a loaded machine does not steal: the steadier figure.
        "cpu_s": round(cpu, 6),
        "cpu_real_time_factor": round(sim_s / cpu, 2) if cpu > 0 else None,
    }


def bench_bullet(
    robot: Robot,
    *,
    time_s: float = 30.0,
    servo: ServoChoice = "futaba3003s",
    fidelity: bool = True,
) -> dict[str, Any]:
    """Bare / oscillators / controller wall times and the fidelity check (``sim bench``)."""
    return bench_engine(robot, engine="bullet", time_s=time_s, servo=servo, fidelity=fidelity)


def bench_engine(
    robot: Robot,
    *,
    engine: EngineName = "bullet",
    time_s: float = 30.0,
    servo: ServoChoice = "futaba3003s",
    fidelity: bool = True,
) -> dict[str, Any]:
    """``sim bench`` of a 3-D engine (``"bullet"`` or ``"mujoco"``), one schema for both.

    Bare stepping, a replay of precomputed targets, open-loop oscillators and the hormone
    controller, each timed in this process, and the engine's own fidelity check. PyBullet
    adds a box chain of as many bodies (``box_chain_floor``); MuJoCo adds a profile of
    one step (``timers``) and PyBullet's oscillator run of the same gait, measured in
    the same process one after the other, the fastest of three runs each (``bullet``,
    ``speedup_oscillators_cpu``).
    """
    settings = SimSettings()
    # MuJoCo is compared with PyBullet on the oscillator run: best of three each.
    repeats = 3 if engine == "mujoco" else 1
    result = _bench_one(robot, engine, settings, time_s=time_s, servo=servo, repeats=repeats)
    sim = result.pop("_sim")
    if fidelity:
        result["fidelity"] = fidelity_check(robot, servo=servo, engine=engine)
    else:
        result["fidelity"] = []
    floor_s = min(time_s, 10.0)
    if engine == "bullet":
        # The same number of bodies as plain boxes: PyBullet's cost at these settings
        # whatever the geometry, and at 1/240 s with 10 iterations (the probe).
        result["box_chain_floor"] = {
            "default": box_chain_floor(len(sim._masses), settings, time_s=floor_s),
            "240hz_10_iterations": box_chain_floor(
                len(sim._masses),
                replace(settings, time_step_s=1.0 / 240.0, solver_iterations=10),
                time_s=floor_s,
            ),
        }
    else:
        result["timers"] = mujoco_timers(robot, servo=servo, time_s=min(time_s, 5.0))
        bullet = _bench_one(
            robot, "bullet", settings, time_s=time_s, servo=servo, only=True, repeats=repeats
        )
        bullet.pop("_sim")
        result["bullet"] = bullet["oscillators"]
        result["speedup_oscillators_cpu"] = round(
            result["oscillators"]["cpu_real_time_factor"]
            / bullet["oscillators"]["cpu_real_time_factor"],
            3,
        )
    return result


def _bench_one(
    robot: Robot,
    engine: EngineName,
    settings: SimSettings,
    *,
    time_s: float,
    servo: ServoChoice,
    only: bool = False,
    repeats: int = 1,
) -> dict[str, Any]:
    """The timed runs of one engine (``only``: the oscillators alone, best of ``repeats``)."""
    from hormodular.sim.episode import simulated_robot

    sim = simulated_robot(robot, engine=engine, servo=servo, settings=settings)
    gait_name, gait, frequency_hz = default_gait(robot)
    oscillators = bench_oscillators(robot)
    dt = sim.time_step_s
    steps = round(time_s / dt)

    def bare() -> None:
        sim._step(steps)  # constant (zero) motor targets, no Python per step

    control_step = 0.02
    per_control = round(control_step / dt)
    targets = [
        [math.radians(o.value(k * control_step)) for o in oscillators]
        for k in range(round(time_s / control_step))
    ]

    def replay() -> None:
        # The gait's targets, precomputed: the physics of walking without any controller.
        for row in targets:
            sim._apply_targets(row)
            sim._step(per_control)

    def open_loop() -> None:
        run_open_loop(sim, oscillators, time_s)

    oscillator_s = _timed(open_loop, sim.reset, repeats=repeats)
    oscillator_speed = 100 * sim.travelled_distance() / sim.time()
    result: dict[str, Any] = {
        "oscillators": {**_entry(oscillator_s, time_s), "speed_cm_s": round(oscillator_speed, 3)},
        "_sim": sim,
    }
    if only:
        sim.close()
        return result
    configuration = discover(robot).configuration_id
    frequencies = FrequencyTable({configuration if configuration is not None else 0: frequency_hz})

    def controller() -> None:
        ModularRobot(robot, sim, gait, frequencies).run(time_s)

    bare_s = _timed(bare, sim.reset)
    replay_s = _timed(replay, sim.reset)
    controller_s = _timed(controller, sim.reset)
    controller_speed = 100 * sim.travelled_distance() / sim.time()
    sim.close()
    iterations = settings.mujoco_iterations if engine == "mujoco" else settings.solver_iterations
    return {
        "robot": robot.name,
        "engine": engine,
        "sim_time_s": time_s,
        "gait": gait_name,
        "time_step_s": dt,
        "solver_iterations": iterations,
        "merged_links": getattr(sim, "merged", False),  # planar robots merge nothing
        "bare": _entry(bare_s, time_s),
        "replay": _entry(replay_s, time_s),
        "oscillators": result["oscillators"],
        "controller": {**_entry(controller_s, time_s), "speed_cm_s": round(controller_speed, 3)},
        "controller_overhead": round(controller_s[0] / bare_s[0], 3),
        "controller_overhead_cpu": round(controller_s[1] / bare_s[1], 3),
        "controller_over_replay_cpu": round(controller_s[1] / replay_s[1], 3),
        "_sim": sim,
    }


def mujoco_timers(
    robot: Robot, *, servo: ServoChoice = "futaba3003s", time_s: float = 5.0
) -> dict[str, float]:
    """Microseconds per step in each stage of MuJoCo's pipeline, replaying the gait.

    MuJoCo's own timers (``mjData.timer``) with ``time.perf_counter`` as the clock; the
    callback adds its own overhead (about 0.1 µs a call), so the shares, not the
    totals, are the figures to read.
    """
    from hormodular.sim.mujoco_engine import MujocoRobot, import_mujoco

    mujoco = import_mujoco()
    sim = MujocoRobot(robot, servo=servo)
    oscillators = bench_oscillators(robot)
    per_control = round(0.02 / sim.time_step_s)
    rows = [
        [math.radians(o.value(k * 0.02)) for o in oscillators] for k in range(round(time_s / 0.02))
    ]
    previous = mujoco.get_mjcb_time()
    mujoco.set_mjcb_time(lambda: time.perf_counter() * 1e6)  # MuJoCo's timers read µs
    try:
        sim.reset()
        for field in sim.data.timer:
            field.duration, field.number = 0.0, 0
        for row in rows:
            sim._apply_targets(row)
            sim._step(per_control)
    finally:
        mujoco.set_mjcb_time(previous)
    steps = max(1, int(sim.data.timer[mujoco.mjtTimer.mjTIMER_STEP].number))
    names = {
        "step": mujoco.mjtTimer.mjTIMER_STEP,
        "forward": mujoco.mjtTimer.mjTIMER_FORWARD,
        "position": mujoco.mjtTimer.mjTIMER_POSITION,
        "collision": mujoco.mjtTimer.mjTIMER_POS_COLLISION,
        "make_constraint": mujoco.mjtTimer.mjTIMER_POS_MAKE,
        "velocity": mujoco.mjtTimer.mjTIMER_VELOCITY,
        "actuation": mujoco.mjtTimer.mjTIMER_ACTUATION,
        "constraint_solver": mujoco.mjtTimer.mjTIMER_CONSTRAINT,
    }
    result = {
        f"{name}_us": round(float(sim.data.timer[index].duration) / steps, 2)
        for name, index in names.items()
    }
    result["contacts_per_step"] = round(float(sim.data.ncon), 1)
    sim.close()
    return result


def box_chain_floor(
    bodies: int,
    settings: SimSettings,
    *,
    time_s: float = 10.0,
    size_m: tuple[float, float, float] = (0.052, 0.036, 0.052),
) -> dict[str, float]:
    """CPU real-time factor of a plain box robot with as many bodies, same settings.

    A straight chain of ``bodies`` boxes (one module half each, 52 x 36 x 52 mm, 60 g)
    joined by hinges whose motors follow a 1 Hz travelling wave, self-collision on, on
    the same ground, step, iterations and contact threshold: no meshes, no controller.
    A reference for what PyBullet's multibody stepping costs at these settings whatever
    the collision geometry (not a strict bound: a lying chain of flat boxes has more
    ground contacts than some walking robots).
    """
    from hormodular.sim.bullet import empty_world, import_pybullet, quiet_stdout

    p = import_pybullet()
    with quiet_stdout():
        cid = p.connect(p.DIRECT)
    try:
        empty_world(p, cid, settings)
        half = [v / 2 for v in size_m]
        box = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=cid)
        links = bodies - 1
        body = p.createMultiBody(
            0.06,
            box,
            -1,
            [0.0, 0.0, half[2] + 0.001],
            [0, 0, 0, 1],
            linkMasses=[0.06] * links,
            linkCollisionShapeIndices=[box] * links,
            linkVisualShapeIndices=[-1] * links,
            linkPositions=[[0.0, size_m[1] + 0.001, 0.0]] * links,
            linkOrientations=[[0, 0, 0, 1]] * links,
            linkInertialFramePositions=[[0, 0, 0]] * links,
            linkInertialFrameOrientations=[[0, 0, 0, 1]] * links,
            linkParentIndices=list(range(links)),
            linkJointTypes=[p.JOINT_REVOLUTE] * links,
            linkJointAxis=[[1, 0, 0]] * links,
            flags=p.URDF_USE_SELF_COLLISION,
            physicsClientId=cid,
        )
        joints = list(range(links))
        per_control = round(0.02 / settings.time_step_s)
        start = time.process_time()
        for k in range(round(time_s / 0.02)):
            targets = [0.6 * math.sin(2 * math.pi * k * 0.02 - 2.0 * j) for j in joints]
            p.setJointMotorControlArray(
                body,
                joints,
                p.POSITION_CONTROL,
                targetPositions=targets,
                forces=[0.4] * links,
                physicsClientId=cid,
            )
            for _ in range(per_control):
                p.stepSimulation(physicsClientId=cid)
        cpu = time.process_time() - start
    finally:
        p.disconnect(cid)
    return {
        "bodies": bodies,
        "cpu_s": round(cpu, 6),
        "cpu_real_time_factor": round(time_s / cpu, 2),
    }


def fidelity_check(
    robot: Robot,
    *,
    servo: ServoChoice = "futaba3003s",
    time_s: float = FIDELITY_TIME_S,
    engine: EngineName = "bullet",
) -> list[dict[str, Any]]:
    """Speeds of the reference gaits under the fast defaults and the accurate setting.

    Each speed is the mean over the starts of :data:`FIDELITY_STARTS` (drop jitter and
    cycle point); both settings run on ``engine`` (``"bullet"`` or ``"mujoco"``).
    """
    from hormodular.sim.episode import evaluate_oscillators
    from hormodular.sim.gaits import wave_oscillators

    def mean_speed(oscillators: list[SinusoidalOscillator], settings: SimSettings) -> float:
        period_s = 1.0 / oscillators[0].frequency_hz
        speeds = [
            evaluate_oscillators(
                robot,
                [o.later(fraction * period_s) for o in oscillators],
                time_s=time_s,
                engine=engine,
                servo=servo,
                settings=replace(settings, seed=seed),
            ).speed_cm_s
            for seed, fraction in FIDELITY_STARTS
        ]
        return sum(speeds) / len(speeds)

    bench_name = default_gait(robot)[0]
    if bench_name.startswith("thesis:"):
        gaits = [(bench_name, bench_oscillators(robot))]
    else:  # no thesis gait: the benchmark drives the first wave already
        gaits = [("wave 40,0,90", wave_oscillators(robot, 40.0, 0.0, 90.0, 1.0))]
    gaits += [
        (f"wave {a:g},{o:g},{phi:g}", wave_oscillators(robot, a, o, phi, 1.0))
        for a, o, phi in REFERENCE_WAVES
    ]
    rows = []
    for name, oscillators in gaits:
        fast = mean_speed(oscillators, SimSettings())
        accurate = mean_speed(oscillators, SimSettings.accurate())
        ratio = fast / accurate if accurate else math.nan
        rows.append(
            {
                "gait": name,
                "fast_cm_s": round(fast, 3),
                "accurate_cm_s": round(accurate, 3),
                "ratio": round(ratio, 3),
            }
        )
    return rows


def bench_planar(
    robot: Robot, *, time_s: float = 30.0, servo: ServoChoice = "futaba3003s"
) -> dict[str, Any]:
    """The same gait on the planar and the PyBullet engine, side by side.

    Each engine replays the gait's joint targets, computed once beforehand, so the
    figures compare the engines; ``open_loop`` repeats the run through the
    controller's ``run_open_loop`` (oscillators evaluated on the fly, a cost both
    engines share).
    """
    from hormodular.sim.bullet import SimulatedRobot
    from hormodular.sim.planar import PlanarRobot

    gait_name, _, _ = default_gait(robot)
    oscillators = bench_oscillators(robot)
    control_step = 0.02
    targets = [
        [o.value(k * control_step) for o in oscillators]
        for k in range(round(time_s / control_step))
    ]
    result: dict[str, Any] = {"robot": robot.name, "sim_time_s": time_s, "gait": gait_name}
    times, open_loop = {}, {}
    for name, factory in (("planar", PlanarRobot), ("bullet", SimulatedRobot)):
        sim = factory(robot, servo=servo)

        def replay(sim=sim) -> None:
            for row in targets:
                sim.set_joint_angles(row)
                sim.advance(control_step)

        def through_controller(sim=sim) -> None:
            run_open_loop(sim, oscillators, time_s, t_step=control_step)

        times[name] = _timed(replay, sim.reset)
        speed = 100 * sim.travelled_distance() / sim.time()
        open_loop[name] = _timed(through_controller, sim.reset)
        result[name] = {
            **_entry(times[name], time_s),
            "speed_cm_s": round(speed, 3),
            "open_loop": _entry(open_loop[name], time_s),
        }
        sim.close()
    result["speedup"] = round(times["bullet"][0] / times["planar"][0], 2)
    result["speedup_cpu"] = round(times["bullet"][1] / times["planar"][1], 2)
    result["speedup_open_loop_cpu"] = round(open_loop["bullet"][1] / open_loop["planar"][1], 2)
    return result
