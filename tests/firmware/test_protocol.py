"""Python encoders and reply parsers against the shared protocol vectors."""

from __future__ import annotations

import binascii

import pytest
from cobs import cobs

from hormodular.firmware import protocol
from hormodular.firmware.errors import SerialLinkError
from hormodular.firmware.vectors import load_vectors

CASES = load_vectors()
HOST_FRAMES = [
    pytest.param(method, args, expected, id=f"{case.name}:{line}")
    for case in CASES
    for method, args, expected, line in case.host_frames()
]


def test_vectors_file_has_the_thesis_examples():
    names = {case.name for case in CASES}
    assert {"set_all_two_joints_thesis_example", "set_one_thesis_example"} <= names
    assert "relay_thesis_example" in names
    assert len(HOST_FRAMES) >= 12


@pytest.mark.parametrize(("method", "args", "expected"), HOST_FRAMES)
def test_encoder_produces_the_vector_bytes(method, args, expected):
    assert protocol.encode(method, args) == expected


def decoded(frame: bytes) -> bytes:
    """Command, length, payload and CRC of one frame, by the independent COBS library."""
    assert frame[0] == 0 and frame[-1] == 0 and 0 not in frame[1:-1]
    return cobs.decode(frame[1:-1])


def test_thesis_examples_inside_version_two_frames():
    # Thesis section 4.4: 0x51 0x02 0x32 (third joint to 50), relayed to the slave board.
    body = decoded(protocol.set_one(2, 50))
    assert body[:-2] == bytes([0x51, 2, 0x02, 0x32])
    assert int.from_bytes(body[-2:], "little") == binascii.crc_hqx(body[:-2], 0xFFFF)
    relayed = decoded(protocol.relay(0x51, 0x02, 0x32))
    assert relayed[:-2] == bytes([0x52, 3, 0x51, 0x02, 0x32])
    # Slave joints are addressed 8..15 on the host and relayed with the local index.
    assert protocol.set_one(10, 50) == protocol.relay(0x51, 0x02, 0x32)


def test_crc_is_crc16_ccitt_false():
    # The catalogue check value of CRC-16/CCITT-FALSE ("123456789" -> 0x29B1).
    assert protocol.crc16(b"123456789") == 0x29B1


def test_motion_and_eeprom_commands_carry_the_confirmation():
    for frame in (protocol.autonomous(1), protocol.save(1), protocol.select_protocol(1)):
        assert decoded(frame)[3:7] == b"HMOK"


def test_no_frame_contains_the_delimiter_inside():
    frames = [
        protocol.set_all(*([0] * 16)),
        protocol.oscillator(0, 0, 0, 0),
        protocol.frequency(0),
        protocol.relay(*([0] * 16)),
    ]
    for frames_bytes in frames:
        for part in frames_bytes.split(b"\x00"):
            assert b"\x00" not in part


def test_every_reply_in_the_vectors_parses():
    replies = [reply for case in CASES for reply in case.replies()]
    identities = [protocol.parse_identity(r) for r in replies if r.startswith("ID ")]
    assert {i.role for i in identities} == {"master", "slave"}
    assert all(i.protocol in (1, 2) and i.joints == 8 for i in identities)
    assert {i.reset for i in identities} >= {"none", "watchdog", "power"}
    statuses = [protocol.parse_status(r) for r in replies if r.startswith("ST ")]
    assert statuses == [
        {
            "frames": 3,
            "bad_frames": 1,
            "garbage": 0,
            "clamped": 1,
            "timeouts": 0,
            "errors": 0,
            "relay_failed": 0,
            "framing": 0,
            "overrun": 0,
            "rx_dropped": 0,
            "link_lost": 0,
            "led": 1,
            "mode": "host",
            "reset": "none",
        }
    ]
    banners = [r for r in replies if r.startswith("Ok!")]
    assert len(banners) == 3 and all(protocol.BANNER_MARK in b for b in banners)
    assert [protocol.banner_reset(b) for b in banners] == ["power", "watchdog", "power"]


def test_documented_pulse_mapping_agrees_with_the_vectors():
    # Every case that states joints and pulses after the same step: pulse = 300 + deg*2000/180.
    checked = 0
    for case in CASES:
        joints = None
        for step in case.steps:
            if step.words[:2] == ("expect", "joints"):
                joints = [int(w) for w in step.words[2:]]
            elif step.words[:2] == ("expect", "pulses") and joints is not None:
                pulses = [int(w) for w in step.words[2:]]
                assert pulses == [round(protocol.pulse_us(d)) for d in joints], case.name
                checked += 1
    assert checked >= 5


@pytest.mark.parametrize(
    ("angle", "servo"),
    [(-90.0, 0), (0.0, 90), (90.0, 180), (-45.0, 45), (12.4, 102), (-120.0, 0), (500.0, 180)],
)
def test_controller_angle_maps_to_servo_degrees_with_clamping(angle, servo):
    assert protocol.servo_degrees(angle) == servo


def test_nan_angle_goes_to_centre():
    assert protocol.servo_degrees(float("nan")) == 90


def test_pulse_end_points_from_the_thesis():
    assert protocol.pulse_us(0) == 300
    assert protocol.pulse_us(90) == 1300
    assert protocol.pulse_us(180) == 2300


def test_encoders_reject_what_the_protocol_cannot_carry():
    with pytest.raises(SerialLinkError):
        protocol.set_all(*([90] * 17))
    with pytest.raises(SerialLinkError):
        protocol.relay(*([0] * 17))
    with pytest.raises(SerialLinkError):
        protocol.set_one(16, 90)
    with pytest.raises(SerialLinkError):
        protocol.oscillator(8, 10, 0, 0)


def test_frequency_is_capped_at_ten_hertz():
    assert decoded(protocol.frequency(25.0))[:4] == bytes([0x56, 2, 0x10, 0x27])  # 10000 mHz


def test_wire_time_of_a_full_sixteen_joint_update():
    frame = protocol.set_all(*([90] * 16))
    # master: 00 + COBS(50 08 v0..v7 crc crc) (13) + 00; relay: 00 + COBS(52 09 50 v..) (14) + 00
    assert len(frame) == 15 + 16
    # 31 bytes * 10 bits / 57600 baud
    assert protocol.wire_seconds(frame) == pytest.approx(310 / 57600)


def test_parse_identity_rejects_other_lines():
    with pytest.raises(SerialLinkError):
        protocol.parse_identity("Ok! hormodular-firmware 2.0 master reset=power")


def test_encoders_reject_bad_modes_and_timeouts():
    with pytest.raises(SerialLinkError):
        protocol.autonomous(3)
    with pytest.raises(SerialLinkError):
        protocol.select_protocol(2)
    with pytest.raises(SerialLinkError):
        protocol.link_timeout(100.0)
    with pytest.raises(SerialLinkError):
        protocol.link_timeout(1.0, "fly")
