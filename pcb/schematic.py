"""Write the board's schematic (``.kicad_sch``) from the circuit description.

Every symbol pin gets a short wire and a net label (or a no-connect flag), so the drawing is a
readable netlist that ERC checks. Symbols are packed in rows on an A2 sheet, grouped by kind.
"""

from __future__ import annotations

import uuid
from dataclasses import dataclass

from hormodular.pcb import sexpr
from hormodular.pcb.circuit import NO_CONNECT, Circuit, Part, natural_key
from hormodular.pcb.library import LIBRARY, POWER_FLAG, Pin, library_symbol, symbol_pins
from hormodular.pcb.sexpr import Atom, Expr

GRID = 2.54
STUB = 2.54
#: Nets with power-input pins but no power-output pin need a PWR_FLAG (they come from a connector).
POWER_FLAG_NETS = ("GND", "VIN")
SCHEMATIC_VERSION = "20250114"
SHEET_W, SHEET_H = 594.0, 420.0
_NAMESPACE = uuid.UUID("6b1f3c2e-9f57-4a8c-9a0e-3f1d2c4b5a69")

n = sexpr.num


def stable_uuid(*names: str) -> str:
    """A UUID derived from ``names`` so regenerated files are identical."""
    return str(uuid.uuid5(_NAMESPACE, "/".join(names)))


@dataclass(frozen=True)
class _Placed:
    lib_id: str  # library:name used in the schematic
    reference: str
    value: str
    x: float
    y: float
    pins: list[Pin]
    part: Part | None


def _font(size: float = 1.27) -> list[Expr]:
    return [Atom("font"), [Atom("size"), n(size), n(size)]]


def _property(key: str, value: str, x: float, y: float, *, hide: bool = False) -> list[Expr]:
    effects: list[Expr] = [Atom("effects"), _font()]
    if hide:
        effects.append([Atom("hide"), Atom("yes")])
    return [Atom("property"), key, value, [Atom("at"), n(x), n(y), n(0)], effects]


def _snap(value: float) -> float:
    return round(value / GRID) * GRID


def _pin_point(placed: _Placed, pin: Pin) -> tuple[float, float]:
    return (round(placed.x + pin.x_mm, 4), round(placed.y - pin.y_mm, 4))


def _outward(pin: Pin) -> tuple[float, float]:
    """Unit vector (sheet frame, y down) pointing away from the symbol body."""
    return {0: (-1.0, 0.0), 90: (0.0, 1.0), 180: (1.0, 0.0), 270: (0.0, -1.0)}[
        int(pin.angle_deg) % 360
    ]


def _label_length(net: str) -> float:
    """Approximate length (mm) of a global label with 1.27 mm text, arrow included."""
    return 1.1 * len(net) + 3.0


def _extent(pins: list[Pin], nets: dict[str, str]) -> tuple[float, float, float, float]:
    """Bounding box (sheet frame, relative to the symbol origin) of body, wires and labels."""
    xs: list[float] = [0.0]
    ys: list[float] = [0.0]
    for pin in pins:
        px, py = pin.x_mm, -pin.y_mm
        dx, dy = _outward(pin)
        net = nets.get(pin.number, NO_CONNECT)
        reach = 0.0 if net == NO_CONNECT else STUB + _label_length(net)
        xs += [px, px + dx * reach]
        ys += [py, py + dy * reach]
    # reference above and value below the body
    return min(xs) - 2.0, min(ys) - 6.0, max(xs) + 8.0, max(ys) + 6.0


