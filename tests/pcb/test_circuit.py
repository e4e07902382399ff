"""The circuit description against the thesis (appendix A) and the firmware's pin map."""

from __future__ import annotations

import pytest

from hormodular.pcb import board_bom, board_outline, load_circuit, sexpr
from hormodular.pcb.library import check_pins

# ATmega328P TQFP-32 pin of each Arduino pin the firmware uses (datasheet pinout).
TQFP_PIN = {
    "D8": "12",
    "D9": "13",
    "D10": "14",
    "D11": "15",
    "D13": "17",
    "A0": "23",
    "A1": "24",
    "A2": "25",
    "A3": "26",
    "A4": "27",
    "A5": "28",
    "D0": "30",
    "D1": "31",
}


def test_servo_pins_match_the_firmware():
    mcu = load_circuit().part("U1")
    servo_pins = ["D8", "D9", "D10", "D11", "A0", "A1", "A2", "A3"]  # digest: servo order
    for index, arduino_pin in enumerate(servo_pins, start=1):
        assert mcu.pins[TQFP_PIN[arduino_pin]] == f"SERVO{index}"


def test_led_i2c_and_serial_pins():
    circuit = load_circuit()
    mcu = circuit.part("U1")
    assert mcu.pins[TQFP_PIN["A4"]] == "SDA" and mcu.pins[TQFP_PIN["A5"]] == "SCL"
    assert mcu.pins[TQFP_PIN["D0"]] == "RXD" and mcu.pins[TQFP_PIN["D1"]] == "TXD"
    led_net = mcu.pins[TQFP_PIN["D13"]]
    # D13 drives the green user LED through a resistor
    resistor = next(
        p for p in circuit.parts if p.reference.startswith("R") and led_net in p.pins.values()
    )
    other = next(net for net in resistor.pins.values() if net != led_net)
    led = next(p for p in circuit.parts if p.reference.startswith("D") and other in p.pins.values())
    assert led.value == "green"


def test_split_servo_supply():
    circuit = load_circuit()
    nets = circuit.nets()
    supply_a = {ref for ref, _ in nets["VSERVO_A"]}
    supply_b = {ref for ref, _ in nets["VSERVO_B"]}
    servo_headers = {
        circuit.part(r).description.split()[1]: r
        for r in supply_a | supply_b
        if circuit.part(r).description.startswith("servo") and r.startswith("J")
    }
    assert {servo_headers[str(i)] for i in range(1, 5)} <= supply_a
    assert {servo_headers[str(i)] for i in range(5, 9)} <= supply_b
    # the regulator is fed (through the power switch) from connector A only
    assert ("U2", "1") in nets["VIN"]
    switch = circuit.part("SW3")
    assert "VSERVO_A" in switch.pins.values() and "VIN" in switch.pins.values()
    # one ceramic per header pair plus a bulk electrolytic (220-470 uF) on each supply
    for supply, members in (("VSERVO_A", supply_a), ("VSERVO_B", supply_b)):
        caps = [r for r in members if circuit.part(r).value == "1uF"]
        assert len(caps) == 2, supply
        assert all(set(circuit.part(c).pins.values()) == {supply, "GND"} for c in caps)
        bulk = [r for r in members if circuit.part(r).value.endswith("uF")
                and 220 <= float(circuit.part(r).value[:-2]) <= 470]  # fmt: skip
        assert len(bulk) == 1 and "low-ESR" in circuit.part(bulk[0]).description


def test_each_supply_input_is_fused_and_reverse_protected():
    circuit = load_circuit()
    nets = circuit.nets()
    for connector, supply in (("J1", "VSERVO_A"), ("J2", "VSERVO_B")):
        inlet = circuit.part(connector).pins["1"]
        (fuse,) = [r for r, _ in nets[inlet] if r != connector]
        assert fuse.startswith("F")
        fused = next(n for n in circuit.part(fuse).pins.values() if n != inlet)
        (fet,) = [r for r, _ in nets[fused] if r != fuse]
        pins = circuit.part(fet).pins
        # P-MOSFET: drain on the input, source on the servo supply, gate to ground, so a
        # reversed battery leaves it off (its body diode blocks)
        assert "P-MOSFET" in circuit.part(fet).description
        assert pins["5"] == fused and {pins[s] for s in ("1", "2", "3")} == {supply}
        assert pins["4"] == "GND"


def test_design_current_from_the_servo_class():
    electrical = load_circuit().electrical
    assert electrical.servo_class == "futaba3003s"
    for supply in electrical.supplies:
        assert supply.servos == 4  # thesis: connector A feeds servos 1-4, B servos 5-8
        assert supply.current_a == pytest.approx(4 * electrical.stall_current_a)
    assert electrical.input_voltage_v == (4.8, 6.0)  # the S3003's rated range


