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
from typing import Annotated, Literal

from pydantic import Field

from hormodular.cad.errors import ServoSpecError
from hormodular.cad.specfile import (
    SPEC_SUFFIXES,
    SpecName,
    builtin_spec_names,
    load_named_spec,
    raise_first_conflict,
)
from hormodular.inputs import InputModel, Integer, NonNegative, Positive, Text, validate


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


class BodyFields(InputModel):
    """``body``: the servo body box (mm)."""

    width_mm: Positive
    length_mm: Positive
    height_mm: Positive


class TabFields(InputModel):
    """``tabs``: the two mounting tabs (mm)."""

    height_mm: Positive = Field(description="bottom face to the underside of the tabs")
    length_mm: Positive = Field(description="tab size across the body")
    width_mm: Positive = Field(description="how far each tab reaches beyond its body end")
    thickness_mm: Positive


class HoleFields(InputModel):
    """``holes``: the tab holes (mm)."""

    count: Literal[2, 4] = Field(description="2 (one per tab) or 4 (two per tab at ±x)")
    radius_mm: Positive
    x_mm: NonNegative
    y_mm: Positive = Field(description="beyond the body end")


class ShaftFields(InputModel):
    """``shaft``: the output shaft (mm)."""

    height_mm: Positive
    radius_mm: Positive
    y_mm: Positive = Field(description="from the body end farther from the shaft")


class HornFields(InputModel):
    """One entry of ``horns`` (mm); ``arms: 0`` is a round disc horn."""

    name: SpecName
    arms: Annotated[Integer, Field(ge=0, le=12)]
    top_height_mm: Positive
    top_radius_mm: Positive
    hub_height_mm: Positive
    hub_radius_mm: Positive
    arm_length_mm: NonNegative | None = Field(None, description="required when arms > 0")
    arm_tip_radius_mm: NonNegative | None = Field(None, description="required when arms > 0")


class ServoFile(InputModel):
    """A servo description file (YAML or TOML; docs/cad.md)."""

    name: SpecName
    description: Text | None = None
    default_pcb: Text | None = Field(None, description="built-in board name or board file")
    body: BodyFields
    tabs: TabFields
    holes: HoleFields
    shaft: ShaftFields
    horn_distance_mm: Positive
    mass_g: Positive
    stall_torque_nm: Positive
    no_load_speed_rad_s: Positive
    horns: list[HornFields] = Field(min_length=1, description="horn variants, default first")


def load_servo(name_or_path: str | os.PathLike[str]) -> Servo:
    """A built-in servo by name, or a servo file (``.yaml``/``.yml``/``.toml``).

    Raises:
        ServoSpecError: unknown name, unreadable file, or a bad field (named).
    """
    spec, source = load_named_spec(
        name_or_path, ServoFile, kind="servos", noun="servo", error=ServoSpecError
    )
    return servo_from_file(spec, source=source)


def servo_from_mapping(data: dict, *, source: str) -> Servo:
    """Build and check a :class:`Servo` from the mapping of a servo file.

    Raises:
        ServoSpecError: every missing, unknown (with the closest known name) or mistyped
            field of the file at once; else the first inconsistent one, named.
    """
    return servo_from_file(
        validate(ServoFile, data, source=source, error=ServoSpecError), source=source
    )


def _horn_conflicts(index: int, horn: HornFields, horn_distance_mm: float) -> list[tuple[str, str]]:
    """Problems between the fields of ``horns[index]``, checked against the horn distance."""
    where = f"horns[{index}]"
    found = []
    if horn.arms > 0:
        for key in ("arm_length_mm", "arm_tip_radius_mm"):
            value = getattr(horn, key)
            if value is None:
                found.append((f"{where}.{key}", "missing field (a horn with arms needs it)"))
            elif value == 0:
                found.append((f"{where}.{key}", f"must be positive, got {value!r}"))
    if found:
        return found
    if horn.hub_height_mm > horn_distance_mm:
        found.append(
            (
                f"{where}.hub_height_mm",
                f"hub ({horn.hub_height_mm}) taller than horn_distance_mm "
                f"({horn_distance_mm}) would sink into the servo",
            )
        )
    if horn.top_radius_mm < horn.hub_radius_mm:
        found.append(
            (
                f"{where}.top_radius_mm",
                f"top ({horn.top_radius_mm}) narrower than the hub ({horn.hub_radius_mm})",
            )
        )
    arm_length, arm_tip = horn.arm_length_mm or 0.0, horn.arm_tip_radius_mm or 0.0
    if horn.arms > 0 and arm_length <= horn.hub_radius_mm:
        found.append(
            (
                f"{where}.arm_length_mm",
                f"arms ({arm_length}) must reach beyond the hub ({horn.hub_radius_mm})",
            )
        )
    if horn.arms > 0 and arm_tip > horn.hub_radius_mm * 2:
        found.append((f"{where}.arm_tip_radius_mm", f"arm tip ({arm_tip}) wider than the hub"))
    return found


