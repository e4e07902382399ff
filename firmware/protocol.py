"""The host side of the board protocol (docs/firmware-protocol.md): frames and replies.

Pure functions, no I/O: :class:`hormodular.firmware.serial_robot.SerialRobot` writes what
these return. The firmware's C++ parser and these encoders are checked against the same
test vectors (``firmware/data/protocol-vectors.txt``).
"""

from __future__ import annotations

import binascii
import math
import struct
from collections.abc import Sequence
from dataclasses import dataclass

from cobs import cobs

from hormodular.firmware.errors import SerialLinkError

PROTOCOL_VERSION = 2
LEGACY_PROTOCOL_VERSION = 1
BAUD = 57600
BITS_PER_BYTE = 10  # 8N1: start + 8 data + stop
JOINTS_PER_BOARD = 8
MAX_BOARDS = 2
MAX_JOINTS = JOINTS_PER_BOARD * MAX_BOARDS
MAX_RELAY_BYTES = 16
KEEP_JOINT = 0xFF
FRAME_TIMEOUT_S = 0.050
BANNER_MARK = "Ok!"
PULSE_MIN_US = 300
PULSE_MAX_US = 2300
MAX_FREQUENCY_HZ = 10.0

SET_ALL = 0x50
SET_ONE = 0x51
RELAY = 0x52
IDENTIFY = 0x53
STATUS = 0x54
OSCILLATOR = 0x55
FREQUENCY = 0x56
AUTONOMOUS = 0x57
SAVE = 0x58
PHASE = 0x59
SELECT_PROTOCOL = 0x5A
LINK_TIMEOUT = 0x5B
TOGGLE_LED = 0x5F

DELIMITER = b"\x00"
#: Confirmation the board wants after the argument of commands that write EEPROM or
#: start motion (0x57, 0x58, 0x5A): line noise cannot produce it and a CRC together.
CONFIRM = b"HMOK"
#: Host-link timeout actions (0x5B).
LINK_ACTIONS = {"hold": 0, "centre": 1, "limp": 2}


def crc16(data: bytes) -> int:
    """CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF), as the firmware computes it."""
    return binascii.crc_hqx(data, 0xFFFF)


def frame(command: int, payload: bytes = b"") -> bytes:
    """One version-2 frame: ``00 COBS(command, length, payload, CRC-16 LE) 00``.

    The delimiter 0x00 cannot occur inside a COBS block, so a receiver finds the next
    frame after any corruption; the leading delimiter ends whatever came before.
    """
    if len(payload) > MAX_RELAY_BYTES:
        raise SerialLinkError(f"payload of {len(payload)} bytes; at most 16", field="payload")
    body = bytes([command, len(payload)]) + payload
    return DELIMITER + cobs.encode(body + struct.pack("<H", crc16(body))) + DELIMITER


def servo_degrees(angle_deg: float) -> int:
    """Map a controller angle in [-90, 90] (0 = straight) to servo degrees 0..180.

    Out-of-range angles are clamped; NaN maps to the centre (90).
    """
    if math.isnan(angle_deg):
        return 90
    return int(min(180, max(0, round(angle_deg + 90.0))))


def pulse_us(servo_deg: float) -> float:
    """Documented servo pulse for servo degrees 0..180 (thesis: 0.3 ms .. 2.3 ms)."""
    clamped = min(180.0, max(0.0, servo_deg))
    return PULSE_MIN_US + clamped * (PULSE_MAX_US - PULSE_MIN_US) / 180.0


def _check_value(value: int, *, field: str) -> int:
    if not 0 <= value <= 255:
        raise SerialLinkError(f"byte value {value} outside 0..255", field=field)
    return value


