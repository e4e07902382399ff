"""End to end: the real firmware image in simavr, driven through SerialRobot and the CLI.

Expected pulse widths come from the thesis mapping (0.3 ms at 0 deg, 2.3 ms at 180 deg,
servo = joint + 90), not from the firmware's own code.
"""

from __future__ import annotations

import contextlib
import json
import math
import subprocess
import sys
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from hormodular.firmware import protocol
from hormodular.firmware.emulator import pulse_trains, read_events, start_board, wait_for
from hormodular.firmware.errors import BoardResetError
from hormodular.firmware.serial_robot import OscillatorParameters, SerialRobot

pytestmark = pytest.mark.slow

SERVO_PINS = ("8", "9", "10", "11", "A0", "A1", "A2", "A3")
TOLERANCE_US = 10


def thesis_pulse_us(joint_deg: float) -> float:
    """Thesis section 4.3.1: 0.3 ms .. 2.3 ms over 0..180 servo degrees; servo = joint+90."""
    servo = min(180, max(0, round(joint_deg + 90)))
    return 300.0 + servo * 2000.0 / 180.0


def robot_cli(*args: str) -> subprocess.CompletedProcess[str]:
    """``hormodular robot ARGS --json``, its output captured."""
    return subprocess.run(
        [sys.executable, "-m", "hormodular.cli", "robot", *args, "--json"],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )


TRIPOD_GAIT = str(resources.files("hormodular.controller") / "data" / "gait-MultiDof-7-tripod.txt")


def tripod_run(board, seconds: float, *options: str) -> subprocess.CompletedProcess[str]:
    """``hormodular robot run MultiDof-7-tripod`` on the board for ``seconds``."""
    return robot_cli(
        "run", "MultiDof-7-tripod", "--port", board.port, "--time", str(seconds), *options
    )


def start_master(firmware_images, harness, pulses: Path, **options):
    """One master board (options: the I2C device's behaviour...)."""
    return start_board(firmware_images["master"].elf, pulses=pulses, harness=harness, **options)


@contextlib.contextmanager
def driven_master(firmware_images, harness, pulses: Path, joints: int, **options):
    """A master board (``options``: its faults) and a started SerialRobot on it."""
    with (
        start_master(firmware_images, harness, pulses, **options) as board,
        SerialRobot(joints, board.port) as robot,
    ):
        yield board, robot


def start_pair(firmware_images, harness, pulses: Path, **options):
    """Master and slave board joined over I2C."""
    return start_board(
        firmware_images["master"].elf,
        slave_elf=firmware_images["slave"].elf,
        pulses=pulses,
        harness=harness,
        **options,
    )


def settled_pulses(board, pin: str, after_us: int, count: int = 3) -> list[int]:
    """The next ``count`` pulses on ``pin`` starting 40 ms (two frames) after ``after_us``."""
    start = after_us + 40_000
    wait_for(lambda: len(board.pulses_since(start, pin)) >= count, timeout_s=5)
    return [int(e["pulse_us"]) for e in board.pulses_since(start, pin)[:count]]


def test_handshake_identifies_the_master(board):
    with SerialRobot(8, board.port) as robot:
        assert robot.identity is not None
        assert (robot.identity.role, robot.identity.joints, robot.identity.protocol) == (
            "master",
            8,
            2,
        )
        assert robot.identity.reset == "power"  # the harness powers the chip on
        status = robot.status()
        assert status["mode"] == "host" and status["reset"] == "power"


def test_set_all_gives_the_documented_pulse_widths_on_each_pin(board):
    angles = [-90.0, -45.0, 0.0, 45.0, 90.0, -60.0, 30.0, 12.0]
    with SerialRobot(8, board.port) as robot:
        robot.set_joint_angles(angles)
        sent_at = board.now_us()
        errors = []
        for pin, angle in zip(SERVO_PINS, angles, strict=True):
            for width in settled_pulses(board, pin, sent_at):
                errors.append(width - thesis_pulse_us(angle))
    assert max(abs(e) for e in errors) <= TOLERANCE_US, errors


