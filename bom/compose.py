"""Compose the BOM tree of a robot from its description, the CAD and the catalog.

robot -> modules (one per module of the robot file) -> printed halves, servo,
fasteners; control boards (one per 8 joints) -> board parts; shared items (one set per
robot, plus the M3 screws and nuts of every link between two modules).

Two pricings:

``thesis``
    appendix A exactly: flat 1.50 per printed half, the thesis' module hardware and
    per-board itemisation, its shared items (40 screws and nuts), thesis unit prices,
    no price breaks.
``catalog``
    printed halves priced from the CAD mass (``parts.json``) x filament price, module
    fasteners from the CAD's screw count, link fasteners from the robot's link count,
    the board from the PCB project's BOM when available, catalog price breaks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from decimal import Decimal

from hormodular.bom.catalog import Catalog, CatalogItem, Kit
from hormodular.bom.errors import BomError
from hormodular.bom.money import format_money
from hormodular.bom.tree import BomAssembly, BomPart

PRICINGS = ("catalog", "thesis")
#: The servo appendix A priced; thesis pricing knows no other.
THESIS_SERVO = "futaba3003s"
#: Servo outputs of one control board (pins 8-11, A0-A3).
JOINTS_PER_BOARD = 8

MODULE = "module"
BOARD = "control board"
SHARED = "shared items"


@dataclass(frozen=True)
class RobotFacts:
    """What the BOM needs from a robot description."""

    name: str
    module_count: int
    link_count: int
    joint_count: int
    #: ``(connector, remote connector)`` of every link (0 front, 1 right, 2 back, 3 left).
    links: tuple[tuple[int, int], ...] = ()

    @property
    def board_count(self) -> int:
        """Control boards: one per :data:`JOINTS_PER_BOARD` joints (7 -> 1, 9 -> 2)."""
        return boards_for(self.joint_count)


@dataclass(frozen=True)
class PrintedPart:
    """One printed half: its name, mass in grams and (from a slicer) print time."""

    name: str
    mass_g: Decimal
    print_time_s: Decimal | None = None


@dataclass(frozen=True)
class CadFastener:
    """One fastener of the CAD's list (``parts.json`` ``fasteners``), as catalog items.

    Attributes:
        name: its position (``tab-0``, ``pivot``, ``connector-1-hole-2``).
        screw: catalog item id of the screw (``iso7380-m3x12``).
        nut: catalog item id of its nut, or ``None``.
        washer: catalog item id of its washer, or ``None``.
        connector: the connector face it joins (0..3), ``None`` for the module's own.
    """

    name: str
    screw: str
    nut: str | None
    washer: str | None
    connector: int | None


@dataclass(frozen=True)
class CadFacts:
    """What the BOM needs from the CAD of one servo's module."""

    servo: str
    lower: PrintedPart
    upper: PrintedPart
    screw_count: int
    source: str
    density_g_cm3: Decimal | None = None
    solid_fraction: Decimal | None = None
    fasteners: tuple[CadFastener, ...] = ()
    #: ``"cad"`` (volume x density x solid fraction) or ``"slicer"`` (PrusaSlicer's grams).
    mass_source: str = "cad"

    @property
    def mass_label(self) -> str:
        """``CAD mass`` or ``slicer mass``: what the printed halves' grams are."""
        return "slicer mass" if self.mass_source == "slicer" else "CAD mass"

    @property
    def material_note(self) -> str:
        """How the parts were weighed, in words."""
        if self.mass_source == "slicer":
            return "PrusaSlicer's filament grams"
        if self.density_g_cm3 is None:
            return "CAD mass as parts.json states it"
        fraction = "" if self.solid_fraction is None else f", solid fraction {self.solid_fraction}"
        return f"CAD mass at {self.density_g_cm3} g/cm3{fraction}"

    def priced_mass_g(self, half: PrintedPart, filament_density_g_cm3: Decimal) -> Decimal:
        """``half``'s mass in the catalog's filament (rescaled when the densities differ)."""
        if self.density_g_cm3 is None or self.density_g_cm3 == filament_density_g_cm3:
            return half.mass_g
        return half.mass_g * filament_density_g_cm3 / self.density_g_cm3


@dataclass(frozen=True)
class BoardParts:
    """The parts of one control board and where the list came from."""

    parts: tuple[BomPart, ...]
    source: str


def boards_for(joint_count: int) -> int:
    """Number of control boards for ``joint_count`` joints (at least one)."""
    if joint_count < 1:
        raise BomError("a robot needs at least one joint", field="joints")
    return math.ceil(joint_count / JOINTS_PER_BOARD)


