"""Standard fasteners as CAD parts: the table, a placed fastener and its solids.

The table (``cad/data/fasteners.yaml``) lists the screws, nuts and washers one can
buy (ISO 7380, 4762, 7045 machine screws, ISO 7049 self-tapping screws, ISO 4032
nuts, ISO 7089 washers) with their standard lengths. A :class:`Fastener` is one
screw (and its nut, if any) placed in the MODULE FRAME (mm): ``origin_mm`` is the
head seat (the plane the head's underside bears on), ``axis`` points from the head
to the tip. Its solids are plain cylinders and hexagonal prisms at the standards'
nominal maximum sizes, so an interference check that passes with them passes with
any conforming part.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache
from importlib import resources
from typing import Any

import numpy as np
import yaml
from manifold3d import CrossSection, Manifold

from hormodular.cad.errors import CadError

#: Self-tapping screws in a printed wall: full thread engaged ≥ this × nominal diameter.
SELF_TAP_ENGAGEMENT_D = 1.0

#: Washers a screw may carry under its head: inner diameter at most this over the
#: screw, outer at most this (the bores behind the base holes are Ø7.0).
WASHER_PLAY_MM = 0.6
WASHER_MAX_OUTER_MM = 6.4

#: Human-readable names of the screw kinds (the standards).
KIND_NAMES = {
    "iso7380": "ISO 7380 button head",
    "iso4762": "ISO 4762 socket head cap screw",
    "iso7045": "ISO 7045 pan head",
    "iso7049": "ISO 7049 self-tapping pan head",
}


@dataclass(frozen=True)
class ScrewSpec:
    """One screw kind and size of the table (mm)."""

    kind: str
    size: str
    diameter_mm: float
    pitch_mm: float
    core_mm: float
    head_diameter_mm: float
    head_height_mm: float
    lengths_mm: tuple[float, ...]

    @property
    def self_tapping(self) -> bool:
        """True for screws that cut their own thread into a pilot hole (ISO 7049)."""
        return self.kind == "iso7049"

    def shortest(self, at_least_mm: float) -> float | None:
        """The shortest standard length ≥ ``at_least_mm`` (``None`` if none is)."""
        fitting = [length for length in self.lengths_mm if length >= at_least_mm - 1e-9]
        return min(fitting) if fitting else None


@dataclass(frozen=True)
class NutSpec:
    """A hexagon nut (ISO 4032), mm."""

    size: str
    across_flats_mm: float
    height_mm: float

    @property
    def across_corners_mm(self) -> float:
        """Diameter of the hexagon's circumscribed circle."""
        return self.across_flats_mm * 2 / math.sqrt(3)


@dataclass(frozen=True)
class WasherSpec:
    """A plain washer (ISO 7089), mm."""

    size: str
    inner_mm: float
    outer_mm: float
    thickness_mm: float


@dataclass(frozen=True)
class FastenerTable:
    """The buyable screws, nuts and washers."""

    screws: tuple[ScrewSpec, ...]
    nuts: tuple[NutSpec, ...]
    washers: tuple[WasherSpec, ...]

    def screw(self, kind: str, size: str) -> ScrewSpec:
        """The screw of ``kind`` and ``size``.

        Raises:
            CadError: not in the table.
        """
        for spec in self.screws:
            if spec.kind == kind and spec.size == size:
                return spec
        raise CadError(f"no {kind} {size} screw in the table", source="fasteners", field=kind)

    def nut(self, size: str) -> NutSpec | None:
        """The hexagon nut for ``size`` (``None`` when none is listed, e.g. ST sizes)."""
        return next((n for n in self.nuts if n.size == size), None)

    def washer(self, size: str) -> WasherSpec | None:
        """The plain washer for ``size``."""
        return next((w for w in self.washers if w.size == size), None)

    def washers_for(self, screw: ScrewSpec) -> list[WasherSpec]:
        """Washers that fit ``screw`` (thinnest first) for setting its head higher."""
        fitting = [
            w
            for w in self.washers
            if screw.diameter_mm < w.inner_mm <= screw.diameter_mm + WASHER_PLAY_MM
            and w.outer_mm <= WASHER_MAX_OUTER_MM
        ]
        return sorted(fitting, key=lambda w: (w.thickness_mm, w.outer_mm))


