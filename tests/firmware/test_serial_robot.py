"""SerialRobot: the RobotInterface contract (scripted port and emulated board), then
mapping, rate limit and errors against a scripted fake port."""

from __future__ import annotations

import time
from collections.abc import Iterator

import pytest
from cobs import cobs

from hormodular.controller import RobotInterface
from hormodular.firmware import protocol
from hormodular.firmware.errors import BoardResetError, SerialLinkError
from hormodular.firmware.serial_robot import OscillatorParameters, SerialRobot

ID_LINE = b"ID hormodular-firmware 2.0 protocol=2 role=master joints=8 reset=power\r\n"
BANNER = b"Ok! hormodular-firmware 2.0 master reset=power\r\n"


def frames_in(data: bytes) -> list[bytes]:
    """Command + payload of every frame in ``data`` (decoded with the cobs library)."""
    return [cobs.decode(part)[:-2] for part in data.split(b"\x00") if part]


def plain(data: bytes) -> list[tuple[int, bytes]]:
    """``(command, payload)`` of every frame in ``data``."""
    return [(body[0], body[2:]) for body in frames_in(data)]


class FakeBoard:
    """A pyserial-like port that answers like the firmware and records what it got."""

    def __init__(self, *, banner: bool = True, role: str = "master", relay_failed=0):
        self.written = bytearray()
        self.lines: list[bytes] = [BANNER] if banner else []
        self.role = role
        self.closed = False
        self.relay_failed = relay_failed  # int, or a list: one value per status request

    def write(self, data: bytes) -> int:
        self.written += data
        for command, _ in plain(data):
            if command == protocol.IDENTIFY:
                self.lines.append(ID_LINE.replace(b"master", self.role.encode()))
            elif command == protocol.STATUS:
                failed = self.relay_failed
                if isinstance(failed, list):
                    failed = failed.pop(0) if len(failed) > 1 else failed[0]
                self.lines.append(
                    f"ST frames=1 bad_frames=0 relay_failed={failed} led=0 mode=host "
                    "reset=power\r\n".encode()
                )
            elif command in (
                protocol.OSCILLATOR,
                protocol.FREQUENCY,
                protocol.AUTONOMOUS,
                protocol.SAVE,
                protocol.LINK_TIMEOUT,
            ):
                self.lines.append(b"OK\r\n")
        return len(data)

    @property
    def in_waiting(self) -> int:
        return len(self.lines[0]) if self.lines else 0

    def read(self, size: int) -> bytes:
        line = self.lines.pop(0)
        if size < len(line):
            self.lines.insert(0, line[size:])
        return line[:size]

    def readline(self) -> bytes:
        if self.lines:
            return self.lines.pop(0)
        time.sleep(0.01)
        return b""

    def reset_input_buffer(self) -> None:
        pass

    def flush(self) -> None:
        pass

    def close(self) -> None:
        self.closed = True


def robot_on(board: FakeBoard, joints: int = 8, **kwargs) -> SerialRobot:
    return SerialRobot(joints, "fake://", serial_factory=lambda *a, **k: board, **kwargs)


def test_is_a_robot_interface_with_unknown_distance():
    board = FakeBoard()
    with robot_on(board) as robot:
        assert isinstance(robot, RobotInterface)
        assert robot.travelled_distance() is None
        assert robot.identity is not None and robot.identity.joints == 8
    assert board.closed


def test_handshake_without_banner_uses_identify():
    board = FakeBoard(banner=False)
    with robot_on(board) as robot:
        assert robot.banner is None
        assert robot.identity.role == "master"


def test_slave_board_on_the_port_is_refused():
    with pytest.raises(SerialLinkError, match="slave board"):
        robot_on(FakeBoard(banner=False, role="slave")).start()


def test_no_banner_on_a_loopback_gives_a_clear_error():
    robot = SerialRobot(8, "loop://", handshake_timeout_s=0.6)
    start = time.monotonic()
    with pytest.raises(SerialLinkError, match=r"no answer from the board within 0\.6 s"):
        robot.start()
    assert time.monotonic() - start < 2.0


