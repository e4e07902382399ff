"""The solids of a REPY-2.1 module, as functions of its :class:`ModuleLayout`.

Every function returns a :class:`manifold3d.Manifold` in the MODULE FRAME (assembly
pose, mm); see :mod:`hormodular.cad.layout` for the frame and the stacking of the
plates. Circle resolution comes from ``layout.fit.segments`` on every call.
"""

from __future__ import annotations

import math

from manifold3d import CrossSection, Manifold, OpType

from hormodular.cad.geometry import (
    box,
    circle,
    cylinder_x,
    cylinder_y,
    prism_x,
    prism_y,
    rectangle,
    rounded_rectangle,
    subtract,
    union,
)
from hormodular.cad.holes import HolePlan, default_hole_plan
from hormodular.cad.layout import (
    ACCESS_DEPTH_MM,
    ACCESS_RADIUS_MM,
    MIN_WALL_MM,
    ModuleLayout,
    horn_arm_angles_deg,
)
from hormodular.cad.servo import Horn

_EPS = 0.01  # overlap so that touching solids fuse and cutters pass fully through
_WINDOW_MARGIN_MM = 2.5  # wall kept between a base's wiring window and its holes


def envelope(layout: ModuleLayout) -> Manifold:
    """The module's outline: the base square swept along Y (square corners).

    Only the bases get rounded corners; clipping the ears with the rounded outline
    would leave knife edges where an ear meets a corner.
    """
    half = layout.side_mm / 2
    a = layout.axis_to_end_mm + 1.0
    return box((-half, half), (-a, a), (-half, half))


def _base_plate(
    layout: ModuleLayout,
    y0: float,
    y1: float,
    window_x: tuple[float, float],
    holes: HolePlan,
    connector: int,
) -> Manifold:
    """A base: rounded square plate over ``y0..y1`` with connector/board holes and window."""
    half = layout.side_mm / 2
    r = layout.base_corner_radius_mm
    plate = prism_y(rounded_rectangle(-half, half, -half, half, r, layout.fit.segments(r)), y0, y1)
    cutters = []
    for x, z, diameter in _base_holes(layout, holes, connector):
        seg = layout.fit.segments(diameter / 2)
        cutters.append(cylinder_y(diameter / 2, (z, x), y0 - _EPS, y1 + _EPS, seg))
    # Wiring window inside the hole square, kept between the ears standing on this base.
    hole_r = holes.connector_hole_mm / 2
    w = min(abs(u) for u, _ in layout.connector_holes_mm) - hole_r - _WINDOW_MARGIN_MM
    x0, x1 = max(-w, window_x[0]), min(w, window_x[1])
    if x1 - x0 > 4.0 and w > 2.0:
        window = rounded_rectangle(-w, w, x0, x1, 2.0, layout.fit.segments(2.0))
        cutters.append(prism_y(window, y0 - _EPS, y1 + _EPS))
    return subtract(plate, cutters)


def _base_holes(
    layout: ModuleLayout, plan: HolePlan, connector: int
) -> list[tuple[float, float, float]]:
    """Holes of a base ``(x, z, diameter)``: the connector square plus the board's own."""
    holes = [
        (u, v, plan.connector_hole(connector, i))
        for i, (u, v) in enumerate(layout.connector_holes_mm)
    ]
    for x, y, diameter in layout.pcb.holes:
        if all(math.hypot(x - u, y - v) > 1e-6 for u, v, _ in holes):
            holes.append((x, y, diameter))
    return holes


def _ear_section(layout: ModuleLayout, *, upper: bool, segments: int | None = None) -> CrossSection:
    """An ear outline in (y, z): hull of a band on the base and a disc round the hinge."""
    half = layout.side_mm / 2
    inner = layout.base_inner_y_mm
    radius = layout.upper_ear_radius_mm if upper else layout.lower_ear_radius_mm
    seg = segments or layout.fit.segments(radius)
    if upper:
        band = rectangle(inner - layout.band_mm, inner + layout.wall_mm / 2, -half, half)
    else:
        band = rectangle(-inner - layout.wall_mm / 2, -inner + layout.band_mm, -half, half)
    return CrossSection.batch_hull([band, circle(radius, (0.0, 0.0), seg)])


