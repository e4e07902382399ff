"""Pricing of a BOM tree from robot facts: thesis figures, price breaks, Decimal totals."""

from __future__ import annotations

import csv
import io
import json
from dataclasses import replace
from decimal import Decimal

import pytest

from hormodular.bom import (
    BomError,
    CadFacts,
    PrintedPart,
    RobotFacts,
    boards_for,
    build_report,
    load_catalog,
    render,
)

THESIS_ROBOT = RobotFacts(name="MultiDof-11-2", module_count=11, link_count=10, joint_count=11)
TRIPOD = RobotFacts(name="tripod", module_count=7, link_count=6, joint_count=7)


def _cad(screws: int = 5) -> CadFacts:
    return CadFacts(
        servo="futaba3003s",
        lower=PrintedPart("lower", Decimal("40.5")),
        upper=PrintedPart("upper-round", Decimal("35.25")),
        screw_count=screws,
        source="test",
    )


def _line(report, item_id: str, assembly: str):
    (line,) = [
        ln for ln in report.priced.lines if ln.item_id == item_id and ln.assembly == assembly
    ]
    return line


def test_thesis_pricing_reproduces_appendix_a() -> None:
    report = build_report(THESIS_ROBOT, pricing="thesis")
    data = report.to_json()
    assert data["total"] == "209.62"
    by_name = {a["name"]: a for a in data["assemblies"]}
    assert by_name["module"] == {
        "name": "module",
        "quantity": 11,
        "unit": "12.30",
        "total": "135.30",
    }
    assert by_name["control board"]["quantity"] == 2
    assert by_name["control board"]["unit"] == "13.54"
    assert by_name["control board"]["total"] == "27.08"
    assert by_name["shared items"]["unit"] == "47.24"
    assert data["currency"] == "EUR" and data["pricing"] == "thesis"


def test_thesis_pricing_ignores_quantity_breaks() -> None:
    one = build_report(THESIS_ROBOT, pricing="thesis", quantity=1)
    ten = build_report(THESIS_ROBOT, pricing="thesis", quantity=10)
    assert [ln.unit_price for ln in ten.priced.lines] == [ln.unit_price for ln in one.priced.lines]
    # A board is exactly 13.538 (printed 13.54): 10 x (135.30 + 2 x 13.538 + 47.24).
    assert ten.total == Decimal("2096.16")


def test_thesis_pricing_refuses_another_servo() -> None:
    with pytest.raises(BomError, match="towerpro-sg90"):
        build_report(THESIS_ROBOT, servo="towerpro-sg90", pricing="thesis")


@pytest.mark.parametrize(
    ("joints", "boards"), [(1, 1), (7, 1), (8, 1), (9, 2), (11, 2), (16, 2), (17, 3)]
)
def test_one_board_per_eight_joints(joints: int, boards: int) -> None:
    assert boards_for(joints) == boards


def test_catalog_pricing_prices_halves_by_cad_mass() -> None:
    report = build_report(TRIPOD, cad=_cad())
    upper = _line(report, "printed:upper-round", "module")
    lower = _line(report, "printed:lower", "module")
    # 35.25 g and 40.5 g of PLA at 20.00 EUR/kg: 0.705 and 0.81 EUR per half.
    assert upper.unit_price == Decimal("0.705")
    assert lower.unit_price == Decimal("0.81")
    assert upper.quantity == lower.quantity == 7
    assert any("CAD mass" in note for note in report.notes)


def test_catalog_module_by_hand() -> None:
    # 0.705 + 0.81 + servo 9.00 + 5 x (screw 0.02 + nut 0.03 + washer 0.02) = 10.865
    report = build_report(TRIPOD, cad=_cad())
    module = report.assembly("module")
    assert module.unit_exact == Decimal("10.865")
    assert module.total == Decimal("76.06")  # 7 x 10.865 = 76.055, rounded half up


def test_link_fasteners_follow_the_link_count() -> None:
    report = build_report(TRIPOD, cad=_cad())
    assert _line(report, "m3x16-screw", "shared items").quantity == 4 * 6
    # 14.73 + 10.63 + 11.22 + 8.66 + 24 x (0.02 + 0.03)
    assert report.assembly("shared items").total == Decimal("46.44")


def test_servo_price_break_at_ten() -> None:
    one = build_report(TRIPOD, cad=_cad(), quantity=1)  # 7 servos
    two = build_report(TRIPOD, cad=_cad(), quantity=2)  # 14 servos
    assert _line(one, "futaba-s3003", "module").unit_price == Decimal("9.00")
    assert _line(two, "futaba-s3003", "module").unit_price == Decimal("8.50")
    assert _line(two, "futaba-s3003", "module").quantity == 14