def test_set_one_changes_only_that_pin(board):
    with SerialRobot(8, board.port) as robot:
        robot.set_joint(2, -40.0)  # servo 50 deg
        sent_at = board.now_us()
        widths = {pin: settled_pulses(board, pin, sent_at, 2) for pin in SERVO_PINS}
    for pin, values in widths.items():
        expected = thesis_pulse_us(-40.0) if pin == "10" else thesis_pulse_us(0.0)
        assert all(abs(v - expected) <= TOLERANCE_US for v in values), (pin, values)


def test_servo_frame_is_fifty_hertz(board):
    wait_for(lambda: len(board.pulses_since(0, "8")) >= 6, timeout_s=5)
    starts = [int(e["t_us"]) for e in board.pulses_since(0, "8")[1:6]]
    periods = np.diff(starts)
    assert np.all(np.abs(periods - 20_000) <= 2), periods


def test_led_toggles(board):
    with SerialRobot(8, board.port) as robot:
        robot.toggle_led()
        wait_for(lambda: any(e.get("pin") == "13" for e in board.events()))
        robot.toggle_led()
        wait_for(lambda: sum(e.get("pin") == "13" for e in board.events()) >= 2)
        assert robot.status()["led"] == 0
    levels = [e["level"] for e in board.events() if e.get("pin") == "13"]
    assert levels == [1, 0]


def test_relay_reaches_the_i2c_bus_at_address_two(board):
    with SerialRobot(11, board.port) as robot:
        robot.set_joint_angles([0.0] * 8 + [-80.0, 0.0, 90.0])
        wait_for(lambda: any("i2c_addr" in e for e in board.events()))
        assert robot.status()["relay_failed"] == 0
    relayed = [e for e in board.events() if "i2c_addr" in e]
    assert relayed[0]["i2c_addr"] == 2
    assert relayed[0]["bytes"] == [0x50, 10, 90, 180, 255, 255, 255, 255, 255]


def test_missing_slave_is_counted_and_does_not_hang(firmware_images, harness, tmp_path):
    with (
        start_master(firmware_images, harness, tmp_path / "p.jsonl", i2c_device=False) as lonely,
        SerialRobot(9, lonely.port) as robot,
    ):
        robot.set_joint_angles([10.0] * 9)
        robot.advance(0.1)
        assert robot.status()["relay_failed"] == 1
        sent_at = lonely.now_us()
        assert settled_pulses(lonely, "8", sent_at, 1)[0] == pytest.approx(
            thesis_pulse_us(10.0), abs=TOLERANCE_US
        )


def test_two_emulated_boards_over_i2c(firmware_images, harness, tmp_path):
    angles = [0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, -80.0, -20.0, 90.0]
    with (
        start_pair(firmware_images, harness, tmp_path / "p.jsonl") as pair,
        SerialRobot(len(angles), pair.port) as robot,
    ):
        assert pair.slave_port is not None
        robot.set_joint_angles(angles)
        sent_at = pair.now_us()
        pins = [*SERVO_PINS, "slave:8", "slave:9", "slave:10"]
        for pin, angle in zip(pins, angles, strict=True):
            widths = settled_pulses(pair, pin, sent_at, 2)
            assert all(abs(w - thesis_pulse_us(angle)) <= TOLERANCE_US for w in widths), pin
        untouched = settled_pulses(pair, "slave:A3", sent_at, 1)[0]
        assert abs(untouched - thesis_pulse_us(0.0)) <= TOLERANCE_US


def tripod_oscillators() -> tuple[list[OscillatorParameters], float]:
    """Thesis table 7.2 tripod gait in module order, with the bundled frequency."""
    from hormodular.controller import bundled_frequency_table, bundled_gait_table, discover
    from hormodular.robots import load_robot

    robot = load_robot("MultiDof-7-tripod")
    table = bundled_gait_table("MultiDof-7-tripod")
    ids = discover(robot, protocol="thesis").ids
    params = [table.lookup(ids[i]) for i in range(robot.joint_count)]
    frequency = bundled_frequency_table().lookup(1)
    return [OscillatorParameters(p.amplitude_deg, p.offset_deg, p.phase_deg) for p in params], (
        frequency
    )


def oscillator_deg(o: OscillatorParameters, frequency: float, t: np.ndarray) -> np.ndarray:
    """Thesis eq. 5.3 clamped to the joint range."""
    raw = o.amplitude_deg * np.sin(2 * math.pi * frequency * t + math.radians(o.phase_deg))
    return np.clip(raw + o.offset_deg, -90.0, 90.0)


