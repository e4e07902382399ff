"""Perturbed worlds: the reality gap as a seeded, engine-independent description.

A :class:`World` says how one simulated world differs from the nominal one (ground
friction, module mass, servo strength and speed, deadband, command latency, joint
calibration offsets, floor tilt, IMU noise). :class:`PerturbationModel` draws worlds
from documented ranges (``docs/robustness.md``); sample ``i`` of seed ``s`` comes from
``numpy.random.default_rng([s, i])`` alone, so it is the same whatever the sample count.

How an engine applies a world (the contract a new engine follows):

* :meth:`World.applied_settings` gives the friction and deadband to simulate;
* :meth:`World.applied_servo` the servo's stall torque and no-load speed;
* :meth:`World.gravity_m_s2` the gravity vector (a tilted floor is tilted gravity, so
  the travelled XY distance stays the distance along the floor's plane up to cos 3°);
* :attr:`World.mass_scale` multiplies every body's mass and inertia before settling;
* :class:`PerturbedInterface`, wrapped around the engine's ``RobotInterface``, adds the
  command latency, the calibration offsets and the IMU noise (no engine work).
"""

from __future__ import annotations

import math
import warnings
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from hormodular.controller import RobotInterface
from hormodular.controller.interface import check_joint_targets
from hormodular.sim.errors import SimError
from hormodular.sim.servo_model import ServoModel
from hormodular.sim.settings import SimSettings


@dataclass(frozen=True)
class World:
    """How one world differs from nominal; the defaults change nothing.

    Attributes:
        friction: ground Coulomb friction; None keeps the settings' value.
        mass_scale: factor on every body's mass and inertia.
        stall_torque_scale: factor on the servos' stall torque.
        no_load_speed_scale: factor on the servos' no-load speed.
        deadband_deg: servo deadband (degrees), added to the settings' deadband.
        latency_s: delay between a command and the servo acting on it (s).
        calibration_offsets_deg: per-module joint zero error (degrees): a command of
            ``a`` puts the joint at ``a + offset``; the servo's own reading is
            ``angle - offset``. Empty = no offsets.
        floor_tilt_deg: floor slope (degrees): gravity tilted by this angle.
        floor_tilt_azimuth_deg: direction the floor rises toward, degrees from +X
            about +Z (0: walking along +X is uphill for a positive tilt).
        imu_noise_deg: standard deviation (degrees) of each component of a random
            rotation added to every module's orientation reading.
        noise_seed: seed of the IMU noise (``numpy.random.default_rng``).
    """

    friction: float | None = None
    mass_scale: float = 1.0
    stall_torque_scale: float = 1.0
    no_load_speed_scale: float = 1.0
    deadband_deg: float = 0.0
    latency_s: float = 0.0
    calibration_offsets_deg: tuple[float, ...] = ()
    floor_tilt_deg: float = 0.0
    floor_tilt_azimuth_deg: float = 0.0
    imu_noise_deg: float = 0.0
    noise_seed: int = 0

    def validated(self, module_count: int | None = None) -> World:
        """Return self, or raise :class:`SimError` naming the first bad field."""
        checks = {
            "friction": self.friction is None or self.friction >= 0,
            "mass_scale": self.mass_scale > 0,
            "stall_torque_scale": self.stall_torque_scale > 0,
            "no_load_speed_scale": self.no_load_speed_scale > 0,
            "deadband_deg": 0 <= self.deadband_deg < 90,
            "latency_s": 0 <= self.latency_s <= 1.0,
            "calibration_offsets_deg": all(abs(o) < 90 for o in self.calibration_offsets_deg)
            and (module_count is None or len(self.calibration_offsets_deg) in (0, module_count)),
            "floor_tilt_deg": abs(self.floor_tilt_deg) < 45,
            "imu_noise_deg": self.imu_noise_deg >= 0,
        }
        for name, ok in checks.items():
            value = getattr(self, name)
            if not ok or (isinstance(value, float) and not math.isfinite(value)):
                raise SimError(f"invalid value {value!r}", source="World", field=name)
        return self

    def applied_settings(self, settings: SimSettings) -> SimSettings:
        """``settings`` with this world's friction and deadband."""
        changes: dict[str, Any] = {
            "servo_deadband_deg": settings.servo_deadband_deg + self.deadband_deg
        }
        if self.friction is not None:
            changes["friction"] = self.friction
        return replace(settings, **changes)

    def applied_servo(self, servo: ServoModel) -> ServoModel:
        """``servo`` with this world's stall torque and no-load speed."""
        return replace(
            servo,
            stall_torque_nm=servo.stall_torque_nm * self.stall_torque_scale,
            no_load_speed_rad_s=servo.no_load_speed_rad_s * self.no_load_speed_scale,
        )

    def gravity_m_s2(self, g: float = 9.81) -> tuple[float, float, float]:
        """World-frame gravity (m/s²): tilted away from the direction the floor rises to."""
        tilt = math.radians(self.floor_tilt_deg)
        azimuth = math.radians(self.floor_tilt_azimuth_deg)
        horizontal = -g * math.sin(tilt)
        return (
            horizontal * math.cos(azimuth),
            horizontal * math.sin(azimuth),
            -g * math.cos(tilt),
        )

    def factors(self) -> dict[str, Any]:
        """The sampled factors, JSON-ready (the report's ``factors``)."""
        return {
            "friction": self.friction,
            "mass_scale": self.mass_scale,
            "stall_torque_scale": self.stall_torque_scale,
            "no_load_speed_scale": self.no_load_speed_scale,
            "deadband_deg": self.deadband_deg,
            "latency_s": self.latency_s,
            "calibration_offsets_deg": list(self.calibration_offsets_deg),
            "floor_tilt_deg": self.floor_tilt_deg,
            "floor_tilt_azimuth_deg": self.floor_tilt_azimuth_deg,
            "imu_noise_deg": self.imu_noise_deg,
        }


