"""The simulated IMU: Euler convention, seeded noise, rest-pose readings, discovery."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hormodular.controller import (
    FrequencyTable,
    KinematicRobotInterface,
    ModularRobot,
    Orientation,
    bundled_gait_tables,
    discover,
)
from hormodular.controller.orientation import rotation_x, rotation_y, rotation_z
from hormodular.controller.role_table import bundled_role_library
from hormodular.robots import load_robot
from hormodular.sim.errors import SimError
from hormodular.sim.imu import (
    ImuSimulatedRobot,
    SimulatedIMU,
    max_angle_error_deg,
    orientation_from_rotation,
    rotation_noise,
)

THESIS_ROBOTS = ("MultiDof-7-tripod", "MultiDof-9-quad", "MultiDof-11-2")


@pytest.mark.parametrize(
    ("rotation", "expected"),
    [
        (rotation_z(90.0), (90.0, 0.0, 0.0)),  # roll turns about world Z
        (rotation_y(270.0), (0.0, 270.0, 0.0)),  # pitch about Y
        (rotation_x(180.0), (0.0, 0.0, 180.0)),  # yaw about X
        # tripod module 2 (roll 270, yaw 90): R = Rx(90) @ Rz(270)
        (rotation_x(90.0) @ rotation_z(270.0), (270.0, 0.0, 90.0)),
    ],
)
def test_euler_angles_follow_the_robot_file_convention(rotation, expected):
    assert orientation_from_rotation(rotation) == pytest.approx(expected, abs=1e-9)


def test_every_reading_gives_back_its_rotation_even_at_gimbal_lock():
    rng = np.random.default_rng(11)
    rotations = [rotation_y(90.0) @ rotation_z(30.0), rotation_x(20.0) @ rotation_y(270.0)]
    rotations += [rotation_noise(rng, 90.0) for _ in range(50)]
    for rotation in rotations:
        angles = orientation_from_rotation(rotation)
        assert all(0.0 <= a < 360.0 for a in angles)
        assert np.allclose(Orientation(*angles).rotation, rotation, atol=1e-9)


def test_noise_is_seeded_and_of_the_asked_size():
    assert np.array_equal(rotation_noise(np.random.default_rng(1), 0.0), np.eye(3))
    first = [rotation_noise(np.random.default_rng(5), 4.0) for _ in range(2)]
    assert np.array_equal(first[0], first[1])
    rng = np.random.default_rng(2)
    angles = max_angle_error_deg(
        [rotation_noise(rng, 4.0) for _ in range(2000)], [np.eye(3)] * 2000
    )
    # Three N(0, 4 deg) components: the rotation angle has RMS 4 * sqrt(3) = 6.93 deg.
    assert math.sqrt(np.mean(np.square(angles))) == pytest.approx(4.0 * math.sqrt(3.0), rel=0.05)


def test_bad_imu_settings_are_errors():
    with pytest.raises(SimError) as error:
        SimulatedIMU(None, noise_deg=-1.0)
    assert error.value.field == "noise_deg"
    with pytest.raises(SimError):
        SimulatedIMU(None, half="middle")


@pytest.fixture(scope="module")
def simulators():
    sims = {name: ImuSimulatedRobot(load_robot(name)) for name in THESIS_ROBOTS}
    yield sims
    for sim in sims.values():
        sim.close()


@pytest.mark.slow
@pytest.mark.parametrize("name", THESIS_ROBOTS)
def test_rest_pose_reads_the_robot_file(simulators, name):
    """Lying on flat ground with straight joints, every module reads its file angles."""
    sim = simulators[name]
    sim.reset()
    robot = load_robot(name)
    errors = max_angle_error_deg(sim.imu.rotations(), [m.rotation for m in robot.modules])
    assert max(errors) < 2.0


class _Readings(KinematicRobotInterface):
    """A physics-free robot that reports given IMU readings (the controller reads them once)."""

    def __init__(self, readings):
        super().__init__(len(readings))
        self.readings = readings

    def module_orientations(self):
        return self.readings


@pytest.mark.slow
@pytest.mark.parametrize("name", THESIS_ROBOTS)
def test_discovery_from_the_imu_gives_the_same_ids(simulators, name):
    """Readings in the rest pose (exact and with 5 degrees of noise) give the file's IDs."""
    sim, robot = simulators[name], load_robot(name)
    sim.reset()
    for noise, seed in ((0.0, 0), (5.0, 1), (5.0, 2)):
        readings = SimulatedIMU(sim, noise_deg=noise, seed=seed).read()
        for protocol in ("thesis", "general"):
            tables = bundled_role_library() if protocol == "general" else bundled_gait_tables()
            controller = ModularRobot(
                robot,
                _Readings(readings),
                tables,
                FrequencyTable({0: 1.0}),
                protocol=protocol,
                use_imu=True,
            )
            run = controller.run(0.8)  # discovery takes at most 7 periods
            reference = discover(robot, protocol=protocol)
            assert run.ids == reference.ids, (noise, seed, protocol)
            assert run.configuration_id == reference.configuration_id
            assert run.signature == reference.signature


@pytest.mark.slow
def test_noise_bench_counts_exact_discoveries():
    from hormodular.sim.imu_bench import discovery_success

    counts = discovery_success([0.0, 60.0], seeds=1, robots=("MultiDof-7-tripod",))
    # Exact readings always work; 60 degrees per axis is far beyond the 30-degree tolerance.
    assert counts == {"thesis": {"0": 1, "60": 0}, "general": {"0": 1, "60": 0}}
