"""Choosing every fastener of a module: kind, size, standard length, nut or pilot hole.

Positions (module frame, zero joint angle):

* **servo tab screws** (lower link): head on the tab, through the tab hole and the
  mount ear's slot, nut under the mount ear;
* **pivot screw** (upper link): head sunk in the upper pivot ear, threaded into that
  ear, its shank the bearing the lower pivot ear turns on;
* **connector screws**, four per connector face. Every bundled robot joins a face to
  another module's *back* face, so the screw is put in from the back module (head
  on the inside of its base) and the face it joins is the *receiving* face: its
  entries (``connector`` 0, 1, 3) are that screw with its head seat in the partner
  (one back-wall thickness outside the face), and either a nut behind the face or a
  self-tapping thread cut into the face's wall. The back face's own entries
  (``connector`` 2) are the screws of a back-to-back link: head here, nut in the
  partner's back.

For each position the candidates are tried in order of preference (machine screw
with nut, then self-tapping screws, larger first; the shortest standard length
that meets the thread rule first) and the first that passes every check is taken:

* **thread rules** — nut: the tip reaches at least the nut's outer face (all of the
  nut's thread engaged); self-tapping screw into a printed wall: full thread
  (length in the wall less one pitch for the tapered tip) ≥ 1.0 × nominal diameter;
  pivot: ≥ 3 pitches threaded in the upper pivot ear (it is a pin: it carries the
  idle side's radial load, no tension);
* **own link** at zero angle: head, shank and nut must not intersect the link the
  fastener moves with (its holes are clearance holes while measuring, so only its
  own hole is touched), nor the servo when that is on the same link;
* **other link** over the whole joint range −90°…+90°: the fastener's swept volume
  (:mod:`hormodular.cad.sweep`) must keep ``Fit.fastener_gap_mm`` from the other
  half, the servo or horn on it, and the other link's fasteners.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from manifold3d import Manifold, OpType

from hormodular.cad import parts
from hormodular.cad.errors import CadError
from hormodular.cad.fasteners import (
    SELF_TAP_ENGAGEMENT_D,
    Fastener,
    FastenerTable,
    NutSpec,
    PlacedNut,
    Prism,
    ScrewSpec,
    fastener_prisms,
    fastener_solid,
    fastener_table,
    prism_solid,
)
from hormodular.cad.holes import HolePlan, default_hole_plan
from hormodular.cad.layout import ModuleLayout
from hormodular.cad.sweep import overlap_and_gap, swept_prisms

#: The pivot screw: pitches threaded into the upper pivot ear.
PIVOT_THREAD_PITCHES = 3
#: Radial allowance for the facets of a round hole and its screw (mm).
OWN_HOLE_FACETS_MM = 0.03
#: Gaps are measured (and reported) up to this distance (mm).
REPORT_GAP_MM = 5.0
#: Overlap (mm³) below which two solids count as only touching.
TOUCH_MM3 = 1e-3


def _point(values: np.ndarray | tuple[float, ...]) -> tuple[float, float, float]:
    """Three floats (a point or direction of the module frame)."""
    x, y, z = (float(v) for v in values)
    return (x, y, z)


#: Receiving connector faces: machine screw + nut first, then self-tapping screws.
CONNECTOR_CANDIDATES = (("iso7380", "M3"), ("iso7049", "ST2.9"), ("iso7049", "ST2.2"))
#: The pivot screw, largest first.
PIVOT_CANDIDATES = (("iso7380", "M3"), ("iso7045", "M2.5"), ("iso7045", "M2"))
#: Servo tab screws (with nuts): pan heads, the largest that passes the tab hole.
TAB_CANDIDATES = (("iso7045", "M3"), ("iso7045", "M2.5"), ("iso7045", "M2"))


@dataclass(frozen=True)
class FastenerCheck:
    """What the planner measured for one chosen fastener (mm, mm³).

    Attributes:
        name: the fastener's position name.
        own_overlap_mm3: intersection with its own link (and servo) at zero angle.
        swept_overlap_mm3: intersection of its swept volume with the other link.
        swept_gap_mm: smallest gap of its swept volume to the other link (capped at
            ``REPORT_GAP_MM``).
        engaged_mm: thread engaged.
    """

    name: str
    own_overlap_mm3: float
    swept_overlap_mm3: float
    swept_gap_mm: float
    engaged_mm: float


@dataclass(frozen=True)
class FastenerPlan:
    """Every fastener of a module, the holes cut for them and what was measured."""

    fasteners: tuple[Fastener, ...]
    holes: HolePlan
    checks: tuple[FastenerCheck, ...]

    def by_connector(self, connector: int) -> list[Fastener]:
        """The fasteners of one connector face."""
        return [f for f in self.fasteners if f.connector == connector]


@dataclass
class _World:
    """The parts the planner checks against (pass-1 solids, clearance holes)."""

    layout: ModuleLayout
    own: dict[str, Manifold]
    other: dict[str, Manifold]
    heads_at_back: dict[tuple[str, str, float], bool] = field(default_factory=dict)


def plan_fasteners(layout: ModuleLayout, table: FastenerTable | None = None) -> FastenerPlan:
    """Choose and check every fastener of the module described by ``layout``.

    Raises:
        CadError: a position where no fastener of the table passes (named).
    """
    table = table or fastener_table()
    holes = default_hole_plan(layout)
    lower = parts.lower_half(layout, holes) + parts.servo_solid(layout)
    uppers = [parts.upper_half(layout, horn, holes) for horn in layout.servo.horns]
    horns = [parts.horn_solid(layout, horn) for horn in layout.servo.horns]
    upper = Manifold.batch_boolean([*uppers, *horns], OpType.Add)
    world = _World(layout, own={"lower": lower, "upper": upper}, other={})
    world.other = {"lower": upper, "upper": lower}

    chosen: list[tuple[Fastener, FastenerCheck]] = []
    chosen += _tab_screws(world, table)
    chosen.append(_pivot_screw(world, table))
    back_heads = _back_face_positions(world)
    for connector in (0, 1, 3):
        chosen += _receiving_face(world, table, connector, back_heads)
    chosen += _back_face(world, table)

    _check_against_each_other([f for f, _ in chosen], layout)
    fasteners = tuple(f for f, _ in chosen)
    return FastenerPlan(
        fasteners, _final_holes(layout, holes, fasteners), tuple(c for _, c in chosen)
    )


# -- checks -----------------------------------------------------------------------
def _inside(prisms: list[Prism], axis: int, keep_below: float | None, keep_above: float | None):
    """Clip pieces along ``axis`` to this module's side of a face plane."""
    kept = []
    for p in prisms:
        if p.axis != axis:
            kept.append(p)
            continue
        start, end = p.start, p.end
        if keep_below is not None:
            end = min(end, keep_below)
        if keep_above is not None:
            start = max(start, keep_above)
        if end - start > 1e-6:
            kept.append(replace(p, start=start, end=end))
    return kept


