"""The build order, the screws of a link, the wiring and the tools, without the CAD.

Expected values are derived by hand from robots/data/MultiDof-7-tripod.yaml (the
rotations R = Rx(yaw) Ry(pitch) Rz(roll) of docs/robots.md), from the board
description pcb/data/skymega_smd.yaml and from the screw standards.
"""

from __future__ import annotations

import pytest

from hormodular.cad.fasteners import Fastener, PlacedNut, fastener_table
from hormodular.guide import GuideError, build_order
from hormodular.guide.assembly import link_screws
from hormodular.guide.hardware import tools_for
from hormodular.guide.wiring import robot_wiring
from hormodular.robots import bundled_robot_names, load_robot

FRONT, RIGHT, BACK, LEFT = 0, 1, 2, 3


def test_the_tripod_is_built_from_its_head_one_limb_after_the_other() -> None:
    # The tripod's links (robot file): 0R-2B, 0B-1B, 0L-3B, 1F-4B, 2F-5B, 3F-6B. Module 0
    # is the only one at most 2 links from every other (the others reach the far limb
    # ends in 3), so the build starts there; depth first in connector order (front,
    # right, back, left): 0's right (2, then 2's front 5), 0's back (1, then 4), 0's
    # left (3, then 6).
    root, steps = build_order(load_robot("MultiDof-7-tripod"))
    assert root == 0
    got = [(s.parent, s.parent_connector, s.child, s.child_connector) for s in steps]
    assert got == [
        (0, RIGHT, 2, BACK),
        (2, FRONT, 5, BACK),
        (0, BACK, 1, BACK),
        (1, FRONT, 4, BACK),
        (0, LEFT, 3, BACK),
        (3, FRONT, 6, BACK),
    ]
    assert [s.step for s in steps] == [1, 2, 3, 4, 5, 6]
    assert [s.depth for s in steps] == [1, 2, 1, 2, 1, 2]


def test_the_tripods_orientations_by_hand() -> None:
    # Module 0: yaw 180, R0 = Rx(180) = diag(1, -1, -1).
    # Module 2: roll 270, yaw 90: R2 e_z = Rx(90) e_z = (0, -1, 0); R0^T of that is
    #   (0, 1, 0): module 2's top points to module 0's front. On connector 1 (turns
    #   about X) Rx(270) e_z = (0, 1, 0): relative orientation 3.
    # Module 1: pitch 90: R1 e_z = Ry(90) e_z = (1, 0, 0); R0^T: (1, 0, 0), toward the
    #   right connector. On connector 2 (turns about Y) Ry(90) e_z = (1, 0, 0): 1.
    # Module 5: roll 270: R5 e_z = e_z; R2^T e_z = Rz(90) Rx(-90) e_z = Rz(90) (0, 1, 0)
    #   = (-1, 0, 0): toward module 2's left. On connector 0 Ry(270) e_z = (-1, 0, 0): 3.
    _, steps = build_order(load_robot("MultiDof-7-tripod"))
    by_child = {s.child: s for s in steps}
    assert by_child[2].child_up_in_parent == (0, 1, 0)
    assert by_child[2].relative_orientation == 3
    assert by_child[2].orientation_words == "its top toward module 0's front connector"
    assert by_child[1].child_up_in_parent == (1, 0, 0)
    assert by_child[1].relative_orientation == 1
    assert by_child[5].child_up_in_parent == (-1, 0, 0)
    assert by_child[5].relative_orientation == 3
    assert by_child[5].orientation_words == "its top toward module 2's left connector"


@pytest.mark.parametrize("name", bundled_robot_names())
def test_every_module_is_placed_once_onto_a_placed_module(name: str) -> None:
    robot = load_robot(name)
    root, steps = build_order(robot)
    assert len(steps) == len(robot.links)
    placed = [root]
    for step in steps:
        assert step.parent in placed, (name, step)
        assert step.child not in placed, (name, step)
        placed.append(step.child)
    assert sorted(placed) == [m.index for m in robot.modules]
    links = {
        frozenset({(k.module, k.connector), (k.remote_module, k.remote_connector)})
        for k in robot.links
    }
    made = {
        frozenset({(s.parent, s.parent_connector), (s.child, s.child_connector)}) for s in steps
    }
    assert made == links


