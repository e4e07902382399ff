"""Sources of BOM facts: parts.json masses and screw count, and the board-parts switch."""

from __future__ import annotations

from dataclasses import dataclass
from decimal import Decimal
from pathlib import Path

import pytest

import hormodular.pcb
from hormodular.bom import BomError, board_parts, cad_facts, cad_facts_from_parts, load_catalog
from hormodular.cad.build import build as build_cad


def _parts_json(**extra: object) -> dict:
    return {
        "servo": "futaba3003s",
        "pcb": "skymega",
        "parts": [
            {"name": "lower", "mass_g": 41.25},
            {"name": "upper-round", "mass_g": 30.5},
            {"name": "upper-4-arm", "mass_g": 31.125},
        ],
        "module": {"cross_section_mm": 55.0, "screw_count": 5},
        **extra,
    }


def test_parts_json_masses_become_exact_decimals() -> None:
    facts = cad_facts_from_parts(_parts_json(), servo="futaba3003s", source="parts.json")
    assert facts.lower.mass_g == Decimal("41.25")
    # The dearest horn variant is priced.
    assert facts.upper.name == "upper-4-arm"
    assert facts.upper.mass_g == Decimal("31.125")
    assert facts.screw_count == 5


def test_parts_json_of_another_servo_is_refused() -> None:
    with pytest.raises(BomError, match="towerpro-sg90"):
        cad_facts_from_parts(_parts_json(), servo="towerpro-sg90", source="parts.json")


def test_parts_json_without_a_lower_part_is_refused() -> None:
    data = _parts_json()
    data["parts"] = data["parts"][1:]
    with pytest.raises(BomError, match="lower"):
        cad_facts_from_parts(data, servo="futaba3003s", source="parts.json")


@dataclass(frozen=True)
class _Row:
    """The fields of hormodular.pcb.BoardPart the BOM reads."""

    reference: str
    mpn: str
    quantity: int
    thesis_line: str
    pins: int = 0


PCB_ROWS = [
    _Row("U1", "ATMEGA328P-AU", 1, "1.2.5"),
    _Row("U2", "MIC5205-5.0YM5-TR", 1, "1.2.14"),
    _Row("C9,C10", "C0603C105Z8VACTU", 2, "1.2.9"),
    _Row("SW3", "OS102011MS2QN1", 1, "1.2.16"),
    _Row("J3,J4,J5,J6,J7,J8,J9,J10", "68004-236HLF", 8, "1.2.18", pins=3),
    _Row("J11", "68004-236HLF", 1, "1.2.18", pins=6),
    _Row("J13,J14", "68004-236HLF", 2, "1.2.18", pins=4),
]


def test_board_parts_switch_to_the_pcb_bom(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(hormodular.pcb, "board_bom", lambda: PCB_ROWS, raising=False)
    board = board_parts(load_catalog(), pricing="catalog")
    assert "KiCad" in board.source
    quantities = {p.item_id: p.quantity for p in board.parts}
    assert quantities == {
        "atmega328p-au": 1,
        "ldo-mic5205-5v": 1,  # same MPN written with a dash instead of a space
        "capacitor-1u-0603": 2,
        "power-switch-2pos": 1,  # a substitute, priced as appendix A 1.2.16
        # 8 x 3 + 6 + 2 x 4 = 38 header pins: two 36-pin strips
        "pin-strip-36-straight": 2,
        "skymega-pcb": 1,  # the bare board is not a KiCad BOM line
    }
    (switch,) = [p for p in board.parts if p.item_id == "power-switch-2pos"]
    assert "OS102011MS2QN1" in switch.name and "substitute" in switch.basis
    # Thesis pricing keeps appendix A's itemisation whatever the PCB says.
    assert "appendix A" in board_parts(load_catalog(), pricing="thesis").source


def test_a_pcb_part_without_a_price_is_named(monkeypatch: pytest.MonkeyPatch) -> None:
    rows = [_Row("U9", "NE555DR", 1, "")]
    monkeypatch.setattr(hormodular.pcb, "board_bom", lambda: rows, raising=False)
    with pytest.raises(BomError, match=r"U9.*NE555DR.*no price"):
        board_parts(load_catalog(), pricing="catalog")


def test_every_line_of_the_real_pcb_bom_is_priced() -> None:
    rows = hormodular.pcb.board_bom()
    catalog = load_catalog()
    board = board_parts(catalog, pricing="catalog")
    assert "KiCad" in board.source
    priced_ids = {p.item_id for p in board.parts}
    for row in rows:
        by_mpn = catalog.item_by_mpn(row.mpn)
        item = by_mpn or catalog.item_by_thesis_code(row.thesis_line)
        assert item is not None, f"{row.reference} {row.mpn}"
        assert item.id in priced_ids
    # Components of the board as the KiCad project counts them, plus the bare PCB.
    placed = sum(row.quantity for row in rows if not row.pins)
    assert sum(p.quantity for p in board.parts if p.item_id.startswith("pin-strip")) >= 1
    assert sum(p.quantity for p in board.parts if not p.item_id.startswith("pin-strip")) == (
        placed + 1
    )


def test_a_report_run_alone_weighs_the_module_the_build_makes(build_dir) -> None:
    # Without a parts.json the BOM builds the CAD itself; it must build the same module
    # as `hormodular build` (the SG90 on its own 35 mm board, not on the 55 mm SkyMega).
    built = Path(build_dir) / "cad" / "towerpro-sg90" / "parts.json"
    if not built.is_file():
        build_cad(build_dir)
    alone = cad_facts("towerpro-sg90")
    from_build = cad_facts("towerpro-sg90", parts_json=built)
    assert (alone.lower, alone.upper) == (from_build.lower, from_build.upper)
    assert alone.screw_count == from_build.screw_count