def _check(
    world: _World,
    fastener: Fastener,
    *,
    own_shank_mm: float | None = None,
    clip: tuple[int, float | None, float | None] | None = None,
) -> FastenerCheck | None:
    """Measure ``fastener`` against its own link and, swept, the other; ``None`` if it fails."""
    fit = world.layout.fit
    pieces = fastener_prisms(fastener)
    own_pieces = fastener_prisms(fastener, shank_diameter_mm=own_shank_mm)
    if clip is not None:
        pieces = _inside(pieces, *clip)
        own_pieces = _inside(own_pieces, *clip)
    # Its own hole may be exactly its size: allow for the two polygons' facets.
    own_pieces = [replace(p, radius=p.radius - OWN_HOLE_FACETS_MM) for p in own_pieces]
    own_solid = Manifold.batch_boolean([prism_solid(p) for p in own_pieces], OpType.Add)
    own_overlap = float((own_solid ^ world.own[fastener.link]).volume())
    if own_overlap > TOUCH_MM3:
        return None
    swept = swept_prisms(pieces)
    other = world.other[fastener.link]
    overlap = float((swept ^ other).volume())
    if overlap > TOUCH_MM3 or swept.min_gap(other, fit.fastener_gap_mm) < fit.fastener_gap_mm:
        return None
    gap = float(swept.min_gap(other, REPORT_GAP_MM))
    return FastenerCheck(fastener.name, own_overlap, overlap, gap, fastener.engaged_mm)


