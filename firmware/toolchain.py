"""Compile the board firmware with Debian's gcc-avr, avr-libc and arduino-core-avr.

The Arduino IDE is not needed: the core's few sources are compiled once into an object
cache and linked with the firmware's own sources (``firmware/src``). Debian's core needs
``-DDECIMAL_DIG=17`` and ships no Servo library, which is why the firmware drives its
servos from Timer1 itself (``servo_timer.cpp``).
"""

from __future__ import annotations

import hashlib
import logging
import os
import re
import shutil
import subprocess
from collections.abc import Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from hormodular.fileio import write_json_atomic
from hormodular.firmware.errors import FirmwareSizeError, ToolchainError

log = logging.getLogger("hormodular.firmware")

MCU = "atmega328p"
F_CPU_HZ = 16_000_000
FLASH_BYTES = 32768  # ATmega328P
RAM_BYTES = 2048
MAX_FLASH_PCT = 90.0
MAX_RAM_PCT = 75.0
ROLES = ("master", "slave")

#: Debian's arduino-core-avr; override with HORMODULAR_ARDUINO_DIR.
DEFAULT_ARDUINO_DIR = Path("/usr/share/arduino/hardware/arduino/avr")

_COMMON_FLAGS = (
    "-Os",
    "-g",
    f"-mmcu={MCU}",
    f"-DF_CPU={F_CPU_HZ}L",
    "-DARDUINO=10813",
    "-DARDUINO_AVR_UNO",
    "-DARDUINO_ARCH_AVR",
    "-DDECIMAL_DIG=17",
    "-ffunction-sections",
    "-fdata-sections",
)
_CXX_FLAGS = ("-std=gnu++11", "-fno-exceptions", "-fno-threadsafe-statics", "-fno-rtti")
_C_FLAGS = ("-std=gnu11",)
_OWN_WARNINGS = ("-Wall", "-Wextra", "-Werror")
FIRMWARE_SOURCES = (
    "protocol.cpp",
    "servo_timer.cpp",
    "uart.cpp",
    "twi.cpp",
    "board_firmware.cpp",
)
#: Core sources the firmware replaces with its own drivers (their interrupt handlers
#: would clash with uart.cpp and twi.cpp).
_REPLACED_CORE = ("HardwareSerial",)
VECTOR_TEST_SOURCES = ("protocol.cpp", "vector_runner.cpp", "vector_test_avr.cpp")


@dataclass(frozen=True)
class FirmwareSize:
    """Flash (text + data) and RAM (data + bss) use of an image."""

    flash_bytes: int
    ram_bytes: int

    @property
    def flash_pct(self) -> float:
        """Flash use in percent of the chip's 32 KiB."""
        return round(100.0 * self.flash_bytes / FLASH_BYTES, 2)

    @property
    def ram_pct(self) -> float:
        """Static RAM use in percent of the chip's 2 KiB (the stack comes on top)."""
        return round(100.0 * self.ram_bytes / RAM_BYTES, 2)

    def to_json(self) -> dict[str, float | int]:
        """The ``size.json`` object."""
        return {
            "flash_bytes": self.flash_bytes,
            "flash_pct": self.flash_pct,
            "ram_bytes": self.ram_bytes,
            "ram_pct": self.ram_pct,
        }


@dataclass(frozen=True)
class FirmwareImage:
    """One built board image."""

    role: str
    elf: Path
    hex: Path
    size_json: Path
    size: FirmwareSize


def source_dir() -> Path:
    """``firmware/src`` as installed (package data)."""
    return Path(str(resources.files("hormodular.firmware") / "src"))


def data_dir() -> Path:
    """``firmware/data`` as installed (package data)."""
    return Path(str(resources.files("hormodular.firmware") / "data"))


def arduino_dir() -> Path:
    """The Arduino AVR core folder (``cores/arduino``, ``variants``, ``libraries``)."""
    return Path(os.environ.get("HORMODULAR_ARDUINO_DIR", DEFAULT_ARDUINO_DIR))


def require_tool(name: str) -> str:
    """Absolute path of a toolchain program, or a ToolchainError naming the package."""
    found = shutil.which(name)
    if found is None:
        raise ToolchainError(
            f"{name} not found; install gcc-avr, avr-libc and arduino-core-avr "
            "(scripts/install-system-deps.sh)",
            source=name,
        )
    return found