@cache
def fastener_table() -> FastenerTable:
    """The built-in table of standard fasteners (``cad/data/fasteners.yaml``)."""
    resource = resources.files("hormodular.cad") / "data" / "fasteners.yaml"
    data = yaml.safe_load(resource.read_text(encoding="utf-8"))
    screws = tuple(
        ScrewSpec(
            kind=str(s["kind"]),
            size=str(s["size"]),
            diameter_mm=float(s["diameter_mm"]),
            pitch_mm=float(s["pitch_mm"]),
            core_mm=float(s["core_mm"]),
            head_diameter_mm=float(s["head_diameter_mm"]),
            head_height_mm=float(s["head_height_mm"]),
            lengths_mm=tuple(float(v) for v in s["lengths_mm"]),
        )
        for s in data["screws"]
    )
    nuts = tuple(
        NutSpec(str(n["size"]), float(n["across_flats_mm"]), float(n["height_mm"]))
        for n in data["nuts"]
    )
    washers = tuple(
        WasherSpec(
            str(w["size"]), float(w["inner_mm"]), float(w["outer_mm"]), float(w["thickness_mm"])
        )
        for w in data["washers"]
    )
    return FastenerTable(screws, nuts, washers)


@dataclass(frozen=True)
class PlacedNut:
    """A nut on a screw: ``origin_mm`` is its bearing face, it extends along the screw axis."""

    spec: NutSpec
    origin_mm: tuple[float, float, float]


@dataclass(frozen=True)
class Fastener:
    """One screw (and nut) of a module, placed in the module frame (mm).

    Attributes:
        name: position, e.g. ``tab-0``, ``pivot``, ``connector-1-hole-2``.
        screw: the screw's kind and size.
        length_mm: standard length (under the head to the tip).
        link: ``"lower"`` or ``"upper"``: the link the screw moves with.
        origin_mm: head seat (where the head's underside bears).
        axis: unit vector from the head toward the tip (±X or ±Y).
        nut: the nut, or ``None`` (self-tapping, or threaded into a tapped hole).
        connector: connector index (0..3) for connector screws, else ``None``.
        role: what it holds (``servo tab``, ``pivot``, ``connector``).
        engaged_mm: thread length engaged by the rule that chose it (nut height, or
            the length cut into a printed wall).
        rule: the engagement rule that chose the length, in words.
        washer: a washer under the head (between the seat and the part), or ``None``;
            ``origin_mm`` is then the washer's top face.
    """

    name: str
    screw: ScrewSpec
    length_mm: float
    link: str
    origin_mm: tuple[float, float, float]
    axis: tuple[float, float, float]
    nut: PlacedNut | None
    connector: int | None
    role: str
    engaged_mm: float
    rule: str
    washer: WasherSpec | None = None

    @property
    def tip_mm(self) -> np.ndarray:
        """(3,) the screw's tip point."""
        return np.asarray(self.origin_mm) + self.length_mm * np.asarray(self.axis)

    def to_json(self) -> dict[str, Any]:
        """The ``parts.json`` entry (the documented fastener schema)."""
        record: dict[str, Any] = {
            "name": self.name,
            "kind": self.screw.kind,
            "size": self.screw.size,
            "length_mm": self.length_mm,
            "head_diameter_mm": self.screw.head_diameter_mm,
            "head_height_mm": self.screw.head_height_mm,
            "link": self.link,
            "origin_mm": [_r(v) for v in self.origin_mm],
            "axis": [float(v) + 0.0 for v in self.axis],
            "self_tapping": self.screw.self_tapping,
            "nut": None,
        }
        if self.nut is not None:
            record["nut"] = {
                "size": self.nut.spec.size,
                "across_flats_mm": self.nut.spec.across_flats_mm,
                "height_mm": self.nut.spec.height_mm,
                "origin_mm": [_r(v) for v in self.nut.origin_mm],
            }
        record["washer"] = None
        if self.washer is not None:
            record["washer"] = {
                "size": self.washer.size,
                "inner_mm": self.washer.inner_mm,
                "outer_mm": self.washer.outer_mm,
                "thickness_mm": self.washer.thickness_mm,
            }
        if self.connector is not None:
            record["connector"] = self.connector
        return record


def _r(value: float) -> float:
    return round(float(value), 4) + 0.0


