"""Run the board firmware in simavr: the C harness (``firmware/harness``) and its output.

The harness bridges the emulated UART0 to a pseudo-terminal and writes every servo pulse
it measures as a JSON line ``{"t_us", "pin", "pulse_us"}`` (LED and I2C lines too, see
``board_harness.c``). :class:`EmulatedBoard` starts it and hands back the pty path, which
:class:`~hormodular.firmware.serial_robot.SerialRobot` opens like any serial device.
"""

from __future__ import annotations

import hashlib
import json
import os
import select
import subprocess
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hormodular.firmware.errors import FirmwareError, ToolchainError
from hormodular.firmware.toolchain import build_all, require_tool, run_tool

HARNESS_SOURCE = "board_harness.c"
SERVO_PINS = ("8", "9", "10", "11", "A0", "A1", "A2", "A3")
LED_PIN = "13"


def harness_source() -> Path:
    """``firmware/harness/board_harness.c`` as installed."""
    from importlib import resources

    return Path(str(resources.files("hormodular.firmware") / "harness" / HARNESS_SOURCE))


def cache_dir() -> Path:
    """Per-user cache for the harness binary and default firmware images."""
    from platformdirs import user_cache_dir

    return Path(user_cache_dir("hormodular")) / "firmware"


def _pkg_config(*args: str) -> list[str]:
    try:
        done = subprocess.run(
            ["pkg-config", *args, "simavr"], capture_output=True, text=True, check=False
        )
    except FileNotFoundError:
        done = None
    if done is None or done.returncode != 0:
        # Debian's libsimavr-dev layout, should pkg-config be missing.
        return ["-I/usr/include/simavr"] if "--cflags" in args else ["-lsimavr"]
    return done.stdout.split()


def build_harness(out_dir: Path | None = None) -> Path:
    """Compile the harness against libsimavr (cached by the source's hash)."""
    source = harness_source()
    digest = hashlib.sha256(source.read_bytes()).hexdigest()[:12]
    out_dir = Path(out_dir) if out_dir is not None else cache_dir()
    exe = out_dir / f"board_harness-{digest}"
    if exe.is_file():
        return exe
    out_dir.mkdir(parents=True, exist_ok=True)
    compiler = require_tool("gcc")
    tmp = exe.with_name(f".{exe.name}.{os.getpid()}")
    try:
        run_tool(
            [
                compiler,
                "-O2",
                "-std=gnu11",
                "-Wall",
                "-Wextra",
                "-Werror",
                *_pkg_config("--cflags"),
                source,
                "-o",
                tmp,
                *_pkg_config("--libs"),
                "-lelf",
                "-lutil",
            ]
        )
    except ToolchainError as error:
        raise ToolchainError(
            f"cannot build the simavr harness (install libsimavr-dev): {error.problem}",
            source=str(source),
        ) from error
    os.replace(tmp, exe)
    return exe


def default_images() -> tuple[Path, Path]:
    """Build (into the cache) and return the master and slave ELF files."""
    images = build_all(cache_dir() / "images")
    return images[0].elf, images[1].elf


@dataclass
class EmulatedBoard:
    """A running harness: the pty of the (master) board and the pulse file.

    Use as a context manager, or call :meth:`stop`. ``slave_port`` is set when two
    boards run joined over I2C.
    """

    process: subprocess.Popen[str]
    port: str
    pulses: Path
    slave_port: str | None = None

    def stop(self) -> int:
        """Terminate the harness; returns its exit status."""
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        return self.process.returncode

    @property
    def running(self) -> bool:
        """True while the emulated board runs."""
        return self.process.poll() is None

    def __enter__(self) -> EmulatedBoard:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()

    def events(self) -> list[dict[str, Any]]:
        """Every line the harness wrote so far (pulses, LED, I2C)."""
        return read_events(self.pulses)

    def pulses_since(self, t_us: int, pin: str | None = None) -> list[dict[str, Any]]:
        """Pulse lines starting at or after ``t_us`` (emulated time), optionally one pin."""
        return [
            e
            for e in self.events()
            if "pulse_us" in e and int(e["t_us"]) >= t_us and (pin is None or e["pin"] == pin)
        ]

    def now_us(self) -> int:
        """Latest emulated time seen in the event file (0 before the first event)."""
        events = self.events()
        return max((int(e["t_us"]) for e in events), default=0)


