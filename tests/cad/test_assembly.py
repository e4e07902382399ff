"""The assembly sequence (the fastener audit): every part goes on along a straight free path.

Read from what ``cad build`` writes, independently of the code that made the
sequence: the parts are the visual STLs read back, screws and nuts are rebuilt from
their ``fasteners`` entries (tests/cad/solids.py), and each part is swept along its
path in steps no longer than half the thinnest wall (walls are ≥ 1.2 mm, so no wall
can be passed between two samples), intersected with every part placed before it.
"""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from manifold3d import Manifold

from .solids import diameter, entry_solid, mesh_solid, nut_solid

#: Sweep step (mm): half the 1.2 mm thinnest wall.
STEP_MM = 0.5
#: Overlap (mm³) allowed at a sample: faces that slide on each other (a tab on its ear).
TOUCH_MM3 = 0.01
#: ISO 261 / ISO 1478 thread minor diameters: a screw that cuts or meets a thread
#: (no nut on a clearance path: the pivot in its tapped hole) passes on its core.
CORE_MM = {"M2": 1.567, "M2.5": 1.960, "M3": 2.387, "ST2.2": 1.63, "ST2.9": 2.18}
#: A hexagon nut can be turned on the way in; the sweep tries these turns (degrees).
NUT_TURNS = (0.0, 30.0, 15.0, 45.0)


@pytest.fixture
def built(module_build):
    _, out, document = module_build
    return out, document


def _blocked(solid: Manifold, direction: np.ndarray, travel: float, placed: list[Manifold]):
    """The first distance from the final pose (0) at which ``solid`` hits ``placed``."""
    box = np.array(solid.bounding_box())
    for t in np.arange(travel, -STEP_MM / 2, -STEP_MM):
        at = max(float(t), 0.0)
        offset = -direction * at
        low, high = box[:3] + offset, box[3:] + offset
        moved = None
        for other in placed:
            b = np.array(other.bounding_box())
            if np.any(high <= b[:3]) or np.any(low >= b[3:]):
                continue
            moved = moved or solid.translate(list(offset))
            overlap = (moved ^ other).volume()
            if overlap > TOUCH_MM3:
                return at, overlap
    return None


def _screw(entry: dict) -> Manifold:
    radius = diameter(entry["size"]) / 2
    if entry["nut"] is None:
        radius = CORE_MM[entry["size"]] / 2
    return entry_solid(entry, shank_radius=radius, with_nut=False)


def _sweep_sequence(out, document, sequence: dict, *, override: dict | None = None) -> list:
    """Every (step, part, distance, overlap) at which a move is blocked."""
    fasteners = {e["name"]: e for e in document["fasteners"]}
    placed = [mesh_solid(trimesh.load(out / document["visual"][sequence["base"]]))]
    blocked = []
    for step in sequence["steps"]:
        for move in step["moves"]:
            direction = np.array(move["direction"], dtype=float)
            assert np.linalg.norm(direction) == pytest.approx(1.0)
            travel = move["travel_mm"]
            if move["kind"] == "part":
                assert move["mesh"] == document["visual"][move["part"]]
                candidates = [(override or {}).get(move["part"])]
                if candidates[0] is None:
                    candidates = [mesh_solid(trimesh.load(out / move["mesh"]))]
            elif move["kind"] == "screw":
                candidates = [_screw(fasteners[move["fastener"]])]
            else:
                entry = fasteners[move["fastener"]]
                bore = diameter(entry["size"])
                candidates = [nut_solid(entry, turn=t, bore_mm=bore) for t in NUT_TURNS]
            results = [(c, _blocked(c, direction, travel, placed)) for c in candidates]
            free = [c for c, hit in results if hit is None]
            if free:
                placed.append(free[0])
            else:
                blocked.append((step["step"], move["part"], *results[0][1]))
                placed.append(candidates[0])
    return blocked


@pytest.mark.slow
def test_every_part_goes_on_along_a_straight_collision_free_path(built):
    out, document = built
    for sequence in document["assembly"]:
        parts = [m["part"] for s in sequence["steps"] for m in s["moves"]]
        horn = sequence["horn"]
        # The order: servo, tab screws (and nuts), upper half, horn, pivot screw.
        tabs = [e["name"] for e in document["fasteners"] if e["name"].startswith("tab-")]
        assert parts[0] == "servo" and parts[-1] == "pivot"
        assert parts.index(f"upper-{horn}") > max(parts.index(t) for t in tabs)
        assert parts.index(f"horn-{horn}") == parts.index(f"upper-{horn}") + 1
        assert set(tabs) | {f"{t}:nut" for t in tabs} <= set(parts)
    # Swept for the default horn (the other variants differ only in the pocket).
    assert _sweep_sequence(out, document, document["assembly"][0]) == []


@pytest.mark.slow
def test_without_the_shaft_slot_the_upper_half_is_blocked_by_the_shaft(built):
    # Negative control: fill the horn ear's slot again; the sweep must find the shaft
    # (the fastener audit: blocked after 1.0-1.5 mm).
    out, document = built
    sequence = document["assembly"][0]
    upper = f"upper-{sequence['horn']}"
    servo = trimesh.load(out / document["visual"]["servo"])
    shaft_top = servo.bounds[1][0]  # the shaft's top is the servo's highest point in x
    # A 1 mm block in the slot, 6-12 mm below the axis, 0.5-1.5 mm under the shaft top:
    # it rides with the upper half and must meet the shaft on the way in.
    plug = Manifold.cube([1.0, 6.0, 2.0]).translate([shaft_top - 1.5, -12.0, -1.0])
    plugged = mesh_solid(trimesh.load(out / document["visual"][upper])) + plug
    blocked = _sweep_sequence(out, document, sequence, override={upper: plugged})
    assert [b[1] for b in blocked] == [upper]