# -- solids ------------------------------------------------------------------------
@dataclass(frozen=True)
class Prism:
    """A straight prism along an axis-parallel direction: a fastener's piece.

    Attributes:
        axis: 0 (X) or 1 (Y), the direction it runs along.
        centre: the other two coordinates of its centre line: ``(y, z)`` for X,
            ``(x, z)`` for Y.
        start, end: its extent along ``axis`` (start < end).
        radius: circumscribed radius of its section.
        sides: 0 for a circle, 6 for a hexagon (flats facing the first cross axis).
    """

    axis: int
    centre: tuple[float, float]
    start: float
    end: float
    radius: float
    sides: int = 0


def fastener_prisms(fastener: Fastener, *, shank_diameter_mm: float | None = None) -> list[Prism]:
    """Head, shank and nut of ``fastener`` as :class:`Prism` pieces.

    ``shank_diameter_mm`` replaces the nominal diameter (e.g. the core diameter of a
    self-tapping screw, to check it against its own pilot hole).
    """
    axis_vec = np.asarray(fastener.axis, dtype=float)
    index = int(np.argmax(np.abs(axis_vec)))
    if index not in (0, 1) or abs(abs(axis_vec[index]) - 1.0) > 1e-9:
        raise CadError("fastener axis must be ±X or ±Y", source=fastener.name, field="axis")
    sign = float(np.sign(axis_vec[index]))
    origin = np.asarray(fastener.origin_mm, dtype=float)
    others = (1, 2) if index == 0 else (0, 2)
    centre = (float(origin[others[0]]), float(origin[others[1]]))
    seat = float(origin[index])
    screw = fastener.screw

    def span(a: float, b: float) -> tuple[float, float]:
        return (min(a, b), max(a, b))

    head = span(seat - sign * screw.head_height_mm, seat)
    shank = span(seat, seat + sign * fastener.length_mm)
    diameter = shank_diameter_mm if shank_diameter_mm is not None else screw.diameter_mm
    pieces = [
        Prism(index, centre, *head, screw.head_diameter_mm / 2),
        Prism(index, centre, *shank, diameter / 2),
    ]
    if fastener.washer is not None:
        washer = span(seat, seat + sign * fastener.washer.thickness_mm)
        pieces.append(Prism(index, centre, *washer, fastener.washer.outer_mm / 2))
    if fastener.nut is not None:
        face = float(fastener.nut.origin_mm[index])
        nut = span(face, face + sign * fastener.nut.spec.height_mm)
        pieces.append(Prism(index, centre, *nut, fastener.nut.spec.across_corners_mm / 2, 6))
    return pieces


def _section(prism: Prism, segments: int) -> CrossSection:
    """The prism's section in its own (first cross axis, z) plane."""
    return _outline(prism, segments).translate(prism.centre)


def _outline(prism: Prism, segments: int) -> CrossSection:
    """The prism's section centred on the origin (a hexagon has flats facing ±u)."""
    if prism.sides == 6:
        return CrossSection.circle(prism.radius, 6).rotate(30.0)
    # Polygon round the true circle (its sides touch it), so checks err on the safe side.
    return CrossSection.circle(prism.radius / math.cos(math.pi / segments), segments)


def prism_solid(prism: Prism, segments: int = 32) -> Manifold:
    """The prism as a solid in the module frame."""
    from hormodular.cad.geometry import prism_x

    section = _section(prism, segments)
    if prism.axis == 0:
        return prism_x(section, prism.start, prism.end)
    # Along Y: draw the (x, z) section as (z, x) for prism_y.
    swapped = _outline(prism, segments).translate((prism.centre[1], prism.centre[0]))
    from hormodular.cad.geometry import prism_y

    return prism_y(swapped, prism.start, prism.end)


def fastener_solid(
    fastener: Fastener, *, segments: int = 32, shank_diameter_mm: float | None = None
) -> Manifold:
    """The fastener (head + shank + nut) as one solid, module frame, zero joint angle."""
    pieces = [
        prism_solid(p, segments)
        for p in fastener_prisms(fastener, shank_diameter_mm=shank_diameter_mm)
    ]
    return Manifold.batch_boolean(pieces, _add())


def _add():
    from manifold3d import OpType

    return OpType.Add
