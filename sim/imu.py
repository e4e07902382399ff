"""A simulated IMU: each module's orientation measured from its PyBullet link pose.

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
    """Reads every module's orientation of a :class:`SimulatedRobot` from PyBullet.

    Args:
        sim: the simulated robot (its physics client must be open).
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
        sim: SimulatedRobot,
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

    def link_indices(self) -> list[int]:
        """PyBullet link index of the IMU body of each module (-1 = the base)."""
        links = body_links(self.sim)
        return [links[(m.index, self.half)] for m in self.sim.assembly.modules]

    def rotations(self) -> list[np.ndarray]:
        """(3, 3) measured module-frame rotation (module frame -> world) of every module."""
        p, cid, body = self.sim._p, self.sim.client, self.sim.body
        result = []
        for module, link in zip(self.sim.assembly.modules, self.link_indices(), strict=True):
            if link == -1:
                # PyBullet reports the base's inertial frame (turned to the principal axes
                # of its inertia); undo that local frame to get the URDF link frame.
                position, orientation = p.getBasePositionAndOrientation(body, physicsClientId=cid)
                local_position, local_orientation = p.getDynamicsInfo(
                    body, -1, physicsClientId=cid
                )[3:5]
                inverse = p.invertTransform(local_position, local_orientation)
                quaternion = p.multiplyTransforms(position, orientation, *inverse)[1]
            else:
                quaternion = p.getLinkState(
                    body, link, computeForwardKinematics=True, physicsClientId=cid
                )[5]
            link_rotation = np.asarray(p.getMatrixFromQuaternion(quaternion), float).reshape(3, 3)
            true = link_rotation @ module.rotation
            result.append(true @ rotation_noise(self.rng, self.noise_deg))
        return result

    def read(self) -> list[tuple[float, float, float]]:
        """One ``(roll, pitch, yaw)`` reading in degrees per module, index = module."""
        return [orientation_from_rotation(r) for r in self.rotations()]


def body_links(sim: SimulatedRobot) -> dict[tuple[int, str], int]:
    """``(module, "lower" | "upper")`` -> PyBullet link index of ``sim``'s body (-1 = base).

    URDF links are named ``m<i>_<half>`` after the first half they hold
    (``sim/urdf.py``); PyBullet reports each joint's child link name, and the base is the
    assembly's root body. In a merged model a half bolted into another's link maps to
    that link (it moves with it).
    """
    from hormodular.sim.merging import rigid_groups

    p, cid, body = sim._p, sim.client, sim.body
    named = {sim.assembly.root: -1}
    for joint in range(p.getNumJoints(body, physicsClientId=cid)):
        name = p.getJointInfo(body, joint, physicsClientId=cid)[12].decode()
        module, _, half = name[1:].partition("_")
        named[(int(module), half)] = joint
    if not sim.merged:
        return named
    group = rigid_groups(sim.assembly)
    head = {group[key]: link for key, link in named.items()}
    return {key: head[group[key]] for key in sim.assembly.bodies()}


class ImuSimulatedRobot(SimulatedRobot):
    """A :class:`SimulatedRobot` whose ``module_orientations()`` come from a simulated IMU.

    Same arguments as :class:`SimulatedRobot`, plus ``imu_noise_deg``, ``imu_seed`` and
    ``imu_half`` (see :class:`SimulatedIMU`). Readings are taken from the current physics
    state each call (after :meth:`reset`: the settled rest pose).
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
        super().__init__(robot, **options)
        self.imu = SimulatedIMU(self, noise_deg=imu_noise_deg, seed=imu_seed, half=imu_half)

    def module_orientations(self) -> list[tuple[float, float, float]] | None:
        """Per module ``(roll, pitch, yaw)`` degrees measured from the link poses."""
        return self.imu.read()


def max_angle_error_deg(
    measured: Sequence[np.ndarray], expected: Sequence[np.ndarray]
) -> list[float]:
    """Angle (degrees) of ``measured[i]ᵀ @ expected[i]`` for every pair of (3, 3) rotations."""
    return [
        float(np.degrees(Rotation.from_matrix(m.T @ e).magnitude()))
        for m, e in zip(measured, expected, strict=True)
    ]
