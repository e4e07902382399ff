"""The board's circuit: parts, their placement and the net of every pin.

Read from ``pcb/data/skymega_smd.yaml``, the one description the schematic, the layout and
the bill of materials are generated from.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import yaml

from hormodular.pcb import ipc2221
from hormodular.pcb.errors import PcbError

DATA_DIR = Path(__file__).resolve().parent / "data"
CIRCUIT_FILE = DATA_DIR / "skymega_smd.yaml"

#: Net name that marks a pin left unconnected on purpose.
NO_CONNECT = "NC"
#: Track width of nets in no net class.
DEFAULT_TRACK_WIDTH_MM = 0.25
#: Copper layer names a pour may use.
POUR_LAYERS = ("F.Cu", "B.Cu")

_REQUIRED = ("symbol", "footprint", "value", "mpn", "manufacturer", "thesis_line", "at", "pins")


@dataclass(frozen=True)
class Part:
    """One component: what it is, where it sits (board frame, mm, y up) and its pin nets."""

    reference: str
    symbol: str  # "Library:Name" in the KiCad symbol libraries
    footprint: str  # "Library:Name" in the KiCad footprint libraries
    value: str
    mpn: str
    manufacturer: str
    thesis_line: str  # line of the thesis' appendix A parts list this part belongs to
    description: str
    x_mm: float
    y_mm: float
    rotation_deg: float
    pins: dict[str, str]  # pin number -> net name (NO_CONNECT for unconnected pins)
    pin_labels: tuple[str, ...] = ()  # silkscreen name of each pin, in pin-number order
    # where the names sit: left, right, above or below the pads; "left+right" puts odd pins'
    # names on the first side and even pins' on the second (double-row headers)
    label_side: str = "below"

    @property
    def bom_line(self) -> str:
        """The "BOM line" field: the appendix A line, or that the part is an addition."""
        if self.thesis_line:
            return f"thesis A.1 {self.thesis_line}"
        return "added (not in the thesis)"

    @property
    def footprint_name(self) -> str:
        """The footprint's name without its library (``TQFP-32_7x7mm_P0.8mm``)."""
        return self.footprint.split(":", 1)[1]

    @property
    def symbol_name(self) -> str:
        """The symbol's name without its library (``ATmega328P-A``)."""
        return self.symbol.split(":", 1)[1]


@dataclass(frozen=True)
class Supply:
    """One servo supply input: its connector, how many servos it feeds, its nets in order.

    ``nets`` runs from the connector to the servo headers (input, after the fuse, after
    the reverse-polarity switch); ``current_a`` is the design current (A).
    """

    name: str
    connector: str
    servos: int
    nets: tuple[str, ...]
    current_a: float


@dataclass(frozen=True)
class NetClass:
    """Nets that share a design current and therefore a minimum track width (mm)."""

    name: str
    nets: tuple[str, ...]
    current_a: float
    width_mm: float
    ipc_width_mm: float  # IPC-2221 width before rounding and the class minimum
    temperature_rise_c: float  # IPC-2221 rise of ``width_mm`` at ``current_a``


@dataclass(frozen=True)
class Pour:
    """A copper pour: union of axis-aligned rectangles ``(x0, y0, x1, y1)`` (board mm)."""

    net: str
    layer: str
    name: str
    rects: tuple[tuple[float, float, float, float], ...]
    admits: tuple[str, ...] = ()  # other nets whose tracks may cross it (a guard's signals)

    def contains(self, x_mm: float, y_mm: float) -> bool:
        """True when the board point lies in one of the rectangles."""
        return any(x0 <= x_mm <= x1 and y0 <= y_mm <= y1 for x0, y0, x1, y1 in self.rects)


@dataclass(frozen=True)
class Electrical:
    """The board's electrical intent: copper, input voltage, servo class, supplies."""

    copper_oz: float
    max_temperature_rise_c: float
    input_voltage_v: tuple[float, float]
    input_voltage_abs_max_v: float
    servo_class: str
    stall_current_a: float
    supplies: tuple[Supply, ...]
    mounting_hole_keepout_mm: float  # diameter free of copper around each mounting hole


@dataclass(frozen=True)
class SilkText:
    """A free silkscreen text (board mm, rotation in degrees)."""

    text: str
    x_mm: float
    y_mm: float
    rotation_deg: float = 0.0


#: Sides a part's pin names may sit on.
LABEL_SIDES = ("left", "right", "above", "below")


