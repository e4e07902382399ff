"""The module's steps in words from a parts.json assembly sequence (docs/cad.md's format)."""

from __future__ import annotations

import pytest

from hormodular.cad.fasteners import Fastener, PlacedNut, fastener_table
from hormodular.guide import GuideError
from hormodular.guide.assembly import CENTRE_SERVO, CHECK_JOINT, module_steps


def _screw(name: str, kind: str, size: str, length: float, nut: bool) -> Fastener:
    table = fastener_table()
    return Fastener(
        name=name,
        screw=table.screw(kind, size),
        length_mm=length,
        link="lower",
        origin_mm=(0.0, 0.0, 0.0),
        axis=(-1.0, 0.0, 0.0),
        nut=PlacedNut(table.nut(size), (-5.0, 0.0, 0.0)) if nut else None,
        connector=None,
        role="servo tab" if nut else "pivot",
        engaged_mm=2.0,
        rule="test",
    )


FASTENERS = [_screw("tab-0", "iso7045", "M2", 8, True), _screw("tab-1", "iso7045", "M2", 8, True)]
FASTENERS.append(_screw("pivot", "iso7045", "M2", 4, False))


def _move(part: str, kind: str, direction: list[float], fastener: str | None = None) -> dict:
    return {"part": part, "kind": kind, "mesh": None, "fastener": fastener,
            "direction": direction, "travel_mm": 20.0}  # fmt: skip


SEQUENCE = {
    "horn": "1-arm",
    "base": "lower",
    "steps": [
        {"step": 1, "title": "Servo in", "moves": [_move("servo", "part", [-1.0, 0.0, 0.0])]},
        {
            "step": 2,
            "title": "Nuts",
            "moves": [
                _move("tab-0:nut", "nut", [0.0, 0.0, 1.0], "tab-0"),
                _move("tab-1:nut", "nut", [0.0, 0.0, -1.0], "tab-1"),
            ],
        },
        {
            "step": 3,
            "title": "Tab screws",
            "moves": [
                _move("tab-0", "screw", [-1.0, 0.0, 0.0], "tab-0"),
                _move("tab-1", "screw", [-1.0, 0.0, 0.0], "tab-1"),
            ],
        },
        {"step": 4, "title": "Upper", "moves": [_move("upper-1-arm", "part", [0.0, -1.0, 0.0])]},
        {"step": 5, "title": "Horn", "moves": [_move("horn-1-arm", "part", [-1.0, 0.0, 0.0])]},
        {"step": 6, "title": "Pivot", "moves": [_move("pivot", "screw", [1.0, 0.0, 0.0], "pivot")]},
    ],
}


def test_every_move_in_words_with_its_screws() -> None:
    steps = module_steps(SEQUENCE, FASTENERS, "towerpro-sg90")
    assert [s.action for s in steps] == [
        "Servo in", "Nuts", "Tab screws", "Upper", "Horn", "Pivot", CHECK_JOINT
    ]  # fmt: skip
    # Module frame: +X is the right (horn) side, +Y the front, +Z up; a part moving
    # along -X comes from the right.
    assert steps[0].moves == ("1 × towerpro-sg90 servo, from the right (horn side)",)
    assert steps[1].moves == ("1 × M2 nut, from below", "1 × M2 nut, from above")
    assert steps[2].moves == ("2 × ISO 7045 pan head M2x8, from the right (horn side)",)
    assert steps[2].fasteners == ((2, "ISO 7045 pan head M2x8 + M2 nut"),)
    assert steps[3].moves == ("1 × upper half (1-arm horn), from the front",)
    assert steps[4].moves == ("1 × 1-arm horn, from the right (horn side)",)
    assert steps[4].note == CENTRE_SERVO and not steps[3].note
    assert steps[5].fasteners == (
        (1, "ISO 7045 pan head M2x4 (into the printed core hole: no nut)"),
    )


def test_a_move_of_an_unknown_fastener_is_refused() -> None:
    sequence = {"steps": [{"title": "x", "moves": [_move("tab-9", "screw", [1, 0, 0], "tab-9")]}]}
    with pytest.raises(GuideError, match="tab-9"):
        module_steps(sequence, FASTENERS, "s")
