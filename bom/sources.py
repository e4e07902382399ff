"""Where the BOM's facts come from: the robot description, the CAD, the PCB project.

Each function converts another folder's output into the small records of
:mod:`hormodular.bom.compose`, so the BOM depends on those folders in one place only.
"""

from __future__ import annotations

import importlib
import json
import logging
import math
import tempfile
from collections.abc import Mapping
from dataclasses import replace
from decimal import Decimal
from pathlib import Path
from typing import Any

from hormodular.bom.catalog import Catalog
from hormodular.bom.compose import BoardParts, CadFacts, PrintedPart, RobotFacts, item_part
from hormodular.bom.compose import kit_parts as _kit_parts
from hormodular.bom.errors import BomError
from hormodular.bom.money import decimal_from_float, parse_decimal
from hormodular.bom.tree import BomPart

log = logging.getLogger("hormodular.bom")


def robot_facts(name_or_path: str) -> RobotFacts:
    """Module, link and joint counts of a bundled robot or robot file.

    Raises:
        RobotFileError: unknown robot or bad file (from ``hormodular.robots``).
    """
    robot = _api("hormodular.robots", "load_robot")(name_or_path)
    return RobotFacts(
        name=robot.name,
        module_count=len(robot.modules),
        link_count=len(robot.links),
        joint_count=robot.joint_count,
    )


def bundled_robots() -> list[str]:
    """Names of the robots shipped with hormodular."""
    return list(_api("hormodular.robots", "bundled_robot_names")())


def builtin_servos() -> list[str]:
    """Names of the servos the CAD knows."""
    return list(_api("hormodular.cad", "builtin_servos")())


def cad_facts(servo: str, *, parts_json: Path | None = None) -> CadFacts:
    """Printed-part masses and screw count of ``servo``'s module.

    ``servo`` is a built-in servo name or a servo file. Reads ``parts_json`` when given
    and present; otherwise builds the parts with ``hormodular.cad`` into a temporary
    folder. The upper half is the heaviest horn variant (the BOM prices the dearest one).
    """
    if parts_json is not None and parts_json.is_file():
        try:
            data = json.loads(parts_json.read_text(encoding="utf-8"))
        except (OSError, json.JSONDecodeError) as error:
            raise BomError(f"cannot read parts.json: {error}", source=str(parts_json)) from None
        source = str(parts_json)
    else:
        data = _build_parts(servo)
        source = f"hormodular.cad build of {servo}"
    name = servo_name(servo)
    return cad_facts_from_parts(data, servo=name, source=source, servo_source=servo)


def servo_name(servo: str) -> str:
    """The name of a built-in servo or of the servo a servo file describes."""
    if servo in builtin_servos():
        return servo
    return str(_api("hormodular.cad", "load_servo")(servo).name)


def cad_facts_from_parts(
    data: Mapping[str, Any], *, servo: str, source: str, servo_source: str | None = None
) -> CadFacts:
    """:class:`CadFacts` from a ``parts.json`` mapping (issue #3 schema).

    ``servo_source`` is where the servo is described (its name or file; default ``servo``).
    """
    if data.get("servo") not in (None, servo):
        raise BomError(
            f"parts.json is for servo {data.get('servo')!r}, not {servo!r}", source=source
        )
    parts = data.get("parts")
    if not isinstance(parts, list):
        raise BomError("parts.json has no parts list", source=source, field="parts")
    halves: dict[str, PrintedPart] = {}
    for i, part in enumerate(parts):
        try:
            name = str(part["name"])
            mass = decimal_from_float(part["mass_g"])
        except (KeyError, TypeError, ValueError):
            raise BomError(
                "part needs name and mass_g", source=source, field=f"parts[{i}]"
            ) from None
        halves[name] = PrintedPart(name=name, mass_g=mass)
    uppers = [p for n, p in halves.items() if n.startswith("upper")]
    if "lower" not in halves or not uppers:
        raise BomError("parts.json needs a lower and an upper part", source=source, field="parts")
    upper = max(uppers, key=lambda p: (p.mass_g, p.name))
    screw_count = _screw_count(data, servo_source or servo, source)
    density, solid_fraction = _material(data, source)
    return CadFacts(
        servo=servo,
        lower=halves["lower"],
        upper=upper,
        screw_count=screw_count,
        source=source,
        density_g_cm3=density,
        solid_fraction=solid_fraction,
    )


def plan_facts(cad: CadFacts, plan: Path) -> CadFacts:
    """``cad`` with the printed halves weighed and timed by PrusaSlicer, from a print
    plan (``hormodular cad print``'s print.json, or the folder holding it).

    The lower half is the plan's ``lower``; the upper the heaviest ``upper-*`` in it.

    Raises:
        BomError: unreadable file, another servo, or no lower/upper part in it.
    """
    path = plan / "print.json" if plan.is_dir() else plan
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as error:
        raise BomError(f"cannot read the print plan: {error}", source=str(path)) from None
    if not isinstance(data, Mapping):
        raise BomError("a print plan is a JSON object", source=str(path))
    if data.get("servo") != cad.servo:
        raise BomError(
            f"the print plan is for servo {data.get('servo')!r}, not {cad.servo!r}",
            source=str(path),
            field="servo",
        )
    raw_slicer = data.get("slicer")
    slicer = raw_slicer if isinstance(raw_slicer, Mapping) else {}
    label = f"{slicer.get('name', 'slicer')} {slicer.get('version', '')} print plan {path}"
    return plan_parts_facts(cad, data.get("parts"), source=label.replace("  ", " "))


