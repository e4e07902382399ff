"""Fastener solids rebuilt from parts.json entries alone, for the CAD tests.

Plain manifold3d cylinders and hexagons sized from the entry (and, where a test asks
for it, from ISO dimensions typed into the test), so the checks do not reuse the
code that placed the fasteners.
"""

from __future__ import annotations

import math

import numpy as np
import trimesh
from manifold3d import CrossSection, Manifold, Mesh


def cylinder_along(
    start: np.ndarray, axis: np.ndarray, length: float, radius: float, sides=48, turn=0.0
) -> Manifold:
    """A cylinder (or a hexagon prism, sides=6, turned by ``turn`` degrees) along ``axis``."""
    section = CrossSection.circle(radius, sides).rotate(turn)
    solid = Manifold.extrude(section, length)  # along +Z from z = 0
    z = np.asarray(axis, float)
    helper = np.array([0.0, 0.0, 1.0]) if abs(z[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    matrix = np.column_stack([x, y, z, np.asarray(start, float)])
    return solid.transform(matrix)


def diameter(size: str) -> float:
    """Nominal diameter of ``M3``, ``ST2.9``... (mm)."""
    return float(size.removeprefix("M").removeprefix("ST"))


def entry_solid(
    entry: dict,
    *,
    shank_radius: float | None = None,
    nut_turn: float = 0.0,
    with_nut: bool = True,
) -> Manifold:
    """Head + washer + shank (+ nut) of one parts.json entry, module frame."""
    origin, axis = np.array(entry["origin_mm"]), np.array(entry["axis"])
    head_h = entry["head_height_mm"]
    radius = shank_radius if shank_radius is not None else diameter(entry["size"]) / 2
    pieces = [
        cylinder_along(origin - axis * head_h, axis, head_h, entry["head_diameter_mm"] / 2),
        cylinder_along(origin, axis, entry["length_mm"], radius),
    ]
    if entry["washer"] is not None:
        washer = entry["washer"]
        pieces.append(cylinder_along(origin, axis, washer["thickness_mm"], washer["outer_mm"] / 2))
    if entry["nut"] is not None and with_nut:
        pieces.append(nut_solid(entry, turn=nut_turn))
    result = pieces[0]
    for piece in pieces[1:]:
        result = result + piece
    return result


def nut_solid(entry: dict, *, turn: float = 0.0, bore_mm: float | None = None) -> Manifold:
    """The entry's nut, a hexagon prism (with a bore of ``bore_mm`` when given)."""
    nut, axis = entry["nut"], np.array(entry["axis"])
    corner = nut["across_flats_mm"] / math.sqrt(3)
    start = np.array(nut["origin_mm"])
    solid = cylinder_along(start, axis, nut["height_mm"], corner, 6, turn)
    if bore_mm is not None:
        solid = solid - cylinder_along(start - axis, axis, nut["height_mm"] + 2, bore_mm / 2)
    return solid


def mesh_solid(mesh: trimesh.Trimesh | trimesh.parent.Geometry) -> Manifold:
    """A trimesh (e.g. an STL read back) as a manifold3d solid."""
    assert isinstance(mesh, trimesh.Trimesh)
    return Manifold(
        Mesh(
            vert_properties=np.asarray(mesh.vertices, dtype=np.float32),
            tri_verts=np.asarray(mesh.faces, dtype=np.uint32),
        )
    )
