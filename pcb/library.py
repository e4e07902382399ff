"""The project's own KiCad library: the symbols and footprints the board uses.

Copied from the installed KiCad 9 libraries (``kicad-symbols``, ``kicad-footprints``) so the
project opens and checks the same way on any machine, plus the mounting-hole footprint made
from the CAD PCB description.
"""

from __future__ import annotations

import copy
import os
from dataclasses import dataclass
from pathlib import Path

from hormodular.pcb import sexpr
from hormodular.pcb.circuit import Circuit
from hormodular.pcb.errors import PcbError
from hormodular.pcb.sexpr import Atom, Expr

#: Nickname of the project library in sym-lib-table / fp-lib-table.
LIBRARY = "hormodular"
MOUNTING_HOLE = "MountingHole_NPTH"
POWER_FLAG = "power:PWR_FLAG"


def kicad_share() -> Path:
    """The KiCad library root (``KICAD_SHARE`` overrides ``/usr/share/kicad``)."""
    return Path(os.environ.get("KICAD_SHARE", "/usr/share/kicad"))


@dataclass(frozen=True)
class Pin:
    """A symbol pin: where it ends (symbol frame, mm, y up) and which way it points."""

    number: str
    name: str
    electrical_type: str
    x_mm: float
    y_mm: float
    angle_deg: float  # direction from the connection point into the symbol body


_symbol_cache: dict[tuple[Path, str], list[Expr]] = {}


def _top_level_symbol(path: Path, name: str) -> list[Expr] | None:
    """Parse only the one top-level symbol block of a (large) library file."""
    key = (path, name)
    if key not in _symbol_cache:
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as error:
            raise PcbError(f"cannot read KiCad library: {error}", source=str(path)) from error
        start = text.find(f'\n\t(symbol "{name}"\n')
        if start < 0:
            return None
        end = text.find('\n\t(symbol "', start + 1)
        block = text[start : end if end > 0 else text.rfind(")")]
        _symbol_cache[key] = sexpr.parse(block)
    return copy.deepcopy(_symbol_cache[key])


def library_symbol(lib_id: str) -> list[Expr]:
    """The symbol ``Library:Name`` with ``extends`` resolved, named ``Name``.

    Raises:
        PcbError: the library or the symbol is not installed.
    """
    library, name = lib_id.split(":", 1)
    path = kicad_share() / "symbols" / f"{library}.kicad_sym"
    if not path.is_file():
        raise PcbError(f"symbol library {library!r} not installed", source=str(path))
    found = _top_level_symbol(path, name)
    if found is None:
        raise PcbError(f"symbol {name!r} not in {library}", source=str(path))
    symbols = {name: found}
    parent_name = sexpr.find(found, "extends")
    if parent_name is not None:
        parent = _top_level_symbol(path, str(parent_name[1]))
        if parent is None:
            raise PcbError(f"parent symbol {parent_name[1]!r} not in {library}", source=str(path))
        symbols[str(parent_name[1])] = parent
    child = copy.deepcopy(symbols[name])
    parent_ref = sexpr.find(child, "extends")
    if parent_ref is None:
        return child
    parent = copy.deepcopy(symbols[str(parent_ref[1])])
    child_props = {str(p[1]): p for p in sexpr.find_all(child, "property")}
    flat: list[Expr] = [Atom("symbol"), name]
    for item in parent[2:]:
        if isinstance(item, list) and item[0] == "property" and str(item[1]) in child_props:
            flat.append(child_props.pop(str(item[1])))
        elif isinstance(item, list) and item[0] == "symbol":
            unit = copy.deepcopy(item)
            unit[1] = name + str(unit[1])[len(str(parent[1])) :]
            flat.append(unit)
        else:
            flat.append(item)
    # properties only the child has go after the inherited ones, before the units
    insert_at = max(i for i, it in enumerate(flat) if isinstance(it, list) and it[0] == "property")
    for prop in child_props.values():
        insert_at += 1
        flat.insert(insert_at, prop)
    return flat


def symbol_pins(symbol: list[Expr]) -> list[Pin]:
    """Every pin of a (flattened) symbol."""
    pins: list[Pin] = []
    for unit in sexpr.find_all(symbol, "symbol"):
        for pin in sexpr.find_all(unit, "pin"):
            at = sexpr.find(pin, "at")
            name = sexpr.find(pin, "name")
            number = sexpr.find(pin, "number")
            assert at is not None and name is not None and number is not None
            pins.append(
                Pin(
                    number=str(number[1]),
                    name=str(name[1]),
                    electrical_type=str(pin[1]),
                    x_mm=float(str(at[1])),
                    y_mm=float(str(at[2])),
                    angle_deg=float(str(at[3])),
                )
            )
    return pins


def check_pins(circuit: Circuit) -> None:
    """Every symbol pin has a net in the circuit and every listed pin exists.

    Raises:
        PcbError: naming the part and the pins that differ.
    """
    for part in circuit.parts:
        numbers = {pin.number for pin in symbol_pins(library_symbol(part.symbol))}
        listed = set(part.pins)
        if numbers != listed:
            raise PcbError(
                f"pins without a net {sorted(numbers - listed)}, unknown pins "
                f"{sorted(listed - numbers)}",
                source=circuit.name,
                field=part.reference,
            )


