"""Every dimension of a REPY-2.1 module, computed from its servo, board and fit.

Pure numbers, no geometry: :class:`ModuleLayout` is what the solid builders in
:mod:`hormodular.cad.parts` and the documentation figure read. Coordinates are in
the MODULE FRAME (mm, zero joint angle): origin on the hinge axis at the module's
centre, +X along the hinge axis toward the right connector, +Y along the module
toward the front connector, +Z up.

Along X (the hinge axis), from the pivot side (-X, left connector) to the horn side
(+X, right connector)::

    upper pivot ear | gap | lower pivot ear | servo body (bottom -> top) | upper horn ear
                                              lower mount ear under the tabs

Along Y: the lower half (servo holder) carries the back connector at y = -a, the
upper half (horn carrier) the front connector at y = +a, a = base + tab width +
shaft distance, so the servo's far tab rests on the lower base and the shaft sits
on the hinge axis. This is the original's assignment (OpenRAVE ``Body`` = back,
``Head`` = front and sides).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from hormodular.cad.errors import CadError
from hormodular.cad.pcb import Pcb
from hormodular.cad.servo import Horn, Servo

#: The base is the board plus this margin on every side (digest: side = PCB side + 3 mm).
BOARD_MARGIN_MM = 1.5
#: The original REPY-2 walls are 4 mm for a 39.5 mm tall servo; walls scale with the servo.
WALL_PER_SERVO_HEIGHT = 4.0 / 39.5
#: Height of the straight band that joins an ear to its base, per mm of servo height.
EAR_BAND_PER_SERVO_HEIGHT = 12.0 / 39.5
#: Every connector: 4 holes on a square of this side, symmetric about the servo axis.
CONNECTOR_PITCH_MM = 30.0
#: Nominal diameter of the connector screws (M3); their holes are ``Fit`` clearance holes.
CONNECTOR_SCREW_MM = 3.0
#: Thinnest wall a part may have (FDM printers: three 0.4 mm perimeters).
MIN_WALL_MM = 1.2
#: Room kept behind a base's connector holes for a nut or a screw head: an M3 nut's
#: corners (3.18 mm) or the largest head (ISO 7380 M3, 2.85 mm) plus 0.3 mm, deep
#: enough for a nut and the screw's tail. Where an ear stands closer to a hole than
#: the radius, it is notched this deep from the base's inner face (cad.parts).
ACCESS_RADIUS_MM = 3.5
ACCESS_DEPTH_MM = 5.0
#: Longest a module is stretched (each end) to keep its side holes clear of that room.
MAX_STRETCH_MM = 30.0
#: Fused-deposition PLA as printed (documented in docs/cad.md).
PLA_DENSITY_G_CM3 = 1.24
PRINT_SOLID_FRACTION = 0.75
#: Printer bed (mm).
BED_SIZE_MM = (200.0, 200.0, 200.0)


@dataclass(frozen=True)
class Fit:
    """Fit tolerances (mm) for FDM prints. Clearances are per side / radial.

    Attributes:
        servo_width_clearance_mm: servo body to cavity, across the body.
        servo_length_clearance_mm: servo body to cavity, along the body.
        servo_top_clearance_mm: servo top face to the horn ear.
        servo_bottom_clearance_mm: servo bottom face to the lower pivot ear, so the
            tabs seat on the mount ear before the bottom touches (taken off that ear).
        ear_clearance_mm: gap between the upper and lower pivot ears along the hinge.
        horn_clearance_mm: horn outline to its pocket (FDM: ≥ 0.2 mm).
        clearance_hole_extra_mm: a screw's clearance hole is its nominal diameter plus
            this (M3: Ø3.4; printed holes come out about 0.2 mm small).
        pilot_extra_mm: a self-tapping screw's pilot hole is its thread core plus this
            (ST2.9: Ø2.4, ST2.2: Ø1.8).
        head_clearance_mm: a sunk screw head to its counterbore, radial.
        head_recess_mm: how far below the face a sunk head's top stays.
        fastener_gap_mm: smallest gap a fastener must keep from every part but its
            own hole, over the whole joint range.
        neighbour_clearance_mm: least gap between a module screwed onto a side
            connector and this module's lower half over the whole joint range.
        shaft_slot_clearance_mm: the servo shaft to the slot in the horn ear it
            passes while the upper half slides on (per side).
        pivot_clearance_mm: pivot screw to its bearing hole in the lower ear (radial;
            it sets how far the hinge may sit off the servo shaft's axis, ≤ 0.1 mm).
        pivot_grip_mm: how much smaller than the screw the hole it threads into is.
        pivot_screw_diameter_mm, pivot_head_diameter_mm, pivot_head_height_mm: the
            largest pivot ("fake axis") screw the layout makes room for (ISO 7380 M3
            button head); the screw itself is chosen by :mod:`hormodular.cad.placement`.
        segments_per_mm: circle resolution: segments = clamp(2π r · this, 24, 96).
    """

    servo_width_clearance_mm: float = 0.25
    servo_length_clearance_mm: float = 0.5
    servo_top_clearance_mm: float = 0.3
    servo_bottom_clearance_mm: float = 0.3
    ear_clearance_mm: float = 0.5
    horn_clearance_mm: float = 0.2
    clearance_hole_extra_mm: float = 0.4
    pilot_extra_mm: float = 0.2
    head_clearance_mm: float = 0.3
    head_recess_mm: float = 0.2
    fastener_gap_mm: float = 0.2
    shaft_slot_clearance_mm: float = 0.3
    neighbour_clearance_mm: float = 0.5
    pivot_clearance_mm: float = 0.1
    pivot_grip_mm: float = 0.2
    pivot_screw_diameter_mm: float = 3.0
    pivot_head_diameter_mm: float = 5.7
    pivot_head_height_mm: float = 1.65
    segments_per_mm: float = 1.5

    def __post_init__(self) -> None:
        for name, value in self.__dict__.items():
            if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0):
                raise CadError(
                    f"must be a finite number >= 0, got {value!r}", source="fit", field=name
                )
        if self.pivot_grip_mm >= self.pivot_screw_diameter_mm / 2:
            raise CadError("grip leaves no hole", source="fit", field="pivot_grip_mm")

    def clearance_diameter(self, screw_diameter_mm: float) -> float:
        """Clearance hole for a screw of ``screw_diameter_mm``."""
        return screw_diameter_mm + self.clearance_hole_extra_mm

    def segments(self, radius_mm: float) -> int:
        """Circular segments for a circle of ``radius_mm`` (a multiple of 4)."""
        count = round(2 * math.pi * radius_mm * self.segments_per_mm / 4.0) * 4
        return max(24, min(96, count))


@dataclass(frozen=True)
class ModuleLayout:
    """All dimensions of one module (mm, module frame). Build with :func:`layout_for`."""

    servo: Servo
    pcb: Pcb
    fit: Fit
    side_mm: float  # cross-section (square) of the bases
    base_corner_radius_mm: float
    wall_mm: float  # base and ear thickness
    band_mm: float  # straight band joining an ear to its base
    axis_to_end_mm: float  # a: hinge axis to each base's outer face
    half_width_mm: float  # c/2: hinge-axis extent of the ears (before clipping)
    pivot_ear_mm: float  # upper pivot ear thickness
    horn_ear_mm: float  # upper horn ear thickness
    servo_bottom_x_mm: float
    servo_top_x_mm: float
    mount_ear_x_mm: tuple[float, float]  # lower ear the tabs rest on
    lower_pivot_ear_x_mm: tuple[float, float]
    upper_pivot_ear_x_mm: tuple[float, float]
    horn_ear_x_mm: tuple[float, float]
    horn_seat_x_mm: float  # plane of the horn hub top (disc underside)
    lower_ear_radius_mm: float
    upper_ear_radius_mm: float
    side_connector_y_mm: float  # centre of the side hole square along Y
    connector_holes_mm: tuple[tuple[float, float], ...] = field(repr=False)

    @property
    def length_mm(self) -> float:
        """Overall length (front face to back face)."""
        return 2 * self.axis_to_end_mm

    @property
    def side_connector_offset_mm(self) -> float:
        """|x| of the side connector faces (ear outer faces, clipped to the base)."""
        return min(self.half_width_mm, self.side_mm / 2)

    @property
    def pivot_face_x_mm(self) -> float:
        """x of the left connector face (the upper pivot ear's outer face, as trimmed)."""
        return max(self.upper_pivot_ear_x_mm[0], -self.side_connector_offset_mm)

    @property
    def hinge_height_mm(self) -> float:
        """Height of the hinge axis above the floor when the module lies on a side."""
        return self.side_mm / 2

    @property
    def base_inner_y_mm(self) -> float:
        """|y| of the inner faces of both bases."""
        return self.axis_to_end_mm - self.wall_mm

    def servo_y_range_mm(self) -> tuple[float, float]:
        """Servo body extent along Y (the shaft is at y = 0)."""
        servo = self.servo
        return (-servo.shaft_y_mm, servo.body_length_mm - servo.shaft_y_mm)

    def tab_hole_centres_mm(self) -> list[tuple[float, float]]:
        """Tab hole centres ``(y, z)`` in the module frame."""
        start = -self.servo.shaft_y_mm
        return [(start + y, x) for x, y in self.servo.hole_positions_mm]

    def side_hole_centres_mm(self) -> list[tuple[float, float]]:
        """Side connector hole centres ``(y, z)`` on the ears."""
        return [(self.side_connector_y_mm + u, v) for u, v in self.connector_holes_mm]


def _side_for(cross_section_mm: float) -> float:
    """The smallest ``side_mm`` (rounded up to 0.1 mm) whose base spans ``cross_section_mm``."""
    return math.ceil(round((cross_section_mm - 2 * BOARD_MARGIN_MM) * 10, 6)) / 10


def layout_for(servo: Servo, pcb: Pcb, fit: Fit | None = None) -> ModuleLayout:
    """Compute a module's dimensions from its servo, board and fit.

    Raises:
        CadError: the servo and board cannot make a working module (named field).
    """
    fit = fit or Fit()
    side = pcb.side_mm + 2 * BOARD_MARGIN_MM
    half = CONNECTOR_PITCH_MM / 2
    hole_r = fit.clearance_diameter(CONNECTOR_SCREW_MM) / 2
    if half + hole_r + MIN_WALL_MM > side / 2:
        enough = _side_for(2 * (half + hole_r + MIN_WALL_MM))
        raise CadError(
            f"a {pcb.side_mm:g} mm board (a {side:.1f} mm base) cannot hold the "
            f"{CONNECTOR_PITCH_MM:.0f} mm connector square; side_mm {enough:.1f} would be enough",
            source=pcb.name,
            field="side_mm",
        )
    wall = WALL_PER_SERVO_HEIGHT * servo.body_height_mm
    if wall < MIN_WALL_MM:
        raise CadError(
            f"servo too small: walls would be {wall:.2f} mm",
            source=servo.name,
            field="body.height_mm",
        )
    band = EAR_BAND_PER_SERVO_HEIGHT * servo.body_height_mm
    axis_to_end = wall + servo.tab_width_mm + servo.shaft_y_mm

    pivot_ear = max(
        wall,
        fit.pivot_head_height_mm + fit.head_recess_mm + MIN_WALL_MM + 0.3,
        self_tapping_wall_mm(wall),
    )
    top_height = max(h.top_height_mm for h in servo.horns)
    if servo.horn_distance_mm - fit.servo_top_clearance_mm < MIN_WALL_MM:
        raise CadError(
            "horn sits too close to the servo top for a horn ear wall",
            source=servo.name,
            field="horn_distance_mm",
        )
    horn_ear = servo.horn_distance_mm - fit.servo_top_clearance_mm + top_height
    width = (
        pivot_ear
        + fit.ear_clearance_mm
        + wall
        + servo.body_height_mm
        + servo.horn_distance_mm
        + top_height
    )
    c2 = width / 2
    # Up to 0.5 mm of the stack may be trimmed by the base outline (SG90 + mini: 0.03);
    # compared to the micrometre, as _side_for rounds, so float noise (53.6 mm computed
    # as 53.60000000000001) neither refuses the side it suggests nor moves it.
    if round(width - side, 6) > 0.5:
        raise CadError(
            f"board too small for the servo: the plates along the hinge axis need "
            f"{width:.1f} mm, a {pcb.side_mm:g} mm board makes a {side:.1f} mm cross-section "
            f"(side_mm + {2 * BOARD_MARGIN_MM:g} mm); side_mm {_side_for(width - 0.5):.1f} "
            "would be enough",
            source=pcb.name,
            field="side_mm",
        )
    # A stack wider than the base is trimmed on the pivot side only, so the horn stays
    # flush with (never proud of) the right connector face.
    right = min(c2, side / 2)
    upper_pivot = (right - width, right - width + pivot_ear)
    bottom = upper_pivot[1] + fit.ear_clearance_mm + wall
    lower_pivot = (upper_pivot[1] + fit.ear_clearance_mm, bottom - fit.servo_bottom_clearance_mm)
    if lower_pivot[1] - lower_pivot[0] < MIN_WALL_MM + 0.3:
        raise CadError(
            "bottom clearance leaves no lower pivot ear",
            source="fit",
            field="servo_bottom_clearance_mm",
        )
    top = bottom + servo.body_height_mm
    mount = (bottom + servo.tab_height_mm - wall, bottom + servo.tab_height_mm)
    if mount[0] < lower_pivot[1] + MIN_WALL_MM:
        raise CadError(
            "tabs too low: no room for the mount ear", source=servo.name, field="tabs.height_mm"
        )
    horn_ear_x = (top + fit.servo_top_clearance_mm, right)
    seat = top + servo.horn_distance_mm

    near_tab_tip = servo.body_length_mm - servo.shaft_y_mm + servo.tab_width_mm
    lower_radius = near_tab_tip + 1.0
    if lower_radius > axis_to_end - wall - fit.ear_clearance_mm:
        raise CadError("near tab reaches the upper base", source=servo.name, field="shaft.y_mm")

    # The module ends where the servo does, unless its side holes would then run into
    # the room kept behind the bases' holes for nuts and heads: the front base's room
    # is notched into the upper ears, the back base's room swept over the joint range
    # is cut from them. A short servo (the SG90) is stretched at both ends until every
    # side hole keeps a whole wall (hole radius + MIN_WALL_MM) clear of both.
    need = hole_r + MIN_WALL_MM + 0.3
    stretched = axis_to_end
    while True:
        base_inner = stretched - wall
        radius_max = base_inner - fit.ear_clearance_mm
        centre = _side_square_centre(half, need, radius_max)
        if centre is not None and _side_holes_clear_of_rooms(centre, half, hole_r, base_inner):
            y_c = centre
            break
        if stretched - axis_to_end >= MAX_STRETCH_MM:
            raise CadError(
                "servo too short for the side connectors", source=servo.name, field="shaft.y_mm"
            )
        stretched = round(stretched + 0.1, 6)
    axis_to_end = stretched
    # Room round the lowest side holes for the hole wall and a nut's corners.
    margin = need + 1.2
    upper_radius = min(radius_max, max(lower_radius, math.hypot(half - y_c, half) + margin))
    max_reach = max(h.reach_mm for h in servo.horns) + fit.horn_clearance_mm
    if max_reach + MIN_WALL_MM > min(upper_radius, side / 2):
        raise CadError("horn larger than the module's ear", source=servo.name, field="horns")

    holes = tuple((sx * half, sz * half) for sx in (-1, 1) for sz in (-1, 1))
    return ModuleLayout(
        servo=servo,
        pcb=pcb,
        fit=fit,
        side_mm=side,
        base_corner_radius_mm=pcb.corner_radius_mm + BOARD_MARGIN_MM,
        wall_mm=wall,
        band_mm=band,
        axis_to_end_mm=axis_to_end,
        half_width_mm=c2,
        pivot_ear_mm=pivot_ear,
        horn_ear_mm=horn_ear,
        servo_bottom_x_mm=bottom,
        servo_top_x_mm=top,
        mount_ear_x_mm=mount,
        lower_pivot_ear_x_mm=lower_pivot,
        upper_pivot_ear_x_mm=upper_pivot,
        horn_ear_x_mm=horn_ear_x,
        horn_seat_x_mm=seat,
        lower_ear_radius_mm=lower_radius,
        upper_ear_radius_mm=upper_radius,
        side_connector_y_mm=y_c,
        connector_holes_mm=holes,
    )


def _side_square_centre(half: float, need: float, radius_max: float) -> float | None:
    """Y of the side hole square's centre, or ``None`` if the ears cannot hold it.

    Centred on the hinge axis when the ear (at most ``radius_max`` round the axis, to
    swing past the lower base) holds the lower holes with ``need`` of wall round them;
    otherwise moved toward the upper base just enough.
    """
    if math.hypot(half, half) + need <= radius_max:
        return 0.0
    reach = radius_max - need
    if reach <= half:
        return None
    return half - math.sqrt(reach**2 - half**2)


def _side_holes_clear_of_rooms(
    centre: float, half: float, hole_r: float, base_inner: float
) -> bool:
    """Do side holes on a square centred at ``centre`` keep their walls out of the rooms?

    The front room is notched into the upper ears ``ACCESS_DEPTH_MM`` deep behind the
    front base from ``ACCESS_RADIUS_MM`` short of the hole row outward, its far side
    rising at 45° to the ears' edge (cad.parts): in the (y, |z|) plane the line
    ``y + |z| = base_inner - ACCESS_DEPTH_MM + half - ACCESS_RADIUS_MM``, which passes
    closest to the upper side holes. The back room's closest approach to the hinge
    axis, swept over the joint range, is the radius of its inner corner.
    """
    wall = hole_r + MIN_WALL_MM
    to_notch = (base_inner - ACCESS_DEPTH_MM - ACCESS_RADIUS_MM - (centre + half)) / math.sqrt(2)
    front_ok = to_notch + 1e-9 >= wall
    room_radius = math.hypot(base_inner - ACCESS_DEPTH_MM, half - ACCESS_RADIUS_MM)
    farthest = max(math.hypot(centre + half, half), math.hypot(centre - half, half))
    return front_ok and farthest + wall <= room_radius + 1e-9


def self_tapping_wall_mm(partner_wall_mm: float) -> float:
    """Thinnest wall that holds a standard self-tapping connector screw's whole thread.

    The left connector face (upper pivot ear) has the lower pivot ear 0.5 mm behind
    it, so a screw joining it to a partner's base (``partner_wall_mm`` thick) must
    end inside the ear with the engagement rule met. Shortest over the table's
    self-tapping screws, lengths and the washers that may set a head higher.
    """
    from hormodular.cad.fasteners import SELF_TAP_ENGAGEMENT_D, fastener_table

    best = math.inf
    table = fastener_table()
    for screw in table.screws:
        if not screw.self_tapping:
            continue
        need = SELF_TAP_ENGAGEMENT_D * screw.diameter_mm + screw.pitch_mm
        for spacer in [0.0, *(w.thickness_mm for w in table.washers_for(screw))]:
            for length in screw.lengths_mm:
                in_wall = length - spacer - partner_wall_mm
                if in_wall >= need - 1e-9:
                    best = min(best, in_wall)
                    break
    return best


def horn_arm_angles_deg(layout: ModuleLayout, horn: Horn) -> list[float]:
    """Arm directions (degrees from +Y toward +Z) keeping arms clear of the side holes.

    Tries phases in [0, 360/arms) in 12 steps and keeps the one whose arms pass
    farthest from every side connector hole centre.
    """
    if horn.arms == 0:
        return []
    step = 360.0 / horn.arms
    best_phase, best_clearance = 0.0, -math.inf
    for k in range(12):
        phase = step * k / 12
        angles = [phase + step * i for i in range(horn.arms)]
        clearance = min(
            _segment_distance((y, z), horn.arm_length_mm, math.radians(a))
            for a in angles
            for y, z in layout.side_hole_centres_mm()
        )
        if clearance > best_clearance + 1e-9:
            best_phase, best_clearance = phase, clearance
    return [best_phase + step * i for i in range(horn.arms)]


def _segment_distance(point: tuple[float, float], length: float, angle: float) -> float:
    """Distance from ``point`` (y, z) to the segment from the origin along ``angle``."""
    dy, dz = math.cos(angle), math.sin(angle)
    t = max(0.0, min(length, point[0] * dy + point[1] * dz))
    return math.hypot(point[0] - t * dy, point[1] - t * dz)