@dataclass(frozen=True)
class Circuit:
    """Every part of the board plus its electrical intent, net classes and pours."""

    name: str
    title: str
    revision: str
    parts: tuple[Part, ...]  # sorted by reference (C1, C2, ..., C10: natural order)
    electrical: Electrical
    net_classes: tuple[NetClass, ...]
    pours: tuple[Pour, ...]
    silk_texts: tuple[SilkText, ...] = ()

    @property
    def net_widths_mm(self) -> dict[str, float]:
        """Net -> minimum track width (mm) of every net in a net class."""
        return {net: c.width_mm for c in self.net_classes for net in c.nets}

    def net_class(self, net: str) -> NetClass | None:
        """The net class of ``net`` (None: the default class)."""
        return next((c for c in self.net_classes if net in c.nets), None)

    def pours_of(self, net: str) -> tuple[Pour, ...]:
        """The pours of ``net``."""
        return tuple(p for p in self.pours if p.net == net)

    def nets(self) -> dict[str, list[tuple[str, str]]]:
        """Net name -> ``[(reference, pin), ...]``, without no-connect pins, sorted by name."""
        nets: dict[str, list[tuple[str, str]]] = {}
        for part in self.parts:
            for pin, net in part.pins.items():
                if net != NO_CONNECT:
                    nets.setdefault(net, []).append((part.reference, pin))
        return dict(sorted(nets.items()))

    def part(self, reference: str) -> Part:
        """The part with this reference designator."""
        for part in self.parts:
            if part.reference == reference:
                return part
        raise PcbError(f"no part {reference!r}", source=self.name)

    def track_width_mm(self, net: str) -> float:
        """Track width used for ``net`` (its class's width, else the default)."""
        found = self.net_class(net)
        return found.width_mm if found else DEFAULT_TRACK_WIDTH_MM


def natural_key(reference: str) -> tuple[str, int]:
    """Sort key putting ``C2`` before ``C10``."""
    match = re.fullmatch(r"([A-Za-z]+)(\d+)", reference)
    if not match:
        return (reference, 0)
    return (match.group(1), int(match.group(2)))


def load_circuit(path: Path | None = None) -> Circuit:
    """Read and check a circuit file (default: the SkyMegaSMD board).

    Raises:
        PcbError: a part lacks a field, a pin has no net, or a net has only one pin.
    """
    path = Path(path) if path is not None else CIRCUIT_FILE
    return _load(str(path.resolve()))


@cache
def _load(path: str) -> Circuit:
    source = Path(path).name
    try:
        raw = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as error:
        raise PcbError(f"cannot read circuit: {error}", source=source) from error
    parts = []
    for reference, fields in (raw.get("parts") or {}).items():
        missing = [key for key in _REQUIRED if key not in fields]
        if missing:
            raise PcbError(f"missing {', '.join(missing)}", source=source, field=reference)
        x_mm, y_mm, rotation = (float(v) for v in fields["at"])
        labels = fields.get("labels") or {}
        side = str(labels.get("side", "below"))
        if any(s not in LABEL_SIDES for s in side.split("+")):
            raise PcbError(f"labels.side must be one of {LABEL_SIDES}", source=source,
                           field=str(reference))  # fmt: skip
        parts.append(
            Part(
                reference=str(reference),
                symbol=str(fields["symbol"]),
                footprint=str(fields["footprint"]),
                value=str(fields["value"]),
                mpn=str(fields["mpn"]),
                manufacturer=str(fields["manufacturer"]),
                thesis_line=str(fields["thesis_line"]),
                description=str(fields.get("description", "")),
                x_mm=x_mm,
                y_mm=y_mm,
                rotation_deg=rotation,
                pins={str(k): str(v) for k, v in fields["pins"].items()},
                pin_labels=tuple(str(n) for n in labels.get("names") or ()),
                label_side=side,
            )
        )
    parts.sort(key=lambda p: natural_key(p.reference))
    electrical = _electrical(raw.get("electrical"), source)
    circuit = Circuit(
        name=str(raw.get("name", Path(path).stem)),
        title=str(raw.get("title", "")),
        revision=str(raw.get("revision", "")),
        parts=tuple(parts),
        electrical=electrical,
        net_classes=_net_classes(raw.get("net_classes") or {}, electrical, source),
        pours=_pours(raw.get("pours") or [], source),
        silk_texts=tuple(
            SilkText(str(s["text"]), *(float(v) for v in s["at"])) for s in raw.get("silk") or ()
        ),
    )
    nets = circuit.nets()
    for net, members in nets.items():
        if len(members) < 2:
            raise PcbError(f"net has a single pin {members[0]}", source=source, field=net)
    for net in [n for c in circuit.net_classes for n in c.nets] + [p.net for p in circuit.pours]:
        if net not in nets:
            raise PcbError(f"net {net!r} is on no pin", source=source, field="net_classes/pours")
    for supply in electrical.supplies:
        if supply.connector not in {p.reference for p in parts}:
            raise PcbError(f"no connector {supply.connector}", source=source, field=supply.name)
    return circuit


