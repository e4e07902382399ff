"""The board's circuit: parts, their placement and the net of every pin.

Read from ``pcb/data/skymega_smd.yaml``, the one description the schematic, the layout and
the bill of materials are generated from, through :mod:`hormodular.inputs` as a
:class:`CircuitFile`.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Annotated, Literal

from pydantic import AfterValidator, Field

from hormodular.inputs import (
    FreeText,
    InputModel,
    Integer,
    NonNegative,
    Number,
    Positive,
    ScalarText,
    Text,
    load_data,
    read_bytes,
    validate,
)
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


def _library_name(value: str) -> str:
    if ":" not in value.strip(":"):
        raise ValueError(f"must be Library:Name, got {value!r}")
    return value


def _label_side(value: str) -> str:
    if any(side not in LABEL_SIDES for side in value.split("+")):
        raise ValueError(f"labels.side must be one of {LABEL_SIDES} (or two joined by +)")
    return value


LibraryName = Annotated[Text, AfterValidator(_library_name)]
#: A current in A: positive and below what any board track carries.
Current = Annotated[Positive, Field(le=1000)]
Point = tuple[Number, Number, Number]


class LabelsEntry(InputModel):
    """Silkscreen pin names of a part and the side they sit on."""

    side: Annotated[Text, AfterValidator(_label_side)] = "below"
    names: list[ScalarText] | None = None


class PartEntry(InputModel):
    """One component under ``parts`` (keyed by reference)."""

    symbol: LibraryName
    footprint: LibraryName
    value: ScalarText
    mpn: ScalarText
    manufacturer: ScalarText
    thesis_line: FreeText
    description: FreeText = ""
    at: Point = Field(description="[x_mm, y_mm, rotation_deg] in board coordinates")
    pins: dict[ScalarText, ScalarText] = Field(min_length=1)
    labels: LabelsEntry | None = None


class SupplyEntry(InputModel):
    """One servo supply input."""

    connector: Text
    servos: Annotated[Integer, Field(ge=1, le=64)]
    nets: list[ScalarText] | None = None


class ServoClassEntry(InputModel):
    """``electrical.servo``: the servo class and its stall current."""

    servo_class: FreeText = Field("", alias="class")
    stall_current_a: Current


class ElectricalEntry(InputModel):
    """``electrical``: what the copper must carry."""

    copper_oz: Annotated[Positive, Field(le=20)]
    max_temperature_rise_c: Annotated[Positive, Field(le=200)]
    input_voltage_v: tuple[Positive, Positive]
    input_voltage_abs_max_v: Positive
    servo: ServoClassEntry
    supplies: dict[ScalarText, SupplyEntry] | None = None
    mounting_hole_keepout_mm: Positive


class NetClassEntry(InputModel):
    """A net class: a supply's nets and current, or its own nets and ``current_a``."""

    supply: ScalarText | None = None
    nets: list[ScalarText] | None = None
    current_a: Current | None = None
    min_width_mm: NonNegative = 0.0


class PourEntry(InputModel):
    """A copper pour: rectangles ``[x0, y0, x1, y1]`` (board mm) of one net on one layer."""

    net: ScalarText
    layer: Literal["F.Cu", "B.Cu"]
    name: FreeText = ""
    rects: list[tuple[Number, Number, Number, Number]] = Field(min_length=1)
    admits: list[ScalarText] | None = None


class SilkEntry(InputModel):
    """A free silkscreen text."""

    text: ScalarText
    at: Point


class CircuitFile(InputModel):
    """The board's circuit file (``pcb/data/skymega_smd.yaml``)."""

    name: ScalarText | None = None
    title: FreeText = ""
    revision: FreeText = ""
    electrical: ElectricalEntry
    net_classes: dict[ScalarText, NetClassEntry] | None = None
    pours: list[PourEntry] | None = None
    silk: list[SilkEntry] | None = None
    parts: dict[ScalarText, PartEntry] = Field(min_length=1)


def load_circuit(path: Path | None = None) -> Circuit:
    """Read and check a circuit file (default: the SkyMegaSMD board).

    Raises:
        PcbError: unreadable or malformed file, a bad field (every one at once), a pin
            without a net, a net with only one pin, an unknown supply or connector.
    """
    path = Path(path) if path is not None else CIRCUIT_FILE
    source = path.name
    data = read_bytes(path, error=PcbError, what="circuit")
    return _parse(data, source, path.stem)


