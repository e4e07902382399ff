"""The contract test every :class:`RobotInterface` implementation runs.

Call :func:`check_robot_interface` from a test with a factory of fresh interfaces (the
simulator, the loopback serial robot, the kinematic stand-in). It raises
``AssertionError`` naming the broken rule. No pytest dependency.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from hormodular.controller.interface import JOINT_LIMIT_DEG, RobotInterface
from hormodular.errors import HormodularError


def check_robot_interface(
    factory: Callable[[], RobotInterface],
    *,
    step_s: float = 0.02,
    time_tolerance_s: float = 1e-6,
    reach_tolerance_deg: float | None = None,
    settle_s: float = 1.0,
) -> None:
    """Exercise one fresh interface from ``factory`` through the contract.

    Args:
        factory: returns a new, not yet started interface.
        step_s: the step used for ``advance``.
        time_tolerance_s: allowed difference between requested and reported time.
        reach_tolerance_deg: when given, joints must be within this of a 20 deg target
            after ``settle_s`` (physical interfaces); None skips the check.
        settle_s: time allowed to reach the target.

    Raises:
        AssertionError: the first rule the interface breaks.
    """
    robot = factory()
    n = robot.joint_count
    assert isinstance(n, int) and n >= 1, f"joint_count must be a positive int, got {n!r}"
    robot.start()
    try:
        robot.reset()
        assert abs(robot.time()) <= time_tolerance_s, f"time after reset is {robot.time()}, not 0"
        robot.set_joint_angles([0.0] * n)
        robot.advance(step_s)
        assert abs(robot.time() - step_s) <= time_tolerance_s, (
            f"after advance({step_s}) time is {robot.time()}"
        )
        angles = robot.joint_angles()
        assert isinstance(angles, list) and len(angles) == n, "joint_angles() must be a list of n"
        assert all(math.isfinite(a) for a in angles), f"non-finite joint angles {angles}"
        angles.append(123.0)
        assert len(robot.joint_angles()) == n, "joint_angles() must return a new list"
        try:
            robot.set_joint_angles([0.0] * (n + 1))
        except HormodularError:
            pass
        else:
            raise AssertionError("a target vector of the wrong length must raise HormodularError")
        target = [20.0] * n
        steps = max(1, round(settle_s / step_s))
        for _ in range(steps):
            robot.set_joint_angles(target)
            robot.advance(step_s)
        measured = robot.joint_angles()
        limit = JOINT_LIMIT_DEG + 5.0
        assert all(-limit <= a <= limit for a in measured), f"joints outside range: {measured}"
        if reach_tolerance_deg is not None:
            worst = max(abs(a - 20.0) for a in measured)
            assert worst <= reach_tolerance_deg, f"joints {worst:.2f} deg from target {target}"
        distance = robot.travelled_distance()
        assert distance is None or (math.isfinite(distance) and distance >= 0), (
            f"travelled_distance() must be None or finite >= 0, got {distance!r}"
        )
        orientations = robot.module_orientations()
        if orientations is not None:
            assert len(orientations) == n, "module_orientations() must give one triple per module"
            assert all(len(o) == 3 for o in orientations), "orientations are (roll, pitch, yaw)"
        pose = robot.base_pose()
        if pose is not None:
            position, quaternion = pose
            assert len(position) == 3 and len(quaternion) == 4, "base_pose() is (xyz, xyzw)"
            assert all(math.isfinite(v) for v in (*position, *quaternion)), "non-finite base pose"
            norm = math.sqrt(sum(q * q for q in quaternion))
            assert abs(norm - 1.0) < 1e-6, f"base_pose() quaternion norm is {norm}, not 1"
        robot.reset()
        assert abs(robot.time()) <= time_tolerance_s, "reset() must restart time at 0"
    finally:
        robot.stop()