def plan_parts_facts(cad: CadFacts, parts: Any, *, source: str) -> CadFacts:
    """``cad`` with lower/upper replaced by the ``parts`` records of a print plan."""
    if not isinstance(parts, list):
        raise BomError("the print plan has no parts list", source=source, field="parts")
    halves: dict[str, PrintedPart] = {}
    for i, part in enumerate(parts):
        try:
            name = str(part["name"])
            halves[name] = PrintedPart(
                name=name,
                mass_g=decimal_from_float(part["filament_g"]),
                print_time_s=decimal_from_float(part["print_time_s"]),
            )
        except (KeyError, TypeError, ValueError):
            raise BomError(
                "part needs name, filament_g and print_time_s", source=source, field=f"parts[{i}]"
            ) from None
    uppers = [p for n, p in halves.items() if n.startswith("upper")]
    if "lower" not in halves or not uppers:
        raise BomError("the print plan needs a lower and an upper part", source=source)
    return replace(
        cad,
        lower=halves["lower"],
        upper=max(uppers, key=lambda p: (p.mass_g, p.name)),
        source=source,
        density_g_cm3=None,
        solid_fraction=None,
        mass_source="slicer",
    )


def sliced_facts(cad: CadFacts, servo_source: str | None = None) -> CadFacts:
    """``cad`` weighed by slicing the lower and default upper half with PrusaSlicer now;
    ``cad`` unchanged (CAD estimate) when PrusaSlicer is not installed.

    ``servo_source`` is the servo's name or file (default: ``cad.servo``, a built-in name).
    """
    slicer_error = _api("hormodular.cad", "SlicerError")
    servo = _api("hormodular.cad", "load_servo")(servo_source or cad.servo)
    pcb = _api("hormodular.cad", "load_pcb")(servo.default_pcb)
    try:
        parts = _api("hormodular.cad.printplan", "slice_module_parts")(servo, pcb)
    except slicer_error as error:
        if "not found" not in error.message:
            raise
        log.warning("printed-part masses from the CAD estimate: %s", error.message)
        return cad
    return plan_parts_facts(cad, parts["parts"], source=parts["source"])


def _screw_count(data: Mapping[str, Any], servo: str, source: str) -> int:
    raw_module = data.get("module")
    module = raw_module if isinstance(raw_module, Mapping) else {}
    for value in (data.get("screw_count"), module.get("screw_count")):
        if value is not None:
            if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                raise BomError("screw_count must be a whole number", source=source)
            return value
    module_class = _api("hormodular.cad", "REPYModule")
    servo_spec = _api("hormodular.cad", "load_servo")(servo)
    pcb = _api("hormodular.cad", "load_pcb")(str(data.get("pcb") or servo_spec.default_pcb))
    return int(module_class(servo_spec, pcb).screw_count)


def _material(data: Mapping[str, Any], source: str) -> tuple[Decimal | None, Decimal | None]:
    """``(density_g_cm3, solid_fraction)`` the CAD weighed the parts with, when it says."""
    material = data.get("material")
    if not isinstance(material, Mapping):
        return None, None
    values: list[Decimal | None] = []
    for key in ("density_g_cm3", "solid_fraction"):
        value = material.get(key)
        if value is None:
            values.append(None)
            continue
        if isinstance(value, bool) or not isinstance(value, int | float) or value <= 0:
            raise BomError("must be a positive number", source=source, field=f"material.{key}")
        values.append(decimal_from_float(value))
    return values[0], values[1]


def _build_parts(servo: str) -> dict[str, Any]:
    """``servo``'s parts.json on its default board, as ``hormodular build`` makes it."""
    servo_spec = _api("hormodular.cad", "load_servo")(servo)
    pcb = _api("hormodular.cad", "load_pcb")(servo_spec.default_pcb)
    build_parts = _api("hormodular.cad", "build_parts")
    with tempfile.TemporaryDirectory(prefix="hormodular-bom-cad-") as tmp:
        log.info("building the CAD parts of %s to weigh them", servo)
        return dict(build_parts(servo_spec, pcb, Path(tmp)))


