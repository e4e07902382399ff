"""Printability checks on generated parts, measured on the triangle meshes.

Each check returns a number or flag for ``parts.json``; :func:`require_printable`
raises :class:`PrintabilityError` naming the part and the failed check.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh
from manifold3d import Manifold

from hormodular.cad.errors import PrintabilityError
from hormodular.cad.layout import BED_SIZE_MM, MIN_WALL_MM

#: Surface samples for the wall measurement, on top of one ray per face centre.
WALL_SAMPLES = 4000
_WALL_SEED = 20130401  # fixed: the wall figure must be the same on every build


@dataclass(frozen=True)
class MeshReport:
    """Measured properties of one part mesh (mm, mm³)."""

    volume_mm3: float
    bbox_mm: tuple[float, float, float]
    triangles: int
    watertight: bool
    is_volume: bool
    bodies: int
    min_wall_mm: float


def min_wall_thickness(mesh: trimesh.Trimesh, *, samples: int = WALL_SAMPLES) -> float:
    """Thinnest wall: shortest inward distance from the surface to the far side.

    From every face centre and ``samples`` seeded surface points a ray is cast along
    the inward normal; the distance to its first hit is the local wall thickness.
    """
    points, face_index = trimesh.sample.sample_surface(mesh, samples, seed=_WALL_SEED)
    normals = np.vstack([mesh.face_normals, mesh.face_normals[face_index]])
    starts = np.vstack([mesh.triangles_center, points]) - normals * 1e-4
    locations, ray_index, _ = mesh.ray.intersects_location(starts, -normals, multiple_hits=False)
    if len(ray_index) == 0:
        return 0.0
    distances = np.full(len(starts), np.inf)
    np.minimum.at(distances, ray_index, np.linalg.norm(locations - starts[ray_index], axis=1))
    return float(np.min(distances) + 1e-4)


def measure(mesh: trimesh.Trimesh, solid: Manifold) -> MeshReport:
    """Measure a part (``mesh`` and the ``solid`` it came from)."""
    extents = mesh.extents if len(mesh.faces) else np.zeros(3)
    return MeshReport(
        volume_mm3=float(solid.volume()),
        bbox_mm=(float(extents[0]), float(extents[1]), float(extents[2])),
        triangles=len(mesh.faces),
        watertight=bool(mesh.is_watertight),
        is_volume=bool(mesh.is_volume),
        bodies=len(solid.decompose()),
        min_wall_mm=min_wall_thickness(mesh) if len(mesh.faces) else 0.0,
    )


def require_printable(part: str, report: MeshReport, *, print_bbox_mm: tuple[float, ...]) -> None:
    """Raise :class:`PrintabilityError` for the first failed check of ``part``."""
    problems = [
        ("watertight", not report.watertight, "mesh is not watertight"),
        (
            "volume",
            report.volume_mm3 <= 0 or not report.is_volume,
            f"volume {report.volume_mm3:.1f} mm³ is not a positive closed volume",
        ),
        ("bodies", report.bodies != 1, f"{report.bodies} separate bodies, expected 1"),
        (
            "min_wall",
            report.min_wall_mm < MIN_WALL_MM,
            f"thinnest wall {report.min_wall_mm:.2f} mm < {MIN_WALL_MM} mm",
        ),
        (
            "bed",
            any(s > b for s, b in zip(print_bbox_mm, BED_SIZE_MM, strict=True)),
            f"{_fmt(print_bbox_mm)} mm does not fit the {_fmt(BED_SIZE_MM)} mm bed",
        ),
    ]
    for check, failed, message in problems:
        if failed:
            raise PrintabilityError(message, source=part, field=check)


def require_servo_fit(
    lower: Manifold,
    cavity: Manifold,
    servo: Manifold,
    grown_body: Manifold,
    *,
    clearance_mm: float,
) -> dict[str, float]:
    """Check the servo against the lower part; return the measured overlaps (mm³).

    ``servo`` (body, tabs, shaft) may only touch the lower part (its locating ribs
    included); ``grown_body`` is the body box grown by just under the stated
    clearance and must still fit ``cavity`` (the lower part without the ribs).
    """
    overlap = float((lower ^ servo).volume())
    grown_overlap = float((cavity ^ grown_body).volume())
    if overlap > 1e-3:
        raise PrintabilityError(
            f"servo intersects the lower part ({overlap:.3f} mm³)",
            source="lower",
            field="servo_fit",
        )
    if grown_overlap > 1e-3:
        raise PrintabilityError(
            f"servo body does not fit its cavity with {clearance_mm} mm clearance "
            f"({grown_overlap:.3f} mm³ overlap)",
            source="lower",
            field="servo_clearance",
        )
    return {"servo_overlap_mm3": overlap, "clearance_overlap_mm3": grown_overlap}


def _fmt(values: tuple[float, ...]) -> str:
    """``a × b × c`` with one decimal."""
    return " × ".join(f"{v:.1f}" for v in values)