def lower_half(
    layout: ModuleLayout, holes: HolePlan | None = None, *, locating: bool = True
) -> Manifold:
    """The lower part: back base, pivot bearing ear and the ear the servo tabs screw to.

    ``locating=False`` leaves out the ribs that locate the servo in its cavity (to
    check the cavity's clearance itself).
    """
    fit = layout.fit
    holes = holes or default_hole_plan(layout)
    a = layout.axis_to_end_mm
    base = _base_plate(
        layout,
        -a,
        -a + layout.wall_mm,
        (layout.lower_pivot_ear_x_mm[1] + 1.0, layout.mount_ear_x_mm[0] - 1.0),
        holes,
        2,
    )
    ear = _ear_section(layout, upper=False)
    pivot = prism_x(ear, *layout.lower_pivot_ear_x_mm)
    bearing_r = holes.pivot_bearing_mm / 2
    pivot = subtract(
        pivot,
        [
            cylinder_x(
                bearing_r,
                (0.0, 0.0),
                layout.lower_pivot_ear_x_mm[0] - _EPS,
                layout.lower_pivot_ear_x_mm[1] + _EPS,
                fit.segments(bearing_r),
            )
        ],
    )
    mount = prism_x(ear, *layout.mount_ear_x_mm)
    mount = subtract(mount, _servo_opening(layout, holes.tab_slot_radius_mm))
    if locating:
        mount = union([mount, *_locating_ribs(layout)])
    ear_ranges = [layout.lower_pivot_ear_x_mm, layout.mount_ear_x_mm]
    ears = subtract(
        union([pivot, mount]),
        [*_access_bores(layout, -1.0, holes, ear_ranges), *_base_room(layout, 1.0, ear_ranges)],
    )
    return subtract(union([base, ears]) ^ envelope(layout), _neighbour_room(layout))


def neighbour_radius_mm(layout: ModuleLayout) -> float:
    """Farthest reach from the hinge axis of a side neighbour's back base (its corners)."""
    half, r = layout.side_mm / 2, layout.base_corner_radius_mm
    return (half - r) * math.sqrt(2.0) + r


def _neighbour_room(layout: ModuleLayout) -> list[Manifold]:
    """Where a module screwed onto a side connector turns past the lower half.

    A side neighbour's back base lies on the right or left face and turns with the
    upper half about the hinge; its corners reach :func:`neighbour_radius_mm` from
    the axis. The lower base, as wide as the module, reaches past the side faces
    (Futaba: 0.7 mm) or up to them (SG90): where that radius plus
    ``Fit.neighbour_clearance_mm`` reaches into it, it is cut back to that clearance
    from each face (a square-cornered notch round the reach, so no knife edge).
    """
    gap = layout.fit.neighbour_clearance_mm
    reach = neighbour_radius_mm(layout) + gap + 0.05  # 0.05: the polygons' facets
    inner = layout.base_inner_y_mm
    if reach <= inner:
        return []
    zc = math.sqrt(reach**2 - inner**2)
    far = layout.side_mm
    if layout.side_mm / 2 - zc < layout.base_corner_radius_mm + MIN_WALL_MM:
        zc = far  # the notch would leave a sliver at the base's rounded corner
    ys, zs = (-reach, -inner + 1.0), (-zc, zc)
    right = layout.side_connector_offset_mm - gap
    left = layout.pivot_face_x_mm + gap
    return [box((right, far), ys, zs), box((-far, left), ys, zs)]


def _servo_opening(layout: ModuleLayout, slot_radius_mm: float) -> list[Manifold]:
    """Cutters for the mount ear: the body cavity and one slot per tab hole.

    The tab holes sit closer to the body than a printable wall (Futaba: 0.75 mm), so
    each screw hole opens into the cavity as a slot instead of leaving a sliver.
    """
    fit = layout.fit
    servo = layout.servo
    y0, y1 = layout.servo_y_range_mm()
    w = servo.body_width_mm / 2 + fit.servo_width_clearance_mm
    cy0, cy1 = y0 - fit.servo_length_clearance_mm, y1 + fit.servo_length_clearance_mm
    x0, x1 = layout.mount_ear_x_mm[0] - _EPS, layout.mount_ear_x_mm[1] + _EPS
    cutters = [prism_x(rectangle(cy0, cy1, -w, w), x0, x1)]
    r = slot_radius_mm
    seg = fit.segments(r)
    near = [(y, z) for y, z in layout.tab_hole_centres_mm() if y > 0]
    for y, z in layout.tab_hole_centres_mm():
        edge = cy0 if y < 0 else cy1
        slot = CrossSection.batch_hull([circle(r, (y, z), seg), circle(r, (edge, z), seg)])
        cutters.append(prism_x(slot, x0, x1))
    if len(near) > 1:
        # Printed base down, the web between two slots of the near tab would start in
        # mid-air (its only anchor is above the slots): one slot joins them, and its
        # ceiling is a bridge between the hole tops, anchored on both sides.
        joined = [circle(r, c, seg) for y, z in near for c in ((y, z), (cy1, z))]
        cutters.append(prism_x(CrossSection.batch_hull(joined), x0, x1))
    return cutters