def board_parts(catalog: Catalog, *, pricing: str) -> BoardParts:
    """The parts of one control board: the one place that decides their source.

    Thesis pricing: appendix A's itemisation. Catalog pricing: the KiCad project's
    BOM through ``hormodular.pcb.board_bom()`` when that exists (plus the bare PCB),
    else the catalog's ``control-board`` kit (appendix A with one PCB per board).
    """
    if pricing == "thesis":
        kit = catalog.kit("control-board-thesis")
        return BoardParts(_kit_parts(kit, catalog, pricing=pricing), kit.note or kit.name)
    rows = _pcb_board_bom()
    if rows is None:
        kit = catalog.kit("control-board")
        return BoardParts(_kit_parts(kit, catalog, pricing=pricing), kit.note or kit.name)
    extras = _kit_parts(catalog.kit("control-board-extras"), catalog, pricing=pricing)
    return BoardParts(
        (*pcb_board_parts(rows, catalog), *extras),
        "KiCad project BOM (hormodular.pcb.board_bom()) plus the bare PCB",
    )


def _pcb_board_bom() -> list[Any] | None:
    try:
        pcb = importlib.import_module("hormodular.pcb")
    except ImportError:
        return None
    board_bom = getattr(pcb, "board_bom", None)
    if board_bom is None:
        return None
    return list(board_bom())


def _row_value(row: Any, name: str) -> Any:
    value = row.get(name) if isinstance(row, Mapping) else getattr(row, name, None)
    return None if value in (None, "") else value


def pcb_board_parts(rows: list[Any], catalog: Catalog) -> tuple[BomPart, ...]:
    """Price the grouped lines of the PCB's BOM (``hormodular.pcb.BoardPart`` or mappings).

    A line is matched to the catalog by MPN, else by its appendix A line
    (``thesis_line``; a substitute part is then priced as the part it replaces, and
    its line says so). Headers cut from a pin strip (``pins`` > 0) are counted in
    whole strips of the item's ``pins_per_unit`` pins.

    Raises:
        BomError: a line has no catalog price (named by reference and MPN).
    """
    parts: list[BomPart] = []
    strip_pins: dict[str, int] = {}
    for row in rows:
        reference = str(_row_value(row, "reference") or _row_value(row, "references") or "?")
        mpn = _row_value(row, "mpn")
        thesis_line = _row_value(row, "thesis_line")
        item = catalog.item_by_mpn(str(mpn)) if mpn is not None else None
        substitute = False
        if item is None and thesis_line is not None:
            item = catalog.item_by_thesis_code(str(thesis_line))
            substitute = item is not None
        if item is None:
            raise BomError(
                f"board part {reference} (MPN {mpn}) has no price in the catalog",
                source=catalog.source,
                field=str(mpn or reference),
            )
        try:
            quantity = parse_decimal(_row_value(row, "quantity"), what="quantity")
        except ValueError as error:
            raise BomError(
                str(error), source="hormodular.pcb.board_bom()", field=reference
            ) from None
        if quantity <= 0 or quantity != quantity.to_integral_value():
            raise BomError("quantity must be a whole number > 0", field=reference)
        pins = int(_row_value(row, "pins") or 0)
        if pins and item.pins_per_unit:
            strip_pins[item.id] = strip_pins.get(item.id, 0) + pins * int(quantity)
            continue
        part = item_part(item, quantity, catalog=catalog, pricing="catalog")
        if substitute:
            part = replace(
                part,
                name=f"{mpn} ({reference}), priced as {item.name}",
                basis=f"{part.basis}; substitute for appendix A {thesis_line}",
            )
        parts.append(part)
    for item_id, pins in strip_pins.items():
        item = catalog.item(item_id)
        assert item.pins_per_unit is not None
        strips = Decimal(math.ceil(pins / item.pins_per_unit))
        part = item_part(item, strips, catalog=catalog, pricing="catalog")
        parts.append(replace(part, basis=f"{part.basis}; {pins} header pins cut from strips"))
    return tuple(parts)


#: The board of pcb/project (the SkyMegaSMD-style control board) is this CAD outline.
CONTROL_BOARD_OUTLINE = "skymega"


def board_placement(servo: str) -> str:
    """Which board a robot of ``servo`` modules carries and where it sits, in words."""
    servo_spec = _api("hormodular.cad", "load_servo")(servo)
    outline = _api("hormodular.cad", "load_pcb")(servo_spec.default_pcb)
    main = _api("hormodular.cad", "load_pcb")(CONTROL_BOARD_OUTLINE)
    board = (
        f"the control board priced here is the SkyMegaSMD-style board of pcb/project "
        f"({main.side_mm:g} x {main.side_mm:g} mm)"
    )
    if outline.name == main.name:
        return f"{board}; it screws onto the base of a {servo_spec.name} module"
    return (
        f"{board}; {servo_spec.name} modules are built around the {outline.side_mm:g} mm "
        f"{outline.name} outline, which has no PCB of its own and is too small for the "
        "control board: the boards ride outside the modules (on top of a module or on a "
        "tether), wired to the servos"
    )


def _api(module: str, name: str) -> Any:
    """``module.name``, or a BomError saying that part of hormodular is not installed."""
    try:
        value = getattr(importlib.import_module(module), name, None)
    except ImportError as error:
        raise BomError(f"{module} cannot be imported: {error}", field=name) from None
    if value is None:
        raise BomError(f"{module} has no {name} (that part of hormodular is not installed)")
    return value
