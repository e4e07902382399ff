"""Clearances FDM prints keep (the fastener audit), measured on what ``cad build`` writes.

Side neighbours are placed from the parts.json connector frames alone and turned with
the hinge; the servo's location is probed by moving its mesh until it meets the
lower half; the pivot bearing is measured by rays from the hinge axis.
"""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from .solids import diameter, mesh_solid

#: The issue's least gap between a side neighbour and the parent, whole joint range.
NEIGHBOUR_GAP_MM = 0.5
#: Polygon facets of the meshes (96-gon arcs of up to 40 mm radius: 0.02 mm).
FACETS_MM = 0.03
#: The issue's bound on the shaft's offset from the hinge axis.
AXIS_OFFSET_MM = 0.1


def _frame(connector: dict) -> tuple[np.ndarray, np.ndarray]:
    """(3, 3) basis [normal, up, normal × up] and origin of a connector frame."""
    n, u = np.array(connector["normal"]), np.array(connector["up"])
    return np.column_stack([n, u, np.cross(n, u)]), np.array(connector["origin_mm"])


def _mate(document: dict, child: int, parent: int) -> np.ndarray:
    """(3, 4) pose of a neighbour whose ``child`` connector is screwed onto ``parent``."""
    frames = document["module"]["connectors"]
    child_basis, child_origin = _frame(frames[str(child)])
    parent_basis, parent_origin = _frame(frames[str(parent)])
    # Faces meet: the child's normal points against the parent's, the ups agree.
    flip = np.diag([-1.0, 1.0, -1.0])
    rotation = parent_basis @ flip @ child_basis.T
    return np.column_stack([rotation, parent_origin - rotation @ child_origin])


@pytest.mark.slow
def test_side_neighbours_keep_half_a_millimetre_over_the_whole_sweep(module_build):
    _, out, document = module_build
    visual = document["visual"]
    parent_lower = mesh_solid(trimesh.load(out / visual["lower"])) + mesh_solid(
        trimesh.load(out / visual["servo"])
    )
    neighbour = mesh_solid(trimesh.load(out / visual["lower"]))  # its back face mates
    for side in (1, 3):
        placed = neighbour.transform(_mate(document, 2, side))
        assert (placed ^ parent_lower).volume() < 1e-3
        worst = min(
            placed.rotate([float(angle), 0.0, 0.0]).min_gap(parent_lower, 2.0)
            for angle in range(-90, 91, 2)
        )
        assert worst >= NEIGHBOUR_GAP_MM - FACETS_MM, (side, worst)


def test_mating_frames_put_the_faces_together(module_build):
    # The pose above is a proper rotation that brings the back face onto each side face.
    _, _, document = module_build
    for side in (1, 3):
        pose = _mate(document, 2, side)
        assert np.linalg.det(pose[:, :3]) == pytest.approx(1.0)
        frames = document["module"]["connectors"]
        moved = pose[:, :3] @ np.array(frames["2"]["origin_mm"]) + pose[:, 3]
        assert moved == pytest.approx(frames[str(side)]["origin_mm"], abs=1e-6)


def _free_travel(servo, lower, direction: np.ndarray) -> float:
    """How far the servo moves along ``direction`` before it meets the lower half (mm)."""
    free = 0.0
    for step in np.arange(0.02, 0.61, 0.02):
        if (servo.translate(list(direction * step)) ^ lower).volume() > 0.01:
            break
        free = float(step)
    return free


@pytest.mark.slow
def test_the_servo_is_located_with_its_shaft_on_the_hinge_axis(module_build):
    _, out, document = module_build
    visual = document["visual"]
    servo_mesh = trimesh.load(out / visual["servo"])
    lower_mesh = trimesh.load(out / visual["lower"])
    servo, lower = mesh_solid(servo_mesh), mesh_solid(lower_mesh)
    # Nominally the shaft (the servo's vertices above its top face) is on the axis.
    top = servo_mesh.bounds[1][0]
    shaft = servo_mesh.vertices[servo_mesh.vertices[:, 0] > top - 0.5]
    centre = (shaft.max(axis=0) + shaft.min(axis=0)) / 2
    assert np.hypot(centre[1], centre[2]) <= 1e-3
    assert document["module"]["hinge_axis"] == [1.0, 0.0, 0.0]
    # Across the hinge axis the servo has no room to move: ribs and stops touch it.
    for direction in ([0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]):
        free = _free_travel(servo, lower, np.array(direction, dtype=float))
        assert free <= AXIS_OFFSET_MM, (direction, free)


def test_the_pivot_bearing_holds_the_axis_within_a_tenth(module_build):
    _, out, document = module_build
    lower = trimesh.load(out / document["visual"]["lower"])
    pivot = next(e for e in document["fasteners"] if e["name"] == "pivot")
    start = pivot["origin_mm"][0]
    angles = np.radians(np.arange(0, 360, 7.5))
    radii = []
    for x in np.linspace(start, start + pivot["length_mm"], 41):
        origins = np.tile([x, 0.0, 0.0], (len(angles), 1))
        rays = np.column_stack([np.zeros_like(angles), np.cos(angles), np.sin(angles)])
        hits, index, _ = lower.ray.intersects_location(origins, rays, multiple_hits=False)
        if len(index) == len(angles):  # inside the lower pivot ear: a hole all round
            radii.append(np.linalg.norm(hits - origins[index], axis=1).min())
    assert radii, "the pivot screw does not pass the lower pivot ear"
    play = min(radii) - diameter(pivot["size"]) / 2
    assert 0.0 < play <= AXIS_OFFSET_MM + FACETS_MM