def _layout(circuit: Circuit) -> list[_Placed]:
    """Pack the symbols in rows by kind (MCU, crystal, connectors, ... capacitors, LEDs)."""
    items: list[tuple[str, str, str, Part | None]] = [
        (p.symbol, p.reference, p.value, p) for p in circuit.parts
    ]
    items += [(POWER_FLAG, f"#FLG{i + 1}", "PWR_FLAG", None) for i in range(len(POWER_FLAG_NETS))]
    order = {"U": 0, "Y": 1, "J": 2, "SW": 3, "F": 4, "Q": 5, "C": 6, "R": 7, "D": 8, "#FLG": 9}

    def key(item: tuple[str, str, str, Part | None]) -> tuple[int, tuple[str, int]]:
        prefix = item[1].rstrip("0123456789")
        return (order.get(prefix, 9), natural_key(item[1].lstrip("#")))

    items.sort(key=key)
    margin, gap = 15.0, 4.0
    x, y, row_height = margin, 20.0, 0.0
    placed: list[_Placed] = []
    for lib_id, reference, value, part in items:
        pins = symbol_pins(library_symbol(lib_id))
        nets = dict(part.pins) if part else {p.number: "PWR" for p in pins}
        x0, y0, x1, y1 = _extent(pins, nets)
        width, height = x1 - x0 + gap, y1 - y0 + gap
        if x + width > SHEET_W - margin:
            x, y, row_height = margin, y + row_height, 0.0
        local = lib_id.split(":", 1)[1]
        placed.append(
            _Placed(
                f"{LIBRARY}:{local}", reference, value, _snap(x - x0), _snap(y - y0), pins, part
            )
        )
        x += width
        row_height = max(row_height, height)
    if y + row_height > SHEET_H:
        raise ValueError(f"schematic needs {y + row_height:.0f} mm, more than the A2 sheet")
    return placed


def _instance(placed: _Placed, root: str, project: str) -> list[Expr]:
    part = placed.part
    fields: list[list[Expr]] = [
        _property("Reference", placed.reference, placed.x + 3.0, placed.y - 4.0 - _top(placed)),
        _property("Value", placed.value, placed.x + 3.0, placed.y + 4.0 + _bottom(placed)),
    ]
    if part is not None:
        fields += [
            _property(
                "Footprint", f"{LIBRARY}:{part.footprint_name}", placed.x, placed.y, hide=True
            ),
            _property("Datasheet", "", placed.x, placed.y, hide=True),
            _property("Description", part.description, placed.x, placed.y, hide=True),
            _property("MPN", part.mpn, placed.x, placed.y, hide=True),
            _property("Manufacturer", part.manufacturer, placed.x, placed.y, hide=True),
            _property("BOM line", part.bom_line, placed.x, placed.y, hide=True),
        ]
    else:
        fields += [
            _property("Footprint", "", placed.x, placed.y, hide=True),
            _property("Datasheet", "", placed.x, placed.y, hide=True),
        ]
    in_bom = Atom("yes" if part is not None else "no")
    pins: list[Expr] = [
        [
            Atom("pin"),
            pin.number,
            [Atom("uuid"), stable_uuid("pin", placed.reference, pin.number)],
        ]
        for pin in placed.pins
    ]
    return [
        Atom("symbol"),
        [Atom("lib_id"), placed.lib_id],
        [Atom("at"), n(placed.x), n(placed.y), n(0)],
        [Atom("unit"), Atom("1")],
        [Atom("exclude_from_sim"), Atom("no")],
        [Atom("in_bom"), in_bom],
        [Atom("on_board"), in_bom],
        [Atom("dnp"), Atom("no")],
        [Atom("uuid"), stable_uuid("symbol", placed.reference)],
        *fields,
        *pins,
        [
            Atom("instances"),
            [
                Atom("project"),
                project,
                [
                    Atom("path"),
                    f"/{root}",
                    [Atom("reference"), placed.reference],
                    [Atom("unit"), Atom("1")],
                ],
            ],
        ],
    ]


def _top(placed: _Placed) -> float:
    return max((p.y_mm for p in placed.pins), default=0.0)


def _bottom(placed: _Placed) -> float:
    return -min((p.y_mm for p in placed.pins), default=0.0)


