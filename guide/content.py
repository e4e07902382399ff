"""What the guide says, gathered from the project's sources (no HTML here).

* print: the print plan's ``print.json`` (PrusaSlicer's grams, plates and hours) when
  there is one, else the CAD's part masses from ``parts.json`` (no plates or hours);
* buy: the BOM report (:func:`hormodular.bom.bom_report`, catalog pricing, the CAD's
  fastener hardware);
* tools: the drivers the robot's fasteners need (:mod:`hormodular.guide.hardware`);
* module: the assembly sequence (:mod:`hormodular.guide.assembly`);
* connections: the build order (:mod:`hormodular.guide.order`) with each link's screws;
* wiring: :mod:`hormodular.guide.wiring`; gait: :func:`hormodular.sim.gaits.default_gait`.
"""

from __future__ import annotations

from dataclasses import dataclass
from decimal import ROUND_HALF_UP, Decimal
from typing import Any

import numpy as np

from hormodular.bom.money import format_money, format_quantity
from hormodular.bom.render import item_label
from hormodular.cad.printplan import robot_part_counts
from hormodular.guide.assembly import AssemblyStep, LinkScrews, link_screws, module_steps
from hormodular.guide.hardware import Tool, tools_for
from hormodular.guide.order import Connection, build_order
from hormodular.guide.wiring import Wiring, robot_wiring

#: Shopping-list totals are shown to the cent (the BOM report keeps them exact).
CENT = Decimal("0.01")

#: World directions of a module's top, in words (the robot stands on the XY plane).
_WORLD_UP = {
    (2, 1): "top up",
    (2, -1): "upside down",
    (0, 1): "top toward +X",
    (0, -1): "top toward −X",
    (1, 1): "top toward +Y",
    (1, -1): "top toward −Y",
}


@dataclass(frozen=True)
class PrintPart:
    """One printed part: copies needed and what one copy costs."""

    name: str
    count: int
    grams: float
    hours: float | None
    cad_grams: float
    supports: str | None
    file: str


@dataclass(frozen=True)
class Plate:
    """One build plate of a print plan (files relative to the guide's folder)."""

    index: int
    parts: tuple[str, ...]
    grams: float
    hours: float
    gcode: str
    model: str
    picture: str


@dataclass(frozen=True)
class PrintSummary:
    """What to print, and where the figures come from (``"slicer"`` or ``"cad"``)."""

    source: str
    source_text: str
    parts: tuple[PrintPart, ...]
    plates: tuple[Plate, ...]
    total_grams: float
    total_hours: float | None


@dataclass(frozen=True)
class BuyLine:
    """One line of the shopping list."""

    assembly: str
    item: str
    quantity: str
    total: str


@dataclass(frozen=True)
class Joining:
    """A connection of the build order with its screws."""

    connection: Connection
    screws: LinkScrews
    world: str


@dataclass(frozen=True)
class GuideContent:
    """Everything the guide page says about one robot built from one servo and board."""

    robot: str
    robot_arg: str
    description: str
    servo: str
    pcb: str
    horn: str
    module_count: int
    root: int
    root_world: str
    joinings: tuple[Joining, ...]
    module_steps: tuple[AssemblyStep, ...]
    tools: tuple[Tool, ...]
    wiring: Wiring
    printing: PrintSummary
    buy: tuple[BuyLine, ...]
    total: str
    currency: str
    gait_description: str
    gait_file: str
    frequency_hz: float


def world_words(rotation: np.ndarray) -> str:
    """Where a module's top points in the world, in words."""
    up = np.asarray(rotation, float) @ np.array([0.0, 0.0, 1.0])
    axis = int(np.argmax(np.abs(up)))
    return _WORLD_UP[(axis, 1 if up[axis] > 0 else -1)]


