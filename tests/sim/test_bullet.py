"""PyBullet engine: servo model, rest pose, the thesis' sanity tests (on MuJoCo too),
determinism, failures."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from hormodular.controller import OscillatorLimitWarning, RobotInterface
from hormodular.robots import load_robot
from hormodular.sim.bullet import SimulatedRobot
from hormodular.sim.episode import evaluate_gait
from hormodular.sim.gaits import default_gait, wave_gait
from hormodular.sim.settings import SimSettings

pytestmark = pytest.mark.slow

#: Digest: hinge axis at the centre of a 55 x 55 mm (Futaba) / 38 x 38 mm (SG90) section.
HINGE_HEIGHT_M = {"futaba3003s": 0.0275, "towerpro-sg90": 0.019}


def _window_speed_cm_s(trajectory: np.ndarray, start_s: float) -> float:
    first = int(np.searchsorted(trajectory[:, 0], start_s - 1e-9))
    rows = trajectory[[first, -1]]
    return 100 * float(np.hypot(*(rows[1, 1:3] - rows[0, 1:3]))) / (rows[1, 0] - rows[0, 0])


def test_it_is_a_robot_interface():
    sim = SimulatedRobot(load_robot("Kusanagi-2"), settings=SimSettings(settle_s=0.2))
    try:
        assert isinstance(sim, RobotInterface)
        assert sim.joint_count == 2 and sim.time() == 0.0
        sim.advance(0.1)
        assert sim.time() == pytest.approx(0.1)
        assert sim.travelled_distance() < 0.005  # at rest, joints at 0
        assert sim.trajectory().shape[1] == 4
    finally:
        sim.close()


@pytest.mark.parametrize("servo", sorted(HINGE_HEIGHT_M))
def test_a_module_lying_flat_has_its_hinge_at_half_the_cross_section(servo):
    settings = SimSettings(merge_fixed_links=False, collision="pieces", settle_s=0.5)
    sim = SimulatedRobot(load_robot("Kusanagi-2"), servo=servo, settings=settings)
    try:
        import pybullet as p

        heights = [
            p.getLinkState(sim.body, j, physicsClientId=sim.client)[4][2] for j in sim._joint_ids
        ]
        # The pieces are inset by PyBullet's 1 mm padding, so only contact sink remains.
        for height in heights:
            assert height == pytest.approx(HINGE_HEIGHT_M[servo], abs=0.0005)
    finally:
        sim.close()


def test_the_servo_follows_the_p_loop_and_its_speed_limit():
    sim = SimulatedRobot(load_robot("Kusanagi-2"), settings=SimSettings(settle_s=0.5))
    try:
        import pybullet as p

        target = math.radians(20.0)
        sim.set_joint_angles([0.0, 20.0])
        speeds, errors = [], []
        for _ in range(10):
            errors.append(target - math.radians(sim.joint_angles()[1]))
            sim.advance(sim.settings.time_step_s)
            speeds.append(
                p.getJointState(sim.body, sim._joint_ids[1], physicsClientId=sim.client)[1]
            )
        # Speed = 8.3/s x error of the step before (the original servo controller).
        for error, speed in zip(errors, speeds, strict=True):
            assert speed == pytest.approx(8.3 * error, rel=0.15)
        sim.set_joint_angles([0.0, 90.0])
        sim.advance(0.05)
        peak = p.getJointState(sim.body, sim._joint_ids[1], physicsClientId=sim.client)[1]
        assert peak <= sim.servo.no_load_speed_rad_s * 1.01
        assert peak > 0.8 * sim.servo.no_load_speed_rad_s
    finally:
        sim.close()


@pytest.mark.parametrize("engine", ["bullet", "mujoco"])
def test_thesis_two_module_snake_moves_more_than_10_cm_in_5_s(engine):
    snake = load_robot("Kusanagi-2")
    gait = wave_gait(snake, 60.0, 0.0, 120.0)
    episode = evaluate_gait(snake, gait, 1.0, time_s=5.0, engine=engine)
    assert not episode.failed
    assert episode.distance_m > 0.10


@pytest.mark.parametrize("engine", ["bullet", "mujoco"])
def test_thesis_tripod_moves_more_than_1_cm_in_25_s_under_the_hormone_controller(engine):
    tripod = load_robot("MultiDof-7-tripod")
    _, gait, frequency = default_gait(tripod)

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", OscillatorLimitWarning)  # thesis row A + |O| > 90
        episode = evaluate_gait(
            tripod,
            gait,
            frequency,
            time_s=25.0,
            controller="hormone",
            protocol="thesis",
            engine=engine,
        )
    assert not episode.failed and episode.distance_m > 0.01
    # Digest: legs 4, 5, 6 end as 83523, 83522, 83524; the head keeps 31466.
    assert episode.ids is not None
    assert {k: episode.ids[k] for k in (0, 4, 5, 6)} == {0: 31466, 4: 83523, 5: 83522, 6: 83524}


@pytest.mark.parametrize("protocol", ["general", "thesis"])
def test_the_controller_reaches_the_hand_set_speed_once_discovery_is_done(protocol):
    snake = load_robot("Kusanagi-3")
    gait = wave_gait(snake, 60.0, 0.0, 120.0)
    by_hand = evaluate_gait(snake, gait, 1.0, time_s=6.0)
    controlled = evaluate_gait(
        snake, gait, 1.0, time_s=6.0, controller="hormone", protocol=protocol
    )
    # Discovery takes well under 1 s (digest: 500-700 ms); compare from 2 s on.
    hand_speed = _window_speed_cm_s(by_hand.trajectory, 2.0)
    controller_speed = _window_speed_cm_s(controlled.trajectory, 2.0)
    assert hand_speed > 1.0
    assert controller_speed == pytest.approx(hand_speed, rel=0.05)


def test_episodes_are_deterministic():
    snake = load_robot("Kusanagi-3")
    gait = wave_gait(snake, 40.0, 0.0, 90.0)
    first = evaluate_gait(snake, gait, 1.0, time_s=2.0)
    again = evaluate_gait(snake, gait, 1.0, time_s=2.0)
    assert first.distance_m == again.distance_m
    np.testing.assert_array_equal(first.trajectory, again.trajectory)
    seeded = evaluate_gait(snake, gait, 1.0, time_s=2.0, settings=SimSettings(seed=7))
    assert seeded.distance_m != first.distance_m


def test_exploded_physics_is_a_failed_episode_not_an_exception(monkeypatch):
    snake = load_robot("Kusanagi-2")
    gait = wave_gait(snake, 60.0, 0.0, 120.0)
    settings = SimSettings(settle_s=0.1)
    monkeypatch.setattr(SimulatedRobot, "centre_of_mass", lambda self: np.full(3, np.nan))
    episode = evaluate_gait(snake, gait, 1.0, time_s=0.5, settings=settings)
    assert episode.failed and math.isnan(episode.speed_cm_s)

    import pybullet

    def broken_step(self, count):
        raise pybullet.error("simulated solver failure")

    monkeypatch.setattr(SimulatedRobot, "_step", broken_step)
    monkeypatch.setattr(SimulatedRobot, "reset", lambda self: None)
    episode = evaluate_gait(snake, gait, 1.0, time_s=0.5, settings=settings)
    assert episode.failed and math.isnan(episode.distance_m)