def test_thesis_firmware_banner_without_identify_is_named():
    board = FakeBoard(banner=False)
    board.lines.append(b"[Debug] Ok!\r\n")
    board.write = lambda data: len(data)  # the original firmware ignores 0x53
    robot = robot_on(board, handshake_timeout_s=0.5)
    with pytest.raises(SerialLinkError, match="other firmware"):
        robot.start()


def test_reply_lines_arriving_in_pieces_are_joined():
    board = FakeBoard(banner=False)
    pieces = [b"ID hormodular-fir", b"mware 2.0 protocol=2 ", b"role=master joints=8\r\n"]
    board.write = lambda data: board.lines.extend(pieces) or len(data)
    with robot_on(board) as robot:
        assert robot.identity.joints == 8


def test_unopenable_port_is_a_serial_link_error():
    with pytest.raises(SerialLinkError, match="cannot open"):
        SerialRobot(8, "/dev/does-not-exist-hormodular").start()


def test_angles_map_to_servo_degrees_with_clamping():
    board = FakeBoard()
    with robot_on(board, joints=3) as robot:
        board.written.clear()
        robot.set_joint_angles([-120.0, 0.0, 45.4])
        # -120 clamps to -90 -> 0; 0 -> 90; 45.4 -> 135; joints 3..7 keep (0xFF)
        assert plain(bytes(board.written)) == [(0x50, bytes([0, 90, 135, 255, 255, 255, 255, 255]))]
        assert robot.joint_angles() == [-90.0, 0.0, 45.0]


def test_eleven_joints_relay_the_slave_part_with_the_offset():
    board = FakeBoard()
    with robot_on(board, joints=11) as robot:
        board.written.clear()
        robot.set_joint_angles([0.0] * 8 + [-80.0, 0.0, 90.0])
        assert plain(bytes(board.written)) == [
            (0x50, bytes([90] * 8)),
            (0x52, bytes([0x50, 10, 90, 180, *[255] * 5])),
        ]


def test_updates_faster_than_the_rate_limit_collapse_to_the_latest():
    board = FakeBoard()
    with robot_on(board, joints=2, max_rate_hz=10.0) as robot:
        board.written.clear()
        for k in range(50):
            robot.set_joint_angles([float(k), 0.0])
        # The first goes out, the rest replace one pending update...
        assert robot.frames_sent == 1  # the handshake is not counted
        assert robot.updates_dropped == 48
        robot.advance(0.06)  # ...which leaves once the link is free again (0.05 s)
        frames = plain(bytes(board.written))
        assert len(frames) == 2
        assert frames[-1] == (0x50, bytes([90 + 49, 90, *[255] * 6]))


def test_advance_keeps_wall_time():
    with robot_on(FakeBoard()) as robot:
        start = robot.time()
        for _ in range(5):
            robot.advance(0.02)
        assert robot.time() - start == pytest.approx(0.1, abs=0.03)


def test_set_one_joint_and_led():
    board = FakeBoard()
    with robot_on(board) as robot:
        board.written.clear()
        robot.set_joint(2, -40.0)
        robot.toggle_led()
        assert plain(bytes(board.written)) == [(0x51, bytes([2, 50])), (0x5F, b"")]


def test_autonomous_upload_sends_the_oscillators_and_starts():
    board = FakeBoard()
    with robot_on(board, joints=2) as robot:
        board.written.clear()
        robot.upload_autonomous(
            [OscillatorParameters(45.0, 0.0, 90.0), OscillatorParameters(30.0, -10.0, 0.0)], 1.0
        )
        assert bytes(board.written) == (
            protocol.oscillator(0, 45, 0, 90)
            + protocol.oscillator(1, 30, -10, 0)
            + protocol.frequency(1.0)
            + protocol.autonomous(1)
        )


