"""Square control boards (:class:`Pcb`) that set a module's cross-section.

Built-in boards live in ``cad/data/pcbs/<name>.yaml`` (``skymega``, ``skymega-mini``); a
user board file has the same fields and is given with ``--pcb-file``.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

from pydantic import Field

from hormodular.cad.errors import PcbSpecError
from hormodular.cad.specfile import (
    SpecName,
    builtin_spec_names,
    load_named_spec,
    raise_first_conflict,
)
from hormodular.inputs import InputModel, NonNegative, Number, Positive, Text, validate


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


class HoleEntry(InputModel):
    """One mounting hole (mm, about the board centre)."""

    x_mm: Number
    y_mm: Number
    diameter_mm: Positive


class BoardFile(InputModel):
    """A board description file (YAML or TOML; docs/cad.md)."""

    name: SpecName
    description: Text | None = None
    side_mm: Positive = Field(description="edge of the square board")
    thickness_mm: Positive
    corner_radius_mm: NonNegative | None = Field(None, description="default: side_mm / 20")
    holes: list[HoleEntry] = Field(min_length=1)


def load_pcb(name_or_path: str | os.PathLike[str]) -> Pcb:
    """A built-in board by name, or a board file (``.yaml``/``.yml``/``.toml``).

    Raises:
        PcbSpecError: unknown name, unreadable file, or a bad field (named).
    """
    spec, source = load_named_spec(
        name_or_path, BoardFile, kind="pcbs", noun="board", error=PcbSpecError
    )
    return pcb_from_file(spec, source=source)


def pcb_from_mapping(data: dict, *, source: str) -> Pcb:
    """Build and check a :class:`Pcb` from the mapping of a board file.

    Raises:
        PcbSpecError: every missing, unknown (with the closest known name) or mistyped
            field of the file at once; else the first inconsistent one, named.
    """
    return pcb_from_file(
        validate(BoardFile, data, source=source, error=PcbSpecError), source=source
    )


def pcb_conflicts(spec: BoardFile) -> list[tuple[str, str]]:
    """``(dotted field, problem)`` of every inconsistency between the fields of a board file."""
    side = spec.side_mm
    corner = spec.corner_radius_mm if spec.corner_radius_mm is not None else side / 20
    found = []
    if corner > side / 2:
        found.append(("corner_radius_mm", f"corner radius {corner} exceeds half the side {side}"))
    for index, hole in enumerate(spec.holes):
        x, y, diameter = hole.x_mm, hole.y_mm, hole.diameter_mm
        if max(abs(x), abs(y)) + diameter / 2 > side / 2:
            found.append(
                (
                    f"holes[{index}].{'x_mm' if abs(x) >= abs(y) else 'y_mm'}",
                    f"hole at ({x}, {y}) Ø{diameter} lies outside the {side} mm board",
                )
            )
    return found


def pcb_from_file(spec: BoardFile, *, source: str) -> Pcb:
    """The :class:`Pcb` of a validated board file, after the checks between its fields.

    Raises:
        PcbSpecError: the first inconsistency (:func:`pcb_conflicts`), named.
    """
    raise_first_conflict(pcb_conflicts(spec), source=source, error=PcbSpecError)
    side = spec.side_mm
    return Pcb(
        name=spec.name,
        side_mm=side,
        thickness_mm=spec.thickness_mm,
        corner_radius_mm=spec.corner_radius_mm if spec.corner_radius_mm is not None else side / 20,
        holes=tuple((h.x_mm, h.y_mm, h.diameter_mm) for h in spec.holes),
        description=spec.description or "",
    )
