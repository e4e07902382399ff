"""Oscillators that drive one joint each (thesis eq. 5.3)."""

from __future__ import annotations

import math
import warnings
from abc import ABC, abstractmethod
from dataclasses import dataclass, replace

import numpy as np

from hormodular.controller.errors import ControllerError
from hormodular.controller.interface import JOINT_LIMIT_DEG


class OscillatorLimitWarning(UserWarning):
    """``|O| + A > 90``: part of the sine lies beyond the joint range and is clamped."""


class Oscillator(ABC):
    """A joint trajectory: :meth:`value` gives the target angle in degrees at time ``t`` s."""

    @abstractmethod
    def value(self, t: float) -> float:
        """Target joint angle, degrees, in [-90, 90], at time ``t`` (s)."""


@dataclass(frozen=True)
class SinusoidalOscillator(Oscillator):
    """``φ(t) = A·sin(2π f t + Φ) + O``, clamped to [-90, 90] (thesis eq. 5.3).

    Rule for the thesis' limit ``|O| + A ≤ 90`` (eq. 5.6): a violation is not an error
    (the thesis' own tripod gait has A 72.14, O -31.77): it emits an
    :class:`OscillatorLimitWarning` and the output is clamped (saturated) to [-90, 90],
    as a servo at its end stop would be. Parameters are kept as given.

    Raises:
        ControllerError: negative or non-finite amplitude, ``|O| > 90``, negative or
            non-finite frequency, non-finite phase.
    """

    amplitude_deg: float
    offset_deg: float
    phase_deg: float
    frequency_hz: float

    def __post_init__(self) -> None:
        for name in ("amplitude_deg", "offset_deg", "phase_deg", "frequency_hz"):
            value = float(getattr(self, name))
            if not math.isfinite(value):
                raise ControllerError(f"{value} is not finite", field=name)
            object.__setattr__(self, name, value)
        if self.amplitude_deg < 0:
            raise ControllerError(
                f"amplitude {self.amplitude_deg:g} deg is negative", field="amplitude_deg"
            )
        if abs(self.offset_deg) > JOINT_LIMIT_DEG:
            raise ControllerError(
                f"offset {self.offset_deg:g} deg is outside [-90, 90]", field="offset_deg"
            )
        if self.frequency_hz < 0:
            raise ControllerError(
                f"frequency {self.frequency_hz:g} Hz is negative", field="frequency_hz"
            )
        if self.exceeds_joint_range:
            warnings.warn(
                f"|O| + A = {abs(self.offset_deg) + self.amplitude_deg:.2f} deg > 90 "
                f"(A {self.amplitude_deg:g}, O {self.offset_deg:g}): output is clamped to "
                "[-90, 90]",
                OscillatorLimitWarning,
                stacklevel=3,
            )

    @property
    def exceeds_joint_range(self) -> bool:
        """True when ``|O| + A > 90`` (the sine is clamped at its extremes)."""
        return abs(self.offset_deg) + self.amplitude_deg > JOINT_LIMIT_DEG + 1e-9

    def later(self, seconds: float) -> SinusoidalOscillator:
        """The same oscillator started ``seconds`` later in its cycle: ``value(t + seconds)``."""
        phase = (self.phase_deg + 360.0 * self.frequency_hz * seconds) % 360.0
        return replace(self, phase_deg=phase)

    def value(self, t: float) -> float:
        """Target angle in degrees at ``t`` s, clamped to [-90, 90]."""
        raw = (
            self.amplitude_deg
            * math.sin(2.0 * math.pi * self.frequency_hz * t + math.radians(self.phase_deg))
            + self.offset_deg
        )
        return max(-JOINT_LIMIT_DEG, min(JOINT_LIMIT_DEG, raw))

    def values(self, times: np.ndarray) -> np.ndarray:
        """Vectorised :meth:`value`: ``(n,)`` times in s -> ``(n,)`` angles in degrees."""
        t = np.asarray(times, dtype=float)
        raw = (
            self.amplitude_deg
            * np.sin(2.0 * np.pi * self.frequency_hz * t + np.radians(self.phase_deg))
            + self.offset_deg
        )
        clipped: np.ndarray = np.clip(raw, -JOINT_LIMIT_DEG, JOINT_LIMIT_DEG)
        return clipped