def fit_to_oscillators(trains, pins, oscillators, frequency, t_from_us, t_to_us):
    """Best start time t0 (s) of the gait and the per-joint RMS error (us) at that t0."""
    samples = []
    for pin, osc in zip(pins, oscillators, strict=True):
        data = np.array([(t, w) for t, w in trains[pin] if t_from_us <= t <= t_to_us], float)
        samples.append((osc, data[:, 0] * 1e-6, data[:, 1]))
    best = (math.inf, 0.0)
    start = t_from_us * 1e-6
    for t0 in np.arange(start - 1.0, start + 1.0, 0.002):
        total = 0.0
        for osc, t, widths in samples:
            expected = 300.0 + (np.round(oscillator_deg(osc, frequency, t - t0)) + 90) * 2000 / 180
            total += float(np.mean((widths - expected) ** 2))
        best = min(best, (total, t0))
    t0 = best[1]
    rms = []
    for osc, t, widths in samples:
        expected = 300.0 + (np.round(oscillator_deg(osc, frequency, t - t0)) + 90) * 2000 / 180
        rms.append(float(np.sqrt(np.mean((widths - expected) ** 2))))
    return t0, rms


def frames_of(trains, pins, t_from_us, t_to_us):
    """Servo frames: the widths of ``pins`` in one 20 ms frame each, (n, len(pins))."""
    first = [t for t, _ in trains[pins[0]] if t_from_us <= t <= t_to_us]
    rows = []
    for start in first:
        row = []
        for pin in pins:
            match = [w for t, w in trains[pin] if start <= t < start + 20_000]
            if not match:
                break
            row.append(match[0])
        if len(row) == len(pins):
            rows.append(row)
    return np.array(rows, float)


def test_tripod_gait_through_robot_run_follows_the_oscillators(board):
    oscillators, frequency = tripod_oscillators()
    seconds = 10.0
    before_us = board.now_us()
    done = tripod_run(board, seconds, "--gait", TRIPOD_GAIT)
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)
    assert summary["frequency_hz"] == pytest.approx(frequency)
    # 50 Hz for 3 s; allow a few updates merged by the rate limiter on a busy machine
    assert summary["frames_sent"] >= 0.8 * seconds / 0.02
    assert summary["board"]["garbage"] == 0 and summary["board"]["timeouts"] == 0
    trains = pulse_trains(board.events())
    pins = SERVO_PINS[:7]
    moving = [t for t, w in trains["9"] if t > before_us and abs(w - 1300) > 20]
    frames = frames_of(trains, pins, moving[0], moving[-1])
    # Each servo frame shows one host command, i.e. the 7 oscillators at one controller
    # time tau, or, when a command arrived mid-frame, the earlier pins at tau and the
    # later ones at tau + 20 ms. Find tau per frame (the emulator's clock may lag the
    # host's on a busy machine, so no common time base is assumed) and check the fit.
    period = 1.0 / frequency
    taus = np.arange(0.0, period, 0.0005)

    def widths_at(t: np.ndarray) -> np.ndarray:  # (len(t), 7)
        return np.stack(
            [
                300.0 + (np.round(oscillator_deg(o, frequency, t)) + 90) * 2000 / 180
                for o in oscillators
            ],
            axis=1,
        )

    old, new = widths_at(taus), widths_at(taus + 0.02)
    residuals, phases = [], []
    for row in frames:
        e_old, e_new = (old - row) ** 2, (new - row) ** 2
        # split j: pins < j old, pins >= j new; j = 7 is "all old"
        prefix = np.concatenate([np.zeros((len(taus), 1)), np.cumsum(e_old, axis=1)], axis=1)
        suffix = np.concatenate(
            [np.cumsum(e_new[:, ::-1], axis=1)[:, ::-1], np.zeros((len(taus), 1))], axis=1
        )
        rms = np.sqrt((prefix + suffix).min(axis=1) / len(pins))
        best = int(np.argmin(rms))
        residuals.append(float(rms[best]))
        phases.append(taus[best] / period)
    residuals = np.array(residuals)
    # The count of emulated frames depends on how fast the loaded machine emulates.
    assert len(frames) >= 100
    assert np.median(residuals) <= 5.0, np.median(residuals)
    assert np.percentile(residuals, 90) <= TOLERANCE_US, np.percentile(residuals, 90)
    # The frames run through the whole gait cycle, forwards.
    assert len(set(np.floor(np.array(phases) * 10).astype(int))) == 10
    # Forwards: one 20 ms frame advances the phase by f * 20 ms = 0.025 of a cycle in real
    # time, more when the emulator falls behind the host's clock, never backwards.
    steps = np.diff(phases) % 1.0
    assert 0.0 < np.median(steps) < 0.25
    swing = [max(w for _, w in trains[p]) - min(w for _, w in trains[p]) for p in pins]
    assert all(s > 100 for s in swing), swing
    # Joint 7 does not exist on this robot: its pin keeps the centre pulse.
    assert {w for t, w in trains["A3"] if t > before_us} <= set(range(1290, 1311))
    print(
        f"tripod: {len(frames)} frames, per-frame fit residual median "
        f"{np.median(residuals):.1f} us, 90th percentile {np.percentile(residuals, 90):.1f} us"
    )