def footprint_source(lib_id: str) -> Path:
    """The installed ``.kicad_mod`` file of footprint ``Library:Name``."""
    library, name = lib_id.split(":", 1)
    path = kicad_share() / "footprints" / f"{library}.pretty" / f"{name}.kicad_mod"
    if not path.is_file():
        raise PcbError(f"footprint {name!r} not installed", source=str(path))
    return path


def mounting_hole_footprint(diameter_mm: float) -> list[Expr]:
    """A non-plated hole of ``diameter_mm`` with a courtyard 0.5 mm larger than the hole."""
    n = sexpr.num
    radius = diameter_mm / 2

    def circle(layer: str, r: float, width: float) -> list[Expr]:
        return [
            Atom("fp_circle"),
            [Atom("center"), n(0), n(0)],
            [Atom("end"), n(r), n(0)],
            [Atom("stroke"), [Atom("width"), n(width)], [Atom("type"), Atom("solid")]],
            [Atom("fill"), Atom("no")],
            [Atom("layer"), layer],
        ]

    def text(kind: str, value: str, y: float, layer: str) -> list[Expr]:
        return [
            Atom("property"),
            kind,
            value,
            [Atom("at"), n(0), n(y), n(0)],
            [Atom("layer"), layer],
            [Atom("hide"), Atom("yes")],
            [
                Atom("effects"),
                [Atom("font"), [Atom("size"), n(1), n(1)], [Atom("thickness"), n(0.15)]],
            ],
        ]

    return [
        Atom("footprint"),
        MOUNTING_HOLE,
        [Atom("version"), Atom("20241229")],
        [Atom("generator"), "hormodular"],
        [Atom("layer"), "F.Cu"],
        [Atom("descr"), f"Mounting hole, non-plated, diameter {n(diameter_mm)} mm (CAD PCB)"],
        [Atom("tags"), "mounting hole"],
        text("Reference", "H", -radius - 1.5, "F.SilkS"),
        text("Value", MOUNTING_HOLE, radius + 1.5, "F.Fab"),
        [
            Atom("attr"),
            Atom("board_only"),
            Atom("exclude_from_pos_files"),
            Atom("exclude_from_bom"),
        ],
        circle("F.CrtYd", radius + 0.5, 0.05),
        circle("Cmts.User", radius, 0.15),
        [
            Atom("pad"),
            "",
            Atom("np_thru_hole"),
            Atom("circle"),
            [Atom("at"), n(0), n(0)],
            [Atom("size"), n(diameter_mm), n(diameter_mm)],
            [Atom("drill"), n(diameter_mm)],
            [Atom("layers"), "*.Cu", "*.Mask"],
        ],
    ]


def write_project_library(circuit: Circuit, project_dir: Path, *, hole_diameter_mm: float) -> None:
    """Write ``hormodular.kicad_sym``, ``hormodular.pretty/`` and the two library tables."""
    symbols: dict[str, list[Expr]] = {}
    for lib_id in sorted({p.symbol for p in circuit.parts} | {POWER_FLAG}):
        symbol = library_symbol(lib_id)
        symbols[str(symbol[1])] = symbol
    lib: list[Expr] = [
        Atom("kicad_symbol_lib"),
        [Atom("version"), Atom("20241209")],
        [Atom("generator"), "hormodular"],
        [Atom("generator_version"), "9.0"],
        *(symbols[name] for name in sorted(symbols)),
    ]
    (project_dir / f"{LIBRARY}.kicad_sym").write_text(sexpr.dumps(lib) + "\n", encoding="utf-8")
    pretty = project_dir / f"{LIBRARY}.pretty"
    pretty.mkdir(parents=True, exist_ok=True)
    for old in pretty.glob("*.kicad_mod"):
        old.unlink()
    for lib_id in sorted({p.footprint for p in circuit.parts}):
        text = footprint_source(lib_id).read_text(encoding="utf-8")
        (pretty / f"{lib_id.split(':', 1)[1]}.kicad_mod").write_text(text, encoding="utf-8")
    hole = mounting_hole_footprint(hole_diameter_mm)
    (pretty / f"{MOUNTING_HOLE}.kicad_mod").write_text(sexpr.dumps(hole) + "\n", encoding="utf-8")
    for table, kind, uri in (
        ("sym-lib-table", "sym_lib_table", f"${{KIPRJMOD}}/{LIBRARY}.kicad_sym"),
        ("fp-lib-table", "fp_lib_table", f"${{KIPRJMOD}}/{LIBRARY}.pretty"),
    ):
        expr: list[Expr] = [
            Atom(kind),
            [Atom("version"), Atom("7")],
            [
                Atom("lib"),
                [Atom("name"), LIBRARY],
                [Atom("type"), "KiCad"],
                [Atom("uri"), uri],
                [Atom("options"), ""],
                [Atom("descr"), "hormodular board parts (copied from the KiCad 9 libraries)"],
            ],
        ]
        (project_dir / table).write_text(sexpr.dumps(expr) + "\n", encoding="utf-8")
