"""The robot the controller drives: a simulator, the serial robot, or the kinematic stand-in."""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence

from hormodular.controller.errors import ControllerError

#: Joint range of a REPY module, degrees (0 = straight).
JOINT_LIMIT_DEG = 90.0


class RobotInterface(ABC):
    """A modular robot as the controller sees it.

    Units: joint angles in degrees, 0 = straight, range [-90, 90]; time in s; distance
    in m. Joint ``i`` is module ``i``. The caller owns the life cycle (``start`` before
    use, ``stop`` after); the controller functions only set joints and ``advance``.
    Not thread-safe: one controller drives one interface. Returned lists are new
    objects the caller may keep.
    """

    #: Number of joints (= modules).
    joint_count: int

    @abstractmethod
    def start(self) -> None:
        """Open the connection or start the simulation."""

    @abstractmethod
    def stop(self) -> None:
        """Close the connection or stop the simulation."""

    @abstractmethod
    def reset(self) -> None:
        """Return to the initial state; :meth:`time` restarts at 0."""

    @abstractmethod
    def set_joint_angles(self, angles_deg: Sequence[float]) -> None:
        """Set the joint targets, degrees, index = module index."""

    @abstractmethod
    def joint_angles(self) -> list[float]:
        """Measured joint angles, degrees."""

    @abstractmethod
    def advance(self, seconds: float) -> None:
        """Let ``seconds`` pass: a simulator steps its physics, hardware sleeps."""

    @abstractmethod
    def time(self) -> float:
        """Seconds since start/reset."""

    @abstractmethod
    def travelled_distance(self) -> float | None:
        """XY distance of the centre of mass from its start, m; None when unknown (hardware)."""

    def module_orientations(self) -> list[tuple[float, float, float]] | None:
        """Per module ``(roll, pitch, yaw)`` degrees, the "IMU"; None when not measured."""
        return None

    def follow_targets(self, angles_deg: Sequence[Sequence[float]], t_step: float) -> None:
        """For each row ``k`` in turn: set the joints to ``angles_deg[k]``, advance ``t_step``.

        An open-loop gait given in advance. The same as calling :meth:`set_joint_angles`
        and :meth:`advance` row by row, which is what this default does; a simulator may
        do it with less work per row, never with another result.
        """
        for row in angles_deg:
            self.set_joint_angles(row)
            self.advance(t_step)

    def base_pose(self) -> tuple[list[float], list[float]] | None:
        """World pose of the base: ``([x, y, z] m, [qx, qy, qz, qw])``; None when not measured.

        The base is the root body of the simulation model (the URDF's root link, framed at
        its hinge point); replays pose the rest of the robot from it and the joint angles.
        """
        return None


def check_joint_targets(angles_deg: Sequence[float], joint_count: int) -> list[float]:
    """Validate a joint target vector; return it clamped to [-90, 90].

    Raises:
        ControllerError: wrong length or a non-finite value.
    """
    values = [float(a) for a in angles_deg]
    if len(values) != joint_count:
        raise ControllerError(
            f"expected {joint_count} joint angles, got {len(values)}", field="angles_deg"
        )
    for index, value in enumerate(values):
        if value != value or value in (float("inf"), float("-inf")):
            raise ControllerError(f"joint {index} target {value} is not finite", field="angles_deg")
    return [max(-JOINT_LIMIT_DEG, min(JOINT_LIMIT_DEG, v)) for v in values]


class KinematicRobotInterface(RobotInterface):
    """An ideal robot without physics: every joint reaches its target at once.

    Used by ``hormodular discover``, by tests, and as the reference implementation of
    the contract. It keeps the history of targets it received when ``record`` is true.
    Distance is unknown (None), as on hardware.
    """

    def __init__(self, joint_count: int, *, record: bool = False):
        if joint_count < 1:
            raise ControllerError("a robot has at least one joint", field="joint_count")
        self.joint_count = joint_count
        self.record = record
        self.history: list[tuple[float, list[float]]] = []
        self._angles = [0.0] * joint_count
        self._time = 0.0
        self.running = False

    def start(self) -> None:
        """Mark the robot running."""
        self.running = True

    def stop(self) -> None:
        """Mark the robot stopped."""
        self.running = False

    def reset(self) -> None:
        """Joints to 0, time to 0, history cleared."""
        self._angles = [0.0] * self.joint_count
        self._time = 0.0
        self.history.clear()

    def set_joint_angles(self, angles_deg: Sequence[float]) -> None:
        """Joints take the (clamped) targets immediately."""
        self._angles = check_joint_targets(angles_deg, self.joint_count)
        if self.record:
            self.history.append((self._time, list(self._angles)))

    def joint_angles(self) -> list[float]:
        """The last targets (clamped)."""
        return list(self._angles)

    def advance(self, seconds: float) -> None:
        """Add ``seconds`` to the clock.

        Raises:
            ControllerError: negative time.
        """
        if seconds < 0:
            raise ControllerError(f"cannot advance by {seconds} s", field="seconds")
        self._time += seconds

    def time(self) -> float:
        """Seconds since reset."""
        return self._time

    def travelled_distance(self) -> float | None:
        """Unknown: this stand-in has no body."""
        return None