def print_summary(
    counts: dict[str, int], parts_json: dict[str, Any], plan: dict[str, Any] | None
) -> PrintSummary:
    """The print table from a print plan (``print.json``) or, without one, the CAD."""
    cad = {p["name"]: float(p["mass_g"]) for p in parts_json["parts"]}
    if plan is None:
        parts = tuple(
            PrintPart(name, n, cad[name], None, cad[name], None, f"parts/{name}.stl")
            for name, n in counts.items()
        )
        return PrintSummary(
            "cad",
            "CAD estimates: volume × 1.24 g/cm³ × 0.75 solid (PrusaSlicer was not used, so "
            "there are no plates or print hours; hormodular cad print makes them)",
            parts,
            (),
            round(sum(p.grams * p.count for p in parts), 2),
            None,
        )
    sliced = {p["name"]: p for p in plan["parts"]}
    parts = tuple(
        PrintPart(
            name,
            n,
            float(sliced[name]["filament_g"]),
            float(sliced[name]["print_time_s"]) / 3600,
            cad[name],
            (sliced[name].get("supports") or {}).get("reason"),
            f"parts/{name}.stl",
        )
        for name, n in counts.items()
    )
    plates = tuple(
        Plate(
            index,
            tuple(p["parts"]),
            float(p["filament_g"]),
            float(p["print_time_s"]) / 3600,
            f"print/{p['gcode']}",
            f"print/{p['file']}",
            f"print/{p['picture']}",
        )
        for index, p in enumerate(plan["plates"], start=1)
    )
    slicer = plan["slicer"]
    return PrintSummary(
        "slicer",
        f"{slicer['name']} {slicer['version']} print plan (hormodular cad print, the "
        "bundled profile): grams and hours from the G-code summaries",
        parts,
        plates,
        float(plan["total"]["filament_g"]),
        float(plan["total"]["print_time_s"]) / 3600,
    )


def buy_lines(report: Any) -> tuple[BuyLine, ...]:
    """The BOM's lines for a shopping list; the control board's parts as one line."""

    lines, board = [], []
    for line in report.priced.lines:
        if line.assembly == "control board":
            board.append(line)
            continue
        lines.append(
            BuyLine(
                line.assembly,
                item_label(line.item, line.estimate),
                format_quantity(line.quantity),
                format_money(line.total.quantize(CENT, rounding=ROUND_HALF_UP)),
            )
        )
    if board:
        boards = next(a for a in report.priced.assemblies if a.name == "control board")
        lines.append(
            BuyLine(
                "control board",
                f"control board: PCB and {len(board)} part lines (see bom.html)",
                str(boards.quantity),
                format_money(boards.total),
            )
        )
    return tuple(lines)


def _sequence(parts_json: dict[str, Any], horn: str) -> dict[str, Any]:
    """The CAD's assembly sequence for ``horn`` (``parts.json`` ``assembly``)."""
    from hormodular.guide.errors import GuideError

    for entry in parts_json.get("assembly", []):
        if entry.get("horn") == horn:
            return entry
    raise GuideError(
        f"no assembly sequence for horn {horn!r}", source="parts.json", field="assembly"
    )


def gather(
    robot: Any,
    robot_arg: str,
    module: Any,
    parts_json: dict[str, Any],
    plan: dict[str, Any] | None,
    report: Any,
    gait: tuple[str, str, float],
) -> GuideContent:
    """Collect the guide's content for ``robot`` built from the CAD ``module``."""

    fasteners = module.fasteners()
    root, order = build_order(robot)
    joinings = []
    used = [f for f in fasteners if f.connector is None]
    for step in order:
        screws = link_screws(
            fasteners, step.parent, step.parent_connector, step.child, step.child_connector
        )
        used += [f for f in fasteners if f.connector == screws.face]
        world = world_words(robot.modules[step.child].rotation)
        joinings.append(Joining(step, screws, world))
    horn = module.servo.horns[0].name
    buy = buy_lines(report)
    return GuideContent(
        robot=robot.name,
        robot_arg=robot_arg,
        description=str(robot.metadata.get("description", "")),
        servo=module.servo.name,
        pcb=module.pcb.name,
        horn=horn,
        module_count=robot.module_count,
        root=root,
        root_world=world_words(robot.modules[root].rotation),
        joinings=tuple(joinings),
        module_steps=tuple(module_steps(_sequence(parts_json, horn), fasteners, module.servo.name)),
        tools=tuple(tools_for(used)),
        wiring=robot_wiring(robot.joint_count),
        printing=print_summary(robot_part_counts(robot, module.servo), parts_json, plan),
        buy=buy,
        total=format_money(report.total),
        currency=report.currency,
        gait_description=gait[0],
        gait_file=gait[1],
        frequency_hz=gait[2],
    )