def test_autonomous_mode_keeps_walking_after_disconnect(board):
    oscillators, frequency = tripod_oscillators()
    robot = SerialRobot(7, board.port)
    robot.start()
    robot.upload_autonomous(oscillators, frequency)
    assert robot.status()["mode"] == "autonomous"
    robot.stop()  # the host is gone
    gone_us = board.now_us()
    wait_for(lambda: board.now_us() > gone_us + 1_600_000, timeout_s=10)
    trains = pulse_trains(board.events())
    pins = SERVO_PINS[:7]
    _, rms = fit_to_oscillators(
        trains, pins, oscillators, frequency, gone_us + 100_000, gone_us + 1_500_000
    )
    # The board computes every frame itself: only the 20 ms update step remains.
    assert max(rms) < 40.0, rms
    after = [w for t, w in trains["9"] if t > gone_us]
    amplitude_us = oscillators[1].amplitude_deg * 2000 / 180
    assert max(after) - min(after) > amplitude_us  # still swinging, not frozen


def test_saved_gait_starts_by_itself_at_the_next_power_on(firmware_images, harness, tmp_path):
    oscillators, frequency = tripod_oscillators()
    eeprom = tmp_path / "eeprom.bin"
    elf = firmware_images["master"].elf
    with start_board(elf, pulses=tmp_path / "a.jsonl", harness=harness, eeprom=eeprom) as first:
        with SerialRobot(7, first.port) as robot:
            robot.upload_autonomous(oscillators, frequency, save=True)
    assert eeprom.stat().st_size == 1024
    # Power on again with no host at all: the board must walk from its EEPROM, fading
    # the gait in over the first 2 s (soft start: not every servo jumps at once).
    with start_board(elf, pulses=tmp_path / "b.jsonl", harness=harness, eeprom=eeprom) as again:
        wait_for(lambda: again.now_us() > 3_500_000, timeout_s=15)
        trains = pulse_trains(again.events())
    _, rms = fit_to_oscillators(
        trains, SERVO_PINS[:7], oscillators, frequency, 2_100_000, 3_400_000
    )
    assert max(rms) < 40.0, rms
    # Joint 1 (A 72 deg) swings less than a fifth of its range in the first 0.3 s.
    early = [w for t, w in trains["9"] if t < 300_000]
    assert max(early) - min(early) < 0.2 * 72 * 2 * 2000 / 180, early


