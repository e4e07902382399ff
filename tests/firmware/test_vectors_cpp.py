"""The C++ parser on the shared vectors: host g++ build and AVR build run in simavr."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from hormodular.firmware import protocol, vector_tests
from hormodular.firmware.vectors import load_vectors, vectors_path

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def host_runner(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return vector_tests.build_host_test(tmp_path_factory.mktemp("host-vectors"))


def test_host_build_passes_every_vector(host_runner):
    run = vector_tests.run_host_test(host_runner)
    assert run.passed, run.output
    assert run.summary == f"vectors: {len(load_vectors())} cases, 0 failures"


def test_host_runner_catches_a_wrong_expectation(host_runner, tmp_path):
    # A 30 degree joint is 633 us; claiming 634 must fail, so the runner really compares.
    text = vectors_path().read_text()
    broken = text.replace("expect pulses 800 633 1300", "expect pulses 800 634 1300", 1)
    assert broken != text
    path = tmp_path / "broken.txt"
    path.write_text(broken)
    run = vector_tests.run_host_test(host_runner, path)
    assert not run.passed
    assert "FAIL set_all_two_joints_thesis_example" in run.output


def test_avr_build_passes_every_vector_on_the_emulated_chip(tmp_path):
    elf = vector_tests.build_avr_test(tmp_path)
    run = vector_tests.run_avr_test(elf)
    assert run.passed, run.output
    assert run.summary == f"vectors: {len(load_vectors())} cases, 0 failures"
    assert "stack headroom bytes:" in run.output


NOTHING_CHANGED = """expect mode host
expect saved none
expect protocol 2
expect led 0
expect frequency 0
expect oscillator 0 0 0 0
expect oscillator 7 0 0 0
expect joints 90 90 90 90 90 90 90 90
"""


def test_random_bursts_change_no_mode_configuration_or_eeprom(host_runner, tmp_path):
    # 150 seeds x 10 kB of line noise (the runner's xorshift32 at 57600 baud, with the
    # 20 ms tick running): no save, no start, no configuration, no joint may change.
    # Under protocol 1 a third of such bursts saved to EEPROM and 11 % left autostart on.
    cases = [
        f"case burst_{seed}\nrandom {seed} 10000\n{NOTHING_CHANGED}"
        f"send {' '.join(f'{b:02X}' for b in protocol.set_one(0, 10))}\n"
        "expect joints 10 90 90 90 90 90 90 90\nend\n"
        for seed in range(1000, 1150)
    ]
    path = tmp_path / "bursts.txt"
    path.write_text("".join(cases))
    run = vector_tests.run_host_test(host_runner, path)
    assert run.passed, run.output[-2000:]
    assert run.summary == "vectors: 150 cases, 0 failures"


def tripod_stream(frames: int) -> list[list[int]]:
    """Servo degrees of the 7-joint tripod gait (thesis table 7.2) at 50 Hz."""
    from hormodular.controller import bundled_frequency_table, bundled_gait_table, discover
    from hormodular.robots import load_robot

    robot = load_robot("MultiDof-7-tripod")
    table = bundled_gait_table("MultiDof-7-tripod")
    ids = discover(robot, protocol="thesis").ids
    params = [table.lookup(ids[i]) for i in range(robot.joint_count)]
    f = bundled_frequency_table().lookup(1)
    stream = []
    for k in range(frames):
        t = 0.02 * k
        angles = [
            p.amplitude_deg * math.sin(2 * math.pi * f * t + math.radians(p.phase_deg))
            + p.offset_deg
            for p in params
        ]
        stream.append([protocol.servo_degrees(a) for a in angles])
    return stream


def test_one_dropped_byte_costs_at_most_one_frame_of_stale_joints(host_runner, tmp_path):
    # Every byte position of one frame of the tripod stream is dropped in turn; after
    # each frame the joints must be that frame's; after the damaged one the previous
    # frame's (stale, never wrong), except when the dropped byte is its leading
    # delimiter, which the previous frame's trailing one replaces (nothing is lost).
    stream = tripod_stream(6)
    frames = [protocol.set_all(*degrees) for degrees in stream]
    damaged = 3
    cases = []
    for drop in range(len(frames[damaged])):
        lines = [f"case drop_{drop}"]
        for k, frame in enumerate(frames):
            sent = frame[:drop] + frame[drop + 1 :] if k == damaged else frame
            lines.append("send " + " ".join(f"{b:02X}" for b in sent))
            shown = stream[k - 1] if k == damaged and drop != 0 else stream[k]
            lines.append("expect joints " + " ".join(str(d) for d in [*shown, 90]))
        lines.append("end")
        cases.append("\n".join(lines) + "\n")
    path = tmp_path / "drops.txt"
    path.write_text("".join(cases))
    run = vector_tests.run_host_test(host_runner, path)
    assert run.passed, run.output[-2000:]
    assert run.summary == f"vectors: {len(frames[damaged])} cases, 0 failures"
