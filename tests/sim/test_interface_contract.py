"""The ``RobotInterface`` contract, run against every simulation engine."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hormodular.errors import HormodularError
from hormodular.robots import load_robot
from hormodular.sim.episode import simulated_robot
from hormodular.sim.settings import SimSettings


@pytest.fixture(params=["bullet", "planar", "mujoco"])
def sim(request):
    robot = simulated_robot(
        load_robot("Kusanagi-2"), engine=request.param, settings=SimSettings(settle_s=0.3)
    )
    yield robot
    robot.close()


def test_reset_starts_the_clock_at_zero_at_rest(sim):
    sim.start()
    assert sim.time() == 0.0 and sim.travelled_distance() == pytest.approx(0.0, abs=1e-9)
    assert all(abs(a) < 2.0 for a in sim.joint_angles())
    sim.advance(0.25)
    assert sim.time() == pytest.approx(0.25, abs=sim.time_step_s)
    sim.reset()
    assert sim.time() == 0.0 and len(sim.trajectory()) == 1
    sim.stop()


def test_many_short_advances_do_not_drift(sim):
    for _ in range(50):
        sim.advance(0.02)
    assert sim.time() == pytest.approx(1.0, abs=1e-9)


def test_targets_are_clamped_to_90_degrees_and_counted(sim):
    sim.set_joint_angles([0.0, 170.0])
    sim.advance(1.0)
    assert sim.joint_angles()[1] == pytest.approx(90.0, abs=3.0)
    with pytest.raises(HormodularError, match="expected 2 joint angles"):
        sim.set_joint_angles([0.0])


def test_the_simulated_imu_reads_the_robot_file(sim):
    assert sim.module_orientations() == [(0.0, 0.0, 0.0), (0.0, 0.0, 0.0)]


def test_the_trajectory_is_sampled_at_10_hz(sim):
    sim.advance(1.0)
    trajectory = sim.trajectory()
    assert trajectory.shape == (11, 4)
    assert trajectory[-1, 0] == pytest.approx(1.0)


def test_a_gait_given_in_advance_is_the_same_as_row_by_row(sim):
    """``follow_targets`` (the engines' fast path) against the interface's own default."""
    from hormodular.controller import RobotInterface

    rows = [[60.0 * math.sin(0.4 * k), 120.0 * math.cos(0.3 * k)] for k in range(40)]
    sim.reset()
    sim.follow_targets(rows, 0.02)
    fast = (sim.trajectory(), sim.joint_angles())
    sim.reset()
    RobotInterface.follow_targets(sim, rows, 0.02)
    assert np.array_equal(sim.trajectory(), fast[0]) and sim.joint_angles() == fast[1]
    with pytest.raises(HormodularError, match="expected 2 joint angles"):
        sim.follow_targets([[0.0, 0.0], [0.0]], 0.02)


def test_a_reset_gives_the_state_of_a_fresh_robot(sim):
    """Engines may keep the settled state; the next episode is the same to the bit."""
    rows = [[50.0 * math.sin(0.5 * k), -40.0] for k in range(50)]
    sim.follow_targets(rows, 0.02)  # the first episode: dropped and settled by the physics
    first = sim.trajectory()
    sim.reset()
    sim.follow_targets(rows, 0.02)
    assert np.array_equal(sim.trajectory(), first)