def kit_parts(kit: Kit, catalog: Catalog, *, pricing: str) -> tuple[BomPart, ...]:
    """The parts of ``kit`` priced for ``pricing``."""
    return tuple(
        item_part(catalog.item(p.item), p.quantity, catalog=catalog, pricing=pricing)
        for p in kit.parts
    )


def item_part(item: CatalogItem, quantity: Decimal, *, catalog: Catalog, pricing: str) -> BomPart:
    """A leaf for ``quantity`` of ``item``: thesis price fixed, or catalog breaks later."""
    if pricing == "thesis":
        if item.thesis_price is None:
            raise BomError(
                f"item {item.id!r} has no thesis_price (appendix A does not list it)",
                source=catalog.source,
                field=item.id,
            )
        return BomPart(
            item_id=item.id,
            name=item.name,
            quantity=quantity,
            basis=f"thesis appendix A {item.thesis_code}",
            unit_price=item.thesis_price,
        )
    return BomPart(
        item_id=item.id,
        name=item.name,
        quantity=quantity,
        basis=f"catalog, {item.price_date.isoformat()}",
        estimate=item.estimate,
    )


def printed_part(half: PrintedPart, label: str, catalog: Catalog, cad: CadFacts) -> BomPart:
    """A printed half priced from its mass (CAD or slicer) at the catalog's filament price."""
    filament = catalog.filament
    mass = cad.priced_mass_g(half, filament.density_g_cm3)
    shown = mass.quantize(Decimal("0.1"))
    return BomPart(
        item_id=f"printed:{half.name}",
        name=f"{label} ({half.name}, {shown} g {filament.material})",
        quantity=Decimal(1),
        basis=(
            f"{cad.mass_label} {mass.quantize(Decimal('0.001'))} g x {filament.material} "
            f"{format_money(filament.price_per_kg)} {filament.currency}/kg"
        ),
        unit_price=filament.price_of_mass(mass),
        estimate=filament.estimate,
    )


def module_assembly(
    *, servo: str, pricing: str, catalog: Catalog, cad: CadFacts | None, count: int
) -> BomAssembly:
    """``count`` modules: printed halves, servo and fasteners."""
    servo_item = catalog.servo_item(servo)
    if pricing == "thesis":
        halves = kit_parts_by_id(("repy-upper-printed", "repy-lower-printed"), catalog, pricing)
        fasteners = kit_parts(catalog.kit("module-fasteners-thesis"), catalog, pricing=pricing)
        note = "appendix A 1.1: flat 1.50 per printed half"
    else:
        if cad is None:
            raise BomError("catalog pricing needs the CAD parts of the servo", field=servo)
        if cad.servo != servo:
            raise BomError(f"the CAD facts are for servo {cad.servo!r}", field=servo)
        halves = (
            printed_part(cad.upper, "Upper half", catalog, cad),
            printed_part(cad.lower, "Lower half", catalog, cad),
        )
        own = [f for f in cad.fasteners if f.connector is None]
        if own:
            fasteners = fastener_parts(own, catalog, where="per module")
            note = (
                f"printed halves from the {cad.mass_label} ({cad.source}); "
                f"{len(own)} module screws from the CAD's fastener list"
            )
        else:
            per_screw = catalog.kit("module-fasteners")
            fasteners = tuple(
                item_part(
                    catalog.item(p.item),
                    p.quantity * cad.screw_count,
                    catalog=catalog,
                    pricing=pricing,
                )
                for p in per_screw.parts
                if cad.screw_count
            )
            note = (
                f"printed halves from the {cad.mass_label} ({cad.source}); "
                f"{cad.screw_count} M3 screws (CAD screw_count)"
            )
    servo_part = item_part(servo_item, Decimal(1), catalog=catalog, pricing=pricing)
    return BomAssembly(
        name=MODULE,
        quantity=count,
        children=(
            BomAssembly("printed halves", 1, halves),
            BomAssembly("servo", 1, (servo_part,)),
            BomAssembly("fasteners", 1, fasteners),
        ),
        note=note,
    )


def kit_parts_by_id(
    item_ids: tuple[str, ...], catalog: Catalog, pricing: str
) -> tuple[BomPart, ...]:
    """One of each catalog item in ``item_ids``."""
    return tuple(
        item_part(catalog.item(i), Decimal(1), catalog=catalog, pricing=pricing) for i in item_ids
    )