def _number(fields: dict, key: str, source: str, where: str) -> float:
    try:
        value = float(fields[key])
    except (KeyError, TypeError, ValueError):
        raise PcbError(f"{key} missing or not a number", source=source, field=where) from None
    if value <= 0:
        raise PcbError(f"{key} must be > 0", source=source, field=where)
    return value


def _electrical(raw: object, source: str) -> Electrical:
    if not isinstance(raw, dict):
        raise PcbError("missing the electrical section", source=source, field="electrical")
    servo = raw.get("servo") or {}
    stall = _number(servo, "stall_current_a", source, "electrical.servo")
    supplies = []
    for name, fields in (raw.get("supplies") or {}).items():
        servos = int(_number(fields, "servos", source, f"electrical.supplies.{name}"))
        supplies.append(
            Supply(
                name=str(name),
                connector=str(fields.get("connector", "")),
                servos=servos,
                nets=tuple(str(n) for n in fields.get("nets") or ()),
                current_a=round(servos * stall, 6),
            )
        )
    low, high = (float(v) for v in raw.get("input_voltage_v") or (0, 0))
    if not 0 < low <= high:
        raise PcbError("input_voltage_v must be [min, max] > 0", source=source, field="electrical")
    return Electrical(
        copper_oz=_number(raw, "copper_oz", source, "electrical"),
        max_temperature_rise_c=_number(raw, "max_temperature_rise_c", source, "electrical"),
        input_voltage_v=(low, high),
        input_voltage_abs_max_v=_number(raw, "input_voltage_abs_max_v", source, "electrical"),
        servo_class=str(servo.get("class", "")),
        stall_current_a=stall,
        supplies=tuple(supplies),
        mounting_hole_keepout_mm=_number(raw, "mounting_hole_keepout_mm", source, "electrical"),
    )


def _net_classes(raw: dict, electrical: Electrical, source: str) -> tuple[NetClass, ...]:
    supplies = {s.name: s for s in electrical.supplies}
    classes = []
    for name, fields in raw.items():
        where = f"net_classes.{name}"
        if "supply" in fields:
            supply = supplies.get(str(fields["supply"]))
            if supply is None:
                raise PcbError(f"unknown supply {fields['supply']!r}", source=source, field=where)
            nets, current = supply.nets, supply.current_a
        else:
            nets = tuple(str(n) for n in fields.get("nets") or ())
            current = _number(fields, "current_a", source, where)
        ipc = ipc2221.track_width_mm(
            current,
            temperature_rise_c=electrical.max_temperature_rise_c,
            copper_oz=electrical.copper_oz,
        )
        width = max(ipc2221.round_up(ipc), float(fields.get("min_width_mm", 0.0)))
        rise = ipc2221.temperature_rise_c(current, width_mm=width, copper_oz=electrical.copper_oz)
        classes.append(NetClass(str(name), nets, current, width, ipc, rise))
    return tuple(classes)


def _pours(raw: list, source: str) -> tuple[Pour, ...]:
    pours = []
    for index, fields in enumerate(raw):
        where = f"pours[{index}]"
        layer = str(fields.get("layer", ""))
        if layer not in POUR_LAYERS:
            raise PcbError(f"layer must be one of {POUR_LAYERS}", source=source, field=where)
        rects = []
        for rect in fields.get("rects") or ():
            x0, y0, x1, y1 = (float(v) for v in rect)
            if not (x0 < x1 and y0 < y1):
                raise PcbError(f"rectangle {rect} is empty", source=source, field=where)
            rects.append((x0, y0, x1, y1))
        if not rects:
            raise PcbError("a pour needs rectangles", source=source, field=where)
        pours.append(
            Pour(
                net=str(fields.get("net", "")),
                layer=layer,
                name=str(fields.get("name", "")),
                rects=tuple(rects),
                admits=tuple(str(n) for n in fields.get("admits") or ()),
            )
        )
    return tuple(pours)