def test_upload_to_two_boards_relays_the_slave_part_and_keeps_it_in_phase():
    board = FakeBoard()
    oscillators = [OscillatorParameters(10.0 * i, 0.0, 0.0) for i in range(9)]
    with robot_on(board, joints=9) as robot:
        board.written.clear()
        robot.upload_autonomous(oscillators, 1.0)
    frames = frames_in(bytes(board.written))
    relays = [f[2:] for f in frames if f[0] == protocol.RELAY]
    assert relays[0] == protocol.unframed(protocol.oscillator(0, 80.0, 0.0, 0.0))
    assert relays[-1] == bytes([protocol.AUTONOMOUS, 1]) + protocol.CONFIRM
    # the master starts last, in mode 2 (phase messages to the slave)
    assert frames[-2] == bytes([protocol.AUTONOMOUS, 5, 2]) + protocol.CONFIRM


def test_upload_fails_when_a_relay_to_the_slave_fails():
    # relay_failed: 0 before the upload, 2 after the slave's part: nothing is started.
    board = FakeBoard(relay_failed=[0, 2])
    oscillators = [OscillatorParameters(10.0, 0.0, 0.0)] * 9
    with robot_on(board, joints=9) as robot:
        with pytest.raises(SerialLinkError, match="2 relay"):
            robot.upload_autonomous(oscillators, 1.0)
    assert protocol.AUTONOMOUS not in [f[0] for f in frames_in(bytes(board.written))]


def test_an_unexpected_banner_is_a_board_reset():
    board = FakeBoard()
    with robot_on(board) as robot:
        robot.set_joint_angles([0.0] * 8)
        board.lines.append(b"Ok! hormodular-firmware 2.0 master reset=watchdog\r\n")
        with pytest.raises(BoardResetError, match="reset=watchdog"):
            robot.advance(0.02)
        assert robot.resets == ["watchdog"]


def test_a_board_with_protocol_one_is_named():
    board = FakeBoard(banner=False)
    board.write = lambda data: (
        board.lines.append(b"ID hormodular-firmware 1.0 protocol=1 role=master joints=8\r\n")
        or len(data)
    )
    with pytest.raises(SerialLinkError, match="protocol 1"):
        robot_on(board).start()


def test_wrong_joint_count_is_rejected():
    with robot_on(FakeBoard(), joints=3) as robot, pytest.raises(Exception, match="3 joint"):
        robot.set_joint_angles([0.0, 0.0])


# -- the RobotInterface contract, on both kinds of link ---------------------------------


@pytest.fixture(params=["scripted", pytest.param("emulated", marks=pytest.mark.slow)])
def serial_robot(request) -> Iterator[SerialRobot]:
    """A 3-joint SerialRobot (not started) on either kind of link."""
    if request.param == "scripted":
        board = FakeBoard()
        yield SerialRobot(3, "fake://", serial_factory=lambda *a, **k: board)
    else:
        yield SerialRobot(3, request.getfixturevalue("board").port)


def test_life_cycle_and_units(serial_robot):
    robot = serial_robot
    assert isinstance(robot, RobotInterface) and robot.joint_count == 3
    robot.stop()  # stopping a robot that never started is harmless
    robot.start()
    try:
        robot.set_joint_angles([40.0, -40.0, 10.0])
        assert robot.joint_angles() == [40.0, -40.0, 10.0]
        before = robot.time()
        robot.advance(0.1)
        assert robot.time() - before == pytest.approx(0.1, abs=0.05)
        robot.reset()
        assert robot.time() < 0.05
        assert robot.joint_angles() == [0.0, 0.0, 0.0]
        assert robot.travelled_distance() is None
        assert robot.module_orientations() is None
        returned = robot.joint_angles()
        returned[0] = 99.0  # the caller owns returned lists
        assert robot.joint_angles()[0] == 0.0
    finally:
        robot.stop()
        robot.stop()


def test_targets_are_clamped_to_the_joint_range(serial_robot):
    with serial_robot as robot:
        robot.set_joint_angles([120.0, -91.0, 0.4])
        assert robot.joint_angles() == [90.0, -90.0, 0.0]


def test_using_a_stopped_robot_is_an_error(serial_robot):
    with pytest.raises(Exception, match="not connected"):
        serial_robot.set_joint_angles([0.0, 0.0, 0.0])