def _check_against_each_other(fasteners: list[Fastener], layout: ModuleLayout) -> None:
    """Swept fasteners of one link must clear the other link's fasteners too."""
    solids = {
        link: [fastener_solid(f) for f in fasteners if f.link == link]
        for link in ("lower", "upper")
    }
    for fastener in fasteners:
        others = solids["upper" if fastener.link == "lower" else "lower"]
        if not others:
            continue
        swept = swept_prisms(_inside_module(fastener, layout))
        target = Manifold.batch_boolean(others, OpType.Add)
        overlap, gap = overlap_and_gap(swept, target)
        if overlap > TOUCH_MM3 or gap < layout.fit.fastener_gap_mm:
            raise CadError(
                f"comes within {gap:.2f} mm of the other link's fasteners over the joint range",
                source=layout.servo.name,
                field=fastener.name,
            )


def _inside_module(fastener: Fastener, layout: ModuleLayout) -> list[Prism]:
    """The pieces of a fastener that lie inside this module (connector screws are clipped)."""
    pieces = fastener_prisms(fastener)
    if fastener.connector is None:
        return pieces
    clip = _face_clip(layout, fastener.connector)
    return _inside(pieces, *clip)


def _face_clip(layout: ModuleLayout, connector: int) -> tuple[int, float | None, float | None]:
    a = layout.axis_to_end_mm
    s = layout.side_connector_offset_mm
    return {
        0: (1, a, None),
        1: (0, s, None),
        2: (1, None, -a),
        3: (0, None, -s),
    }[connector]


# -- positions --------------------------------------------------------------------
def _tab_screws(world: _World, table: FastenerTable) -> list[tuple[Fastener, FastenerCheck]]:
    """Servo tab screws: pan head on the tab, nut under the mount ear."""
    layout = world.layout
    servo = layout.servo
    seat_x = layout.servo_bottom_x_mm + servo.tab_height_mm + servo.tab_thickness_mm
    ear_low = layout.mount_ear_x_mm[0]
    grip = seat_x - ear_low
    result = []
    for index, (y, z) in enumerate(layout.tab_hole_centres_mm()):
        found = None
        for kind, size in TAB_CANDIDATES:
            screw = table.screw(kind, size)
            nut = table.nut(size)
            if nut is None or screw.diameter_mm > 2 * servo.hole_radius_mm + 1e-9:
                continue
            length = screw.shortest(grip + nut.height_mm)
            if length is None:
                continue
            fastener = Fastener(
                name=f"tab-{index}",
                screw=screw,
                length_mm=length,
                link="lower",
                origin_mm=(seat_x, y, z),
                axis=(-1.0, 0.0, 0.0),
                nut=PlacedNut(nut, (ear_low, y, z)),
                connector=None,
                role="servo tab",
                engaged_mm=nut.height_mm,
                rule="nut: tip at least flush with the nut",
            )
            check = _check(world, fastener)
            if check is not None:
                found = (fastener, check)
                break
        if found is None:
            raise CadError(
                "no tab screw with nut fits (the nut would touch the servo or an ear)",
                source=servo.name,
                field=f"tab-{index}",
            )
        result.append(found)
    return result


