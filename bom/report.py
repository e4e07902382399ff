"""A priced BOM for one robot, servo, quantity and pricing, and its JSON form."""

from __future__ import annotations

from dataclasses import dataclass
from decimal import Decimal
from pathlib import Path
from typing import Any

from hormodular.bom.catalog import Catalog, load_catalog
from hormodular.bom.compose import (
    THESIS_SERVO,
    BoardParts,
    CadFacts,
    RobotFacts,
    robot_tree,
)
from hormodular.bom.money import format_money, json_quantity
from hormodular.bom.tree import AssemblyTotal, PricedBom, price_tree

DEFAULT_SERVO = THESIS_SERVO


@dataclass(frozen=True)
class BomReport:
    """Everything a renderer needs: the order, the priced tree and notes on the model."""

    robot: str
    servo: str
    quantity: int
    pricing: str
    currency: str
    module_count: int
    board_count: int
    link_count: int
    priced: PricedBom
    notes: tuple[str, ...]
    #: Where the printed halves' grams came from (None for thesis pricing).
    printed_parts: dict[str, Any] | None = None

    @property
    def total(self) -> Decimal:
        """Order total in :attr:`currency`, rounded to cents."""
        return self.priced.total

    def assembly(self, name: str) -> AssemblyTotal:
        """The subtotal record of assembly ``name`` (KeyError when there is none)."""
        for total in self.priced.assemblies:
            if total.name == name:
                return total
        raise KeyError(name)

    def to_json(self) -> dict[str, Any]:
        """The report as the JSON document of docs/bom.md, with ``notes`` on the pricing model."""
        return {
            "robot": self.robot,
            "servo": self.servo,
            "quantity": self.quantity,
            "pricing": self.pricing,
            "currency": self.currency,
            "total": format_money(self.total),
            "assemblies": [
                {
                    "name": a.name,
                    "quantity": a.quantity,
                    "unit": format_money(a.unit),
                    "total": format_money(a.total),
                }
                for a in self.priced.assemblies
            ],
            "lines": [
                {
                    "item": line.item + (" (estimate)" if line.estimate else ""),
                    "quantity": json_quantity(line.quantity),
                    "unit_price": format_money(line.unit_price),
                    "total": format_money(line.total),
                    "assembly": line.assembly,
                }
                for line in self.priced.lines
            ],
            "notes": list(self.notes),
            "printed_parts": self.printed_parts,
        }


def build_report(
    robot: RobotFacts,
    *,
    servo: str = DEFAULT_SERVO,
    quantity: int = 1,
    pricing: str = "catalog",
    catalog: Catalog | None = None,
    cad: CadFacts | None = None,
    board: BoardParts | None = None,
    servo_source: str | None = None,
) -> BomReport:
    """Price ``quantity`` robots from facts already gathered (no other folder is asked).

    ``board`` defaults to :func:`hormodular.bom.sources.board_parts`; ``servo_source`` is
    the servo's file when it is not a built-in one (for the board note).
    """
    from hormodular.bom.sources import board_parts

    catalog = catalog if catalog is not None else load_catalog()
    board = board if board is not None else board_parts(catalog, pricing=pricing)
    tree = robot_tree(
        robot,
        servo=servo,
        pricing=pricing,
        catalog=catalog,
        quantity=quantity,
        board=board,
        cad=cad,
    )
    notes = _notes(
        robot,
        servo=servo,
        servo_source=servo_source,
        pricing=pricing,
        quantity=quantity,
        catalog=catalog,
        cad=cad,
        board=board,
    )
    return BomReport(
        robot=robot.name,
        servo=servo,
        quantity=quantity,
        pricing=pricing,
        currency=catalog.currency,
        module_count=robot.module_count,
        board_count=robot.board_count,
        link_count=robot.link_count,
        priced=price_tree(tree, catalog),
        notes=notes,
        printed_parts=_printed_parts(robot, cad),
    )


