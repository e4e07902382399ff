"""Square control boards (:class:`Pcb`) that set a module's cross-section.

Built-in boards live in ``cad/data/pcbs/<name>.yaml`` (``skymega``, ``skymega-mini``); a
user board file has the same fields and is given with ``--pcb-file``.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

from hormodular.cad.errors import PcbSpecError
from hormodular.cad.specfile import (
    SPEC_NAME,
    FieldReader,
    builtin_spec_names,
    read_named_spec,
    read_spec,
)


@dataclass(frozen=True)
class Pcb:
    """A square board in mm, centred on the origin.

    Attributes:
        side_mm: edge length of the square.
        thickness_mm: board thickness.
        corner_radius_mm: radius of the rounded corners.
        holes: mounting holes ``(x_mm, y_mm, diameter_mm)`` about the centre.
    """

    name: str
    side_mm: float
    thickness_mm: float
    corner_radius_mm: float
    holes: tuple[tuple[float, float, float], ...]
    description: str = ""


def builtin_pcbs() -> list[str]:
    """Names of the boards that ship with hormodular."""
    return builtin_spec_names("pcbs")


def load_pcb(name_or_path: str | os.PathLike[str]) -> Pcb:
    """A built-in board by name, or a board file (``.yaml``/``.yml``/``.toml``).

    Raises:
        PcbSpecError: unknown name, unreadable file, or a bad field (named).
    """
    data, source = read_named_spec(name_or_path, kind="pcbs", noun="board", error=PcbSpecError)
    return pcb_from_mapping(data, source=source)


def pcb_from_mapping(data: dict, *, source: str) -> Pcb:
    """Build and check a :class:`Pcb` from the mapping of a board file.

    Raises:
        PcbSpecError: every missing, unknown (with the closest known name) or mistyped
            field of the file at once; else the first inconsistent one, named.
    """
    top = FieldReader(data, source=source, error=PcbSpecError)
    return read_spec(top, lambda: _pcb_from_reader(top))


def _pcb_from_reader(top: FieldReader) -> Pcb:
    """The body of :func:`pcb_from_mapping`: read every field through ``top``."""
    name = top.text("name")
    if not SPEC_NAME.match(name):
        top.invalid("name", "use lower-case letters, digits, '.', '_' or '-'")
    description = top.text("description", required=False, default="")
    side = top.number("side_mm")
    thickness = top.number("thickness_mm")
    corner = top.number("corner_radius_mm", allow_zero=True, required=False, default=side / 20)
    if corner > side / 2:
        top.conflict("corner_radius_mm", f"corner radius {corner} exceeds half the side {side}")
    holes = []
    for item in top.items("holes"):
        x = item.number("x_mm", positive=False)
        y = item.number("y_mm", positive=False)
        diameter = item.number("diameter_mm")
        if max(abs(x), abs(y)) + diameter / 2 > side / 2:
            item.conflict(
                "x_mm" if abs(x) >= abs(y) else "y_mm",
                f"hole at ({x}, {y}) Ø{diameter} lies outside the {side} mm board",
            )
        item.reject_unknown()
        holes.append((x, y, diameter))
    top.reject_unknown()
    return Pcb(
        name=name,
        side_mm=side,
        thickness_mm=thickness,
        corner_radius_mm=corner,
        holes=tuple(holes),
        description=description,
    )