def harness_command(
    *,
    elf: Path,
    pulses: Path,
    slave_elf: Path | None = None,
    i2c_device: bool = True,
    realtime: bool = True,
    text: bool = False,
    eeprom: Path | None = None,
    slave_eeprom: Path | None = None,
    harness: Path | None = None,
    stats: Path | None = None,
    i2c_stretch_us: int = 0,
    i2c_hang_after: int | None = None,
    hang_at_us: int | None = None,
    framing_error_every: int = 0,
) -> list[str]:
    """The command line that runs the harness (``stats``: the instrumented run's JSON)."""
    command = [str(harness or build_harness()), "--elf", str(elf), "--pulses", str(pulses)]
    if slave_elf is not None:
        command += ["--slave-elf", str(slave_elf)]
    if not i2c_device:
        command.append("--no-i2c-device")
    if not realtime:
        command.append("--fast")
    if text:
        command.append("--text")
    if eeprom is not None:
        command += ["--eeprom", str(eeprom)]
    if slave_eeprom is not None:
        command += ["--slave-eeprom", str(slave_eeprom)]
    if stats is not None:
        command += ["--stats", str(stats)]
    faults = {
        "--i2c-stretch-us": i2c_stretch_us or None,
        "--i2c-hang-after": i2c_hang_after,
        "--hang-at-us": hang_at_us,
        "--framing-error-every": framing_error_every or None,
    }
    for option, value in faults.items():
        if value is not None:
            command += [option, str(value)]
    return command


def start_board(
    elf: Path,
    *,
    pulses: Path | None = None,
    slave_elf: Path | None = None,
    i2c_device: bool = True,
    realtime: bool = True,
    ready_timeout_s: float = 10.0,
    eeprom: Path | None = None,
    slave_eeprom: Path | None = None,
    harness: Path | None = None,
    stats: Path | None = None,
    i2c_stretch_us: int = 0,
    i2c_hang_after: int | None = None,
    hang_at_us: int | None = None,
    framing_error_every: int = 0,
) -> EmulatedBoard:
    """Start the harness on ``elf`` and wait for its ready line.

    ``i2c_stretch_us`` / ``i2c_hang_after``: the recording I2C device stretches every
    byte, or holds SCL from its N-th transaction on until the master's bus recovery.
    ``hang_at_us``: the main loop hangs at that emulated time (the watchdog's test).
    ``framing_error_every``: every N-th byte to the master has a framing error.
    ``stats``: instrumented run (interrupt handler lengths, interrupts-off spans,
    lowest stack pointer), written as JSON to that file when the board stops.

    Raises:
        FirmwareError: the harness exits or stays silent for ``ready_timeout_s``.
    """
    if pulses is None:
        fd, name = tempfile.mkstemp(prefix="hormodular-pulses-", suffix=".jsonl")
        os.close(fd)
        pulses = Path(name)
    command = harness_command(
        elf=Path(elf),
        pulses=pulses,
        slave_elf=slave_elf,
        i2c_device=i2c_device,
        realtime=realtime,
        eeprom=eeprom,
        slave_eeprom=slave_eeprom,
        harness=harness,
        stats=stats,
        i2c_stretch_us=i2c_stretch_us,
        i2c_hang_after=i2c_hang_after,
        hang_at_us=hang_at_us,
        framing_error_every=framing_error_every,
    )
    process = subprocess.Popen(command, stdout=subprocess.PIPE, text=True)
    assert process.stdout is not None
    ready, _, _ = select.select([process.stdout], [], [], ready_timeout_s)
    line = process.stdout.readline() if ready else ""
    if not line:
        process.kill()
        process.wait()
        raise FirmwareError(
            f"the simavr harness did not start within {ready_timeout_s} s", source=str(elf)
        )
    info = json.loads(line)
    return EmulatedBoard(
        process=process,
        port=info["port"],
        pulses=Path(info["pulses"]),
        slave_port=info.get("slave_port"),
    )


def read_events(path: Path) -> list[dict[str, Any]]:
    """Parse the harness' JSON lines; a line still being written is skipped."""
    events = []
    try:
        text = Path(path).read_text()
    except FileNotFoundError:
        return []
    for line in text.splitlines():
        try:
            events.append(json.loads(line))
        except json.JSONDecodeError:
            continue
    return events


def pulse_trains(events: Sequence[dict[str, Any]]) -> dict[str, list[tuple[int, int]]]:
    """Pin -> ``[(t_us, pulse_us), ...]`` in time order."""
    trains: dict[str, list[tuple[int, int]]] = {}
    for event in events:
        if "pulse_us" in event:
            trains.setdefault(str(event["pin"]), []).append(
                (int(event["t_us"]), int(event["pulse_us"]))
            )
    return trains


def wait_for(
    predicate: Callable[[], bool], *, timeout_s: float = 5.0, interval_s: float = 0.05
) -> None:
    """Poll ``predicate()`` until true or the timeout passes (used by tests)."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(interval_s)
    raise FirmwareError(f"condition not met within {timeout_s} s", field="emulator")