def _locating_ribs(layout: ModuleLayout) -> list[Manifold]:
    """Ribs in the mount ear's cavity that put the servo's shaft on the hinge axis.

    The cavity keeps its clearance (``Fit.servo_width_clearance_mm``,
    ``servo_length_clearance_mm``) for the servo to go in; these ribs, running through
    the ear along X, reach exactly to the nominal servo body, so it sits centred
    across (two ribs on each side wall, a trapezoid 2 mm wide at the wall, 1 mm at the
    tip) and against the lower base along Y (its far tab rests on the base; a 45°
    gusset in each near corner of the cavity stops the body's near end, and in a
    module stretched past its servo one in each far corner too). Printed
    holes come out a little small, so the ribs grip: they are crush ribs.
    """
    fit = layout.fit
    servo = layout.servo
    y0, y1 = layout.servo_y_range_mm()
    half = servo.body_width_mm / 2
    w = half + fit.servo_width_clearance_mm
    cy1 = y1 + fit.servo_length_clearance_mm
    x0, x1 = layout.mount_ear_x_mm
    ribs = []
    for yc in (y0 + 0.25 * (y1 - y0), y0 + 0.75 * (y1 - y0)):
        for sign in (-1.0, 1.0):
            rib = CrossSection.hull_points(
                [
                    (yc - 1.0, sign * (w + _EPS)),
                    (yc + 1.0, sign * (w + _EPS)),
                    (yc + 0.5, sign * half),
                    (yc - 0.5, sign * half),
                ]
            )
            ribs.append(prism_x(rib, x0, x1))
    ends = [(y1, cy1 + _EPS)]
    if layout.base_inner_y_mm > -y0 + servo.tab_width_mm + 1e-6:
        # A module stretched past its servo (layout_for) leaves the far tab short of the
        # base: gussets in the far corners stop the body's far end as well.
        ends.append((y0, y0 - fit.servo_length_clearance_mm - _EPS))
    if fit.servo_length_clearance_mm > 0:
        stop = fit.servo_length_clearance_mm
        for body_end, cavity_end in ends:
            for sign in (-1.0, 1.0):
                gusset = CrossSection.hull_points(
                    [
                        (cavity_end, sign * (w - 2.0 - stop)),
                        (body_end, sign * (w - 2.0)),
                        (body_end, sign * (w + _EPS)),
                        (cavity_end, sign * (w + _EPS)),
                    ]
                )
                ribs.append(prism_x(gusset, x0, x1))
    return ribs