@pytest.mark.parametrize(("modules", "price"), [(9, "9.00"), (10, "8.50"), (11, "8.50")])
def test_servo_break_starts_exactly_at_ten(modules: int, price: str) -> None:
    # Catalog: futaba-s3003 9.00 from 1, 8.50 from 10 (the break's own boundary).
    chain = RobotFacts(
        name="chain", module_count=modules, link_count=modules - 1, joint_count=modules
    )
    line = _line(build_report(chain, cad=_cad()), "futaba-s3003", "module")
    assert line.quantity == modules
    assert line.unit_price == Decimal(price)


@pytest.mark.parametrize(
    ("robots", "price"), [(24, "2.50"), (25, "2.30"), (99, "2.30"), (100, "2.10")]
)
def test_microcontroller_breaks_at_25_and_100(robots: int, price: str) -> None:
    report = build_report(TRIPOD, cad=_cad(), quantity=robots)  # one board per robot
    line = _line(report, "atmega328p-au", "control board")
    assert line.quantity == robots
    assert line.unit_price == Decimal(price)


def test_breaks_count_an_item_over_every_assembly() -> None:
    # Nuts: 7 modules x 5 + 6 links x 4 = 59 per robot; 2 robots need 118 >= 100,
    # although neither assembly alone reaches 100 (70 and 48).
    one = build_report(TRIPOD, cad=_cad(), quantity=1)
    two = build_report(TRIPOD, cad=_cad(), quantity=2)
    assert _line(one, "m3-nut", "module").unit_price == Decimal("0.03")
    assert _line(two, "m3-nut", "module").quantity == 70
    assert _line(two, "m3-nut", "module").unit_price == Decimal("0.015")
    assert _line(two, "m3-nut", "shared items").unit_price == Decimal("0.015")


def test_quantity_must_be_positive() -> None:
    with pytest.raises(BomError, match="quantity"):
        build_report(TRIPOD, cad=_cad(), quantity=0)


def test_csv_and_json_totals_agree() -> None:
    report = build_report(THESIS_ROBOT, cad=_cad(), quantity=3)
    data = json.loads(render(report, "json"))
    rows = list(csv.DictReader(io.StringIO(render(report, "csv"))))
    (total_row,) = [r for r in rows if r["kind"] == "total"]
    assert total_row["total"] == data["total"]
    subtotals = {r["assembly"]: r["total"] for r in rows if r["kind"] == "subtotal"}
    assert subtotals == {a["name"]: a["total"] for a in data["assemblies"]}
    assert sum(Decimal(a["total"]) for a in data["assemblies"]) == Decimal(data["total"])
    # Lines in both formats extend to the same exact sum per assembly.
    for assembly in subtotals:
        csv_sum = sum(
            (
                Decimal(r["total"])
                for r in rows
                if r["kind"] == "line" and r["assembly"] == assembly
            ),
            Decimal(0),
        )
        json_sum = sum(Decimal(ln["total"]) for ln in data["lines"] if ln["assembly"] == assembly)
        assert csv_sum == json_sum
        assert csv_sum.quantize(Decimal("0.01")) == Decimal(subtotals[assembly])


def test_json_schema_of_issue_10() -> None:
    data = build_report(TRIPOD, cad=_cad()).to_json()
    assert {
        "robot",
        "servo",
        "quantity",
        "pricing",
        "currency",
        "total",
        "assemblies",
        "lines",
    } <= set(data)
    for assembly in data["assemblies"]:
        assert set(assembly) == {"name", "quantity", "unit", "total"}
        Decimal(assembly["unit"])
        Decimal(assembly["total"])
    for line in data["lines"]:
        assert set(line) == {"item", "quantity", "unit_price", "total", "assembly"}
        assert isinstance(line["quantity"], int | float)
        assert Decimal(line["unit_price"]) * Decimal(str(line["quantity"])) == Decimal(
            line["total"]
        )


def test_every_line_is_priced_from_the_catalog() -> None:
    catalog = load_catalog()
    report = build_report(TRIPOD, cad=_cad(), catalog=catalog)
    for line in report.priced.lines:
        if line.item_id.startswith("printed:"):
            continue
        item = catalog.item(line.item_id)
        assert line.unit_price in {b.unit_price for b in item.prices}


def test_cad_mass_is_rescaled_to_the_catalog_filament_density() -> None:
    # The CAD weighed at 1.00 g/cm3; the catalog's PLA is 1.24 g/cm3: 40.5 g -> 50.22 g.
    cad = replace(_cad(), density_g_cm3=Decimal("1.00"), solid_fraction=Decimal("0.75"))
    report = build_report(TRIPOD, cad=cad)
    lower = _line(report, "printed:lower", "module")
    assert lower.unit_price == Decimal("50.22") * Decimal("20.00") / 1000
    assert any("solid fraction 0.75" in note for note in report.notes)


def test_cad_facts_of_another_servo_are_refused() -> None:
    with pytest.raises(BomError, match="futaba3003s"):
        build_report(TRIPOD, servo="towerpro-sg90", cad=_cad())
