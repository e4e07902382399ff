"""Picture of measured servo pulse trains (the harness' JSON lines) for the docs."""

from __future__ import annotations

from pathlib import Path

from hormodular.fileio import atomic_output_path
from hormodular.firmware.emulator import SERVO_PINS, pulse_trains, read_events
from hormodular.firmware.errors import FirmwareError


def plot_pulses(
    pulses: Path, out: Path, *, seconds: float = 3.0, pins: tuple[str, ...] = SERVO_PINS
) -> Path:
    """Plot pulse width against time for ``pins``: the last ``seconds`` in which they moved.

    Raises:
        FirmwareError: the file is missing or holds no pulses.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if not Path(pulses).is_file():
        raise FirmwareError(
            "no such pulse file (write one with 'firmware emulate --pulses')", source=str(pulses)
        )
    trains = pulse_trains(read_events(pulses))
    shown = [p for p in pins if p in trains]
    if not shown:
        raise FirmwareError("no servo pulses in the file", source=str(pulses))
    # End the window where the pulses last changed (after a run the widths hold still).
    changes = [
        t1
        for p in shown
        for (_, w0), (t1, w1) in zip(trains[p], trains[p][1:], strict=False)
        if abs(w1 - w0) > 20
    ]
    end = max(changes) if changes else max(t for p in shown for t, _ in trains[p])
    start = end - seconds * 1e6
    figure, axis = plt.subplots(figsize=(7.5, 3.6), dpi=100)
    for pin in shown:
        points = [(t, w) for t, w in trains[pin] if start <= t <= end]
        axis.plot(
            [(t - start) * 1e-6 for t, _ in points],
            [w for _, w in points],
            linewidth=1.2,
            label=f"pin {pin}",
        )
    axis.set_xlabel("emulated time, s")
    axis.set_ylabel("pulse width, µs")
    axis.set_ylim(250, 2350)
    axis.grid(alpha=0.3)
    axis.legend(ncol=4, fontsize=7, loc="upper right")
    axis.set_title("Servo pulses measured on the emulated ATmega328P", fontsize=10)
    figure.tight_layout()
    tmp, final = atomic_output_path(out)
    try:
        figure.savefig(tmp, format=final.suffix.lstrip(".") or "png")
        tmp.chmod(0o644)  # mkstemp made it private; a picture is for sharing
        tmp.replace(final)
    finally:
        plt.close(figure)
        tmp.unlink(missing_ok=True)
    return final