def test_autonomous_mode_on_two_boards(firmware_images, harness, tmp_path):
    from hormodular.controller import bundled_frequency_table, bundled_gait_table, discover
    from hormodular.robots import load_robot

    robot_model = load_robot("MultiDof-11-2")
    table = bundled_gait_table("MultiDof-11-2")
    ids = discover(robot_model, protocol="thesis").ids
    oscillators = [
        OscillatorParameters(p.amplitude_deg, p.offset_deg, p.phase_deg)
        for p in (table.lookup(ids[i]) for i in range(robot_model.joint_count))
    ]
    frequency = bundled_frequency_table().lookup(0)
    boards = {
        "elf": firmware_images["master"].elf,
        "slave_elf": firmware_images["slave"].elf,
        "harness": harness,
        "eeprom": tmp_path / "master.eeprom",
        "slave_eeprom": tmp_path / "slave.eeprom",
    }
    with start_board(pulses=tmp_path / "p.jsonl", **boards) as pair:
        with SerialRobot(11, pair.port) as robot:
            robot.upload_autonomous(oscillators, frequency, save=True)
            assert robot.status()["relay_failed"] == 0
        gone_us = pair.now_us()
        wait_for(lambda: pair.now_us() > gone_us + 1_600_000, timeout_s=15)
        trains = pulse_trains(pair.events())
        # The master keeps the slave in phase: 0x59 and its ms since the start, every 1 s.
        phases = [e for e in pair.events() if "i2c_addr" in e and e["bytes"][0] == 0x59]
    assert len(phases) >= 1
    elapsed = [int.from_bytes(bytes(e["bytes"][1:5]), "little") for e in phases]
    assert all(e % 1000 <= 20 for e in elapsed), elapsed  # on a 20 ms tick after each second
    window = (gone_us + 100_000, gone_us + 1_500_000)
    _, master_rms = fit_to_oscillators(trains, SERVO_PINS, oscillators[:8], frequency, *window)
    slave_pins = ["slave:8", "slave:9", "slave:10"]
    _, slave_rms = fit_to_oscillators(trains, slave_pins, oscillators[8:], frequency, *window)
    assert max(master_rms) < 40.0, master_rms
    assert max(slave_rms) < 40.0, slave_rms
    # Both boards saved their part: after a power cycle the whole robot walks alone.
    with start_board(pulses=tmp_path / "again.jsonl", **boards) as again:
        wait_for(lambda: again.now_us() > 3_500_000, timeout_s=20)
        trains = pulse_trains(again.events())
    _, slave_rms = fit_to_oscillators(
        trains, slave_pins, oscillators[8:], frequency, 2_100_000, 3_400_000
    )
    assert max(slave_rms) < 40.0, slave_rms


def test_random_bursts_leave_mode_configuration_and_eeprom_alone(
    firmware_images, harness, tmp_path
):
    # Three seeds x 10 kB of line noise on the emulated board (the PC-compiled parser
    # takes 150 seeds, tests/firmware/test_vectors_cpp.py); then the board must still
    # answer, be in host mode, have written nothing to EEPROM, and come up in host mode
    # at the next power-on.
    eeprom = tmp_path / "eeprom.bin"
    elf = firmware_images["master"].elf
    with start_board(elf, pulses=tmp_path / "a.jsonl", harness=harness, eeprom=eeprom) as first:
        with SerialRobot(8, first.port) as robot:
            for seed in (11, 12, 13):
                garbage = np.random.default_rng(seed).integers(0, 256, 10_000, np.uint8)
                written_at = first.now_us()
                robot._serial.write(garbage.tobytes())  # raw bytes: below the driver
                robot._serial.flush()
                # 10,000 bytes take 1.74 s on the line (emulated time)
                wait_for(lambda t=written_at: first.now_us() > t + 1_800_000, timeout_s=60)
            status = robot.status(timeout_s=10.0)
            assert status["mode"] == "host", status
            assert status["bad_frames"] > 50  # noise seen, and dropped
            assert status["frames"] < 5, status  # nothing random executed but queries
            # the firmware keeps up with the line: no byte lost in the 2-byte FIFO
            assert status["overrun"] == 0 and status["rx_dropped"] == 0, status
            robot.set_joint_angles([30.0] * 8)
            sent_at = first.now_us()
            widths = settled_pulses(first, "A0", sent_at, 2)
            assert all(abs(w - thesis_pulse_us(30.0)) <= TOLERANCE_US for w in widths)
    assert eeprom.read_bytes() == b"\xff" * 1024  # erased, as it came
    with start_board(elf, pulses=tmp_path / "b.jsonl", harness=harness, eeprom=eeprom) as again:
        with SerialRobot(8, again.port) as robot:
            assert robot.status()["mode"] == "host"
        trains = pulse_trains(again.events())
    assert {w for _, w in trains["9"]} <= set(range(1298, 1303))  # centre, no gait