def _pivot_screw(world: _World, table: FastenerTable) -> tuple[Fastener, FastenerCheck]:
    """The pivot: head sunk in the upper pivot ear, longest length that clears the servo."""
    layout = world.layout
    fit = layout.fit
    px0, px1 = layout.pivot_face_x_mm, layout.upper_pivot_ear_x_mm[1]
    for kind, size in PIVOT_CANDIDATES:
        screw = table.screw(kind, size)
        if screw.head_diameter_mm > fit.pivot_head_diameter_mm + 1e-9:
            continue
        seat = px0 + screw.head_height_mm + fit.head_recess_mm
        threaded = px1 - seat
        if threaded < PIVOT_THREAD_PITCHES * screw.pitch_mm:
            continue
        tap = screw.diameter_mm - 2 * fit.pivot_grip_mm
        for length in sorted(screw.lengths_mm, reverse=True):
            if seat + length <= layout.lower_pivot_ear_x_mm[0]:
                break  # shorter ones do not even reach the bearing
            fastener = Fastener(
                name="pivot",
                screw=screw,
                length_mm=length,
                link="upper",
                origin_mm=(seat, 0.0, 0.0),
                axis=(1.0, 0.0, 0.0),
                nut=None,
                connector=None,
                role="pivot",
                engaged_mm=round(threaded, 4),
                rule=f"threaded into the upper pivot ear: ≥ {PIVOT_THREAD_PITCHES} pitches",
            )
            pivot_world = _World(
                layout,
                own={"upper": _pivot_ear(layout, screw, tap, seat)},
                other=world.other,
            )
            check = _check(pivot_world, fastener, own_shank_mm=tap)
            if check is not None:
                return fastener, check
    raise CadError("no pivot screw fits the pivot ears", source=layout.servo.name, field="pivot")


def _pivot_ear(layout: ModuleLayout, screw: ScrewSpec, tap: float, seat: float) -> Manifold:
    """The upper half cut for one pivot screw candidate (its own-link check)."""
    fit = layout.fit
    holes = replace(
        default_hole_plan(layout),
        pivot_tap_mm=tap,
        pivot_recess_diameter_mm=screw.head_diameter_mm + 2 * fit.head_clearance_mm,
        pivot_recess_depth_mm=seat - layout.upper_pivot_ear_x_mm[0],
    )
    return parts.upper_half(layout, layout.servo.horns[0], holes)


def _face_geometry(layout: ModuleLayout, connector: int):
    """``(normal, inner face coordinate, wall thickness, hole centres in 3-D)`` of a face."""
    a = layout.axis_to_end_mm
    if connector in (0, 2):
        sign = 1.0 if connector == 0 else -1.0
        normal = np.array([0.0, sign, 0.0])
        centres = [np.array([u, sign * a, v]) for u, v in layout.connector_holes_mm]
        return normal, layout.wall_mm, centres
    sign = 1.0 if connector == 1 else -1.0
    s = layout.side_connector_offset_mm
    normal = np.array([sign, 0.0, 0.0])
    if connector == 1:
        wall = s - layout.horn_ear_x_mm[0]
    else:
        wall = layout.upper_pivot_ear_x_mm[1] + s
    centres = [np.array([sign * s, y, z]) for y, z in layout.side_hole_centres_mm()]
    return normal, wall, centres


def _back_face_positions(world: _World) -> list[np.ndarray]:
    """Head seats on the inside of the back base (where receiving screws' heads sit)."""
    layout = world.layout
    return [c + np.array([0.0, layout.wall_mm, 0.0]) for c in _face_geometry(layout, 2)[2]]


def _receiving_face(
    world: _World, table: FastenerTable, connector: int, back_heads: list[np.ndarray]
) -> list[tuple[Fastener, FastenerCheck]]:
    """The four screws that join ``connector`` to a partner's back face."""
    layout = world.layout
    normal, wall, centres = _face_geometry(layout, connector)
    partner_wall = layout.wall_mm  # the partner's back base (same module type)
    link = "upper"
    result = []
    for index, centre in enumerate(centres):
        seat = centre + normal * partner_wall
        inner = centre - normal * wall
        found = None
        for fastener in _receiving_candidates(
            table, connector, index, seat, inner, -normal, partner_wall, wall, link
        ):
            if not _head_fits_at_back(world, fastener, back_heads):
                continue
            check = _check(world, fastener, clip=_face_clip(layout, connector))
            if check is not None:
                found = (fastener, check)
                break
        if found is None:
            found = _from_this_side(world, table, connector, index, centre, inner, normal, wall)
        if found is None:
            raise CadError(
                "no screw joins this hole to a back face (no room for a nut, "
                "a self-tapping thread or the screw's tip)",
                source=layout.servo.name,
                field=f"connector-{connector}-hole-{index}",
            )
        result.append(found)
    return result