# Where this board departs from appendix A on purpose (MPN -> our quantity): R9 in series
# with the Bluetooth TX; C3-C5 moved to 0402 to sit within 2 mm of their pins; one 1 uF
# per header pair (next to the new bulk capacitors); C7 replaced by a 16 V part.
DEVIATIONS = {"RR0816P-102-D": 6, "C0603C104K3RACTU": 1, "C0603C105Z8VACTU": 4, "F931A106MAA": 1}


def test_bom_quantities_follow_thesis_appendix_a():
    # appendix A.1, lines 1.2.2 .. 1.2.16: MPN -> quantity
    expected = {
        "VLMS1300-GS08": 2,
        "LTST-C193TBKT-5A": 2,
        "LG Q971-KN-1": 1,
        "ATMEGA328P-AU": 1,
        "RR0816P-102-D": 5,
        "CRCW060310K0FKEA": 3,
        "C0603C104K3RACTU": 4,
        "C0603C105Z8VACTU": 8,
        "C0603C270J5GACTU": 2,
        "F931A106MAA": 2,
        "7A-16.000MAAJ-T": 1,
        "FSMSM": 2,
        "22-27-2021": 2,
    }
    quantities: dict[str, int] = {}
    for line in board_bom():
        quantities[line.mpn] = quantities.get(line.mpn, 0) + line.quantity
    for mpn, quantity in {**expected, **DEVIATIONS}.items():
        assert quantities[mpn] == quantity, mpn
    assert quantities["MIC5205-5.0YM5-TR"] == 1  # appendix: MIC5205-5.0YM5 TR


def test_every_part_has_value_footprint_mpn_and_bom_line():
    for line in board_bom():
        assert line.value and line.footprint and line.mpn
        assert line.thesis_line.startswith("1.2.") or line.thesis_line == ""  # "" = added
        assert line.quantity == len(line.reference.split(","))
    headers = sum(line.pins * line.quantity for line in board_bom())
    assert headers == 8 * 3 + 6 + 4 + 6  # servo, FTDI, I2C, Bluetooth pins from strips


def test_every_symbol_pin_has_a_net():
    check_pins(load_circuit())  # raises naming the part otherwise


def test_outline_matches_digest():
    outline = board_outline()
    assert outline.side_mm == 52.0
    assert outline.corner_radius_mm == pytest.approx(52.0 / 20)
    assert sorted(outline.holes) == sorted(
        (x, y, 3.0) for x in (-15.0, 15.0) for y in (-15.0, 15.0)
    )


def test_sexpr_round_trip():
    text = '(kicad_pcb (version 20241229) (net 1 "+5V") (at 1.5 -2) (name "a \\"q\\""))'
    expr = sexpr.parse(text)
    assert sexpr.parse(sexpr.dumps(expr)) == expr
    assert expr[2] == ["net", "1", "+5V"] and isinstance(expr[2][2], str)
    assert sexpr.find(expr, "name")[1] == 'a "q"'
    with pytest.raises(ValueError):
        sexpr.parse("(a (b)")


def _circuit_file(tmp_path, edit):
    """A copy of the board description with ``edit`` applied to its text."""
    from hormodular.pcb.circuit import CIRCUIT_FILE

    text = edit(CIRCUIT_FILE.read_text(encoding="utf-8"))
    path = tmp_path / "board.yaml"
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda t: t.replace("  Servo_A: {supply: A}", "  Servo_A: {supply: C}"),
         "net_classes.Servo_A: unknown supply 'C'"),
        (lambda t: t.replace("    stall_current_a: 1.0", "    stall_current_a: -1"),
         "electrical.servo.stall_current_a: must be positive, got -1"),
        (lambda t: t.replace("F.Cu, name: servo supply A", "In1.Cu, name: servo supply A"),
         "pours[0].layer: must be one of"),
    ],
)  # fmt: skip
def test_bad_electrical_intent_names_the_field(tmp_path, edit, message):
    from hormodular.pcb import PcbError

    with pytest.raises(PcbError) as error:
        load_circuit(_circuit_file(tmp_path, edit))
    assert message in str(error.value) and "board.yaml" in str(error.value)


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        # Crashed with AttributeError ('list' object has no attribute 'get') before.
        (lambda t: "- a\n- b\n", "board.yaml: the file must hold a mapping of fields, got a list"),
        # Crashed with an uncaught ValueError (float('x')) before.
        (lambda t: t.replace("    at: [0, 2, 0]", "    at: [x, 2, 0]", 1),
         "board.yaml: parts.U1.at[0]: must be a number, got 'x'"),
        (lambda t: t.replace("    at: [0, 2, 0]", "    at: [.nan, 2, 0]", 1),
         "board.yaml: parts.U1.at[0]: must be finite, got nan"),
    ],
)  # fmt: skip
def test_a_circuit_that_is_no_mapping_or_has_a_bad_number_is_a_pcb_error(tmp_path, edit, message):
    from hormodular.pcb import PcbError

    with pytest.raises(PcbError) as error:
        load_circuit(_circuit_file(tmp_path, edit))
    assert str(error.value) == message