def test_emulate_command_prints_port_and_pulses(firmware_images, tmp_path):
    pulses = tmp_path / "cli-pulses.jsonl"
    process = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "hormodular.cli",
            "firmware",
            "emulate",
            "--elf",
            str(firmware_images["master"].elf),
            "--pulses",
            str(pulses),
            "--json",
        ],
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        line = process.stdout.readline()
        info = json.loads(line)
        assert set(info) == {"port", "pulses"}
        assert Path(info["pulses"]) == pulses and info["port"].startswith("/dev/pts/")
        wait_for(lambda: pulses.is_file() and pulses.stat().st_size > 0, timeout_s=5)
        wait_for(lambda: "pulse_us" in pulses.read_text(), timeout_s=5)
        lines = [json.loads(line) for line in pulses.read_text().splitlines()]
        first = next(e for e in lines if "pulse_us" in e)
        assert set(first) == {"t_us", "pin", "pulse_us"}
        assert process.poll() is None  # keeps running until killed
    finally:
        process.terminate()
        process.wait(timeout=5)


@pytest.mark.parametrize("protocol", [None, "thesis"])
def test_hormone_controller_through_robot_run(board, protocol):
    from hormodular.controller.role_table import bundled_role_library

    before_us = board.now_us()
    options = [] if protocol is None else ["--protocol", protocol]
    done = tripod_run(board, 3.0, "--controller", "hormone", *options)
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)
    # The modules learn the tripod configuration (thesis: configuration 1) and its IDs.
    assert summary["mode"] == "hormone" and summary["configuration_id"] == 1
    if protocol is None:  # the general protocol: the head (module 0) is rank 0, role H
        (tripod,) = [t for t in bundled_role_library().values() if t.robot == "MultiDof-7-tripod"]
        assert summary["protocol"] == "general" and summary["signature"] == tripod.signature
        assert summary["ids"]["0"] == 0
    else:
        assert summary["protocol"] == "thesis" and summary["signature"] is None
        assert summary["ids"]["0"] == 31466
    trains = pulse_trains(board.events())
    swings = [
        max(w for t, w in trains[p] if t > before_us)
        - min(w for t, w in trains[p] if t > before_us)
        for p in SERVO_PINS[:7]
    ]
    # Every module oscillates once it has its gait (joint 3: A 7.2 deg = 80 us swing).
    assert all(s >= 70 for s in swings), swings


def test_emulate_two_boards_reports_both_ports(firmware_images, tmp_path):
    process = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "hormodular.cli",
            "firmware",
            "emulate",
            "--elf",
            str(firmware_images["master"].elf),
            "--slave-elf",
            str(firmware_images["slave"].elf),
            "--pulses",
            str(tmp_path / "two.jsonl"),
            "--json",
        ],
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        info = json.loads(process.stdout.readline())
        assert set(info) == {"port", "pulses", "slave_port"}
        with SerialRobot(9, info["port"]) as robot:
            robot.set_joint(8, 45.0)  # relayed 0x51 to the slave's joint 0
        wait_for(
            lambda: any(
                e.get("pin") == "slave:8" and abs(int(e["pulse_us"]) - 1800) <= TOLERANCE_US
                for e in read_events(tmp_path / "two.jsonl")
            ),
            timeout_s=10,
        )
    finally:
        process.terminate()
        process.wait(timeout=5)


def test_uart_runs_57600_baud_within_one_percent_with_u2x(board):
    # Datasheet (ATmega328P, 20.3.1): U2X0=1 gives baud = f / (8 (UBRR0 + 1)), else f / 16.
    # 57600 at 16 MHz: UBRR0 = 34 with U2X0 is -0.79 %; UBRR0 = 16 without it +2.12 %.
    wait_for(lambda: any("registers" in e for e in board.events()), timeout_s=5)
    (registers,) = [e["registers"] for e in board.events() if "registers" in e]
    u2x = bool(registers["UCSR0A"] & 0x02)
    divisor = 8 if u2x else 16
    baud = 16_000_000 / (divisor * (registers["UBRR0"] + 1))
    assert (registers["UBRR0"], u2x) == (34, True), registers
    assert abs(baud / 57600 - 1) < 0.01, baud
    assert registers["UCSR0B"] & 0x18 == 0x18  # receiver and transmitter on
    assert registers["UCSR0C"] & 0x06 == 0x06  # 8 data bits