def _from_this_side(
    world: _World,
    table: FastenerTable,
    connector: int,
    index: int,
    centre: np.ndarray,
    inner: np.ndarray,
    normal: np.ndarray,
    wall: float,
) -> tuple[Fastener, FastenerCheck] | None:
    """Last resort: the screw put in from this face's side, its nut in the partner's back.

    For a face too thin for a self-tapping thread whose inside has room for a head
    but not for a nut and the screw's tail (a thin front base the lower ear sweeps by).
    """
    layout = world.layout
    screw = table.screw(*CONNECTOR_CANDIDATES[0])
    nut = table.nut(screw.size)
    partner_wall = layout.wall_mm
    length = screw.shortest(wall + partner_wall + nut.height_mm) if nut else None
    if nut is None or length is None:
        return None
    fastener = _nut_in_partner(
        screw, nut, length, "upper", connector, index, centre, normal, wall, partner_wall
    )
    tail = length - wall - partner_wall - nut.height_mm
    key = ("nut-at-back", screw.size, length)
    if key not in world.heads_at_back:
        # The nut and the screw's tail inside the partner's back base, as one block.
        block = replace(
            screw, head_diameter_mm=nut.across_corners_mm, head_height_mm=nut.height_mm + tail
        )
        world.heads_at_back[key] = all(
            _check(
                world,
                replace(
                    fastener,
                    name=f"{fastener.name}-nut-at-back",
                    screw=block,
                    link="lower",
                    origin_mm=_point(seat),
                    axis=(0.0, -1.0, 0.0),
                    length_mm=partner_wall,
                    nut=None,
                    connector=2,
                ),
                clip=_face_clip(layout, 2),
            )
            is not None
            for seat in _back_face_positions(world)
        )
    if not world.heads_at_back[key]:
        return None
    check = _check(world, fastener, clip=_face_clip(layout, connector))
    return None if check is None else (fastener, check)


def _nut_in_partner(
    screw: ScrewSpec,
    nut: NutSpec,
    length: float,
    link: str,
    connector: int,
    index: int,
    centre: np.ndarray,
    normal: np.ndarray,
    wall: float,
    partner_wall: float,
) -> Fastener:
    """A connector screw put in from inside this module, its nut in the partner module.

    ``centre`` is the hole centre on the face, ``normal`` the face's outward normal,
    ``wall`` this face's thickness (the head bears on its inside), ``partner_wall``
    the partner's (its nut bears on the partner's inside).
    """
    return Fastener(
        name=f"connector-{connector}-hole-{index}",
        screw=screw,
        length_mm=length,
        link=link,
        origin_mm=_point(centre - normal * wall),
        axis=_point(normal),
        nut=PlacedNut(nut, _point(centre + normal * partner_wall)),
        connector=connector,
        role="connector",
        engaged_mm=nut.height_mm,
        rule="nut (in the partner): tip at least flush with the nut",
    )


def _head_fits_at_back(world: _World, fastener: Fastener, back_heads: list[np.ndarray]) -> bool:
    """Does this screw's head fit inside a partner's back base at every hole?"""
    spacer = fastener.washer.thickness_mm if fastener.washer is not None else 0.0
    key = (fastener.screw.kind, fastener.screw.size, spacer)
    if key not in world.heads_at_back:
        world.heads_at_back[key] = all(
            _check(
                world,
                replace(
                    fastener,
                    name=f"{fastener.name}-head-at-back",
                    link="lower",
                    origin_mm=(float(seat[0]), float(seat[1]) + spacer, float(seat[2])),
                    axis=(0.0, -1.0, 0.0),
                    length_mm=world.layout.wall_mm + spacer,
                    nut=None,
                    connector=2,
                ),
                clip=_face_clip(world.layout, 2),
            )
            is not None
            for seat in back_heads
        )
    return world.heads_at_back[key]


