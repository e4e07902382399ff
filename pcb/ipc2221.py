"""Track current capacity after IPC-2221 (the chart's fitted formula).

``I = k * dT**0.44 * A**0.725`` with ``I`` in A, ``dT`` the temperature rise in °C, ``A`` the
track cross-section in mil² and ``k`` = 0.048 for outer layers (0.024 inner). One ounce of
copper per square foot is 1.378 mil (35 µm) thick.
"""

from __future__ import annotations

import math

#: Copper thickness of 1 oz/ft² in mil.
MIL_PER_OZ = 1.378
MM_PER_MIL = 0.0254
K_EXTERNAL = 0.048
K_INTERNAL = 0.024


def _k(external: bool) -> float:
    return K_EXTERNAL if external else K_INTERNAL


def track_width_mm(
    current_a: float, *, temperature_rise_c: float, copper_oz: float, external: bool = True
) -> float:
    """Narrowest track (mm) that carries ``current_a`` with at most ``temperature_rise_c``."""
    if current_a <= 0 or temperature_rise_c <= 0 or copper_oz <= 0:
        raise ValueError("current, temperature rise and copper weight must be > 0")
    area_mil2 = (current_a / (_k(external) * temperature_rise_c**0.44)) ** (1 / 0.725)
    return area_mil2 / (copper_oz * MIL_PER_OZ) * MM_PER_MIL


def temperature_rise_c(
    current_a: float, *, width_mm: float, copper_oz: float, external: bool = True
) -> float:
    """Temperature rise (°C) of a track ``width_mm`` wide carrying ``current_a``."""
    area_mil2 = width_mm / MM_PER_MIL * copper_oz * MIL_PER_OZ
    return (current_a / (_k(external) * area_mil2**0.725)) ** (1 / 0.44)


def round_up(width_mm: float, step_mm: float = 0.1) -> float:
    """``width_mm`` rounded up to a multiple of ``step_mm`` (a width one can draw)."""
    return round(math.ceil(width_mm / step_mm - 1e-9) * step_mm, 6)