def test_every_pulse_on_both_boards_is_exact_under_full_serial_and_i2c_load(
    firmware_images, harness, tmp_path
):
    # 16 joints streamed back to back (the line 100 % busy, every update relayed over
    # I2C to the slave) for 1,000 servo frames: every pulse on all 16 pins within 2 us
    # of a commanded width and every frame 20,000 +- 2 us. (Before the lean I2C
    # interrupt, 11 of 1,080 slave pulses were 26-60 us off.) --fast: the emulated
    # clock runs as fast as the machine allows; the pty paces the stream at 57600 baud.
    commands = [[20 + 10 * ((block + j) % 15) for j in range(16)] for block in range(14)]
    updates_per_command = 270  # 270 x 31 bytes = 1.45 s per command
    stream = b"".join(
        protocol.set_all(*degrees) for degrees in commands for _ in range(updates_per_command)
    )
    with (
        start_pair(firmware_images, harness, tmp_path / "load.jsonl", realtime=False) as pair,
        SerialRobot(16, pair.port, handshake_timeout_s=20) as robot,
    ):
        start_us = pair.now_us()
        robot._serial.write(stream)  # blocks while the emulated line takes it
        robot._serial.flush()
        status = robot.status(timeout_s=20)
        trains = pulse_trains(pair.events())
    assert status["relay_failed"] == 0 and status["bad_frames"] == 0, status
    assert status["overrun"] == 0, status
    pins = [*SERVO_PINS, *(f"slave:{p}" for p in SERVO_PINS)]
    for index, pin in enumerate(pins):
        train = [(t, w) for t, w in trains[pin] if t > start_us + 100_000]
        assert len(train) >= 1000, (pin, len(train))
        allowed = np.array(sorted({300 + c[index] * 2000 / 180 for c in commands}))
        widths = np.array([w for _, w in train], float)
        error = np.min(np.abs(widths[:, None] - allowed[None, :]), axis=1)
        assert error.max() <= 2.0, (pin, widths[error.argmax()], error.max())
        if pin in ("8", "slave:8"):
            periods = np.diff([t for t, _ in train])
            assert np.all(np.abs(periods - 20_000) <= 2), (pin, periods.min(), periods.max())


def exact_pulses(trains, pins, allowed_us, after_us) -> None:
    """Every pulse on ``pins`` after ``after_us`` within 2 us of one of ``allowed_us``."""
    for pin in pins:
        seen = [w for t, w in trains[pin] if t > after_us]
        ok = all(min(abs(w - a) for a in allowed_us) <= 2 for w in seen)
        assert seen and ok, (pin, sorted(set(seen)))


def test_a_hung_i2c_slave_is_counted_recovered_and_stretches_no_pulse(
    firmware_images, harness, tmp_path
):
    # The device holds SCL from the first relay on: the master gives up after 3 ms,
    # clocks the bus free (9 clocks), counts relay_failed and the next relay goes through.
    hung = driven_master(firmware_images, harness, tmp_path / "hang.jsonl", 9, i2c_hang_after=0)
    with hung as (board, robot):
        robot.set_joint_angles([10.0] * 9)
        sent_at = board.now_us()
        wait_for(lambda: any("i2c_recovered" in e for e in board.events()), timeout_s=10)
        assert robot.status()["relay_failed"] == 1
        robot.set_joint_angles([20.0] * 9)
        wait_for(lambda: any("i2c_addr" in e for e in board.events()), timeout_s=10)
        status = robot.status()
        wait_for(lambda: board.now_us() > sent_at + 200_000, timeout_s=10)
        trains = pulse_trains(board.events())
    assert status["relay_failed"] == 1  # the relay after the recovery was acknowledged
    (recovered,) = [e for e in board.events() if "i2c_recovered" in e]
    assert recovered["i2c_recovered"] == 9
    relayed = [e["bytes"] for e in board.events() if "i2c_addr" in e]
    assert relayed == [[0x50, 110, *[255] * 7]]
    # No pulse was stretched by the hang or the recovery: every pulse on every pin is
    # exactly one of the two commands (10 deg, then 20 deg from the second update on).
    allowed = (thesis_pulse_us(10.0), thesis_pulse_us(20.0))
    exact_pulses(trains, SERVO_PINS, allowed, sent_at + 40_000)