def fastener_parts(
    fasteners: list[CadFastener], catalog: Catalog, *, where: str, times: int = 1
) -> tuple[BomPart, ...]:
    """One line per catalog item of ``fasteners`` (screws, nuts, washers), counted.

    Each line's basis names the CAD positions its count comes from.

    Raises:
        BomError: a fastener whose screw, nut or washer has no catalog item.
    """
    counts: dict[str, list[str]] = {}
    for fastener in fasteners:
        for item_id in (fastener.screw, fastener.nut, fastener.washer):
            if item_id is not None:
                counts.setdefault(item_id, []).append(fastener.name)
    parts = []
    for item_id, names in counts.items():
        try:
            item = catalog.item(item_id)
        except BomError:
            raise BomError(
                f"the CAD's fastener {names[0]} needs catalog item {item_id!r}, which has no price",
                source=catalog.source,
                field=item_id,
            ) from None
        part = item_part(item, Decimal(len(names) * times), catalog=catalog, pricing="catalog")
        positions = ", ".join(sorted(set(names)))
        basis = f"{part.basis}; CAD fasteners {positions} {where}"
        parts.append(replace(part, basis=basis))
    return tuple(parts)


def link_fasteners(robot: RobotFacts, cad: CadFacts, catalog: Catalog) -> tuple[BomPart, ...]:
    """The screws of every link, from the CAD's connector fasteners.

    A link joins some face to another module's back face; its four screws are the
    CAD's entries of that face (``connector`` 0, 1 or 3; 2 for back to back).

    Raises:
        BomError: a link between two faces neither of which is a back face.
    """
    by_face: dict[int, int] = {}
    for local, remote in robot.links:
        if 2 not in (local, remote):
            raise BomError(
                f"a link joins connectors {local} and {remote}; the CAD's fastener plan "
                "covers links to a back face (2) only",
                source=robot.name,
                field="links",
            )
        face = local if remote == 2 else remote
        by_face[face] = by_face.get(face, 0) + 1
    parts: dict[str, BomPart] = {}
    for face, count in sorted(by_face.items()):
        entries = [f for f in cad.fasteners if f.connector == face]
        if not entries:
            raise BomError(f"the CAD lists no fasteners for connector {face}", source=cad.source)
        for part in fastener_parts(
            entries, catalog, where=f"x {count} links to face {face}", times=count
        ):
            if part.item_id in parts:
                old = parts[part.item_id]
                cad_basis = part.basis.split("; ", 1)[1]
                part = replace(
                    old, quantity=old.quantity + part.quantity, basis=f"{old.basis}; {cad_basis}"
                )
            parts[part.item_id] = part
    return tuple(parts.values())


def shared_assembly(
    robot: RobotFacts, *, pricing: str, catalog: Catalog, cad: CadFacts | None = None
) -> BomAssembly:
    """One set of shared items per robot (plus link fasteners for catalog pricing)."""
    if pricing == "thesis":
        parts = kit_parts(catalog.kit("shared-thesis"), catalog, pricing=pricing)
        return BomAssembly(SHARED, 1, parts, note="appendix A 1.3 as listed (40 screws and nuts)")
    parts = kit_parts(catalog.kit("shared"), catalog, pricing=pricing)
    children: tuple[BomAssembly | BomPart, ...] = parts
    if cad is not None and cad.fasteners and robot.links:
        hardware = link_fasteners(robot, cad, catalog)
        children = (*parts, BomAssembly("link fasteners", 1, hardware))
        note = f"{robot.link_count} links, screws from the CAD's connector fasteners"
        return BomAssembly(SHARED, 1, children, note=note)
    link_kit = kit_parts(catalog.kit("link-fasteners"), catalog, pricing=pricing)
    if robot.link_count:
        children = (*parts, BomAssembly("link fasteners", robot.link_count, link_kit))
    return BomAssembly(
        SHARED, 1, children, note=f"{robot.link_count} links x 4 M3x16 screws and nuts"
    )


def robot_tree(
    robot: RobotFacts,
    *,
    servo: str,
    pricing: str,
    catalog: Catalog,
    quantity: int,
    board: BoardParts,
    cad: CadFacts | None = None,
) -> BomAssembly:
    """The BOM tree for ``quantity`` robots (the root's quantity).

    Raises:
        BomError: unknown pricing, bad quantity, a servo the catalog does not price,
            thesis pricing of another servo than the thesis', or a missing price.
    """
    if pricing not in PRICINGS:
        raise BomError(f"unknown pricing {pricing!r}; use one of {', '.join(PRICINGS)}")
    if quantity < 1:
        raise BomError("quantity must be at least 1", field="--quantity")
    if pricing == "thesis" and servo != THESIS_SERVO:
        raise BomError(
            f"thesis pricing covers only the thesis' servo {THESIS_SERVO}; "
            "use --pricing catalog for other servos",
            field=servo,
        )
    modules = module_assembly(
        servo=servo, pricing=pricing, catalog=catalog, cad=cad, count=robot.module_count
    )
    boards = BomAssembly(BOARD, robot.board_count, board.parts, note=board.source)
    shared = shared_assembly(robot, pricing=pricing, catalog=catalog, cad=cad)
    return BomAssembly(robot.name, quantity, (modules, boards, shared))