def upper_half(layout: ModuleLayout, horn: Horn, holes: HolePlan | None = None) -> Manifold:
    """The upper part for one horn: front base, pivot-screw ear and horn ear."""
    fit = layout.fit
    holes = holes or default_hole_plan(layout)
    a = layout.axis_to_end_mm
    base = _base_plate(
        layout,
        a - layout.wall_mm,
        a,
        (layout.upper_pivot_ear_x_mm[1] + 1.0, layout.horn_ear_x_mm[0] - 1.0),
        holes,
        0,
    )
    ear = _ear_section(layout, upper=True)

    px0, px1 = layout.upper_pivot_ear_x_mm
    pivot_cutters = _side_holes(layout, holes, 3, px0, px1)
    tap_r = holes.pivot_tap_mm / 2
    pivot_cutters.append(cylinder_x(tap_r, (0.0, 0.0), px0 - _EPS, px1 + _EPS, fit.segments(tap_r)))
    head_r = holes.pivot_recess_diameter_mm / 2
    pivot_cutters.append(
        cylinder_x(
            head_r,
            (0.0, 0.0),
            px0 - 1.0,
            px0 + holes.pivot_recess_depth_mm,
            fit.segments(head_r),
        )
    )
    pivot = subtract(prism_x(ear, px0, px1), pivot_cutters)

    hx0, hx1 = layout.horn_ear_x_mm
    horn_cutters = _side_holes(layout, holes, 1, hx0, hx1)
    hub_r = horn.hub_radius_mm + fit.horn_clearance_mm
    horn_cutters.append(
        cylinder_x(hub_r, (0.0, 0.0), hx0 - _EPS, layout.horn_seat_x_mm + _EPS, fit.segments(hub_r))
    )
    horn_cutters.append(
        prism_x(horn_outline(layout, horn, fit.horn_clearance_mm), layout.horn_seat_x_mm, hx1 + 1.0)
    )
    horn_cutters.append(shaft_slot(layout))
    horn_ear = subtract(prism_x(ear, hx0, hx1), horn_cutters)
    ear_ranges = [layout.upper_pivot_ear_x_mm, layout.horn_ear_x_mm]
    ears = subtract(
        union([pivot, horn_ear]),
        [*_access_bores(layout, 1.0, holes, ear_ranges), *_base_room(layout, -1.0, ear_ranges)],
    )
    return union([base, ears]) ^ envelope(layout)


def shaft_slot(layout: ModuleLayout) -> Manifold:
    """The slot through the horn ear from the hub hole to the ear's edge toward −Y.

    The servo shaft stands past the horn ear's inner face, so the upper half slides
    on along −Y (:data:`UPPER_HALF_DIRECTION`) with the shaft running in this slot;
    the horn goes on afterwards from outside, along the shaft.
    """
    x0, x1 = layout.horn_ear_x_mm
    w = layout.servo.shaft_radius_mm + layout.fit.shaft_slot_clearance_mm
    r = layout.upper_ear_radius_mm
    # The mouth flares out at 45° so the ear's rim meets the slot at an obtuse corner
    # (a square cut through the rounded rim would leave two knife edges).
    flare = 2.5
    mouth = CrossSection.hull_points(
        [(-(r + 1.0), -(w + flare)), (-(r + 1.0), w + flare), (-(r - 1.5), w), (-(r - 1.5), -w)]
    )
    section = rectangle(-(r + 1.0), 0.0, -w, w) + mouth
    return prism_x(section, x0 - 1.0, x1 + 1.0)


#: How the upper half goes on: sliding along −Y (from the front), the shaft in its slot.
UPPER_HALF_DIRECTION = (0.0, -1.0, 0.0)
#: The round horn is keyed by two flats, each this fraction of its radius from the
#: centre; the maker cuts them with pliers, as the thesis does for every horn (fig. 4.14).
ROUND_HORN_FLAT = 0.8


def _access_bores(
    layout: ModuleLayout, side: float, holes: HolePlan, ears: list[tuple[float, float]]
) -> list[Manifold]:
    """The connector holes through the ears' roots, and room behind them (cut from the ears).

    ``side`` is +1 for the front (upper) base, -1 for the back (lower) base; ``ears``
    the x ranges of the ear plates standing on it. The ears reach into the base plate
    to fuse with it, so each hole is cut through them too. Where an ear stands closer
    to a hole than ``ACCESS_RADIUS_MM`` (room for a screw head or a nut), the ear is
    notched over its whole thickness from the hole's side to its outer edge,
    ``ACCESS_DEPTH_MM`` deep from the base's inner face (a notch, not a round bore,
    so no knife edge is left on the ear). The notch's far side rises at 45° toward
    the ear's edge (:func:`_notch_section`): printed base down, the ear above it
    then grows out at 45° instead of hanging flat over the notch.
    """
    inner = side * layout.base_inner_y_mm
    outer = side * (layout.axis_to_end_mm + 1.0)
    w0, w1 = sorted((inner, outer))
    connector = 0 if side > 0 else 2
    cutters = []
    for index, (x, z) in enumerate(layout.connector_holes_mm):
        r = holes.connector_hole(connector, index) / 2
        cutters.append(cylinder_y(r, (z, x), w0 - _EPS, w1, layout.fit.segments(r)))
        for e0, e1 in ears:
            if e1 <= x - ACCESS_RADIUS_MM or e0 >= x + ACCESS_RADIUS_MM:
                continue
            cutters.append(prism_x(_notch_section(layout, side, z), e0 - _EPS, e1 + _EPS))
    return cutters


