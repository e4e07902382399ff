"""Hobby servo descriptions: the :class:`Servo` and :class:`Horn` records and their files.

A servo is described in millimetres in the servo's own terms (body, mounting tabs,
tab holes, output shaft, horns). Built-in servos live in ``cad/data/servos/<name>.yaml``;
users describe their own in the same format (YAML or TOML) and pass the file with
``--servo-file``. Every field is checked; a bad one raises :class:`ServoSpecError`
naming it (``tabs.width_mm``, ``horns[2].arm_length_mm``...).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from hormodular.cad.errors import ServoSpecError
from hormodular.cad.specfile import (
    SPEC_NAME,
    SPEC_SUFFIXES,
    FieldReader,
    builtin_spec_names,
    read_named_spec,
    read_spec,
)


@dataclass(frozen=True)
class Horn:
    """One horn variant of a servo (mm). ``arms == 0`` is a round disc horn.

    The hub (``hub_radius_mm`` × ``hub_height_mm``) sits on the shaft; the top part
    (a disc of ``top_radius_mm`` plus ``arms`` arms reaching ``arm_length_mm`` from
    the axis to the centre of their rounded tip of ``arm_tip_radius_mm``) lies on
    top of the hub, ``top_height_mm`` thick.
    """

    name: str
    arms: int
    top_height_mm: float
    top_radius_mm: float
    hub_height_mm: float
    hub_radius_mm: float
    arm_length_mm: float = 0.0
    arm_tip_radius_mm: float = 0.0

    @property
    def reach_mm(self) -> float:
        """Largest distance of the horn outline from the axis."""
        if self.arms == 0:
            return self.top_radius_mm
        return max(self.top_radius_mm, self.arm_length_mm + self.arm_tip_radius_mm)


@dataclass(frozen=True)
class Servo:
    """A hobby servo, in millimetres, grams and SI ratings.

    Servo axes: *width* across the body, *length* along it (the shaft sits
    ``shaft_y_mm`` from the body end farther from it), *height* from the bottom face
    to the top face the shaft comes out of.

    Attributes:
        body_width_mm, body_length_mm, body_height_mm: the body box.
        tab_height_mm: bottom face to the underside of the two mounting tabs.
        tab_length_mm: tab size across the body (along the width).
        tab_width_mm: how far each tab reaches beyond its body end.
        tab_thickness_mm: tab thickness (along the height).
        hole_count: 2 (one per tab at ``x = hole_x_mm``) or 4 (two per tab at ±x).
        hole_radius_mm, hole_x_mm, hole_y_mm: tab holes; ``hole_y_mm`` beyond the body end.
        shaft_height_mm, shaft_radius_mm, shaft_y_mm: the output shaft.
        horn_distance_mm: top face to the top of the mounted horn's hub.
        mass_g, stall_torque_nm, no_load_speed_rad_s: for the BOM and the simulator.
        horns: horn variants; the first is the default.
        default_pcb: the board the module is usually built with: a built-in name or a
            board file (a relative path in a servo file is relative to that file).
    """

    name: str
    body_width_mm: float
    body_length_mm: float
    body_height_mm: float
    tab_height_mm: float
    tab_length_mm: float
    tab_width_mm: float
    tab_thickness_mm: float
    hole_count: int
    hole_radius_mm: float
    hole_x_mm: float
    hole_y_mm: float
    shaft_height_mm: float
    shaft_radius_mm: float
    shaft_y_mm: float
    horn_distance_mm: float
    mass_g: float
    stall_torque_nm: float
    no_load_speed_rad_s: float
    horns: tuple[Horn, ...]
    default_pcb: str = "skymega"
    description: str = ""

    def horn(self, name: str | None = None) -> Horn:
        """The horn called ``name`` (the default horn when ``None``).

        Raises:
            ServoSpecError: no horn of that name.
        """
        if name is None:
            return self.horns[0]
        for horn in self.horns:
            if horn.name == name:
                return horn
        known = ", ".join(h.name for h in self.horns)
        raise ServoSpecError(f"no horn {name!r} (horns: {known})", source=self.name, field="horn")

    @property
    def horn_names(self) -> list[str]:
        """Names of the horn variants, default first."""
        return [horn.name for horn in self.horns]

    @property
    def hole_positions_mm(self) -> list[tuple[float, float]]:
        """Tab hole centres ``(x across, y along from the shaft-far body end)``."""
        xs = [self.hole_x_mm] if self.hole_count == 2 else [-self.hole_x_mm, self.hole_x_mm]
        ys = [-self.hole_y_mm, self.body_length_mm + self.hole_y_mm]
        return [(x, y) for y in ys for x in xs]


def builtin_servos() -> list[str]:
    """Names of the servos that ship with hormodular."""
    return builtin_spec_names("servos")


def load_servo(name_or_path: str | os.PathLike[str]) -> Servo:
    """A built-in servo by name, or a servo file (``.yaml``/``.yml``/``.toml``).

    Raises:
        ServoSpecError: unknown name, unreadable file, or a bad field (named).
    """
    data, source = read_named_spec(name_or_path, kind="servos", noun="servo", error=ServoSpecError)
    return servo_from_mapping(data, source=source)


def servo_from_mapping(data: dict, *, source: str) -> Servo:
    """Build and check a :class:`Servo` from the mapping of a servo file.

    Raises:
        ServoSpecError: every missing, unknown (with the closest known name) or mistyped
            field of the file at once; else the first inconsistent one, named.
    """
    top = FieldReader(data, source=source, error=ServoSpecError)
    return read_spec(top, lambda: _servo_from_reader(top))


def _servo_from_reader(top: FieldReader) -> Servo:
    """The body of :func:`servo_from_mapping`: read every field through ``top``."""
    name = top.text("name")
    if not SPEC_NAME.match(name):
        top.invalid("name", "use lower-case letters, digits, '.', '_' or '-'")
    description = top.text("description", required=False, default="")
    default_pcb = top.text("default_pcb", required=False, default="skymega")
    board = Path(default_pcb)
    if board.suffix.lower() in SPEC_SUFFIXES and not board.is_absolute():
        if not top.source.startswith("builtin:"):  # a board file beside the servo file
            default_pcb = str(Path(top.source).parent / board)

    body = top.section("body")
    width = body.number("width_mm")
    length = body.number("length_mm")
    height = body.number("height_mm")
    body.reject_unknown()

    tabs = top.section("tabs")
    tab_height = tabs.number("height_mm")
    tab_length = tabs.number("length_mm")
    tab_width = tabs.number("width_mm")
    tab_thickness = tabs.number("thickness_mm")
    if tab_height + tab_thickness > height:
        tabs.conflict(
            "height_mm",
            f"tabs ({tab_height} + {tab_thickness} thick) stand above the body top ({height})",
        )
    if tab_length < width / 2:
        tabs.conflict(
            "length_mm",
            f"tabs ({tab_length}) shorter than half the body width ({width}) cannot hold the servo",
        )
    if tab_length > width + 2 * tab_width:
        tabs.conflict("length_mm", f"tabs ({tab_length}) much wider than the body ({width})")
    tabs.reject_unknown()

    holes = top.section("holes")
    count = holes.integer("count")
    if count not in (2, 4):
        holes.invalid("count", f"must be 2 (one per tab) or 4 (two per tab), got {count}")
    radius = holes.number("radius_mm")
    hole_x = holes.number("x_mm", allow_zero=True)
    hole_y = holes.number("y_mm")
    if hole_y - radius < 0:
        holes.conflict("y_mm", f"hole (y {hole_y}, radius {radius}) reaches into the body")
    if hole_y + radius > tab_width:
        holes.conflict(
            "y_mm",
            f"hole (y {hole_y}, radius {radius}) lies outside its tab (tab width {tab_width})",
        )
    if count == 4 and hole_x == 0:
        holes.conflict("x_mm", "4 holes need x_mm > 0 (two holes per tab at ±x)")
    if hole_x + radius > tab_length / 2:
        holes.conflict(
            "x_mm",
            f"hole (x {hole_x}, radius {radius}) lies outside its tab (tab length {tab_length})",
        )
    holes.reject_unknown()

    shaft = top.section("shaft")
    shaft_height = shaft.number("height_mm")
    shaft_radius = shaft.number("radius_mm")
    shaft_y = shaft.number("y_mm")
    if shaft_radius >= width / 2:
        shaft.conflict(
            "radius_mm", f"shaft radius {shaft_radius} does not fit the body width {width}"
        )
    if not shaft_radius <= shaft_y <= length - shaft_radius:
        shaft.conflict("y_mm", f"shaft centre {shaft_y} lies outside the body length {length}")
    if shaft_y < length / 2:
        shaft.conflict(
            "y_mm",
            "measure y_mm from the body end farther from the shaft "
            f"(got {shaft_y} < half the length {length / 2})",
        )
    shaft.reject_unknown()

    horn_distance = top.number("horn_distance_mm")
    mass = top.number("mass_g")
    torque = top.number("stall_torque_nm")
    speed = top.number("no_load_speed_rad_s")

    horns = tuple(_read_horn(item, horn_distance) for item in top.items("horns"))
    names = [h.name for h in horns]
    for index, horn_name in enumerate(names):
        if horn_name in names[:index]:
            top.conflict(f"horns[{index}].name", f"duplicate horn name {horn_name!r}")
    top.reject_unknown()
    return Servo(
        name=name,
        body_width_mm=width,
        body_length_mm=length,
        body_height_mm=height,
        tab_height_mm=tab_height,
        tab_length_mm=tab_length,
        tab_width_mm=tab_width,
        tab_thickness_mm=tab_thickness,
        hole_count=count,
        hole_radius_mm=radius,
        hole_x_mm=hole_x,
        hole_y_mm=hole_y,
        shaft_height_mm=shaft_height,
        shaft_radius_mm=shaft_radius,
        shaft_y_mm=shaft_y,
        horn_distance_mm=horn_distance,
        mass_g=mass,
        stall_torque_nm=torque,
        no_load_speed_rad_s=speed,
        horns=horns,
        default_pcb=default_pcb,
        description=description,
    )


def _read_horn(item: FieldReader, horn_distance_mm: float) -> Horn:
    """One entry of ``horns``, checked against the servo's horn distance."""
    name = item.text("name")
    if not SPEC_NAME.match(name):
        item.invalid("name", "use lower-case letters, digits, '.', '_' or '-'")
    arms = item.integer("arms")
    if arms < 0 or arms > 12:
        item.invalid("arms", f"must be 0 (round horn) to 12, got {arms}")
    top_height = item.number("top_height_mm")
    top_radius = item.number("top_radius_mm")
    hub_height = item.number("hub_height_mm")
    hub_radius = item.number("hub_radius_mm")
    if hub_height > horn_distance_mm:
        item.conflict(
            "hub_height_mm",
            f"hub ({hub_height}) taller than horn_distance_mm "
            f"({horn_distance_mm}) would sink into the servo",
        )
    if top_radius < hub_radius:
        item.conflict("top_radius_mm", f"top ({top_radius}) narrower than the hub ({hub_radius})")
    arm_length = item.number("arm_length_mm", allow_zero=arms == 0, required=arms > 0, default=0.0)
    arm_tip = item.number("arm_tip_radius_mm", allow_zero=arms == 0, required=arms > 0, default=0.0)
    if arms > 0 and arm_length <= hub_radius:
        item.conflict(
            "arm_length_mm", f"arms ({arm_length}) must reach beyond the hub ({hub_radius})"
        )
    if arms > 0 and arm_tip > hub_radius * 2:
        item.conflict("arm_tip_radius_mm", f"arm tip ({arm_tip}) wider than the hub")
    item.reject_unknown()
    return Horn(
        name=name,
        arms=arms,
        top_height_mm=top_height,
        top_radius_mm=top_radius,
        hub_height_mm=hub_height,
        hub_radius_mm=hub_radius,
        arm_length_mm=arm_length,
        arm_tip_radius_mm=arm_tip,
    )