def _fastener(name: str, kind: str, size: str, length: float, connector: int | None, nut: bool):
    table = fastener_table()
    return Fastener(
        name=name,
        screw=table.screw(kind, size),
        length_mm=length,
        link="upper",
        origin_mm=(0.0, 0.0, 0.0),
        axis=(0.0, 1.0, 0.0),
        nut=PlacedNut(table.nut(size), (0.0, 5.0, 0.0)) if nut else None,
        connector=connector,
        role="connector" if connector is not None else "pivot",
        engaged_mm=2.4,
        rule="test",
    )


FASTENERS = [
    *(_fastener(f"connector-0-hole-{i}", "iso7380", "M3", 12, FRONT, True) for i in range(4)),
    *(_fastener(f"connector-1-hole-{i}", "iso7049", "ST2.9", 9.5, RIGHT, False) for i in range(4)),
    *(_fastener(f"connector-2-hole-{i}", "iso7380", "M3", 16, BACK, True) for i in range(4)),
    _fastener("pivot", "iso7045", "M2.5", 6, None, False),
]


def test_a_link_takes_the_receiving_faces_four_screws() -> None:
    # The face joined to a back face receives the screws (docs/cad.md): front here.
    front = link_screws(FASTENERS, 4, FRONT, 7, BACK)
    assert front.face == FRONT
    assert front.fasteners == ((4, "ISO 7380 button head M3x12 + M3 nut"),)
    assert "inside module 7's base" in front.how and "module 4's front face" in front.how
    # The same link written the other way round.
    assert link_screws(FASTENERS, 7, BACK, 4, FRONT).face == FRONT
    right = link_screws(FASTENERS, 0, RIGHT, 2, BACK)
    assert right.fasteners == (
        (4, "ISO 7049 self-tapping pan head ST2.9x9.5 (cuts its own thread: no nut)"),
    )
    assert "cut their own thread into module 0's wall" in right.how
    # Back to back: the back face's own entries.
    assert link_screws(FASTENERS, 0, BACK, 1, BACK).fasteners == (
        (4, "ISO 7380 button head M3x16 + M3 nut"),
    )
    with pytest.raises(GuideError, match="back face only"):
        link_screws(FASTENERS, 0, FRONT, 1, LEFT)


def test_tools_follow_the_screw_standards() -> None:
    # ISO 7380-1: M3 takes a 2 mm hex key; ISO 7049: ST2.9 a PH1 cross recess; ISO 7045
    # M2.5 a PH1; ISO 4032 M3 nut: 5.5 mm across flats; the pivot's core hole: an M2.5 tap.
    tools = {t.tool: t.purpose for t in tools_for(FASTENERS)}
    assert "ISO 7380 button head M3x12" in tools["hex key 2 mm"]
    assert "ISO 7049 self-tapping pan head ST2.9x9.5" in tools["cross-recess screwdriver PH1"]
    assert "ISO 7045 pan head M2.5x6" in tools["cross-recess screwdriver PH1"]
    assert tools["spanner or nut driver 5.5 mm"] == "M3 nuts"
    assert "tap M2.5" in tools


def test_servo_headers_and_the_slave_board_from_the_board_description() -> None:
    # pcb/data/skymega_smd.yaml: J3..J6 are servo 1-4 (D8..D11, +V from A), J7..J10
    # servo 5-8 (A0..A3, +V from B), J13 the I2C header GND 5V SDA SCL.
    wiring = robot_wiring(11)
    assert wiring.boards == 2
    plugs = {p.module: p for p in wiring.plugs}
    assert (plugs[0].board, plugs[0].output, plugs[0].header, plugs[0].signal) == (
        "master",
        1,
        "J3",
        "D8",
    )
    assert plugs[0].supply.startswith("A") and plugs[4].supply.startswith("B")
    assert (plugs[4].header, plugs[4].signal) == ("J7", "A0")
    assert (plugs[7].header, plugs[7].signal) == ("J10", "A3")
    assert (plugs[8].board, plugs[8].output, plugs[8].header) == ("slave", 1, "J3")
    assert (plugs[10].board, plugs[10].header) == ("slave", "J5")
    assert (wiring.i2c_header, wiring.i2c_pins) == ("J13", ("GND", "5V", "SDA", "SCL"))
    assert robot_wiring(7).boards == 1 and robot_wiring(8).boards == 1
    assert robot_wiring(9).boards == 2
    with pytest.raises(GuideError, match="16 servos at most"):
        robot_wiring(17)
