"""argparse ``type=`` converters that refuse bad numbers before a command starts.

A converter raises :class:`argparse.ArgumentTypeError`; the parser turns it into the
command's usage line, ``argument --seed: must be ...`` and exit status 2, so a negative
seed or a zero-pixel image never reaches the code that would fail with a traceback.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable

#: numpy's SeedSequence and PyBullet both take seeds in [0, 2**32).
SEED_MAX = 2**32 - 1
#: The longest simulated episode a command accepts (one hour of robot time).
MAX_SIM_SECONDS = 3600.0
#: The smallest picture side a renderer is asked for (as ``sim render``).
MIN_PIXELS = 16
#: The largest picture side (a 8192 x 8192 RGBA frame is 256 MiB).
MAX_PIXELS = 8192


def seed(text: str) -> int:
    """A random seed: an integer in [0, 2**32 - 1]."""
    return integer(minimum=0, maximum=SEED_MAX)(text)


def integer(*, minimum: int | None = None, maximum: int | None = None) -> Callable[[str], int]:
    """A converter for integers in ``[minimum, maximum]`` (either bound may be open)."""

    def convert(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        _check_range(value, minimum, maximum, text)
        return value

    convert.__name__ = "integer"  # argparse names the type in its messages
    return convert


def number(
    *,
    minimum: float | None = None,
    maximum: float | None = None,
    positive: bool = False,
) -> Callable[[str], float]:
    """A converter for finite floats in ``[minimum, maximum]``; ``positive`` also excludes 0."""

    def convert(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
        if positive and value <= 0:
            raise argparse.ArgumentTypeError(f"must be > 0, got {text}")
        _check_range(value, minimum, maximum, text)
        return value

    convert.__name__ = "number"
    return convert


def sim_seconds(text: str) -> float:
    """Simulated seconds: > 0 and at most :data:`MAX_SIM_SECONDS`."""
    return number(positive=True, maximum=MAX_SIM_SECONDS)(text)


def pixels(text: str) -> int:
    """An image side in pixels: [:data:`MIN_PIXELS`, :data:`MAX_PIXELS`]."""
    return integer(minimum=MIN_PIXELS, maximum=MAX_PIXELS)(text)


def _check_range(value: float, minimum: float | None, maximum: float | None, text: str) -> None:
    if minimum is not None and maximum is not None and not minimum <= value <= maximum:
        raise argparse.ArgumentTypeError(
            f"must be in [{_bound(minimum)}, {_bound(maximum)}], got {text}"
        )
    if minimum is not None and value < minimum:
        raise argparse.ArgumentTypeError(f"must be >= {_bound(minimum)}, got {text}")
    if maximum is not None and value > maximum:
        raise argparse.ArgumentTypeError(f"must be <= {_bound(maximum)}, got {text}")


def _bound(value: float) -> str:
    return str(value) if isinstance(value, int) else f"{value:g}"
