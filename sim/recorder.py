"""Episode bookkeeping shared by the engines: clock, start point, trajectory."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from hormodular.sim.errors import SimError

if TYPE_CHECKING:
    from hormodular.robots import Robot
    from hormodular.sim.assembly import Assembly
    from hormodular.sim.geometry import ModuleGeometry, PcbChoice, ServoChoice
    from hormodular.sim.servo_model import ServoModel
    from hormodular.sim.settings import SimSettings

#: A centre of mass this far from the start (m) means the physics exploded.
_FLUNG_AWAY_M = 100.0


def xy_distance(start: np.ndarray, now: np.ndarray) -> float:
    """Point-to-point XY distance (m), the thesis' travelled distance."""
    return float(math.hypot(now[0] - start[0], now[1] - start[1]))


class SteppedEpisode:
    """Clock, trajectory and distance for an engine that steps at a fixed ``dt``.

    The engine provides ``_dt`` (s), ``_step(count)`` (advance ``count`` physics steps
    and add them to ``_steps``), ``centre_of_mass()`` ((3,) float, m), ``_measured_rad()``
    (joint angles, rad), ``_apply_targets(targets_rad)`` (the servos' set points),
    ``robot`` and ``settings``; it calls :meth:`_begin_episode` at the end of ``reset()``. Time
    advances on a global grid of whole steps (many short ``advance`` calls do not
    drift); the centre of mass is sampled every ``1 / trajectory_rate_hz`` seconds.
    """

    _dt: float
    _steps: int
    robot: Robot
    settings: SimSettings
    assembly: Assembly
    servo: ServoModel
    joint_count: int

    if TYPE_CHECKING:  # what the engine provides (see above)

        def _step(self, count: int) -> None: ...
        def centre_of_mass(self) -> np.ndarray: ...
        def _measured_rad(self) -> list[float]: ...
        def _apply_targets(self, targets_rad: Sequence[float]) -> None: ...

    def _set_up(
        self,
        robot: Robot,
        servo: ServoChoice,
        settings: SimSettings | None,
        pcb: PcbChoice | None,
    ) -> ModuleGeometry:
        """Settings, robot, assembly, joint count and servo model; the module geometry."""
        from hormodular.sim.assembly import assemble
        from hormodular.sim.geometry import geometry_for
        from hormodular.sim.servo_model import ServoModel
        from hormodular.sim.settings import SimSettings

        self.settings = (settings or SimSettings()).validated()
        self.robot = robot
        self.assembly = assemble(robot, geometry_for(servo, pcb=pcb))
        self.joint_count = len(self.assembly.modules)
        geometry = self.assembly.geometry
        self.servo = ServoModel.for_module(geometry, self.settings)
        return geometry

    def set_joint_angles(self, angles_deg: Sequence[float]) -> None:
        """Set the servo targets (degrees, index = module); clamped to ±90, then the
        servo's deadband applied against the measured angles."""
        if len(angles_deg) != self.joint_count:
            raise SimError(
                f"expected {self.joint_count} joint angles, got {len(angles_deg)}",
                source=str(self.assembly.name),
            )
        targets = [math.radians(max(-90.0, min(90.0, float(a)))) for a in angles_deg]
        if self.servo.deadband_rad > 0:
            measured = self._measured_rad()
            targets = [
                self.servo.effective_target(t, m) for t, m in zip(targets, measured, strict=True)
            ]
        self._apply_targets(targets)

    def joint_angles(self) -> list[float]:
        """Measured joint angles (degrees)."""
        return [math.degrees(a) for a in self._measured_rad()]

    def _begin_episode(self) -> None:
        self._steps = 0
        self._clock_s = 0.0
        self._failed = False
        self._sample_every = max(1, round(1.0 / (self.settings.trajectory_rate_hz * self._dt)))
        self._start_com = self.centre_of_mass()
        self._rows: list[tuple[float, float, float, float]] = []
        self._record()

    def _record(self) -> None:
        com = self.centre_of_mass()
        if not np.all(np.isfinite(com)) or xy_distance(self._start_com, com) > _FLUNG_AWAY_M:
            self._failed = True
        self._rows.append((self._steps * self._dt, float(com[0]), float(com[1]), float(com[2])))

    def advance(self, seconds: float) -> None:
        """Step the physics by ``seconds`` (rounded to whole steps on a global grid)."""
        self._clock_s += max(0.0, float(seconds))
        end = round(self._clock_s / self._dt)
        every = self._sample_every
        while self._steps < end:
            next_sample = (self._steps // every + 1) * every
            self._step(min(end, next_sample) - self._steps)
            if self._steps == next_sample:
                self._record()

    @property
    def time_step_s(self) -> float:
        """The engine's fixed physics step (s); times are whole multiples of it."""
        return self._dt

    def time(self) -> float:
        """Simulated seconds since start/reset."""
        return self._steps * self._dt

    def travelled_distance(self) -> float:
        """XY distance (m) of the centre of mass from where the episode started."""
        return xy_distance(self._start_com, self.centre_of_mass())

    def module_orientations(self) -> list[tuple[float, float, float]] | None:
        """The robot file's (roll, pitch, yaw) per module: the thesis' simulated IMU."""
        return [
            (float(m.roll_deg), float(m.pitch_deg), float(m.yaw_deg)) for m in self.robot.modules
        ]

    @property
    def failed(self) -> bool:
        """True once the physics produced NaN or flung the robot away."""
        return self._failed

    def trajectory(self) -> np.ndarray:
        """(n, 4) float ``[t, x, y, z]`` of the centre of mass (world frame, s and m)."""
        if not self._rows:
            return np.zeros((0, 4))
        return np.asarray(self._rows, float)
