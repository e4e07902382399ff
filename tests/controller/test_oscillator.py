"""The sinusoidal oscillator (eq. 5.3) and its |O| + A <= 90 rule."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from hormodular.controller import ControllerError, OscillatorLimitWarning, SinusoidalOscillator


def test_issue_sine() -> None:
    # A 30, O 60, T 3 s, Φ 90: 60 + 30·cos(2πk/200) at t = k·15 ms.
    oscillator = SinusoidalOscillator(30, 60, 90, 1 / 3)
    for k in range(0, 400):
        assert oscillator.value(k * 0.015) == pytest.approx(
            60 + 30 * math.cos(2 * math.pi * k / 200), abs=1e-9
        )


def test_later_starts_the_same_sine_further_into_its_cycle() -> None:
    # A 30, O 60, T 3 s, Φ 90 started 0.75 s (a quarter period) later:
    # 60 + 30·cos(2π(t + 0.75)/3) = 60 - 30·sin(2πt/3).
    later = SinusoidalOscillator(30, 60, 90, 1 / 3).later(0.75)
    assert later.phase_deg == pytest.approx(180.0)
    for k in range(0, 200):
        t = k * 0.015
        assert later.value(t) == pytest.approx(60 - 30 * math.sin(2 * math.pi * t / 3), abs=1e-9)


def test_matches_the_original_sinewave_file(reference_dir: Path) -> None:
    expected = [float(v) for v in (reference_dir / "test" / "sinewave.txt").read_text().split()]
    oscillator = SinusoidalOscillator(30, 60, 90, 1 / 3)
    got = oscillator.values(np.arange(len(expected)) * 0.015)
    assert np.allclose(got, expected, atol=1e-6)


def test_limit_rule_warns_and_clamps() -> None:
    with pytest.warns(OscillatorLimitWarning, match="103.91"):
        oscillator = SinusoidalOscillator(72.14, -31.77, 0, 1.0)
    # At t = 0.75 s the sine is -1: -72.14 - 31.77 = -103.91, clamped to -90.
    assert oscillator.value(0.75) == -90.0
    assert oscillator.value(0.25) == pytest.approx(72.14 - 31.77)
    assert oscillator.exceeds_joint_range


def test_at_the_limit_no_warning(recwarn: pytest.WarningsRecorder) -> None:
    SinusoidalOscillator(30, 60, 0, 1.0)
    assert not [w for w in recwarn if issubclass(w.category, OscillatorLimitWarning)]


@pytest.mark.parametrize(
    "arguments",
    [(-1, 0, 0, 1), (10, 91, 0, 1), (10, 0, 0, -1), (math.nan, 0, 0, 1), (10, 0, math.inf, 1)],
)
def test_invalid_parameters(arguments: tuple[float, float, float, float]) -> None:
    with pytest.raises(ControllerError):
        SinusoidalOscillator(*arguments)