def _connections(placed: _Placed, flag_nets: dict[str, str]) -> list[list[Expr]]:
    """Wire stubs with labels, or no-connect flags, for every pin (stacked pins once)."""
    out: list[list[Expr]] = []
    seen: set[tuple[float, float]] = set()
    for pin in placed.pins:
        point = _pin_point(placed, pin)
        if point in seen:
            continue
        seen.add(point)
        net = placed.part.pins[pin.number] if placed.part else flag_nets[placed.reference]
        tag = (placed.reference, pin.number)
        if net == NO_CONNECT:
            out.append(
                [
                    Atom("no_connect"),
                    [Atom("at"), n(point[0]), n(point[1])],
                    [Atom("uuid"), stable_uuid("nc", *tag)],
                ]
            )
            continue
        dx, dy = _outward(pin)
        end = (round(point[0] + dx * STUB, 4), round(point[1] + dy * STUB, 4))
        out.append(
            [
                Atom("wire"),
                [
                    Atom("pts"),
                    [Atom("xy"), n(point[0]), n(point[1])],
                    [Atom("xy"), n(end[0]), n(end[1])],
                ],
                [Atom("stroke"), [Atom("width"), n(0)], [Atom("type"), Atom("default")]],
                [Atom("uuid"), stable_uuid("wire", *tag)],
            ]
        )
        angle = {(-1.0, 0.0): 180, (1.0, 0.0): 0, (0.0, -1.0): 90, (0.0, 1.0): 270}[(dx, dy)]
        justify = Atom("right" if angle in (180, 270) else "left")
        # global labels: the net is called "GND", not "/GND", exactly as on the board
        out.append(
            [
                Atom("global_label"),
                net,
                [Atom("shape"), Atom("passive")],
                [Atom("at"), n(end[0]), n(end[1]), n(angle)],
                [Atom("fields_autoplaced"), Atom("yes")],
                [Atom("effects"), _font(), [Atom("justify"), justify]],
                [Atom("uuid"), stable_uuid("label", *tag)],
                [
                    Atom("property"),
                    "Intersheetrefs",
                    "${INTERSHEET_REFS}",
                    [Atom("at"), n(end[0]), n(end[1]), n(0)],
                    [
                        Atom("effects"),
                        _font(),
                        [Atom("justify"), justify],
                        [Atom("hide"), Atom("yes")],
                    ],
                ],
            ]
        )
    return out


def schematic(circuit: Circuit, *, project: str = "hormodular") -> str:
    """The complete ``.kicad_sch`` text of the board."""
    root = stable_uuid("root", circuit.name)
    placed = _layout(circuit)
    flag_nets = {f"#FLG{i + 1}": net for i, net in enumerate(POWER_FLAG_NETS)}
    lib_symbols: dict[str, list[Expr]] = {}
    for item in placed:
        if item.lib_id not in lib_symbols:
            symbol = library_symbol(item.part.symbol if item.part else POWER_FLAG)
            symbol[1] = item.lib_id
            lib_symbols[item.lib_id] = symbol
    body: list[Expr] = [
        Atom("kicad_sch"),
        [Atom("version"), Atom(SCHEMATIC_VERSION)],
        [Atom("generator"), "hormodular"],
        [Atom("generator_version"), "9.0"],
        [Atom("uuid"), root],
        [Atom("paper"), "A2"],
        [
            Atom("title_block"),
            [Atom("title"), circuit.title],
            [Atom("rev"), circuit.revision],
            [Atom("company"), "hormodular"],
            [Atom("comment"), Atom("1"), "generated by hormodular pcb generate from pcb/data"],
        ],
        [Atom("lib_symbols"), *(lib_symbols[k] for k in sorted(lib_symbols))],
    ]
    for item in placed:
        body.extend(_connections(item, flag_nets))
    for item in placed:
        body.append(_instance(item, root, project))
    body.append([Atom("sheet_instances"), [Atom("path"), "/", [Atom("page"), "1"]]])
    body.append([Atom("embedded_fonts"), Atom("no")])
    return sexpr.dumps(body) + "\n"
