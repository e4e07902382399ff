"""Shapes of Gerber objects as read by gerbonara, turned into shapely geometry (mm).

Used by :mod:`hormodular.pcb.fabcheck` and :mod:`hormodular.pcb.fabimages`, which read the
fab files back with an independent reader; nothing here knows how the files were written.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

import shapely
from gerbonara import graphic_primitives as gp
from gerbonara.utils import MM
from shapely.geometry import LineString, Point, Polygon
from shapely.geometry.base import BaseGeometry

#: Largest chord error when arcs become polylines (mm).
ARC_TOLERANCE_MM = 0.002


def arc_points(
    x1: float, y1: float, x2: float, y2: float, cx: float, cy: float, clockwise: bool
) -> list[tuple[float, float]]:
    """Points along a circular arc from ``(x1, y1)`` to ``(x2, y2)`` around ``(cx, cy)``.

    A full circle when start and end coincide.
    """
    radius = math.hypot(x1 - cx, y1 - cy)
    start = math.atan2(y1 - cy, x1 - cx)
    end = math.atan2(y2 - cy, x2 - cx)
    sweep = end - start
    if clockwise:
        sweep = sweep if sweep < 0 else sweep - 2 * math.pi
    else:
        sweep = sweep if sweep > 0 else sweep + 2 * math.pi
    if math.isclose(x1, x2, abs_tol=1e-9) and math.isclose(y1, y2, abs_tol=1e-9):
        sweep = -2 * math.pi if clockwise else 2 * math.pi
    if radius <= ARC_TOLERANCE_MM:
        return [(x1, y1), (x2, y2)]
    step = 2 * math.acos(max(-1.0, 1 - ARC_TOLERANCE_MM / radius))
    count = max(2, math.ceil(abs(sweep) / step) + 1)
    return [
        (cx + radius * math.cos(start + sweep * i / (count - 1)),
         cy + radius * math.sin(start + sweep * i / (count - 1)))
        for i in range(count)
    ]  # fmt: skip


def primitive_shape(primitive: gp.GraphicPrimitive) -> BaseGeometry:
    """The area a gerbonara graphic primitive covers."""
    if isinstance(primitive, gp.Circle):
        return Point(primitive.x, primitive.y).buffer(primitive.r, quad_segs=32)
    if isinstance(primitive, gp.Rectangle):
        half_w, half_h = primitive.w / 2, primitive.h / 2
        c, s = math.cos(primitive.rotation), math.sin(primitive.rotation)
        corners = [(-half_w, -half_h), (half_w, -half_h), (half_w, half_h), (-half_w, half_h)]
        return Polygon(
            [(primitive.x + c * u - s * v, primitive.y + s * u + c * v) for u, v in corners]
        )
    if isinstance(primitive, gp.Line):
        line = LineString([(primitive.x1, primitive.y1), (primitive.x2, primitive.y2)])
        return line.buffer(primitive.width / 2, quad_segs=16)
    if isinstance(primitive, gp.Arc):
        points = arc_points(
            primitive.x1, primitive.y1, primitive.x2, primitive.y2,
            primitive.cx, primitive.cy, primitive.clockwise,
        )  # fmt: skip
        return LineString(points).buffer(primitive.width / 2, quad_segs=16)
    if isinstance(primitive, gp.ArcPoly):
        outline: list[tuple[float, float]] = []
        for (x1, y1), (x2, y2), (clockwise, (cx, cy)) in primitive.segments:
            if clockwise is None:
                outline.append((x1, y1))
            else:
                outline.extend(arc_points(x1, y1, x2, y2, cx, cy, clockwise)[:-1])
        polygon = Polygon(outline) if len(outline) >= 3 else Polygon()
        return polygon if polygon.is_valid else shapely.make_valid(polygon)
    raise TypeError(f"unknown Gerber primitive {type(primitive).__name__}")


def object_shape(obj: Any) -> BaseGeometry:
    """The area one Gerber object (flash, line, arc, region) covers, dark and clear parts
    of an aperture macro applied in order."""
    shape: BaseGeometry = Polygon()
    for primitive in obj.to_primitives(MM):
        piece = primitive_shape(primitive)
        shape = shape.union(piece) if primitive.polarity_dark else shape.difference(piece)
    return shape


def dark_shapes(objects: Iterable[object]) -> list[BaseGeometry]:
    """Shapes of the dark (copper-adding) objects of a layer, in file order."""
    return [object_shape(obj) for obj in objects if getattr(obj, "polarity_dark", True)]
