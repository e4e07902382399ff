"""Perturbed worlds in MuJoCo: every factor changes the compiled model or what it does.

Mirrors ``test_perturb.py`` (PyBullet): each test reads the engine's own state (the
model's friction, masses, force range and gravity; the joints' positions, speeds and
actuator forces), not only a walking speed.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hormodular.robots import load_robot
from hormodular.sim.perturb import PerturbedInterface, World
from hormodular.sim.settings import SimSettings

pytestmark = pytest.mark.slow

FAST = SimSettings(settle_s=0.3)


def _sim(world: World | None = None, robot: str = "Kusanagi-2"):
    from hormodular.sim.mujoco_engine import MujocoRobot

    return MujocoRobot(load_robot(robot), settings=FAST, world=world)


def test_friction_sets_every_geoms_coefficient():
    import mujoco

    nominal, sim = _sim(), _sim(World(friction=0.9))
    ground = mujoco.mj_name2id(sim.model, mujoco.mjtObj.mjOBJ_GEOM, "ground")
    # MuJoCo takes the larger coefficient of a pair: ground and robot carry the same one.
    np.testing.assert_array_equal(sim.model.geom_friction[:, 0], 0.9)
    assert sim.model.geom_friction[ground, 0] == 0.9
    np.testing.assert_array_equal(nominal.model.geom_friction[:, 0], 0.5)
    assert sim.model.ngeom == nominal.model.ngeom > 2


def test_mass_scale_scales_every_bodys_mass_and_inertia():
    nominal, heavy = _sim(), _sim(World(mass_scale=1.1))
    np.testing.assert_allclose(heavy.model.body_mass[1:], 1.1 * nominal.model.body_mass[1:])
    np.testing.assert_allclose(heavy.model.body_inertia[1:], 1.1 * nominal.model.body_inertia[1:])
    # The subtree masses the centre of mass is computed from follow (mj_setConst).
    assert heavy.model.body_subtreemass[0] == pytest.approx(1.1 * nominal.model.body_subtreemass[0])
    assert heavy.model.body_subtreemass[0] == pytest.approx(1.1 * sum(nominal.model.body_mass))


def _step_response(world: World):
    """Peak |actuator force| and |joint speed| over 0.3 s after a 60-degree step of joint 0."""
    sim = _sim(world)
    sim.set_joint_angles([60.0, 0.0])
    actuator = int(sim._order[0])
    torque = speed = 0.0
    for _ in range(75):
        sim.advance(sim.time_step_s)
        torque = max(torque, abs(float(sim.data.actuator_force[actuator])))
        speed = max(speed, abs(sim.joint_speeds()[0]))
    return torque, speed, sim


def test_stall_torque_scale_is_the_actuators_force_limit():
    nominal_torque, _, nominal = _step_response(World())
    torque, _, sim = _step_response(World(stall_torque_scale=0.05))
    stall = 0.05 * sim.assembly.geometry.stall_torque_nm
    np.testing.assert_allclose(
        sim.model.actuator_forcerange, 0.05 * nominal.model.actuator_forcerange
    )
    assert sim.model.actuator_forcerange[0, 1] == pytest.approx(stall, rel=1e-6)
    assert nominal_torque > 1.5 * stall
    assert torque == pytest.approx(stall, rel=1e-6)  # the motor saturates at the new limit


def test_no_load_speed_scale_is_the_joints_speed_limit():
    _, nominal_speed, _ = _step_response(World())
    _, speed, sim = _step_response(World(no_load_speed_scale=0.8))
    limit = 0.8 * sim.assembly.geometry.no_load_speed_rad_s
    assert sim.servo.no_load_speed_rad_s == pytest.approx(limit)
    assert nominal_speed > 1.1 * limit
    assert speed == pytest.approx(limit, rel=0.03)


def test_deadband_leaves_small_commands_uncorrected():
    for deadband, moves in ((2.0, False), (0.0, True)):
        sim = _sim(World(deadband_deg=deadband))
        before = sim.joint_angles()[0]
        sim.set_joint_angles([before + 1.5, 0.0])
        target = math.degrees(sim._targets[sim._order[0]])  # the actuator's set point
        assert target == pytest.approx(before + 1.5 if moves else before, abs=1e-9)
        sim.advance(0.5)
        moved = sim.joint_angles()[0] - before
        # MuJoCo's P-loop sags under the module's weight: 1.5 degrees come out as ~1.2.
        assert (moved > 1.0) if moves else (abs(moved) < 0.05), deadband


def test_latency_delays_the_command_reaching_the_motor():
    sim = _sim()
    robot = PerturbedInterface(sim, World(latency_s=0.040))
    robot.set_joint_angles([60.0, 0.0])
    start = sim.joint_angles()[0]
    speeds = []
    for _ in range(20):  # 20 x 4 ms
        robot.advance(0.004)
        speeds.append(abs(sim.joint_speeds()[0]))
    assert max(speeds[:9]) < 0.05  # the first 36 ms: the motor still holds 0
    assert speeds[10] > 1.0  # from 44 ms on it drives to 60 degrees
    assert sim.joint_angles()[0] > start


def test_calibration_offset_shifts_each_joints_zero():
    offsets = (2.5, -3.0)
    sim, reference = _sim(), _sim()
    robot = PerturbedInterface(sim, World(calibration_offsets_deg=offsets))
    robot.set_joint_angles([0.0, 0.0])
    robot.advance(0.5)
    reference.set_joint_angles(list(offsets))  # the engine told the offsets directly
    reference.advance(0.5)
    measured = np.degrees(sim.data.qpos[sim._qpos])
    np.testing.assert_allclose(measured, np.degrees(reference.data.qpos[reference._qpos]))
    np.testing.assert_allclose(np.degrees(sim._targets[sim._order]), offsets, atol=1e-12)
    # MuJoCo's P-loop sags up to ~16 % here: ground friction holds the halves back.
    np.testing.assert_allclose(measured, offsets, atol=0.6)
    np.testing.assert_allclose(robot.joint_angles(), measured - offsets, atol=1e-9)


def test_floor_tilt_tilts_gravity():
    sim = _sim(World(floor_tilt_deg=3.0, floor_tilt_azimuth_deg=90.0))
    g = np.array(sim.model.opt.gravity)
    assert np.linalg.norm(g) == pytest.approx(9.81)
    assert math.degrees(math.acos(-g[2] / np.linalg.norm(g))) == pytest.approx(3.0, abs=1e-6)
    assert g[0] == pytest.approx(0.0, abs=1e-9) and g[1] < 0  # rises toward +Y
    assert list(_sim().model.opt.gravity) == [0.0, 0.0, -9.81]


def test_imu_noise_turns_the_engines_orientation_readings():
    from scipy.spatial.transform import Rotation

    sim = _sim()
    robot = PerturbedInterface(sim, World(imu_noise_deg=2.0, noise_seed=5))
    angles = []
    for _ in range(200):
        for true, read in zip(sim.module_orientations(), robot.module_orientations(), strict=True):
            a = Rotation.from_euler("XYZ", true[::-1], degrees=True)
            b = Rotation.from_euler("XYZ", read[::-1], degrees=True)
            angles.append(math.degrees((a.inv() * b).magnitude()))
    # |N(0, s^2 I_3)| has mean s * sqrt(8 / pi) (Maxwell distribution).
    assert np.mean(angles) == pytest.approx(2.0 * math.sqrt(8 / math.pi), rel=0.08)


def test_a_world_moves_the_walk_and_the_nominal_world_changes_nothing():
    from hormodular.sim.episode import evaluate_oscillators
    from hormodular.sim.gaits import wave_oscillators

    robot = load_robot("Kusanagi-2")
    gait = wave_oscillators(robot, 60.0, 0.0, 120.0, 1.0)

    def speed(world: World | None) -> float:
        episode = evaluate_oscillators(
            robot, gait, time_s=1.0, engine="mujoco", settings=FAST, world=world
        )
        return float(episode.speed_cm_s)

    nominal = speed(None)
    assert speed(World()) == nominal  # bit-identical: a nominal world touches nothing
    assert speed(World(friction=1.2, no_load_speed_scale=0.8, floor_tilt_deg=3.0)) != nominal