def run_tool(command: Sequence[str | os.PathLike[str]]) -> str:
    """Run one compiler/linker step; a failure becomes a ToolchainError with its output."""
    args = [str(part) for part in command]
    log.debug("%s", " ".join(args))
    done = subprocess.run(args, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        message = (done.stderr or done.stdout).strip().splitlines()
        tail = "\n".join(message[-15:])
        raise ToolchainError(f"failed:\n{tail}", source=Path(args[0]).name)
    return done.stdout


def _include_flags() -> list[str]:
    core = arduino_dir()
    return [
        f"-I{core / 'cores' / 'arduino'}",
        f"-I{core / 'variants' / 'standard'}",
    ]


def _compile(source: Path, obj: Path, extra: Sequence[str] = ()) -> Path:
    flags: tuple[str, ...]
    if source.suffix == ".c":
        compiler, flags = require_tool("avr-gcc"), _C_FLAGS
    elif source.suffix == ".S":
        compiler, flags = require_tool("avr-gcc"), ("-x", "assembler-with-cpp")
    else:
        compiler, flags = require_tool("avr-g++"), _CXX_FLAGS
    obj.parent.mkdir(parents=True, exist_ok=True)
    run_tool([compiler, "-c", *_COMMON_FLAGS, *flags, *extra, source, "-o", obj])
    return obj


def core_objects(obj_dir: Path) -> list[Path]:
    """Compile (once; cached by flags) the Arduino core without its serial driver."""
    core = arduino_dir()
    if not (core / "cores" / "arduino" / "Arduino.h").is_file():
        raise ToolchainError(
            "Arduino AVR core not found; install arduino-core-avr", source=str(core)
        )
    sources = sorted((core / "cores" / "arduino").glob("*.c"))
    sources += sorted((core / "cores" / "arduino").glob("*.cpp"))
    sources += sorted((core / "cores" / "arduino").glob("*.S"))
    sources = [s for s in sources if not s.name.startswith(_REPLACED_CORE)]
    key = hashlib.sha256(" ".join((*_COMMON_FLAGS, str(core))).encode()).hexdigest()[:12]
    cache = obj_dir / f"core-{key}"
    objects = []
    for source in sources:
        obj = cache / f"{source.name}.o"
        if not obj.is_file() or obj.stat().st_mtime < source.stat().st_mtime:
            # -w: the core is not ours to fix; our own sources build with -Werror.
            _compile(source, obj, ["-w", *_include_flags()])
        objects.append(obj)
    return objects


def parse_size(elf: Path) -> FirmwareSize:
    """Flash and RAM bytes of an ELF from ``avr-size -A``."""
    output = run_tool([require_tool("avr-size"), "-A", elf])
    sections: dict[str, int] = {}
    for line in output.splitlines():
        match = re.match(r"^(\.\w+)\s+(\d+)\s+\d+", line.strip())
        if match:
            sections[match.group(1)] = int(match.group(2))
    flash = sections.get(".text", 0) + sections.get(".data", 0)
    ram = sections.get(".data", 0) + sections.get(".bss", 0) + sections.get(".noinit", 0)
    return FirmwareSize(flash_bytes=flash, ram_bytes=ram)


def check_size(size: FirmwareSize, *, source: str) -> None:
    """Raise FirmwareSizeError when flash > 90 % or RAM > 75 % of the chip."""
    if 100.0 * size.flash_bytes / FLASH_BYTES > MAX_FLASH_PCT:
        raise FirmwareSizeError(
            f"flash {size.flash_bytes} bytes is {size.flash_pct} % of the chip "
            f"(limit {MAX_FLASH_PCT} %)",
            source=source,
            field="flash",
        )
    if 100.0 * size.ram_bytes / RAM_BYTES > MAX_RAM_PCT:
        raise FirmwareSizeError(
            f"RAM {size.ram_bytes} bytes is {size.ram_pct} % of the chip (limit {MAX_RAM_PCT} %)",
            source=source,
            field="ram",
        )


def link(objects: Sequence[Path], elf: Path) -> Path:
    """Link objects into an ELF (garbage-collected sections, libm)."""
    elf.parent.mkdir(parents=True, exist_ok=True)
    run_tool(
        [
            require_tool("avr-gcc"),
            "-Os",
            f"-mmcu={MCU}",
            "-Wl,--gc-sections",
            "-o",
            elf,
            *objects,
            "-lm",
        ]
    )
    return elf


def to_hex(elf: Path, hex_path: Path) -> Path:
    """Intel HEX of the flash image (without EEPROM)."""
    run_tool([require_tool("avr-objcopy"), "-O", "ihex", "-R", ".eeprom", elf, hex_path])
    return hex_path


def build_image(out_dir: Path, *, role: str = "master") -> FirmwareImage:
    """Build one board image into ``out_dir`` (``ROLE.elf``, ``ROLE.hex``, size json).

    The master's size file is ``size.json``, the slave's ``size-slave.json``. Images
    newer than every file in ``firmware/src`` are reused as they are.
    Raises ToolchainError on a compile failure and FirmwareSizeError when too big.
    """
    if role not in ROLES:
        raise ToolchainError(f"unknown board role {role!r} (master, slave)", field="role")
    out_dir = Path(out_dir)
    src = source_dir()
    obj_dir = out_dir / "obj"
    elf = out_dir / f"{role}.elf"
    hex_path = out_dir / f"{role}.hex"
    size_json = out_dir / ("size.json" if role == "master" else f"size-{role}.json")
    newest_source = max(p.stat().st_mtime for p in src.iterdir() if p.is_file())
    if all(p.is_file() and p.stat().st_mtime >= newest_source for p in (elf, hex_path, size_json)):
        size = parse_size(elf)  # up to date: nothing to compile
        check_size(size, source=str(elf))
        return FirmwareImage(role=role, elf=elf, hex=hex_path, size_json=size_json, size=size)
    defines = ["-DHM_SLAVE_BOARD"] if role == "slave" else []
    objects = core_objects(obj_dir)
    for name in FIRMWARE_SOURCES:
        objects.append(
            _compile(
                src / name,
                obj_dir / role / f"{name}.o",
                [*_OWN_WARNINGS, *defines, *_include_flags()],
            )
        )
    link(objects, elf)
    to_hex(elf, hex_path)
    size = parse_size(elf)
    write_json_atomic(size_json, size.to_json())
    check_size(size, source=str(elf))
    return FirmwareImage(role=role, elf=elf, hex=hex_path, size_json=size_json, size=size)


def build_all(out_dir: Path) -> list[FirmwareImage]:
    """Build the master and the slave image into ``out_dir``."""
    return [build_image(out_dir, role=role) for role in ROLES]
