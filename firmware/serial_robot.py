"""``SerialRobot``: the controller's :class:`RobotInterface` for a board on a serial link.

Any pyserial URL works: a device (``/dev/ttyUSB0``), the emulator's pty, ``loop://``,
``socket://host:port``. The thesis' ``SerialModularRobotInterface``, with the original's
defects fixed (see docs/firmware-protocol.md).
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from hormodular.controller import RobotInterface, check_joint_targets
from hormodular.firmware import protocol
from hormodular.firmware.errors import BoardResetError, SerialLinkError

log = logging.getLogger("hormodular.firmware")

#: Servos refresh at 50 Hz: updates faster than that cannot move them any sooner.
DEFAULT_MAX_RATE_HZ = 50.0
_RATE_TOLERANCE = 0.5
_SEND_SLACK_S = 0.003
_MAX_CATCH_UP_S = 0.1


@dataclass(frozen=True)
class OscillatorParameters:
    """One joint's autonomous-mode oscillator: ``A·sin(2π f t + Φ) + O`` in degrees."""

    amplitude_deg: float
    offset_deg: float
    phase_deg: float


class SerialRobot(RobotInterface):
    """A robot whose board runs the hormodular firmware, driven over a serial link.

    Joint angles are degrees in [-90, 90] (0 = straight), mapped to servo degrees
    0..180 by +90 and clamped; joints 8..15 go to the slave board through the I2C relay.
    There is no position feedback: :meth:`joint_angles` returns the last angles sent
    (rounded to whole servo degrees) and :meth:`travelled_distance` is None.

    Updates are rate limited to what the link carries at ``baud`` (8N1) and to
    ``max_rate_hz``: a :meth:`set_joint_angles` arriving while the link is busy replaces
    the pending update, which goes out as soon as the link is free (during
    :meth:`advance`), so the board never lags behind the controller.

    Args:
        joint_count: joints of the robot (1..16).
        port: pyserial URL or device path.
        baud: line speed; the firmware uses 57600.
        handshake_timeout_s: how long :meth:`start` waits for the banner or an ID reply.
        max_rate_hz: upper bound on joint updates per second.
        serial_factory: opens the port (default ``serial.serial_for_url``); for tests.

    Not thread-safe. The object owns the serial port between :meth:`start` and
    :meth:`stop`.
    """

    def __init__(
        self,
        joint_count: int,
        port: str,
        *,
        baud: int = protocol.BAUD,
        handshake_timeout_s: float = 5.0,
        max_rate_hz: float = DEFAULT_MAX_RATE_HZ,
        serial_factory: Callable[..., Any] | None = None,
    ):
        if not 1 <= joint_count <= protocol.MAX_JOINTS:
            raise SerialLinkError(
                f"{joint_count} joints; one board drives 8, two boards 16", field="joint_count"
            )
        if max_rate_hz <= 0:
            raise SerialLinkError("max_rate_hz must be positive", field="max_rate_hz")
        self.joint_count = joint_count
        self.port = port
        self.baud = baud
        self.handshake_timeout_s = handshake_timeout_s
        self.max_rate_hz = max_rate_hz
        self._factory = serial_factory
        self._serial: Any = None
        self._angles = [0.0] * joint_count
        self._pending: bytes | None = None
        self._link_free_at = 0.0
        self._start = 0.0
        self._deadline = 0.0
        self.identity: protocol.Identity | None = None
        self.banner: str | None = None
        self.frames_sent = 0
        self.updates_dropped = 0
        self.resets: list[str] = []
        self._rx = bytearray()

    # -- life cycle -------------------------------------------------------------------

    def start(self) -> None:
        """Open the port and handshake (banner or identify reply).

        Raises:
            SerialLinkError: the port cannot be opened, or no board answered within
                ``handshake_timeout_s``.
        """
        if self._serial is not None:
            return
        factory = self._factory
        if factory is None:
            import serial

            factory = serial.serial_for_url
        try:
            self._serial = factory(self.port, baudrate=self.baud, timeout=0.05)
        except Exception as error:  # pyserial raises SerialException/OSError/ValueError
            raise SerialLinkError(f"cannot open: {error}", source=self.port) from error
        try:
            self._handshake()
        except BaseException:
            self._close()
            raise
        self._start = time.monotonic()
        self._deadline = self._start
        self._link_free_at = self._start

    def stop(self) -> None:
        """Send any pending update and close the port (an autonomous gait keeps running)."""
        if self._serial is None:
            return
        try:
            self._flush_pending(wait=True)
            self._serial.flush()
        finally:
            self._close()

    def reset(self) -> None:
        """Joints to 0 (servo 90) and the clock to 0."""
        self._require_open()
        self._pending = None
        self.set_joint_angles([0.0] * self.joint_count)
        self._flush_pending(wait=True)
        self._start = time.monotonic()
        self._deadline = self._start

    def __enter__(self) -> SerialRobot:
        self.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()

    # -- RobotInterface ---------------------------------------------------------------

    def set_joint_angles(self, angles_deg: Sequence[float]) -> None:
        """Send joint targets (clamped to [-90, 90]); rate limited, see the class doc."""
        self._require_open()
        clamped = check_joint_targets(angles_deg, self.joint_count)
        servo = [protocol.servo_degrees(a) for a in clamped]
        self._angles = [s - 90.0 for s in servo]
        if self._pending is not None:
            self.updates_dropped += 1
        self._pending = protocol.set_all(*servo)
        self._flush_pending(wait=False)

    def joint_angles(self) -> list[float]:
        """The last commanded angles, degrees (no feedback on this hardware)."""
        return list(self._angles)

    def advance(self, seconds: float) -> None:
        """Sleep until ``seconds`` after the previous deadline, sending pending updates."""
        self._require_open()
        if seconds < 0:
            raise SerialLinkError(f"cannot advance by {seconds} s", field="seconds")
        self._poll_input()
        self._deadline += seconds
        now = time.monotonic()
        if self._deadline < now - _MAX_CATCH_UP_S:
            self._deadline = now  # far behind (a stall): do not rush to catch up
        while True:
            now = time.monotonic()
            if self._pending is not None and now >= self._link_free_at:
                self._flush_pending(wait=False)
            if now >= self._deadline:
                if self._pending is not None and self._link_free_at - now <= _SEND_SLACK_S:
                    self._flush_pending(wait=True)  # free within the slack: send it now
                return
            wake = self._deadline
            if self._pending is not None:
                wake = min(wake, self._link_free_at)
            time.sleep(max(0.0, wake - now))

    def time(self) -> float:
        """Seconds since :meth:`start` or :meth:`reset` (wall clock)."""
        return time.monotonic() - self._start if self._serial is not None else 0.0

    def travelled_distance(self) -> float | None:
        """Unknown on hardware: None."""
        return None

    # -- board commands ---------------------------------------------------------------

    def set_joint(self, index: int, angle_deg: float) -> None:
        """Set one joint (0x51; relayed for joints 8..15), clamped to [-90, 90]."""
        if not 0 <= index < self.joint_count:
            raise SerialLinkError(f"joint {index} outside 0..{self.joint_count - 1}", field="index")
        targets = list(self._angles)
        targets[index] = angle_deg
        servo = protocol.servo_degrees(check_joint_targets(targets, self.joint_count)[index])
        self._flush_pending(wait=True)
        self._write(protocol.set_one(index, servo))
        self._angles[index] = servo - 90.0

    def toggle_led(self) -> None:
        """Toggle the board's user LED (pin 13)."""
        self._write(protocol.toggle_led())

    def identify(self, *, timeout_s: float = 1.0) -> protocol.Identity:
        """Ask the master board who it is."""
        line = self._query(protocol.identify(), "ID ", timeout_s=timeout_s)
        return protocol.parse_identity(line)

    def status(self, *, timeout_s: float = 1.0) -> dict[str, int | str]:
        """The master board's counters (frames, garbage, clamped, timeouts, errors...)."""
        return protocol.parse_status(self._query(protocol.status(), "ST ", timeout_s=timeout_s))

    def upload_autonomous(
        self,
        oscillators: Sequence[OscillatorParameters],
        frequency_hz: float,
        *,
        save: bool = False,
    ) -> None:
        """Upload one oscillator per joint and start the board's own gait.

        Joints 8..15 are relayed to the slave board (which cannot answer over I2C: the
        master's ``relay_failed`` counter is checked instead, before and after the
        start). With ``save`` each board stores its oscillators in EEPROM and starts
        them at every power-on. On two boards the master sends the slave its phase
        every second, so the boards do not drift apart.

        Raises:
            SerialLinkError: wrong count, the master refused a command, or a relay to
                the slave board failed (counted in ``relay_failed``); then neither board
                is started.
        """
        if len(oscillators) != self.joint_count:
            raise SerialLinkError(
                f"{len(oscillators)} oscillators for {self.joint_count} joints",
                field="oscillators",
            )
        self._flush_pending(wait=True)
        self._pending = None
        per = protocol.JOINTS_PER_BOARD
        has_slave = self.joint_count > per
        failed_before = int(self.status()["relay_failed"]) if has_slave else 0
        for index, o in enumerate(oscillators):
            frame = protocol.oscillator(index % per, o.amplitude_deg, o.offset_deg, o.phase_deg)
            if index < per:
                self._expect_ok(frame, f"oscillator {index}")
            else:
                self._relay(frame)
        if has_slave:
            self._relay(protocol.frequency(frequency_hz))
        self._expect_ok(protocol.frequency(frequency_hz), "frequency")
        # Mode 2: the master keeps the slave in phase (a phase message every second).
        mode = 2 if has_slave else 1
        if save:
            if has_slave:
                self._relay(protocol.save(1))
            self._expect_ok(protocol.save(mode), "save")
        if has_slave:
            # Every relay so far must have reached the slave before anything starts.
            self._check_relays(failed_before, "the slave's oscillators")
            # Start the slave first: both boards then start within one frame time (~1 ms).
            self._relay(protocol.autonomous(1))
        self._expect_ok(protocol.autonomous(mode), "autonomous")
        if has_slave:
            self._check_relays(failed_before, "the slave's start")

    def set_link_timeout(self, timeout_s: float, action: str = "centre") -> None:
        """After ``timeout_s`` without a frame from the host (in host mode) the board
        applies ``action``: ``hold``, ``centre`` (every joint to 0, servo 90) or ``limp``
        (no pulses). 0 switches it off (the power-on default)."""
        self._expect_ok(protocol.link_timeout(timeout_s, action), "link timeout")

    def stop_autonomous(self) -> None:
        """Stop the board's own gait (joints stay where they are)."""
        if self.joint_count > protocol.JOINTS_PER_BOARD:
            self._relay(protocol.autonomous(False))
        self._expect_ok(protocol.autonomous(False), "autonomous")

    # -- internals --------------------------------------------------------------------

    def _require_open(self) -> None:
        if self._serial is None:
            raise SerialLinkError("not connected: call start() first", source=self.port)

    def _close(self) -> None:
        try:
            self._serial.close()
        finally:
            self._serial = None

    def _handshake(self) -> None:
        """Wait for the banner (a board that just reset) or an ID reply (one that runs)."""
        deadline = time.monotonic() + self.handshake_timeout_s
        next_query = time.monotonic() + 0.3
        while time.monotonic() < deadline:
            line = self._read_line()
            if line is None:
                if time.monotonic() >= next_query:
                    # More than the frame timeout after any earlier byte: a fresh frame.
                    self._serial.write(protocol.identify())
                    next_query = time.monotonic() + 0.5
                continue
            if protocol.BANNER_MARK in line and self.banner is None:
                self.banner = line
                self._serial.write(protocol.identify())
                next_query = time.monotonic() + 0.5
            elif line.startswith("ID "):
                self.identity = protocol.parse_identity(line)
                if self.identity.protocol != protocol.PROTOCOL_VERSION:
                    raise SerialLinkError(
                        f"the board speaks protocol {self.identity.protocol}, this host "
                        f"{protocol.PROTOCOL_VERSION}: flash the current firmware",
                        source=self.port,
                    )
                if self.identity.role != "master":
                    raise SerialLinkError(
                        f"the board on this port is a {self.identity.role} board; connect "
                        "the master",
                        source=self.port,
                    )
                log.info("%s: %s", self.port, line)
                return
        if self.banner is not None:
            raise SerialLinkError(
                f"the board sent {self.banner!r} but does not answer identify (0x53): it "
                "runs other firmware; flash the hormodular firmware",
                source=self.port,
            )
        raise SerialLinkError(
            f"no answer from the board within {self.handshake_timeout_s:g} s (neither the "
            f"'{protocol.BANNER_MARK}' banner nor an ID reply): is the hormodular firmware "
            f"flashed and the line at {self.baud} baud?",
            source=self.port,
        )

    def _read_line(self) -> str | None:
        """One complete reply line, or None after the port's read timeout.

        Partial lines stay buffered: a line still arriving is never parsed half.
        """
        while b"\n" not in self._rx:
            chunk = self._serial.readline()  # up to a newline or the read timeout
            if not chunk:
                return None
            self._rx += chunk
        raw, _, rest = bytes(self._rx).partition(b"\n")
        self._rx = bytearray(rest)
        text = raw.decode("ascii", errors="replace").strip()
        return text or None

    def _write(self, frame: bytes) -> None:
        self._require_open()
        now = time.monotonic()
        if now < self._link_free_at:
            time.sleep(self._link_free_at - now)
            now = self._link_free_at
        self._serial.write(frame)
        self.frames_sent += 1
        self._link_free_at = now + protocol.wire_seconds(frame, baud=self.baud)

    def _flush_pending(self, *, wait: bool) -> None:
        if self._pending is None:
            return
        now = time.monotonic()
        if now < self._link_free_at and not wait:
            return
        frame, self._pending = self._pending, None
        self._write(frame)
        # Joint updates also respect max_rate_hz (with some tolerance, so a caller
        # stepping at exactly that rate is not thinned out by timer jitter); queries
        # (_write alone) only respect the wire time.
        spacing = _RATE_TOLERANCE / self.max_rate_hz
        self._link_free_at = max(self._link_free_at, now + spacing)

    def _relay(self, frame: bytes) -> None:
        """Send the command of ``frame`` to the slave board through the master."""
        self._write(protocol.relay(*protocol.unframed(frame)))

    def _check_relays(self, failed_before: int, what: str) -> None:
        failed = int(self.status()["relay_failed"]) - failed_before
        if failed > 0:
            raise SerialLinkError(
                f"{failed} relay(s) to the slave board failed while sending {what}: is the "
                "slave connected and powered (I2C address 2)?",
                source=self.port,
            )

    def _check_banner(self, line: str) -> None:
        """A banner after the handshake means the board reset: raise, naming the cause."""
        cause = protocol.banner_reset(line)
        if cause is None:
            return
        self.resets.append(cause)
        raise BoardResetError(
            f"the board reset (reset={cause}): it re-centred its servos and lost any "
            f"uploaded gait or link timeout; banner {line!r}",
            source=self.port,
        )

    def _poll_input(self) -> None:
        """Read whatever the board sent unasked and look for a banner (a reset)."""
        waiting = getattr(self._serial, "in_waiting", 0)
        if not waiting:
            return
        self._rx += self._serial.read(waiting)
        while b"\n" in self._rx:
            raw, _, rest = bytes(self._rx).partition(b"\n")
            self._rx = bytearray(rest)
            self._check_banner(raw.decode("ascii", errors="replace").strip())

    def _query(self, frame: bytes, prefix: str, *, timeout_s: float = 1.0) -> str:
        self._flush_pending(wait=True)
        self._poll_input()
        self._rx.clear()
        self._write(frame)
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            line = self._read_line()
            if line is None:
                continue
            self._check_banner(line)
            if line.startswith(prefix):
                return line
        raise SerialLinkError(f"no {prefix.strip()} reply within {timeout_s:g} s", source=self.port)

    def _expect_ok(self, frame: bytes, what: str, *, attempts: int = 3) -> None:
        """Send a configuration frame and wait for ``OK``; a frame the board dropped
        (no reply: a CRC error on the line) is sent again, up to ``attempts`` times
        (every configuration command is idempotent)."""
        for attempt in range(attempts):
            try:
                line = self._query(frame, "", timeout_s=1.0)
            except BoardResetError:
                raise
            except SerialLinkError:
                if attempt + 1 == attempts:
                    raise
                continue
            if line != "OK":
                raise SerialLinkError(f"board refused {what}: {line!r}", source=self.port)
            return