def _notch_section(layout: ModuleLayout, side: float, z: float) -> CrossSection:
    """The (y, z) outline of an ear's notch behind a base hole at height ``z``.

    Room ``ACCESS_DEPTH_MM`` deep from the base's inner face from ``ACCESS_RADIUS_MM``
    short of the hole's centre out to the ear's edge; beyond the room its ceiling
    rises at 45° to the edge, so no layer of the ear hangs out flat over the notch.
    """
    inner = side * layout.base_inner_y_mm + side * _EPS
    deep = side * (layout.base_inner_y_mm - ACCESS_DEPTH_MM)
    edge = layout.side_mm / 2 + 0.5
    start = abs(z) - ACCESS_RADIUS_MM
    sign = 1.0 if z > 0 else -1.0
    points = [
        (inner, sign * start),
        (deep, sign * start),
        (deep - side * (edge - start), sign * edge),
        (inner, sign * edge),
    ]
    return CrossSection.hull_points(points)


def _base_room(
    layout: ModuleLayout, side: float, ears: list[tuple[float, float]]
) -> list[Manifold]:
    """Where the other half's ears would sweep through the room behind a base's holes.

    ``side`` is +1 for the front base (cut from the lower ears), -1 for the back base
    (cut from the upper ears); ``ears`` the x ranges of the ear plates cut. The halves
    turn ±90° about the hinge; on a short module one half's ear corners pass behind the
    other half's base, where the connector's screw heads or nuts sit. The access bore
    behind each of that base's holes, swept over the joint range
    (:func:`hormodular.cad.sweep.swept_section`), is cut through the whole thickness of
    every ear plate it reaches (no sliver is left at the plate's side).
    """
    from hormodular.cad.sweep import swept_section

    inner = side * layout.base_inner_y_mm
    y0, y1 = sorted((inner, inner - side * ACCESS_DEPTH_MM))
    cutters = []
    for x, z in layout.connector_holes_mm:
        section = None
        for e0, e1 in ears:
            if e1 <= x - ACCESS_RADIUS_MM or e0 >= x + ACCESS_RADIUS_MM:
                continue
            if section is None:
                bore = rectangle(y0, y1, z - ACCESS_RADIUS_MM, z + ACCESS_RADIUS_MM)
                section = swept_section(bore)
            cutters.append(prism_x(section, e0 - _EPS, e1 + _EPS))
    return cutters


def _side_holes(
    layout: ModuleLayout, holes: HolePlan, connector: int, x0: float, x1: float
) -> list[Manifold]:
    """Cutters for the four holes of side connector ``connector`` through ``x0..x1``."""
    cutters = []
    for index, centre in enumerate(layout.side_hole_centres_mm()):
        r = holes.connector_hole(connector, index) / 2
        cutters.append(cylinder_x(r, centre, x0 - _EPS, x1 + _EPS, layout.fit.segments(r)))
    return cutters


def horn_outline(layout: ModuleLayout, horn: Horn, grow_mm: float = 0.0) -> CrossSection:
    """The horn's top (disc plus arms) in (y, z), grown by ``grow_mm``.

    A round horn (no arms) is a disc with two flats at z = ±``ROUND_HORN_FLAT`` × its
    radius, so its pocket passes torque by shape.
    """
    seg_top = layout.fit.segments(horn.top_radius_mm)
    disc = circle(horn.top_radius_mm + grow_mm, (0.0, 0.0), seg_top)
    if horn.arms == 0:
        flat = ROUND_HORN_FLAT * horn.top_radius_mm + grow_mm
        big = horn.top_radius_mm + grow_mm + 1.0
        return disc ^ rectangle(-big, big, -flat, flat)
    pieces = [disc]
    for angle in horn_arm_angles_deg(layout, horn):
        tip = (
            horn.arm_length_mm * math.cos(math.radians(angle)),
            horn.arm_length_mm * math.sin(math.radians(angle)),
        )
        root_r = max(horn.arm_tip_radius_mm, horn.hub_radius_mm)
        pieces.append(
            CrossSection.batch_hull(
                [
                    circle(root_r + grow_mm, (0.0, 0.0), layout.fit.segments(root_r)),
                    circle(
                        horn.arm_tip_radius_mm + grow_mm,
                        tip,
                        layout.fit.segments(horn.arm_tip_radius_mm),
                    ),
                ]
            )
        )
    return CrossSection.batch_boolean(pieces, OpType.Add)


