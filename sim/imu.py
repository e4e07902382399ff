"""A simulated IMU: each module's orientation measured from its body pose (PyBullet or MuJoCo).

The thesis' controller reads its orientation from an IMU; the robot file's angles only
stand in for one. Here each module's reading comes from the world pose of one of its
rigid bodies (by default the lower half, which carries the module frame at any joint
angle), turned into the robot-file convention (roll about world Z, pitch about Y, yaw
about X: ``R = Rx(yaw) @ Ry(pitch) @ Rz(roll)``) and perturbed by a seeded random
rotation.

Frames: the URDF's link frames are world-aligned at zero joint angles (``sim/urdf.py``),
so a module whose body has world rotation ``L`` (from PyBullet) has module frame
``L @ R_file``, with ``R_file`` the rotation the URDF was built from. A robot lying in its
rest pose therefore reads (close to) its file angles, and a robot turned as a whole reads
angles turned with it; the relative orientations the controller uses do not change.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from scipy.spatial.transform import Rotation

from hormodular.sim.bullet import SimulatedRobot
from hormodular.sim.errors import SimError
from hormodular.sim.mujoco_engine import MujocoRobot

if TYPE_CHECKING:
    from hormodular.robots import Robot

#: Rigid body of a module the IMU sits on.
IMU_HALVES = ("lower", "upper")


def orientation_from_rotation(rotation: np.ndarray) -> tuple[float, float, float]:
    """``(roll, pitch, yaw)`` degrees in [0, 360) with ``Rx(yaw) @ Ry(pitch) @ Rz(roll) = R``.

    ``rotation`` is a (3, 3) rotation matrix. At pitch ±90 degrees (gimbal lock) the
    split between roll and yaw is not unique; yaw is then 0, and the angles still give
    back ``rotation``, which is all the controller uses.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # scipy's gimbal-lock notice
        # Upper-case axes are intrinsic: X, then the new Y, then the new Z, which is the
        # matrix product Rx(a) @ Ry(b) @ Rz(c) of the robot-file convention.
        yaw, pitch, roll = Rotation.from_matrix(np.asarray(rotation, float)).as_euler(
            "XYZ", degrees=True
        )
    return _wrapped(roll), _wrapped(pitch), _wrapped(yaw)


def _wrapped(angle_deg: float) -> float:
    value = math.fmod(float(angle_deg), 360.0)
    value = value + 360.0 if value < 0 else value
    value = 0.0 if value >= 360.0 - 1e-9 else value
    return 0.0 if abs(value) < 1e-9 else value


def rotation_noise(rng: np.random.Generator, noise_deg: float) -> np.ndarray:
    """(3, 3) random rotation: rotation vector with N(0, ``noise_deg``) per component."""
    if noise_deg == 0:
        return np.eye(3)
    vector = rng.normal(0.0, math.radians(noise_deg), size=3)
    return Rotation.from_rotvec(vector).as_matrix()


class SimulatedIMU:
    """Reads every module's orientation of a simulated robot from its body poses.

    Args:
        sim: the simulated robot: PyBullet's ``SimulatedRobot`` or MuJoCo's
            ``MujocoRobot`` (anything with ``assembly`` and ``half_rotations(half)``), its
            physics loaded.
        noise_deg: standard deviation (degrees) of each component of the rotation-vector
            error added to every reading, in the module frame; 0 = exact.
        seed: seed of the noise (``numpy.random.default_rng``); every reading draws new
            noise, so a fixed seed repeats the same sequence of readings.
        half: the body the IMU sits on, ``"lower"`` (default) or ``"upper"``.

    Raises:
        SimError: negative or non-finite noise, unknown half.
    """

    def __init__(
        self,
        sim: SimulatedRobot | MujocoRobot,
        *,
        noise_deg: float = 0.0,
        seed: int | None = 0,
        half: str = "lower",
    ):
        if not (math.isfinite(noise_deg) and noise_deg >= 0):
            raise SimError(f"IMU noise must be >= 0 degrees, got {noise_deg!r}", field="noise_deg")
        if half not in IMU_HALVES:
            raise SimError(f"IMU half must be one of {IMU_HALVES}, got {half!r}", field="half")
        self.sim = sim
        self.noise_deg = float(noise_deg)
        self.half = half
        self.rng = np.random.default_rng(seed)

    def rotations(self) -> list[np.ndarray]:
        """(3, 3) measured module-frame rotation (module frame -> world) of every module."""
        result = []
        bodies = self.sim.half_rotations(self.half)
        for module, link_rotation in zip(self.sim.assembly.modules, bodies, strict=True):
            true = link_rotation @ module.rotation
            result.append(true @ rotation_noise(self.rng, self.noise_deg))
        return result

    def read(self) -> list[tuple[float, float, float]]:
        """One ``(roll, pitch, yaw)`` reading in degrees per module, index = module."""
        return [orientation_from_rotation(r) for r in self.rotations()]


class ImuReadings:
    """Mixin for an engine with ``half_rotations``: ``module_orientations()`` from a
    :class:`SimulatedIMU` (``imu_noise_deg``, ``imu_seed``, ``imu_half``).

    Readings are taken from the current physics state each call (after ``reset``: the
    settled rest pose).
    """

    def __init__(
        self,
        robot: Robot,
        *,
        imu_noise_deg: float = 0.0,
        imu_seed: int | None = 0,
        imu_half: str = "lower",
        **options: Any,
    ):
        super().__init__(robot, **options)  # type: ignore[call-arg]  # the engine's, by the MRO
        self.imu = SimulatedIMU(self, noise_deg=imu_noise_deg, seed=imu_seed, half=imu_half)  # type: ignore[arg-type]  # self is an engine by the MRO

    def module_orientations(self) -> list[tuple[float, float, float]] | None:
        """Per module ``(roll, pitch, yaw)`` degrees measured from the body poses."""
        return self.imu.read()


class ImuSimulatedRobot(ImuReadings, SimulatedRobot):
    """A PyBullet :class:`SimulatedRobot` whose orientations come from a simulated IMU.

    Same arguments as :class:`SimulatedRobot`, plus those of :class:`ImuReadings`.
    """


class ImuMujocoRobot(ImuReadings, MujocoRobot):
    """A :class:`~hormodular.sim.mujoco_engine.MujocoRobot` whose orientations come from
    a simulated IMU (arguments of ``MujocoRobot`` plus those of :class:`ImuReadings`)."""


def imu_robot(
    robot: Robot, *, engine: str = "bullet", **options: Any
) -> ImuSimulatedRobot | ImuMujocoRobot:
    """A robot with a simulated IMU on ``engine`` (``"bullet"`` or ``"mujoco"``).

    Raises:
        SimError: another engine (the planar one has no 3-D orientation).
    """
    if engine == "bullet":
        return ImuSimulatedRobot(robot, **options)
    if engine == "mujoco":
        return ImuMujocoRobot(robot, **options)
    raise SimError(
        f"the simulated IMU needs the bullet or mujoco engine, not {engine!r}", field="engine"
    )


def max_angle_error_deg(
    measured: Sequence[np.ndarray], expected: Sequence[np.ndarray]
) -> list[float]:
    """Angle (degrees) of ``measured[i]ᵀ @ expected[i]`` for every pair of (3, 3) rotations."""
    return [
        float(np.degrees(Rotation.from_matrix(m.T @ e).magnitude()))
        for m, e in zip(measured, expected, strict=True)
    ]