def _receiving_candidates(
    table: FastenerTable,
    connector: int,
    index: int,
    seat: np.ndarray,
    inner: np.ndarray,
    axis: np.ndarray,
    partner_wall: float,
    wall: float,
    link: str,
):
    """Candidate fasteners for one receiving hole, in order of preference."""
    grip = partner_wall + wall
    name = f"connector-{connector}-hole-{index}"
    common: dict[str, Any] = {
        "name": name,
        "link": link,
        "origin_mm": _point(seat),
        "axis": _point(axis),
        "connector": connector,
        "role": "connector",
    }
    for kind, size in CONNECTOR_CANDIDATES:
        screw = table.screw(kind, size)
        if not screw.self_tapping:
            nut = table.nut(size)
            if nut is None:
                continue
            length = screw.shortest(grip + nut.height_mm)
            if length is None:
                continue
            yield Fastener(
                screw=screw,
                length_mm=length,
                nut=PlacedNut(nut, _point(inner)),
                engaged_mm=nut.height_mm,
                rule="nut: tip at least flush with the nut",
                **common,
            )
            continue
        need = SELF_TAP_ENGAGEMENT_D * screw.diameter_mm
        for washer in [None, *table.washers_for(screw)]:
            spacer = washer.thickness_mm if washer is not None else 0.0
            for length in screw.lengths_mm:
                engaged = min(length - spacer - partner_wall, wall) - screw.pitch_mm
                if engaged + 1e-9 < need:
                    continue
                yield Fastener(
                    screw=screw,
                    length_mm=length,
                    nut=None,
                    engaged_mm=round(engaged, 4),
                    rule=f"self-tapping: full thread in the wall ≥ {SELF_TAP_ENGAGEMENT_D:g} d",
                    washer=washer,
                    **{**common, "origin_mm": _point(seat - axis * spacer)},
                )


def _back_face(world: _World, table: FastenerTable) -> list[tuple[Fastener, FastenerCheck]]:
    """The back face's screws for a back-to-back link: head here, nut in the partner."""
    layout = world.layout
    normal, wall, centres = _face_geometry(layout, 2)
    screw = table.screw(*CONNECTOR_CANDIDATES[0])
    nut = table.nut(screw.size)
    assert nut is not None
    length = screw.shortest(2 * wall + nut.height_mm)
    if length is None:
        raise CadError("no standard length joins two back faces", source=layout.servo.name)
    result = []
    for index, centre in enumerate(centres):
        fastener = _nut_in_partner(
            screw, nut, length, "lower", 2, index, centre, normal, wall, wall
        )
        check = _check(world, fastener, clip=_face_clip(layout, 2))
        if check is None:
            raise CadError(
                "no room for the screw head inside the back base",
                source=layout.servo.name,
                field=fastener.name,
            )
        result.append((fastener, check))
    return result


def _final_holes(
    layout: ModuleLayout, holes: HolePlan, fasteners: tuple[Fastener, ...]
) -> HolePlan:
    """The holes cut for the chosen fasteners: pilots, the pivot's, the tab slots."""
    fit = layout.fit
    pilots = {}
    pivot = next(f for f in fasteners if f.role == "pivot")
    tab = next(f for f in fasteners if f.role == "servo tab")
    for fastener in fasteners:
        if fastener.connector is not None and fastener.screw.self_tapping:
            index = int(fastener.name.rsplit("-", 1)[1])
            pilots[(fastener.connector, index)] = fastener.screw.core_mm + fit.pilot_extra_mm
    return replace(
        holes,
        connector_pilots=pilots,
        pivot_tap_mm=pivot.screw.diameter_mm - 2 * fit.pivot_grip_mm,
        pivot_recess_diameter_mm=pivot.screw.head_diameter_mm + 2 * fit.head_clearance_mm,
        pivot_recess_depth_mm=pivot.origin_mm[0] - layout.upper_pivot_ear_x_mm[0],
        pivot_bearing_mm=pivot.screw.diameter_mm + 2 * fit.pivot_clearance_mm,
        tab_slot_radius_mm=max(
            layout.servo.hole_radius_mm, fit.clearance_diameter(tab.screw.diameter_mm) / 2
        ),
    )
