"""How a module goes together: the assembly sequence, every insertion a straight path.

Starting from the lower half on the bench (module frame, zero joint angle), each
step moves one or more parts along a straight line into their final pose:

1. the servo into the lower half, along −X (bottom first through the mount ear);
2. the tab nuts slid sideways (along ∓Z) under the mount ear;
3. the tab screws along their axes, through the tabs into the nuts;
4. the upper half along −Y from the front, the servo shaft running in the horn
   ear's slot (:func:`hormodular.cad.parts.shaft_slot`);
5. the horn along −X onto the shaft and into its pocket (keyed by shape), held by
   the servo's own horn screw;
6. the pivot screw along +X into the upper pivot ear, through the lower one.

A move's part starts ``travel_mm`` back along ``direction`` from its final pose,
where it is clear of everything placed before it (their bounding boxes, plus
:data:`START_MARGIN_MM`). ``parts.json`` lists the sequence per horn under
``assembly`` (:func:`assembly_json`); ``tests/cad/test_assembly.py`` sweeps each part
along its path against the parts already placed, with its own solids.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from manifold3d import Manifold

from hormodular.cad import parts
from hormodular.cad.fasteners import Fastener, fastener_prisms, fastener_solid, prism_solid
from hormodular.cad.module import REPYModule

#: A part starts this far clear of everything already placed.
START_MARGIN_MM = 5.0


@dataclass(frozen=True)
class Move:
    """One part moved straight into its final pose.

    Attributes:
        part: ``servo``, ``upper-<horn>``, ``horn-<horn>``, a fastener's name (its
            screw) or ``<fastener>:nut`` (its nut).
        kind: ``part`` (a mesh of ``visual``), ``screw`` or ``nut``.
        direction: (3,) unit vector the part moves along (module frame).
        travel_mm: distance from its start pose to its final pose.
        fastener: the fastener entry the screw or nut belongs to, else ``None``.
    """

    part: str
    kind: str
    direction: tuple[float, float, float]
    travel_mm: float
    fastener: str | None = None


@dataclass(frozen=True)
class Step:
    """One assembly step: what is done, and the moves it makes."""

    title: str
    moves: tuple[Move, ...]


def assembly_sequence(module: REPYModule, horn: str | None = None) -> list[Step]:
    """The assembly steps of ``module`` with ``horn`` (default horn when ``None``)."""
    name = module.servo.horn(horn).name
    fasteners = {f.name: f for f in module.fasteners()}
    tabs = [f for f in module.fasteners() if f.role == "servo tab"]
    pivot = fasteners["pivot"]
    placed: list[Manifold] = [module.lower()]
    steps: list[Step] = []

    def add(title: str, items: list[tuple[str, str, Manifold, tuple[float, ...], str | None]]):
        moves = []
        for part, kind, solid, direction, owner in items:
            travel = _travel(solid, placed, np.asarray(direction, dtype=float))
            moves.append(Move(part, kind, _unit(direction), travel, owner))
        placed.extend(solid for _, _, solid, _, _ in items)
        steps.append(Step(title, tuple(moves)))

    add("Servo into the lower half", [("servo", "part", module.servo_solid(), (-1, 0, 0), None)])
    add(
        "Tab nuts under the mount ear",
        [(f"{f.name}:nut", "nut", _nut_solid(f), _nut_direction(f), f.name) for f in tabs],
    )
    add(
        "Tab screws through the tabs into the nuts",
        [(f.name, "screw", _screw_solid(f), f.axis, f.name) for f in tabs],
    )
    add(
        "Upper half on from the front, the shaft in the horn ear's slot",
        [(f"upper-{name}", "part", module.upper(name), parts.UPPER_HALF_DIRECTION, None)],
    )
    add(
        "Horn onto the shaft and into its pocket; the servo's horn screw",
        [(f"horn-{name}", "part", module.horn_solid(name), (-1, 0, 0), None)],
    )
    add("Pivot screw", [(pivot.name, "screw", _screw_solid(pivot), pivot.axis, pivot.name)])
    return steps


def assembly_json(module: REPYModule, visual: dict[str, str]) -> list[dict[str, Any]]:
    """The ``assembly`` key of parts.json: one sequence per horn variant.

    ``visual`` maps part names to their mesh files (assembly pose); screws and nuts
    are the ``fasteners`` entries named by ``fastener``.
    """
    result = []
    for horn in module.horns:
        steps = []
        for number, step in enumerate(assembly_sequence(module, horn), start=1):
            moves = [
                {
                    "part": move.part,
                    "kind": move.kind,
                    "mesh": visual.get(move.part),
                    "fastener": move.fastener,
                    "direction": [float(v) + 0.0 for v in move.direction],
                    "travel_mm": round(move.travel_mm, 3),
                }
                for move in step.moves
            ]
            steps.append({"step": number, "title": step.title, "moves": moves})
        result.append({"horn": horn, "base": "lower", "steps": steps})
    return result


def _travel(solid: Manifold, placed: list[Manifold], direction: np.ndarray) -> float:
    """How far back along ``direction`` the part starts clear of everything placed."""
    d = direction / np.linalg.norm(direction)
    lead = max(float(np.dot(c, d)) for c in _corners(solid))
    back = min(float(np.dot(c, d)) for other in placed for c in _corners(other))
    return max(lead - back, 0.0) + START_MARGIN_MM


def _corners(solid: Manifold) -> np.ndarray:
    """(8, 3) corners of the solid's bounding box."""
    box = solid.bounding_box()
    return np.array([[x, y, z] for x in box[0::3] for y in box[1::3] for z in box[2::3]])


def _unit(direction: tuple[float, ...]) -> tuple[float, float, float]:
    v = np.asarray(direction, dtype=float)
    v = v / np.linalg.norm(v)
    return (float(v[0]) + 0.0, float(v[1]) + 0.0, float(v[2]) + 0.0)


def _screw_solid(fastener: Fastener) -> Manifold:
    """The screw alone (head, washer, shank), without its nut."""
    return fastener_solid(_without_nut(fastener))


def _without_nut(fastener: Fastener) -> Fastener:
    return replace(fastener, nut=None)


def _nut_solid(fastener: Fastener) -> Manifold:
    """The nut of ``fastener`` alone (the last of its prisms)."""
    assert fastener.nut is not None
    return prism_solid(fastener_prisms(fastener)[-1])


def _nut_direction(fastener: Fastener) -> tuple[float, float, float]:
    """A tab nut slides in across the module (along ∓Z) toward its hole."""
    z = fastener.origin_mm[2]
    return (0.0, 0.0, 1.0) if z < 0 else (0.0, 0.0, -1.0)
