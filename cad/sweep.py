"""Swept volumes about the hinge axis, for interference checks over the joint range.

A fastener moves with its link; seen from the other link it turns about the hinge
axis (+X) through the whole joint range. :func:`swept_prisms` builds, for each of
its straight pieces, a solid that contains every position the piece takes over that
range: the piece's section in the (y, z) plane is rotated in small steps, the hull
of each two neighbouring positions is taken (a convex section sweeps inside that
hull but for the sagitta of its points' arcs, which is added as an offset) and the
union is extruded over the piece's extent along X. A piece along Y is first
replaced by its bounding box (its section is then the rectangle its x slices all
lie in). The result over-approximates the true swept volume, so "no intersection"
with it proves no contact anywhere in the range, not only at sampled angles.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable

from manifold3d import CrossSection, JoinType, Manifold, OpType

from hormodular.cad.fasteners import Prism, _outline
from hormodular.cad.geometry import prism_x, rectangle

#: The joint range the module must allow (degrees).
JOINT_RANGE_DEG = (-90.0, 90.0)
#: Angular step between hulled positions (degrees).
SWEEP_STEP_DEG = 3.0


def _section_yz(prism: Prism, segments: int) -> tuple[CrossSection, tuple[float, float]]:
    """The piece's (y, z) section and its x extent."""
    if prism.axis == 0:
        return _outline(prism, segments).translate(prism.centre), (prism.start, prism.end)
    x, z = prism.centre
    section = rectangle(prism.start, prism.end, z - prism.radius, z + prism.radius)
    return section, (x - prism.radius, x + prism.radius)


def swept_section(
    section: CrossSection,
    angles_deg: tuple[float, float] = JOINT_RANGE_DEG,
    step_deg: float = SWEEP_STEP_DEG,
) -> CrossSection:
    """Region a convex (y, z) section covers while turning about the origin."""
    low, high = angles_deg
    count = max(1, math.ceil((high - low) / step_deg))
    angles = [low + (high - low) * k / count for k in range(count + 1)]
    turned = [section.rotate(angle) for angle in angles]
    hulls = [CrossSection.batch_hull([a, b]) for a, b in itertools.pairwise(turned)]
    region = CrossSection.batch_boolean(hulls or turned, OpType.Add)
    bounds = section.bounds()
    radius = max(math.hypot(u, v) for u in (bounds[0], bounds[2]) for v in (bounds[1], bounds[3]))
    sagitta = radius * (1 - math.cos(math.radians(step_deg) / 2))
    return region.offset(sagitta + 1e-3, JoinType.Round, 2.0, 24)


def swept_prisms(
    prisms: Iterable[Prism],
    angles_deg: tuple[float, float] = JOINT_RANGE_DEG,
    *,
    segments: int = 32,
) -> Manifold:
    """A solid containing every position of ``prisms`` over the joint range."""
    solids = []
    for prism in prisms:
        section, (x0, x1) = _section_yz(prism, segments)
        solids.append(prism_x(swept_section(section, angles_deg), x0, x1))
    return Manifold.batch_boolean(solids, OpType.Add)


def swept_solid(
    solid: Manifold,
    angles_deg: tuple[float, float] = JOINT_RANGE_DEG,
    step_deg: float = 5.0,
) -> list[Manifold]:
    """``solid`` rotated about +X at every ``step_deg`` over the range (sampled copies)."""
    low, high = angles_deg
    count = max(1, math.ceil((high - low) / step_deg))
    return [solid.rotate([low + (high - low) * k / count, 0.0, 0.0]) for k in range(count + 1)]


def overlap_and_gap(a: Manifold, b: Manifold, *, search_mm: float = 5.0) -> tuple[float, float]:
    """``(intersection volume mm³, smallest gap mm up to search_mm)`` of two solids."""
    volume = float((a ^ b).volume())
    gap = 0.0 if volume > 1e-6 else float(a.min_gap(b, search_mm))
    return volume, gap
