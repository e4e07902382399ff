"""Module orientations (the thesis' simulated IMU) and the relative orientation of a link.

Conventions (reference digest; thesis 3.3.12): roll turns about world Z, pitch about
world Y, yaw about world X, all about fixed axes, so ``R = Rx(yaw) @ Ry(pitch) @ Rz(roll)``.
Angles are kept in [0, 360).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from hormodular.controller.errors import OrientationError

#: Default tolerance, in degrees, between ``k'`` and the nearest quarter turn of ``e_z``
#: (and of ``k'`` out of the turning plane). Exact robot files match to 1e-12; the
#: tolerance lets a noisy IMU reading through while 45 degrees (ambiguous) is refused.
DEFAULT_TOLERANCE_DEG = 30.0

_E_Z = np.array([0.0, 0.0, 1.0])


def _normalised(angle_deg: float) -> float:
    value = math.fmod(float(angle_deg), 360.0)
    if value < 0:
        value += 360.0
    return 0.0 if value >= 360.0 else value


def rotation_x(angle_deg: float) -> np.ndarray:
    """(3, 3) rotation about X by ``angle_deg`` (right-handed)."""
    c, s = math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rotation_y(angle_deg: float) -> np.ndarray:
    """(3, 3) rotation about Y by ``angle_deg`` (right-handed)."""
    c, s = math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rotation_z(angle_deg: float) -> np.ndarray:
    """(3, 3) rotation about Z by ``angle_deg`` (right-handed)."""
    c, s = math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@dataclass(frozen=True)
class Orientation:
    """Tait-Bryan angles in degrees as the thesis names them (roll Z, pitch Y, yaw X).

    Any float is accepted and normalised to [0, 360); the IMU need not give multiples of 90.
    """

    roll_deg: float = 0.0
    pitch_deg: float = 0.0
    yaw_deg: float = 0.0

    def __post_init__(self) -> None:
        for name in ("roll_deg", "pitch_deg", "yaw_deg"):
            value = getattr(self, name)
            if not math.isfinite(value):
                raise OrientationError(f"angle {value!r} is not finite", field=name)
            object.__setattr__(self, name, _normalised(value))

    @property
    def rotation(self) -> np.ndarray:
        """(3, 3) float ``Rx(yaw) @ Ry(pitch) @ Rz(roll)`` (module frame -> world)."""
        rotation: np.ndarray = (
            rotation_x(self.yaw_deg) @ rotation_y(self.pitch_deg) @ rotation_z(self.roll_deg)
        )
        return rotation

    def to_text(self) -> str:
        """The ping hormone's data field, ``"roll pitch yaw"`` (e.g. ``"90 180 270"``)."""
        return " ".join(f"{v:g}" for v in (self.roll_deg, self.pitch_deg, self.yaw_deg))

    @classmethod
    def from_text(cls, text: str) -> Orientation:
        """Parse ``"roll pitch yaw"``.

        Raises:
            OrientationError: not three numbers.
        """
        parts = text.split()
        try:
            if len(parts) != 3:
                raise ValueError
            roll, pitch, yaw = (float(p) for p in parts)
        except ValueError:
            raise OrientationError(
                f"expected three angles 'roll pitch yaw', got {text!r}", field="orientation"
            ) from None
        return cls(roll, pitch, yaw)


def relative_orientation(
    connector: int,
    local: Orientation,
    remote: Orientation,
    *,
    tolerance_deg: float = DEFAULT_TOLERANCE_DEG,
) -> int:
    """Relative orientation (0..3) of the module seen on local ``connector``.

    ``k' = R_localᵀ R_remote e_z``; ``e_z`` is turned in +90 degree steps about the local
    Y axis (connectors 0 front, 2 back) or X axis (1 right, 3 left) until it matches
    ``k'``; the number of steps is the value (thesis 3.3.12, digest).

    Raises:
        OrientationError: no quarter turn matches within ``tolerance_deg`` (for example
            the remote Z axis lies along the connector's turning axis), or a bad connector.
    """
    if connector not in (0, 1, 2, 3):
        raise OrientationError(f"connector must be 0..3, got {connector!r}", field="connector")
    return _relative_orientation(connector, local, remote, float(tolerance_deg))


# Discovery asks the same question many times (every module rebuilds its view); the
# answer depends only on these hashable arguments.
@functools.lru_cache(maxsize=4096)
def _relative_orientation(
    connector: int, local: Orientation, remote: Orientation, tolerance_deg: float
) -> int:
    k_prime = local.rotation.T @ remote.rotation @ _E_Z
    turn = rotation_y if connector in (0, 2) else rotation_x
    axis_name = "Y" if connector in (0, 2) else "X"
    axis = np.array([0.0, 1.0, 0.0]) if connector in (0, 2) else np.array([1.0, 0.0, 0.0])
    # Only the part of k' across the turning axis says how far to turn; in a consistent
    # assembly k' lies in that plane, a noisy IMU tilts it a little.
    along = float(np.dot(k_prime, axis))
    across = k_prime - along * axis
    cosines = [float(np.dot(turn(90.0 * steps) @ _E_Z, across)) for steps in range(4)]
    best = int(np.argmax(cosines))
    norm = float(np.linalg.norm(across))
    angle = math.degrees(math.acos(max(-1.0, min(1.0, cosines[best] / norm)))) if norm else 180.0
    tilt = math.degrees(math.asin(max(-1.0, min(1.0, abs(along)))))
    if angle > tolerance_deg or tilt > tolerance_deg:
        raise OrientationError(
            f"no quarter turn of e_z about local {axis_name} matches k' = "
            f"({k_prime[0]:.3f}, {k_prime[1]:.3f}, {k_prime[2]:.3f}) (nearest turn {angle:.1f} "
            f"deg off, {tilt:.1f} deg out of the turning plane, tolerance {tolerance_deg:g} "
            f"deg): local {local.to_text()}, remote {remote.to_text()}",
            field=f"connector {connector}",
        )
    return best
