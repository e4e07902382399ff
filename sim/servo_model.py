"""The hobby-servo model both engines use.

A hobby servo is a position loop around a DC motor. Like the original OpenMR servo
controller, the model is a P-loop on the joint speed: the commanded speed is
``gain * (target - angle)``, clamped to the servo's no-load speed, and the motor may
apply at most its stall torque to reach that speed. An optional deadband leaves errors
smaller than it uncorrected (a real servo ignores pulse-width changes of a few µs).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from hormodular.sim.geometry import ModuleGeometry
    from hormodular.sim.settings import SimSettings


@dataclass(frozen=True)
class ServoModel:
    """Limits and loop gain of one servo. SI units (N·m, rad/s, 1/s, rad).

    Attributes:
        stall_torque_nm: largest torque the motor applies (at zero speed).
        no_load_speed_rad_s: largest joint speed.
        p_gain: commanded speed per radian of error (1/s).
        deadband_rad: errors below this are not corrected.
    """

    stall_torque_nm: float
    no_load_speed_rad_s: float
    p_gain: float = 8.3
    deadband_rad: float = 0.0

    @classmethod
    def for_module(cls, geometry: ModuleGeometry, settings: SimSettings) -> ServoModel:
        """The servo of a ``ModuleGeometry`` with the gain and deadband of ``SimSettings``."""
        return cls(
            stall_torque_nm=geometry.stall_torque_nm,
            no_load_speed_rad_s=geometry.no_load_speed_rad_s,
            p_gain=settings.servo_p_gain,
            deadband_rad=math.radians(settings.servo_deadband_deg),
        )

    def commanded_speed(self, target_rad: float, angle_rad: float) -> float:
        """Joint speed (rad/s) the servo asks its motor for at this error."""
        error = target_rad - angle_rad
        if abs(error) < self.deadband_rad:
            return 0.0
        speed = self.p_gain * error
        limit = self.no_load_speed_rad_s
        return max(-limit, min(limit, speed))

    def effective_target(self, target_rad: float, angle_rad: float) -> float:
        """The target a position-loop engine should track: inside the deadband, stay put."""
        if abs(target_rad - angle_rad) < self.deadband_rad:
            return angle_rad
        return target_rad
