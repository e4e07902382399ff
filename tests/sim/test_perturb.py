"""Perturbed worlds: sampling is reproducible and every factor changes the PyBullet world."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from hormodular.robots import load_robot
from hormodular.sim.bullet import SimulatedRobot
from hormodular.sim.perturb import PerturbationModel, PerturbedInterface, World
from hormodular.sim.settings import SimSettings

FAST = SimSettings(settle_s=0.3)


def _sim(world: World | None = None, robot: str = "Kusanagi-2") -> SimulatedRobot:
    return SimulatedRobot(load_robot(robot), settings=FAST, world=world)


def _joint_states(sim: SimulatedRobot) -> list[tuple]:
    import pybullet as p

    return p.getJointStates(sim.body, sim._joint_ids, physicsClientId=sim.client)


def test_a_sample_is_reproducible_from_seed_and_index():
    model = PerturbationModel()
    assert model.sample(7, 3, 5) == model.sample(7, 3, 5)
    assert model.sample(7, 3, 5) != model.sample(7, 4, 5)
    assert model.sample(7, 3, 5) != model.sample(8, 3, 5)
    many = [model.sample(1, i, 7) for i in range(200)]
    frictions = [w.friction for w in many]
    assert 0.3 <= min(frictions) < 0.35 and 1.15 < max(frictions) <= 1.2
    offsets = np.array([w.calibration_offsets_deg for w in many])
    assert offsets.shape == (200, 7) and np.abs(offsets).max() <= 3.0
    assert max(w.latency_s for w in many) <= 0.040
    assert all(abs(w.floor_tilt_deg) <= 3.0 for w in many)
    for w in many:
        w.validated(7)


def test_the_nominal_world_changes_nothing():
    settings = SimSettings()
    assert World().applied_settings(settings) == settings
    assert World().gravity_m_s2() == (0.0, 0.0, -9.81)


@pytest.mark.slow
def test_friction_sets_the_grounds_coefficient():
    import pybullet as p

    sim = _sim(World(friction=0.9))
    try:
        ground = p.getDynamicsInfo(sim._ground, -1, physicsClientId=sim.client)[1]
        robot = p.getDynamicsInfo(sim.body, -1, physicsClientId=sim.client)[1]
        assert ground * robot == pytest.approx(0.9)
    finally:
        sim.close()


@pytest.mark.slow
def test_mass_scale_scales_every_bodys_mass_and_inertia():
    import pybullet as p

    def bodies(sim):
        ids = [-1, *range(p.getNumJoints(sim.body, physicsClientId=sim.client))]
        infos = [p.getDynamicsInfo(sim.body, i, physicsClientId=sim.client) for i in ids]
        return np.array([i[0] for i in infos]), np.array([i[2] for i in infos])

    nominal, heavy = _sim(), _sim(World(mass_scale=1.1))
    try:
        (m0, i0), (m1, i1) = bodies(nominal), bodies(heavy)
        np.testing.assert_allclose(m1, 1.1 * m0, rtol=1e-9)
        np.testing.assert_allclose(i1, 1.1 * i0, rtol=1e-9)
        assert heavy._masses.sum() == pytest.approx(1.1 * nominal._masses.sum())
    finally:
        nominal.close()
        heavy.close()


def _step_response(world: World) -> tuple[float, float, SimulatedRobot]:
    """Peak |motor torque| and |joint speed| over 0.3 s after a 60-degree step of joint 0."""
    sim = _sim(world)
    sim.set_joint_angles([60.0, 0.0])
    torque = speed = 0.0
    for _ in range(75):
        sim.advance(sim.time_step_s)
        state = _joint_states(sim)[0]
        torque, speed = max(torque, abs(state[3])), max(speed, abs(state[1]))
    return torque, speed, sim


@pytest.mark.slow
def test_stall_torque_scale_is_the_motors_force_limit():
    # A light module's 60-degree step needs ~0.05 N m, under the 0.4 N m servo: a scale
    # of 0.05 puts the limit (0.02 N m) under the demand, so the motor saturates at it.
    nominal, _, sim = _step_response(World())
    sim.close()
    torque, _, sim = _step_response(World(stall_torque_scale=0.05))
    try:
        stall = 0.05 * sim.assembly.geometry.stall_torque_nm
        assert nominal > 1.5 * stall
        assert torque == pytest.approx(stall, rel=1e-3)
    finally:
        sim.close()


@pytest.mark.slow
def test_no_load_speed_scale_is_the_joints_speed_limit():
    _, speed, sim = _step_response(World(no_load_speed_scale=0.8))
    try:
        limit = 0.8 * sim.assembly.geometry.no_load_speed_rad_s
        assert speed == pytest.approx(limit, rel=0.02)
    finally:
        sim.close()


@pytest.mark.slow
def test_deadband_leaves_small_commands_uncorrected():
    for deadband, moves in ((2.0, False), (0.0, True)):
        sim = _sim(World(deadband_deg=deadband))
        try:
            before = math.degrees(_joint_states(sim)[0][0])
            sim.set_joint_angles([before + 1.5, 0.0])
            sim.advance(0.5)
            moved = math.degrees(_joint_states(sim)[0][0]) - before
            assert (abs(moved - 1.5) < 0.3) if moves else (abs(moved) < 0.3)
        finally:
            sim.close()


@pytest.mark.slow
def test_latency_delays_the_command_reaching_the_motor():
    sim = _sim()
    try:
        robot = PerturbedInterface(sim, World(latency_s=0.040))
        robot.set_joint_angles([60.0, 0.0])
        start = _joint_states(sim)[0][0]
        speeds = []
        for _ in range(20):  # 20 x 4 ms
            robot.advance(0.004)
            speeds.append(abs(_joint_states(sim)[0][1]))
        assert max(speeds[:9]) < 0.05  # the first 36 ms: the motor still holds 0
        assert speeds[10] > 1.0  # from 44 ms on it drives to 60 degrees
        assert _joint_states(sim)[0][0] > start
    finally:
        sim.close()


@pytest.mark.slow
def test_calibration_offset_shifts_each_joints_zero():
    offsets = (2.5, -3.0)
    sim, reference = _sim(), _sim()
    try:
        robot = PerturbedInterface(sim, World(calibration_offsets_deg=offsets))
        robot.set_joint_angles([0.0, 0.0])
        robot.advance(0.5)
        reference.set_joint_angles(list(offsets))  # the engine told the offsets directly
        reference.advance(0.5)
        measured = [math.degrees(s[0]) for s in _joint_states(sim)]
        expected = [math.degrees(s[0]) for s in _joint_states(reference)]
        np.testing.assert_allclose(measured, expected, atol=1e-9)
        np.testing.assert_allclose(measured, offsets, atol=0.15)  # gravity sag of the P-loop
        np.testing.assert_allclose(robot.joint_angles(), np.subtract(measured, offsets), atol=1e-9)
    finally:
        sim.close()
        reference.close()


@pytest.mark.slow
def test_floor_tilt_tilts_gravity():
    import pybullet as p

    sim = _sim(World(floor_tilt_deg=3.0, floor_tilt_azimuth_deg=90.0))
    try:
        params = p.getPhysicsEngineParameters(physicsClientId=sim.client)
        g = np.array([params[f"gravityAcceleration{a}"] for a in "XYZ"])
        assert np.linalg.norm(g) == pytest.approx(9.81)
        tilt = math.degrees(math.acos(-g[2] / np.linalg.norm(g)))
        assert tilt == pytest.approx(3.0, abs=1e-6)
        assert g[0] == pytest.approx(0.0, abs=1e-9) and g[1] < 0  # rises toward +Y
    finally:
        sim.close()


def test_imu_noise_turns_each_reading_by_the_documented_spread():
    class Still:
        joint_count = 2

        def time(self):
            return 0.0

        def module_orientations(self):
            return [(0.0, 0.0, 0.0), (90.0, 0.0, 270.0)]

    sigma = 2.0
    robot = PerturbedInterface(Still(), World(imu_noise_deg=sigma, noise_seed=3))
    angles = []
    for _ in range(1000):
        for true, read in zip(
            Still().module_orientations(), robot.module_orientations(), strict=True
        ):
            a = Rotation.from_euler("XYZ", true[::-1], degrees=True)
            b = Rotation.from_euler("XYZ", read[::-1], degrees=True)
            angles.append(math.degrees((a.inv() * b).magnitude()))
    # |N(0, s^2 I_3)| has mean s * sqrt(8 / pi) (Maxwell distribution).
    assert np.mean(angles) == pytest.approx(sigma * math.sqrt(8 / math.pi), rel=0.05)
    again = PerturbedInterface(Still(), World(imu_noise_deg=sigma, noise_seed=3))
    assert (
        again.module_orientations()
        == PerturbedInterface(
            Still(), World(imu_noise_deg=sigma, noise_seed=3)
        ).module_orientations()
    )


@pytest.mark.slow
def test_a_perturbed_robot_keeps_the_robot_interface_contract():
    from hormodular.controller.interface_contract import check_robot_interface

    made: list[SimulatedRobot] = []

    def factory() -> PerturbedInterface:
        made.append(_sim())
        world = World(latency_s=0.02, calibration_offsets_deg=(1.0, -1.0), imu_noise_deg=1.0)
        return PerturbedInterface(made[-1], world)

    try:
        check_robot_interface(factory, reach_tolerance_deg=3.0)
    finally:
        for sim in made:
            sim.close()
