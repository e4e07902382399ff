"""Gaits the simulator picks by itself: travelling waves and the thesis' bundled gaits."""

from __future__ import annotations

from typing import TYPE_CHECKING

from hormodular.controller import (
    CONFIGURATION_NAMES,
    GaitParameters,
    GaitTable,
    SinusoidalOscillator,
    bundled_frequency_table,
    bundled_gait_table,
    discover,
)
from hormodular.sim.errors import SimError

if TYPE_CHECKING:
    from hormodular.robots import Robot


def wave_gait(
    robot: Robot, amplitude_deg: float, offset_deg: float, phase_step_deg: float
) -> GaitTable:
    """A travelling wave: module ``i`` gets ``(A, O, i * Δφ)``, keyed by its final ID.

    Final IDs of the thesis protocol; ``role_table_from_gait_table`` re-keys the table for
    the general protocol.

    This is the thesis' snake gait (A 60°, O 0°, Δφ 120°, T 1 s) for any chain. Modules
    that share a final ID get the first one's parameters (a gait table is per ID).
    """
    ids = discover(robot, protocol="thesis").ids
    entries: dict[int, GaitParameters] = {}
    for index in sorted(ids):
        entries.setdefault(
            ids[index],
            GaitParameters(
                amplitude_deg=float(amplitude_deg),
                offset_deg=float(offset_deg),
                phase_deg=float(phase_step_deg * index) % 360.0,
            ),
        )
    return GaitTable(entries)


def wave_oscillators(
    robot: Robot,
    amplitude_deg: float,
    offset_deg: float,
    phase_step_deg: float,
    frequency_hz: float,
) -> list[SinusoidalOscillator]:
    """One oscillator per module index: module ``i`` gets phase ``i * Δφ`` (open loop).

    Unlike :func:`wave_gait` this works when modules share a final ID (a snake's middle).
    """
    return [
        SinusoidalOscillator(
            float(amplitude_deg),
            float(offset_deg),
            float(phase_step_deg * index) % 360.0,
            float(frequency_hz),
        )
        for index in range(len(robot.modules))
    ]


def parse_wave(text: str) -> tuple[float, float, float]:
    """``"A,O,DPHI"`` (degrees) -> ``(A, O, DPHI)`` floats."""
    try:
        a, o, phi = (float(part) for part in text.split(","))
    except ValueError:
        raise SimError(f"expected A,O,DPHI in degrees, got {text!r}", field="--wave") from None
    return a, o, phi


def default_gait(robot: Robot) -> tuple[str, GaitTable, float]:
    """The thesis' evolved gait and frequency for its three configurations, else a wave.

    Returns ``(description, gait table, frequency_hz)``; robots other than the thesis
    configurations get the snake gait (A 60°, O 0°, Δφ 120°) at 1 Hz.
    """

    name = str(robot.name)
    for configuration, configuration_name in CONFIGURATION_NAMES.items():
        if configuration_name == name:
            frequency = bundled_frequency_table().lookup(configuration)
            return f"thesis:{name}", bundled_gait_table(name), float(frequency)
    return "wave 60,0,120", wave_gait(robot, 60.0, 0.0, 120.0), 1.0