@dataclass(frozen=True)
class PerturbationModel:
    """Uniform ranges the worlds are drawn from (``(low, high)`` each).

    The defaults are the model of ``docs/robustness.md``. The calibration offset is
    drawn independently per module in ``±calibration_offset_deg``; the tilt direction
    uniformly in [0, 360)°; IMU noise only matters when the hormone controller reads
    orientations.
    """

    friction: tuple[float, float] = (0.3, 1.2)
    mass_scale: tuple[float, float] = (0.9, 1.1)
    stall_torque_scale: tuple[float, float] = (0.8, 1.2)
    no_load_speed_scale: tuple[float, float] = (0.8, 1.2)
    deadband_deg: tuple[float, float] = (0.0, 2.0)
    latency_s: tuple[float, float] = (0.0, 0.040)
    calibration_offset_deg: float = 3.0
    floor_tilt_deg: tuple[float, float] = (-3.0, 3.0)
    imu_noise_deg: tuple[float, float] = (0.0, 2.0)

    def sample(self, seed: int, index: int, module_count: int) -> World:
        """World ``index`` of ``seed``: the same for the same three numbers."""
        rng = np.random.default_rng([int(seed), int(index)])

        def uniform(bounds: tuple[float, float]) -> float:
            return float(rng.uniform(*bounds))

        return World(
            friction=uniform(self.friction),
            mass_scale=uniform(self.mass_scale),
            stall_torque_scale=uniform(self.stall_torque_scale),
            no_load_speed_scale=uniform(self.no_load_speed_scale),
            deadband_deg=uniform(self.deadband_deg),
            latency_s=uniform(self.latency_s),
            calibration_offsets_deg=tuple(
                float(v)
                for v in rng.uniform(
                    -self.calibration_offset_deg, self.calibration_offset_deg, module_count
                )
            ),
            floor_tilt_deg=uniform(self.floor_tilt_deg),
            floor_tilt_azimuth_deg=float(rng.uniform(0.0, 360.0)),
            imu_noise_deg=uniform(self.imu_noise_deg),
            noise_seed=int(rng.integers(0, 2**31 - 1)),
        )

    def sweeps(self, module_count: int, *, imu: bool) -> dict[str, list[tuple[float, World]]]:
        """One-at-a-time sweeps: per factor, ``(value, world)`` with the others nominal.

        Three or more values per factor: both ends of its range and the nominal value
        (friction: also 0.8). The calibration sweep gives every module the same offset;
        the tilt sweep tilts about Y (azimuth 0). ``imu`` adds the IMU-noise sweep.
        """
        low, high = self.friction
        values: dict[str, list[float]] = {
            "friction": [low, SimSettings().friction, 0.8, high],
            "mass_scale": [self.mass_scale[0], 1.0, self.mass_scale[1]],
            "stall_torque_scale": [self.stall_torque_scale[0], 1.0, self.stall_torque_scale[1]],
            "no_load_speed_scale": [self.no_load_speed_scale[0], 1.0, self.no_load_speed_scale[1]],
            "deadband_deg": [
                self.deadband_deg[0],
                sum(self.deadband_deg) / 2,
                self.deadband_deg[1],
            ],
            "latency_s": [self.latency_s[0], sum(self.latency_s) / 2, self.latency_s[1]],
            "calibration_offset_deg": [
                -self.calibration_offset_deg,
                0.0,
                self.calibration_offset_deg,
            ],
            "floor_tilt_deg": [self.floor_tilt_deg[0], 0.0, self.floor_tilt_deg[1]],
        }
        if imu:
            values["imu_noise_deg"] = [
                self.imu_noise_deg[0],
                sum(self.imu_noise_deg) / 2,
                self.imu_noise_deg[1],
            ]
        sweeps: dict[str, list[tuple[float, World]]] = {}
        for name, points in values.items():
            sweeps[name] = [(float(v), _one_factor(name, float(v), module_count)) for v in points]
        return sweeps