def bom_report(
    robot: str,
    *,
    servo: str = DEFAULT_SERVO,
    quantity: int = 1,
    pricing: str = "catalog",
    catalog: Catalog | None = None,
    parts_json: Path | None = None,
    print_plan: Path | None = None,
    slice_parts: bool = False,
) -> BomReport:
    """Price ``quantity`` of robot ``robot`` (bundled name or file) with ``servo``.

    ``servo`` is a built-in servo name or a servo file (priced by the catalog item whose
    ``servo`` is the file's ``name``). Catalog pricing weighs the printed halves from
    ``parts_json`` (built with ``hormodular.cad`` when it is None or missing), or with
    PrusaSlicer's grams from the print plan ``print_plan`` (a print.json or its folder), or,
    with ``slice_parts``, from slicing the halves now (the CAD estimate stays when
    PrusaSlicer is not installed; the notes say which).

    Raises:
        HormodularError: unknown robot or servo, missing price (the message names it).
    """
    from hormodular.bom.sources import cad_facts, plan_facts, robot_facts, servo_name, sliced_facts

    catalog = catalog if catalog is not None else load_catalog()
    name = servo_name(servo)
    catalog.servo_item(name)  # an unpriced servo fails before any robot or CAD is read
    facts = robot_facts(robot)
    cad = None
    if pricing == "catalog":
        cad = cad_facts(servo, parts_json=parts_json)
        if print_plan is not None:
            cad = plan_facts(cad, print_plan)
        elif slice_parts:
            cad = sliced_facts(cad, servo)
    return build_report(
        facts,
        servo=name,
        quantity=quantity,
        pricing=pricing,
        catalog=catalog,
        cad=cad,
        servo_source=servo,
    )


def _notes(
    robot: RobotFacts,
    *,
    servo: str,
    servo_source: str | None,
    pricing: str,
    quantity: int,
    catalog: Catalog,
    cad: CadFacts | None,
    board: BoardParts,
) -> tuple[str, ...]:
    filament = catalog.filament
    notes = [
        f"{robot.module_count} modules, {robot.board_count} control board(s) "
        f"(one per 8 joints), {robot.link_count} links, from the robot description",
    ]
    if pricing == "thesis":
        notes.append(
            "pricing thesis: appendix A unit prices (thesis of 2014-06-22), flat 1.50 EUR per "
            "printed half, no price breaks"
        )
    else:
        assert cad is not None
        notes.append(
            f"pricing catalog: printed halves from the {cad.mass_label}, not the thesis' flat "
            f"1.50 EUR per half: {cad.upper.name} {cad.upper.mass_g:f} g + {cad.lower.name} "
            f"{cad.lower.mass_g:f} g ({cad.material_note}; {cad.source}) x "
            f"{format_money(filament.price_per_kg)} {filament.currency}/kg "
            f"{filament.material}{' (estimate)' if filament.estimate else ''}; "
            "filament only, no machine time"
        )
        notes.append(_mass_source_note(cad))
        hours = print_hours(robot, cad)
        if hours is not None:
            notes.append(
                f"print time (PrusaSlicer estimate): {cad.lower.name} "
                f"{_h(cad.lower.print_time_s)} + {cad.upper.name} {_h(cad.upper.print_time_s)} "
                f"per module, {hours:.1f} h for {robot.module_count} modules"
            )
        if cad.fasteners:
            notes.append(
                "module and link fasteners: from the CAD's fastener list (parts.json "
                "'fasteners'): each module's tab and pivot screws, and per link the four "
                "screws of the face joined to the other module's back; each line names "
                "the CAD positions its count comes from"
            )
        else:
            notes.append(
                f"module fasteners: {cad.screw_count} M3 screws with nut and washer "
                "(CAD screw count); link fasteners: 4 M3x16 screws and nuts per link"
            )
        notes.append(f"price breaks for {quantity} robot(s), on each item's total order quantity")
    notes.append(f"control board parts: {board.source}")
    if pricing == "catalog":
        from hormodular.bom.sources import board_placement

        notes.append(board_placement(servo_source or servo))
    notes.append("lines marked (estimate) are estimates, not quotes")
    return tuple(notes)


def _printed_parts(robot: RobotFacts, cad: CadFacts | None) -> dict[str, Any] | None:
    if cad is None:
        return None
    hours = print_hours(robot, cad)
    return {
        "mass_source": cad.mass_source,
        "source": cad.source,
        "lower_g": float(cad.lower.mass_g),
        "upper_g": float(cad.upper.mass_g),
        "print_time_s": None if hours is None else float(hours * 3600),
    }


def _mass_source_note(cad: CadFacts) -> str:
    if cad.mass_source == "slicer":
        return f"printed-part masses: slicer ({cad.source})"
    return (
        "printed-part masses: CAD estimate (volume x 1.24 g/cm3 x 0.75 solid); give a print "
        "plan (--print-plan, or --slice with PrusaSlicer installed) for the slicer's grams"
    )


def print_hours(robot: RobotFacts, cad: CadFacts | None) -> Decimal | None:
    """Printing hours of all printed halves of one robot, when a slicer timed them."""
    if cad is None or cad.lower.print_time_s is None or cad.upper.print_time_s is None:
        return None
    seconds = (cad.lower.print_time_s + cad.upper.print_time_s) * robot.module_count
    return seconds / Decimal(3600)


def _h(seconds: Decimal | None) -> str:
    minutes = round((seconds or Decimal(0)) / 60)
    return f"{minutes // 60} h {minutes % 60:02d} min"