@lru_cache(maxsize=8)
def _parse(data: bytes, source: str, stem: str) -> Circuit:
    parsed = load_data(data, suffix=".yaml", source=source, error=PcbError)
    spec = validate(CircuitFile, parsed, source=source, error=PcbError)
    electrical = _electrical(spec.electrical, source)
    parts = sorted(
        (_part(str(reference), entry) for reference, entry in spec.parts.items()),
        key=lambda p: natural_key(p.reference),
    )
    circuit = Circuit(
        name=spec.name or stem,
        title=spec.title,
        revision=spec.revision,
        parts=tuple(parts),
        electrical=electrical,
        net_classes=_net_classes(spec.net_classes or {}, electrical, source),
        pours=_pours(spec.pours or [], source),
        silk_texts=tuple(SilkText(s.text, *s.at) for s in spec.silk or ()),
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


def _part(reference: str, entry: PartEntry) -> Part:
    labels = entry.labels or LabelsEntry()
    x_mm, y_mm, rotation = entry.at
    return Part(
        reference=reference,
        symbol=entry.symbol,
        footprint=entry.footprint,
        value=entry.value,
        mpn=entry.mpn,
        manufacturer=entry.manufacturer,
        thesis_line=entry.thesis_line,
        description=entry.description,
        x_mm=x_mm,
        y_mm=y_mm,
        rotation_deg=rotation,
        pins=dict(entry.pins),
        pin_labels=tuple(labels.names or ()),
        label_side=labels.side,
    )


def _electrical(raw: ElectricalEntry, source: str) -> Electrical:
    stall = raw.servo.stall_current_a
    supplies = tuple(
        Supply(
            name=str(name),
            connector=fields.connector,
            servos=fields.servos,
            nets=tuple(fields.nets or ()),
            current_a=round(fields.servos * stall, 6),
        )
        for name, fields in (raw.supplies or {}).items()
    )
    low, high = raw.input_voltage_v
    if not low <= high:
        raise PcbError(
            "input_voltage_v must be [min, max] > 0",
            source=source,
            field="electrical.input_voltage_v",
        )
    return Electrical(
        copper_oz=raw.copper_oz,
        max_temperature_rise_c=raw.max_temperature_rise_c,
        input_voltage_v=(low, high),
        input_voltage_abs_max_v=raw.input_voltage_abs_max_v,
        servo_class=raw.servo.servo_class,
        stall_current_a=stall,
        supplies=supplies,
        mounting_hole_keepout_mm=raw.mounting_hole_keepout_mm,
    )


def _net_classes(
    raw: dict[str, NetClassEntry], electrical: Electrical, source: str
) -> tuple[NetClass, ...]:
    supplies = {s.name: s for s in electrical.supplies}
    classes = []
    for name, fields in raw.items():
        where = f"net_classes.{name}"
        if fields.supply is not None:
            supply = supplies.get(fields.supply)
            if supply is None:
                raise PcbError(f"unknown supply {fields.supply!r}", source=source, field=where)
            nets, current = supply.nets, supply.current_a
        elif fields.current_a is None:
            raise PcbError(
                "a net class needs a supply or current_a", source=source, field=f"{where}.current_a"
            )
        else:
            nets, current = tuple(fields.nets or ()), fields.current_a
        ipc = ipc2221.track_width_mm(
            current,
            temperature_rise_c=electrical.max_temperature_rise_c,
            copper_oz=electrical.copper_oz,
        )
        width = max(ipc2221.round_up(ipc), fields.min_width_mm)
        rise = ipc2221.temperature_rise_c(current, width_mm=width, copper_oz=electrical.copper_oz)
        classes.append(NetClass(str(name), nets, current, width, ipc, rise))
    return tuple(classes)


def _pours(raw: list[PourEntry], source: str) -> tuple[Pour, ...]:
    pours = []
    for index, fields in enumerate(raw):
        for rect in fields.rects:
            x0, y0, x1, y1 = rect
            if not (x0 < x1 and y0 < y1):
                raise PcbError(
                    f"rectangle {list(rect)} is empty", source=source, field=f"pours[{index}].rects"
                )
        pours.append(
            Pour(
                net=fields.net,
                layer=fields.layer,
                name=fields.name,
                rects=tuple(fields.rects),
                admits=tuple(fields.admits or ()),
            )
        )
    return tuple(pours)