def horn_solid(layout: ModuleLayout, horn: Horn) -> Manifold:
    """The horn itself, mounted on the shaft (assembly pose; its bore on the shaft)."""
    seat = layout.horn_seat_x_mm
    hub = cylinder_x(
        horn.hub_radius_mm,
        (0.0, 0.0),
        seat - horn.hub_height_mm,
        seat,
        layout.fit.segments(horn.hub_radius_mm),
    )
    top = prism_x(horn_outline(layout, horn), seat, seat + horn.top_height_mm)
    # The hub's splined bore sits on the shaft (modelled at the shaft's radius).
    shaft = layout.servo
    bore = cylinder_x(
        shaft.shaft_radius_mm,
        (0.0, 0.0),
        seat - horn.hub_height_mm - _EPS,
        layout.servo_top_x_mm + shaft.shaft_height_mm,
        layout.fit.segments(shaft.shaft_radius_mm),
    )
    return (hub + top) - bore


def servo_solid(layout: ModuleLayout) -> Manifold:
    """The servo body, tabs (with holes) and shaft in assembly pose."""
    servo = layout.servo
    x0, x1 = layout.servo_bottom_x_mm, layout.servo_top_x_mm
    y0, y1 = layout.servo_y_range_mm()
    w = servo.body_width_mm / 2
    body = box((x0, x1), (y0, y1), (-w, w))
    tx0 = x0 + servo.tab_height_mm
    tx1 = tx0 + servo.tab_thickness_mm
    t = servo.tab_length_mm / 2
    tabs = [
        box((tx0, tx1), (y0 - servo.tab_width_mm, y0 + _EPS), (-t, t)),
        box((tx0, tx1), (y1 - _EPS, y1 + servo.tab_width_mm), (-t, t)),
    ]
    shaft = cylinder_x(
        servo.shaft_radius_mm,
        (0.0, 0.0),
        x1 - _EPS,
        x1 + servo.shaft_height_mm,
        layout.fit.segments(servo.shaft_radius_mm),
    )
    holes = [
        cylinder_x(
            servo.hole_radius_mm,
            c,
            tx0 - _EPS,
            tx1 + _EPS,
            layout.fit.segments(servo.hole_radius_mm),
        )
        for c in layout.tab_hole_centres_mm()
    ]
    return subtract(union([body, *tabs, shaft]), holes)


def servo_body_box(layout: ModuleLayout, grow_mm: tuple[float, float] = (0.0, 0.0)) -> Manifold:
    """The servo body box alone, grown by ``(across, along)`` mm per side."""
    y0, y1 = layout.servo_y_range_mm()
    w = layout.servo.body_width_mm / 2 + grow_mm[0]
    return box(
        (layout.servo_bottom_x_mm, layout.servo_top_x_mm),
        (y0 - grow_mm[1], y1 + grow_mm[1]),
        (-w, w),
    )


def collision_solids(layout: ModuleLayout) -> dict[str, list[Manifold]]:
    """Convex pieces for the simulator, per link, with coarse circles (24 segments).

    The lower link's pieces include the servo body (the servo is bolted to it).
    """
    a = layout.axis_to_end_mm
    half = layout.side_mm / 2
    r = layout.base_corner_radius_mm
    plate = rounded_rectangle(-half, half, -half, half, r, 24)
    outline = envelope(layout)
    lower_ear = _ear_section(layout, upper=False, segments=24)
    upper_ear = _ear_section(layout, upper=True, segments=24)
    lower = [
        prism_y(plate, -a, -a + layout.wall_mm),
        prism_x(lower_ear, *layout.lower_pivot_ear_x_mm) ^ outline,
        prism_x(lower_ear, *layout.mount_ear_x_mm) ^ outline,
        servo_body_box(layout),
    ]
    upper = [
        prism_y(plate, a - layout.wall_mm, a),
        prism_x(upper_ear, *layout.upper_pivot_ear_x_mm) ^ outline,
        prism_x(upper_ear, *layout.horn_ear_x_mm) ^ outline,
    ]
    return {"lower": [p.hull() for p in lower], "upper": [p.hull() for p in upper]}
