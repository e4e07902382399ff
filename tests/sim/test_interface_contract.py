"""The ``RobotInterface`` contract, run against every simulation engine."""

from __future__ import annotations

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
