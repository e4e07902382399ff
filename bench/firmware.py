"""Pulse-width accuracy and timing of the emulated firmware.

``python -m hormodular.bench.firmware [--step DEG] [--json]`` builds the firmware and the
simavr harness, sweeps every joint through the servo range and compares the measured
pulse widths with the thesis mapping (300 µs + deg × 2000/180 µs).
``--load FRAMES`` instead streams 16-joint updates back to back (the serial line and the
I2C relay fully busy) through two emulated boards for FRAMES servo frames, with the
harness instrumented: pulse errors, frame periods, interrupt handler lengths, the
longest interrupts-off span, stack high-water marks and the share of CPU time in
interrupts. Prints the statistics; nothing is written to the repository.
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from hormodular.firmware import protocol
from hormodular.firmware.emulator import SERVO_PINS, build_harness, pulse_trains, start_board
from hormodular.firmware.serial_robot import SerialRobot
from hormodular.firmware.toolchain import F_CPU_HZ, build_all

#: ATmega328P interrupt vector numbers of the handlers the firmware has.
VECTOR_NAMES = {
    "11": "TIMER1_COMPA (servo edges)",
    "16": "TIMER0_OVF (millis)",
    "18": "USART_RX",
    "19": "USART_UDRE",
    "24": "TWI",
}
RAM_START = 0x100
RAM_END = 0x8FF


def sweep(step_deg: int = 5) -> dict[str, Any]:
    """Measure the error of every pin at servo degrees 0, step, ..., 180."""
    with tempfile.TemporaryDirectory(prefix="hormodular-bench-fw-") as tmp:
        out = Path(tmp)
        images = build_all(out / "fw")
        harness = build_harness(out / "harness")
        errors: list[float] = []
        worst: tuple[float, str, int] = (0.0, "", 0)
        with (
            start_board(images[0].elf, pulses=out / "pulses.jsonl", harness=harness) as board,
            SerialRobot(8, board.port) as robot,
        ):
            for servo_deg in range(0, 181, step_deg):
                robot.set_joint_angles([servo_deg - 90.0] * 8)
                robot.advance(0.01)
                start = board.now_us() + 40_000
                while min(len(board.pulses_since(start, p)) for p in SERVO_PINS) < 2:
                    time.sleep(0.02)
                expected = 300.0 + servo_deg * 2000.0 / 180.0
                for pin in SERVO_PINS:
                    for event in board.pulses_since(start, pin)[:2]:
                        error = float(event["pulse_us"]) - expected
                        errors.append(error)
                        if abs(error) > abs(worst[0]):
                            worst = (error, pin, servo_deg)
    values = np.array(errors)
    return {
        "samples": len(errors),
        "mean_error_us": round(float(values.mean()), 2),
        "max_abs_error_us": round(float(np.abs(values).max()), 2),
        "worst": {"error_us": worst[0], "pin": worst[1], "servo_deg": worst[2]},
    }


def _us(cycles: float) -> float:
    return round(cycles * 1e6 / F_CPU_HZ, 1)


def load(frames: int = 1000) -> dict[str, Any]:
    """Two boards under full serial and I2C load for ``frames`` servo frames."""
    commands = [[20 + 10 * ((block + j) % 15) for j in range(16)] for block in range(15)]
    updates = int(frames * 0.020 / protocol.wire_seconds(protocol.set_all(*commands[0]))) + 40
    per_command = updates // len(commands) + 1
    stream = b"".join(protocol.set_all(*c) for c in commands for _ in range(per_command))
    with tempfile.TemporaryDirectory(prefix="hormodular-bench-fw-") as tmp:
        out = Path(tmp)
        images = build_all(out / "fw")
        stats_path = out / "stats.json"
        with (
            start_board(
                images[0].elf,
                slave_elf=images[1].elf,
                pulses=out / "pulses.jsonl",
                harness=build_harness(out / "harness"),
                realtime=False,
                stats=stats_path,
            ) as pair,
            SerialRobot(16, pair.port, handshake_timeout_s=20) as robot,
        ):
            start = pair.now_us() + 100_000
            robot._serial.write(stream)
            robot._serial.flush()
            status = robot.status(timeout_s=20)
            trains = pulse_trains(pair.events())
        stats = json.loads(stats_path.read_text())
        ram = {"master": images[0].size.ram_bytes, "slave": images[1].size.ram_bytes}
    result: dict[str, Any] = {"status": status}
    for board, prefix in (("master", ""), ("slave", "slave:")):
        errors, periods, counts = [], [], []
        for index, pin in enumerate(SERVO_PINS):
            offset = 8 if prefix else 0
            allowed = np.array(sorted({300 + c[index + offset] * 2000 / 180 for c in commands}))
            train = [(t, w) for t, w in trains[prefix + pin] if t > start]
            counts.append(len(train))
            widths = np.array([w for _, w in train], float)
            nearest = allowed[np.argmin(np.abs(widths[:, None] - allowed[None, :]), axis=1)]
            errors.extend(widths - nearest)
            if index == 0:
                periods = np.diff([t for t, _ in train]).tolist()
        s = stats[board]
        result[board] = {
            "pulses_per_pin": min(counts),
            "pulse_error_us": {
                "mean": round(float(np.mean(errors)), 2),
                "max_abs": round(float(np.max(np.abs(errors))), 2),
            },
            "frame_period_us": {"min": min(periods), "max": max(periods)},
            "handlers_us": {
                VECTOR_NAMES.get(v, v): {
                    "count": h["count"],
                    "max": _us(h["max_cycles"]),
                    "mean": _us(h["mean_cycles"]),
                }
                for v, h in s["isr"].items()
            },
            "max_interrupts_off_us": _us(s["max_interrupts_off_cycles"]),
            "stack_high_water_bytes": RAM_END - s["min_sp"],
            "stack_headroom_bytes": s["min_sp"] - (RAM_START + ram[board]),
            "interrupt_cpu_pct": round(100.0 * s["isr_cycles"] / s["cycles"], 2),
        }
    return result


def main() -> int:
    """Run the sweep (or the load run) and print its statistics."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--step", type=int, default=5, help="servo degrees between samples")
    parser.add_argument("--load", type=int, metavar="FRAMES", help="timing under full load")
    parser.add_argument("--json", action="store_true", help="JSON on stdout")
    args = parser.parse_args()
    result = load(args.load) if args.load else sweep(args.step)
    print(json.dumps(result) if args.json else result)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