def test_a_clock_stretching_slave_still_gets_every_relay(firmware_images, harness, tmp_path):
    # 150 us more per byte: 9 bytes x (90 + 150) us = 2.2 ms, inside the 3 ms hang limit.
    with (
        start_master(
            firmware_images, harness, tmp_path / "stretch.jsonl", i2c_stretch_us=150
        ) as board,
        SerialRobot(9, board.port) as robot,
    ):
        for angle in (10.0, 20.0, 30.0):
            robot.set_joint_angles([angle] * 9)
            robot.advance(0.05)
        status = robot.status()
        sent_at = board.now_us()
        wait_for(lambda: board.now_us() > sent_at + 100_000, timeout_s=10)
        trains = pulse_trains(board.events())
    assert status["relay_failed"] == 0
    assert len([e for e in board.events() if "i2c_addr" in e]) == 3
    exact_pulses(trains, SERVO_PINS, [thesis_pulse_us(30.0)], sent_at)


def test_robot_run_with_link_timeout_centres_the_joints_when_the_host_goes(board):
    done = tripod_run(board, 1.0, "--gait", TRIPOD_GAIT, "--link-timeout", "0.3")
    assert done.returncode == 0, done.stderr
    gone_us = board.now_us()
    wait_for(lambda: board.now_us() > gone_us + 600_000, timeout_s=10)
    trains = pulse_trains(board.events())
    moving = [w for t, w in trains["9"] if t < gone_us]
    assert max(moving) - min(moving) > 100  # the gait ran
    # 0.3 s after the last frame every joint is back at the centre (servo 90 deg).
    exact_pulses(trains, SERVO_PINS, [1300], gone_us + 400_000)
    with SerialRobot(7, board.port) as robot:
        assert robot.status()["link_lost"] == 1


def test_a_hung_loop_is_reset_by_the_watchdog_and_the_host_is_told(
    firmware_images, harness, tmp_path
):
    stuck = driven_master(firmware_images, harness, tmp_path / "wdt.jsonl", 8, hang_at_us=800_000)
    with stuck as (board, robot):
        robot.set_joint_angles([30.0] * 8)
        wait_for(lambda: board.now_us() > 2_000_000, timeout_s=15)
        with pytest.raises(BoardResetError, match="reset=watchdog"):
            robot.status()
        assert robot.resets == ["watchdog"]
        assert robot.status()["reset"] == "watchdog"
        events = board.events()
    (hung,) = [e["t_us"] for e in events if "loop_hung" in e]
    boots = [e["t_us"] for e in events if "registers" in e]
    assert len(boots) == 2  # the power-on and the watchdog reset
    # WDTCSR 0x0D: WDE with WDP2|WDP0, 0.5 s; the reset follows the hang by that much.
    assert all(e["registers"]["WDTCSR"] == 0x0D for e in events if "registers" in e)
    assert 450_000 <= boots[1] - hung <= 700_000, boots[1] - hung
    # The servo interrupt kept pulsing through the hang; after the reset: centre.
    a0 = [(t, w) for t, w in pulse_trains(events)["A0"]]
    assert all(abs(w - thesis_pulse_us(30.0)) <= 2 for t, w in a0 if hung - 200_000 < t < hung)
    assert all(abs(w - 1300) <= 2 for t, w in a0 if t > boots[1])


def test_uart_framing_errors_are_counted_and_their_frames_dropped(
    firmware_images, harness, tmp_path
):
    # Every 97th byte arrives without its stop bit: the UART flags it, the firmware
    # drops and counts it, and the frame it belonged to fails its check.
    with (
        start_master(
            firmware_images, harness, tmp_path / "fe.jsonl", framing_error_every=97
        ) as board,
        SerialRobot(8, board.port) as robot,
    ):
        frame = protocol.set_one(0, 10)  # 9 bytes
        for _ in range(100):
            robot._serial.write(frame)
        robot._serial.flush()
        wait_for(lambda: board.now_us() > 500_000, timeout_s=10)
        status = robot.status(timeout_s=5)
    # 900 bytes plus the handshake's and this query's: 9 or 10 flagged bytes
    assert 9 <= status["framing"] <= 10, status
    # a flagged delimiter costs nothing (each frame has one at either end), a flagged
    # byte inside a frame costs that frame
    assert 1 <= status["bad_frames"] <= status["framing"], status
    assert status["overrun"] == 0