def _one_factor(name: str, value: float, module_count: int) -> World:
    if name == "calibration_offset_deg":
        return World(calibration_offsets_deg=(value,) * module_count) if value else World()
    factor: dict[str, Any] = {name: value}
    return World(**factor)


class PerturbedInterface(RobotInterface):
    """A ``RobotInterface`` seen through a world's latency, calibration and IMU noise.

    Commands reach ``inner`` ``world.latency_s`` after they were given (delivered on the
    engine's step grid), shifted by the module's calibration offset; measured angles come
    back minus it (the servo's own potentiometer shares its zero error); orientations are
    the inner ones turned by a random rotation of ``world.imu_noise_deg``. Owns nothing:
    ``inner`` keeps its life cycle. Not thread-safe.
    """

    def __init__(self, inner: RobotInterface, world: World):
        self.inner = inner
        self.world = world.validated(inner.joint_count)
        self.joint_count = inner.joint_count
        self._offsets = list(world.calibration_offsets_deg) or [0.0] * inner.joint_count
        self._rng = np.random.default_rng(world.noise_seed)
        self._clear()

    def _clear(self) -> None:
        self._pending: deque[tuple[float, list[float]]] = deque()
        self._clock_s = self.inner.time()

    def start(self) -> None:
        """Start ``inner``; no command is pending."""
        self.inner.start()
        self._clear()

    def stop(self) -> None:
        """Stop ``inner``."""
        self.inner.stop()

    def reset(self) -> None:
        """Reset ``inner``; pending commands are dropped."""
        self.inner.reset()
        self._clear()

    def set_joint_angles(self, angles_deg: Sequence[float]) -> None:
        """Queue the targets (degrees) for ``latency_s`` from now, calibration-shifted."""
        targets = check_joint_targets(angles_deg, self.joint_count)  # raises now, not late
        shifted = [a + o for a, o in zip(targets, self._offsets, strict=True)]
        if self.world.latency_s <= 0:
            self.inner.set_joint_angles(shifted)
            return
        self._pending.append((self._clock_s + self.world.latency_s, shifted))

    def advance(self, seconds: float) -> None:
        """Advance ``inner``, delivering each queued command when it falls due."""
        end = self._clock_s + max(0.0, float(seconds))
        while self._pending and self._pending[0][0] <= end + 1e-12:
            due, targets = self._pending.popleft()
            if due > self._clock_s:
                self.inner.advance(due - self._clock_s)
                self._clock_s = due
            self.inner.set_joint_angles(targets)
        if end > self._clock_s:
            self.inner.advance(end - self._clock_s)
        self._clock_s = end

    def joint_angles(self) -> list[float]:
        """Angles the servos report (degrees): measured minus their calibration offset."""
        return [a - o for a, o in zip(self.inner.joint_angles(), self._offsets, strict=True)]

    def time(self) -> float:
        """The inner clock (s)."""
        return self.inner.time()

    def travelled_distance(self) -> float | None:
        """The inner travelled distance (m)."""
        return self.inner.travelled_distance()

    def base_pose(self) -> tuple[list[float], list[float]] | None:
        """The inner base pose."""
        return self.inner.base_pose()

    def module_orientations(self) -> list[tuple[float, float, float]] | None:
        """Inner orientations (roll, pitch, yaw degrees) with fresh noise per reading."""
        readings = self.inner.module_orientations()
        if readings is None or self.world.imu_noise_deg == 0:
            return readings
        noisy = []
        for roll, pitch, yaw in readings:
            # Robot-file convention R = Rx(yaw) @ Ry(pitch) @ Rz(roll) is intrinsic "XYZ".
            rotation = Rotation.from_euler("XYZ", [yaw, pitch, roll], degrees=True)
            error = Rotation.from_rotvec(
                self._rng.normal(0.0, math.radians(self.world.imu_noise_deg), 3)
            )
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)  # scipy's gimbal-lock notice
                y, p, r = (rotation * error).as_euler("XYZ", degrees=True)
            noisy.append((float(r) % 360.0, float(p) % 360.0, float(y) % 360.0))
        return noisy