def set_all(*servo_deg: int) -> bytes:
    """0x50 frames for up to 16 joints (servo degrees); joints 8..15 go through a relay.

    Every 0x50 frame carries exactly 8 values: missing joints are 0xFF (keep).
    """
    if len(servo_deg) > MAX_JOINTS:
        raise SerialLinkError(f"{len(servo_deg)} joints; at most {MAX_JOINTS}", field="joints")
    values = [_check_value(int(v), field="joints") for v in servo_deg]
    master = values[:JOINTS_PER_BOARD]
    frames = frame(SET_ALL, bytes([*master, *[KEEP_JOINT] * (JOINTS_PER_BOARD - len(master))]))
    slave = values[JOINTS_PER_BOARD:]
    if slave:
        inner = bytes([SET_ALL, *slave, *[KEEP_JOINT] * (JOINTS_PER_BOARD - len(slave))])
        frames += relay(*inner)
    return frames


def set_one(index: int, servo_deg: int) -> bytes:
    """0x51 frame for one joint (0..15; 8..15 relayed to the slave board)."""
    if not 0 <= index < MAX_JOINTS:
        raise SerialLinkError(f"joint index {index} outside 0..{MAX_JOINTS - 1}", field="index")
    payload = bytes([index % JOINTS_PER_BOARD, _check_value(servo_deg, field="value")])
    if index < JOINTS_PER_BOARD:
        return frame(SET_ONE, payload)
    return relay(SET_ONE, *payload)


def relay(*message: int) -> bytes:
    """0x52 frame: send ``message`` (one command and its payload, 1..16 bytes) to the
    slave board over I2C, where it is executed as one command."""
    if not 1 <= len(message) <= MAX_RELAY_BYTES:
        raise SerialLinkError(
            f"relay of {len(message)} bytes; 1..{MAX_RELAY_BYTES} allowed", field="relay"
        )
    return frame(RELAY, bytes(_check_value(b, field="relay") for b in message))


def unframed(frames: bytes) -> bytes:
    """The command and payload of one frame (what a relay carries to the slave)."""
    decoded = cobs.decode(frames.strip(DELIMITER))
    return decoded[:1] + decoded[2:-2]


def identify() -> bytes:
    """0x53: ask for the ``ID ...`` line."""
    return frame(IDENTIFY)


def status() -> bytes:
    """0x54: ask for the ``ST ...`` counters line."""
    return frame(STATUS)


def toggle_led() -> bytes:
    """0x5F: toggle the user LED."""
    return frame(TOGGLE_LED)


def select_protocol(version: int) -> bytes:
    """0x5A: switch the board's serial link to protocol ``version`` (1) until reset."""
    if version != LEGACY_PROTOCOL_VERSION:
        raise SerialLinkError(f"protocol {version}: only 1 can be selected", field="version")
    return frame(SELECT_PROTOCOL, bytes([version]) + CONFIRM)


def link_timeout(timeout_s: float, action: str = "centre") -> bytes:
    """0x5B: after ``timeout_s`` without a valid host frame (host mode), apply ``action``
    (``hold``, ``centre`` = every joint to 90 servo degrees, ``limp`` = no pulses);
    0 switches the timeout off."""
    if action not in LINK_ACTIONS:
        raise SerialLinkError(
            f"link action {action!r}; one of {sorted(LINK_ACTIONS)}", field="action"
        )
    milliseconds = round(timeout_s * 1000.0)
    if not 0 <= milliseconds <= 0xFFFF:
        raise SerialLinkError(f"link timeout {timeout_s} s outside 0..65.535 s", field="timeout")
    return frame(LINK_TIMEOUT, struct.pack("<HB", milliseconds, LINK_ACTIONS[action]))


def _tenths(value_deg: float) -> int:
    return round(value_deg * 10.0)


def oscillator(index: int, amplitude_deg: float, offset_deg: float, phase_deg: float) -> bytes:
    """0x55: oscillator parameters of one joint of this board (index 0..7).

    A, O and PHI travel as little-endian int16 tenths of a degree; the board clamps
    A to 0..90 and O to -90..90 and wraps PHI into 0..360.
    """
    if not 0 <= index < JOINTS_PER_BOARD:
        raise SerialLinkError(f"oscillator index {index} outside 0..7", field="index")
    values = [_tenths(amplitude_deg), _tenths(offset_deg), _tenths(math.fmod(phase_deg, 360.0))]
    values = [max(-32768, min(32767, v)) for v in values]
    return frame(OSCILLATOR, bytes([index]) + struct.pack("<hhh", *values))


