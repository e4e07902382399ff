"""Which servo plugs into which header, and the boards a robot needs.

Everything is read from the board description (``pcb/data/skymega_smd.yaml`` through
:func:`hormodular.pcb.load_circuit`) and the firmware's joint order (docs/firmware.md):
joint ``k`` of the robot (module ``k``) is the board's servo output ``k mod 8 + 1``
(firmware pins D8, D9, D10, D11, A0, A1, A2, A3), on the master board for ``k < 8``
and on the slave board (I²C address 2, same firmware built with ``HM_SLAVE_BOARD``)
for ``8 ≤ k < 16``.
"""

from __future__ import annotations

from dataclasses import dataclass

from hormodular.firmware.emulator import SERVO_PINS
from hormodular.guide.errors import GuideError
from hormodular.pcb import load_circuit

#: Servo outputs per board (the firmware's servo timer drives 8 pins).
SERVOS_PER_BOARD = 8
#: Boards the protocol addresses: the master and one slave (joints 8..15).
MAX_BOARDS = 2
#: The slave board's I²C address (docs/firmware-protocol.md).
SLAVE_ADDRESS = 2


@dataclass(frozen=True)
class ServoPlug:
    """Where one module's servo cable goes.

    Attributes:
        module: module (= joint) index.
        board: ``"master"`` or ``"slave"``.
        output: the board's servo output, 1..8.
        header: the header's reference designator (``J3``).
        signal: the firmware pin of the signal (``D8``).
        supply: the supply input that powers the header (``A (J1)``).
        pins: the header's pin names in order (``S + -``).
    """

    module: int
    board: str
    output: int
    header: str
    signal: str
    supply: str
    pins: tuple[str, ...]


@dataclass(frozen=True)
class Wiring:
    """The robot's wiring: servo plugs, boards and the board's other headers."""

    plugs: tuple[ServoPlug, ...]
    boards: int
    i2c_header: str
    i2c_pins: tuple[str, ...]
    serial_header: str
    serial_pins: tuple[str, ...]
    isp_header: str
    supplies: tuple[tuple[str, str, int], ...]  # (supply name, connector, servos it feeds)


def _part_with_net(circuit, net: str, *, symbol: str = "Connector_Generic:"):
    for part in circuit.parts:
        if part.symbol.startswith(symbol) and net in part.pins.values():
            return part
    raise GuideError(f"no connector carries net {net}", source=circuit.name)


def robot_wiring(joint_count: int) -> Wiring:
    """The wiring of a robot with ``joint_count`` modules.

    Raises:
        GuideError: more joints than the boards can drive (16).
    """

    if joint_count > SERVOS_PER_BOARD * MAX_BOARDS:
        raise GuideError(
            f"{joint_count} modules: the master and slave boards drive "
            f"{SERVOS_PER_BOARD * MAX_BOARDS} servos at most",
            field="modules",
        )
    circuit = load_circuit()
    supply_of = {}
    for supply in circuit.electrical.supplies:
        for net in supply.nets:
            supply_of[net] = f"{supply.name} ({supply.connector})"
    plugs = []
    for module in range(joint_count):
        output = module % SERVOS_PER_BOARD + 1
        header = _part_with_net(circuit, f"SERVO{output}_HDR")
        power = next((supply_of[n] for n in header.pins.values() if n in supply_of), "")
        pin = SERVO_PINS[output - 1]
        signal = f"D{pin}" if pin.isdigit() else pin
        plugs.append(
            ServoPlug(
                module=module,
                board="master" if module < SERVOS_PER_BOARD else "slave",
                output=output,
                header=header.reference,
                signal=signal,
                supply=power,
                pins=tuple(header.pin_labels),
            )
        )
    i2c = _part_with_net(circuit, "SDA")
    serial = _part_with_net(circuit, "DTR")
    isp = _part_with_net(circuit, "MISO")
    return Wiring(
        plugs=tuple(plugs),
        boards=-(-joint_count // SERVOS_PER_BOARD),
        i2c_header=i2c.reference,
        i2c_pins=tuple(i2c.pin_labels),
        serial_header=serial.reference,
        serial_pins=tuple(serial.pin_labels),
        isp_header=isp.reference,
        supplies=tuple((s.name, s.connector, s.servos) for s in circuit.electrical.supplies),
    )