def servo_conflicts(spec: ServoFile) -> list[tuple[str, str]]:
    """``(dotted field, problem)`` of every inconsistency between the fields of a servo file.

    A horn with arms but no arm length comes first: it is a missing field.
    """
    body, tabs, holes, shaft = spec.body, spec.tabs, spec.holes, spec.shaft
    width, length, height = body.width_mm, body.length_mm, body.height_mm
    horns = [
        c for i, h in enumerate(spec.horns) for c in _horn_conflicts(i, h, spec.horn_distance_mm)
    ]
    missing = [c for c in horns if c[1].startswith(("missing", "must be"))]
    if missing:
        return missing
    found = []
    if tabs.height_mm + tabs.thickness_mm > height:
        found.append(
            (
                "tabs.height_mm",
                f"tabs ({tabs.height_mm} + {tabs.thickness_mm} thick) stand above the body top "
                f"({height})",
            )
        )
    if tabs.length_mm < width / 2:
        found.append(
            (
                "tabs.length_mm",
                f"tabs ({tabs.length_mm}) shorter than half the body width ({width}) cannot hold "
                "the servo",
            )
        )
    if tabs.length_mm > width + 2 * tabs.width_mm:
        found.append(
            ("tabs.length_mm", f"tabs ({tabs.length_mm}) much wider than the body ({width})")
        )
    hole = f"hole (y {holes.y_mm}, radius {holes.radius_mm})"
    if holes.y_mm - holes.radius_mm < 0:
        found.append(("holes.y_mm", f"{hole} reaches into the body"))
    if holes.y_mm + holes.radius_mm > tabs.width_mm:
        found.append(("holes.y_mm", f"{hole} lies outside its tab (tab width {tabs.width_mm})"))
    if holes.count == 4 and holes.x_mm == 0:
        found.append(("holes.x_mm", "4 holes need x_mm > 0 (two holes per tab at ±x)"))
    if holes.x_mm + holes.radius_mm > tabs.length_mm / 2:
        found.append(
            (
                "holes.x_mm",
                f"hole (x {holes.x_mm}, radius {holes.radius_mm}) lies outside its tab "
                f"(tab length {tabs.length_mm})",
            )
        )
    if shaft.radius_mm >= width / 2:
        found.append(
            (
                "shaft.radius_mm",
                f"shaft radius {shaft.radius_mm} does not fit the body width {width}",
            )
        )
    if not shaft.radius_mm <= shaft.y_mm <= length - shaft.radius_mm:
        found.append(
            ("shaft.y_mm", f"shaft centre {shaft.y_mm} lies outside the body length {length}")
        )
    if shaft.y_mm < length / 2:
        found.append(
            (
                "shaft.y_mm",
                "measure y_mm from the body end farther from the shaft "
                f"(got {shaft.y_mm} < half the length {length / 2})",
            )
        )
    found += horns
    names = [h.name for h in spec.horns]
    found += [
        (f"horns[{i}].name", f"duplicate horn name {name!r}")
        for i, name in enumerate(names)
        if name in names[:i]
    ]
    return found


def servo_from_file(spec: ServoFile, *, source: str) -> Servo:
    """The :class:`Servo` of a validated servo file, after the checks between its fields.

    Raises:
        ServoSpecError: the first inconsistency (:func:`servo_conflicts`), named.
    """
    raise_first_conflict(servo_conflicts(spec), source=source, error=ServoSpecError)
    default_pcb = spec.default_pcb or "skymega"
    board = Path(default_pcb)
    if board.suffix.lower() in SPEC_SUFFIXES and not board.is_absolute():
        if not source.startswith("builtin:"):  # a board file beside the servo file
            default_pcb = str(Path(source).parent / board)
    body, tabs, holes, shaft = spec.body, spec.tabs, spec.holes, spec.shaft
    return Servo(
        name=spec.name,
        body_width_mm=body.width_mm,
        body_length_mm=body.length_mm,
        body_height_mm=body.height_mm,
        tab_height_mm=tabs.height_mm,
        tab_length_mm=tabs.length_mm,
        tab_width_mm=tabs.width_mm,
        tab_thickness_mm=tabs.thickness_mm,
        hole_count=holes.count,
        hole_radius_mm=holes.radius_mm,
        hole_x_mm=holes.x_mm,
        hole_y_mm=holes.y_mm,
        shaft_height_mm=shaft.height_mm,
        shaft_radius_mm=shaft.radius_mm,
        shaft_y_mm=shaft.y_mm,
        horn_distance_mm=spec.horn_distance_mm,
        mass_g=spec.mass_g,
        stall_torque_nm=spec.stall_torque_nm,
        no_load_speed_rad_s=spec.no_load_speed_rad_s,
        horns=tuple(
            Horn(
                name=h.name,
                arms=h.arms,
                top_height_mm=h.top_height_mm,
                top_radius_mm=h.top_radius_mm,
                hub_height_mm=h.hub_height_mm,
                hub_radius_mm=h.hub_radius_mm,
                arm_length_mm=h.arm_length_mm or 0.0,
                arm_tip_radius_mm=h.arm_tip_radius_mm or 0.0,
            )
            for h in spec.horns
        ),
        default_pcb=default_pcb,
        description=spec.description or "",
    )