def frequency(hz: float) -> bytes:
    """0x56: oscillator frequency in Hz (sent as uint16 millihertz; the board caps 10 Hz)."""
    millihertz = round(min(MAX_FREQUENCY_HZ, max(0.0, hz)) * 1000.0)
    return frame(FREQUENCY, struct.pack("<H", millihertz))


def _mode(value: int | bool) -> int:
    mode = int(value)
    if mode not in (0, 1, 2):
        raise SerialLinkError(f"mode {value}; 0, 1 or 2", field="mode")
    return mode


def autonomous(start: int | bool) -> bytes:
    """0x57: start (1), start and keep the slave board in phase (2), or stop (0) the
    board's own oscillators; carries the confirmation."""
    return frame(AUTONOMOUS, bytes([_mode(start)]) + CONFIRM)


def save(autostart: int | bool) -> bytes:
    """0x58: store the oscillators in EEPROM; 1 = start them at every power-on (2: and
    keep the slave in phase), 0 = don't; carries the confirmation."""
    return frame(SAVE, bytes([_mode(autostart)]) + CONFIRM)


def wire_seconds(frames: bytes, *, baud: int = BAUD) -> float:
    """Time the frames occupy the serial line (8N1)."""
    return len(frames) * BITS_PER_BYTE / baud


def banner_reset(line: str) -> str | None:
    """The reset cause of a banner line (``Ok! ... reset=watchdog``), else None."""
    if BANNER_MARK not in line:
        return None
    for part in line.split():
        if part.startswith("reset="):
            return part.removeprefix("reset=")
    return "unknown"


@dataclass(frozen=True)
class Identity:
    """What the board says about itself in its ``ID`` line."""

    firmware: str
    version: str
    protocol: int
    role: str
    joints: int
    reset: str = "unknown"


def parse_identity(line: str) -> Identity:
    """Parse ``ID hormodular-firmware 2.0 protocol=2 role=master joints=8 reset=power``."""
    parts = line.strip().split()
    if len(parts) < 3 or parts[0] != "ID":
        raise SerialLinkError(f"not an identify reply: {line!r}", field="ID")
    fields = dict(part.split("=", 1) for part in parts[3:] if "=" in part)
    try:
        return Identity(
            firmware=parts[1],
            version=parts[2],
            protocol=int(fields["protocol"]),
            role=fields["role"],
            joints=int(fields["joints"]),
            reset=fields.get("reset", "unknown"),
        )
    except (KeyError, ValueError) as error:
        raise SerialLinkError(f"incomplete identify reply: {line!r}", field="ID") from error


def parse_status(line: str) -> dict[str, int | str]:
    """Parse ``ST frames=.. garbage=.. ... led=0 mode=host`` into a dict (ints where numeric)."""
    parts = line.strip().split()
    if not parts or parts[0] != "ST":
        raise SerialLinkError(f"not a status reply: {line!r}", field="ST")
    result: dict[str, int | str] = {}
    for part in parts[1:]:
        key, _, value = part.partition("=")
        result[key] = int(value) if value.isdigit() else value
    return result


def encode(method: str, args: Sequence[str]) -> bytes:
    """Call an encoder by the name the test vectors use (``host METHOD ARGS``)."""
    if method in {"set_all"}:
        return set_all(*(int(a) for a in args))
    if method == "set_one":
        return set_one(int(args[0]), int(args[1]))
    if method == "relay":
        return relay(*(int(a, 16) for a in args))
    if method == "select_protocol":
        return select_protocol(int(args[0]))
    if method == "link_timeout":
        return link_timeout(float(args[0]), args[1])
    if method == "oscillator":
        return oscillator(int(args[0]), float(args[1]), float(args[2]), float(args[3]))
    if method == "frequency":
        return frequency(float(args[0]))
    if method in {"autonomous", "save"}:
        return {"autonomous": autonomous, "save": save}[method](int(args[0]))
    if method in {"identify", "status", "toggle_led"}:
        return {"identify": identify, "status": status, "toggle_led": toggle_led}[method]()
    raise SerialLinkError(f"unknown encoder {method!r}", field="host")
