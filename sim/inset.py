"""Shrink convex collision pieces by PyBullet's collision margin.

PyBullet (Bullet) pads every convex mesh shape with a margin of 1 mm
(``gUrdfDefaultCollisionMargin``): the shape that collides is the mesh grown by a
1 mm sphere. The REPY module leaves 0.3 mm between its two halves, so the padded
pieces of the lower and upper half overlap by 1.7 mm, and every piece rides 1 mm
above the ground. Insetting each piece's face planes by the margin makes the padded
shape the CAD's piece again (with edges rounded by 1 mm). ``changeDynamics(...,
collisionMargin=)`` cannot do it: it does not reach the children of a compound shape
except on the base link. Hand-written because it is four lines of scipy: no mesh
library offers a convex inset.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import trimesh

#: Bullet's default margin for convex meshes loaded from URDF (m).
BULLET_CONVEX_MARGIN_M = 0.001


def inset_convex(
    mesh: trimesh.Trimesh, distance_m: float = BULLET_CONVEX_MARGIN_M
) -> trimesh.Trimesh:
    """The convex ``trimesh.Trimesh`` ``mesh`` with every face plane moved in by ``distance_m``.

    Raises:
        ValueError: the piece is thinner than ``2 * distance_m`` somewhere (nothing left).
    """
    import trimesh
    from scipy.spatial import HalfspaceIntersection

    hull = mesh.convex_hull
    normals = np.asarray(hull.face_normals, float)
    offsets = -np.einsum("ij,ij->i", normals, np.asarray(hull.triangles_center, float))
    # Halfspaces n.x + c <= 0, moved inwards: n.x + c + d <= 0.
    halfspaces = np.hstack([normals, (offsets + distance_m)[:, None]])
    interior = _interior_point(halfspaces)
    if interior is None:
        raise ValueError(f"collision piece thinner than {2 * distance_m * 1e3:g} mm")
    points = HalfspaceIntersection(halfspaces, interior).intersections
    return trimesh.convex.convex_hull(points)


def _interior_point(halfspaces: np.ndarray) -> np.ndarray | None:
    """The centre of the largest ball inside the halfspaces (Chebyshev centre), or None."""
    from scipy.optimize import linprog

    norms = np.linalg.norm(halfspaces[:, :3], axis=1)
    a = np.hstack([halfspaces[:, :3], norms[:, None]])
    result = linprog(
        c=[0, 0, 0, -1],
        A_ub=a,
        b_ub=-halfspaces[:, 3],
        bounds=[(None, None)] * 3 + [(0, None)],
        method="highs",
    )
    if not result.success or result.x is None or result.x[3] <= 1e-9:
        return None
    centre: np.ndarray = result.x[:3]
    return centre
