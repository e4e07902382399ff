"""Which hole each fastener position gets: the :class:`HolePlan` the solids are cut with.

The fastener planner (:mod:`hormodular.cad.placement`) decides per position whether a
screw passes a clearance hole or cuts its thread into a pilot hole, and which pivot
screw the upper pivot ear is sunk for; the solid builders in :mod:`hormodular.cad.parts`
read the plan. :func:`default_hole_plan` (clearance holes everywhere, the layout's
largest pivot screw) is what the planner measures the free space with.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from hormodular.cad.layout import CONNECTOR_SCREW_MM, ModuleLayout


@dataclass(frozen=True)
class HolePlan:
    """Hole diameters of one module (mm).

    Attributes:
        connector_hole_mm: default diameter of the connector holes (M3 clearance).
        connector_pilots: ``{(connector, hole index): diameter}`` for holes a
            self-tapping screw threads into (hole index as in
            ``layout.connector_holes_mm``).
        pivot_tap_mm: hole in the upper pivot ear the pivot screw threads into.
        pivot_recess_diameter_mm, pivot_recess_depth_mm: counterbore for its head.
        pivot_bearing_mm: its bearing hole in the lower pivot ear.
        tab_slot_radius_mm: radius of the slots the tab screws pass in the mount ear.
    """

    connector_hole_mm: float
    pivot_tap_mm: float
    pivot_recess_diameter_mm: float
    pivot_recess_depth_mm: float
    pivot_bearing_mm: float
    tab_slot_radius_mm: float
    connector_pilots: dict[tuple[int, int], float] = field(default_factory=dict)

    def connector_hole(self, connector: int, index: int) -> float:
        """Diameter of hole ``index`` of ``connector``."""
        return self.connector_pilots.get((connector, index), self.connector_hole_mm)


def default_hole_plan(layout: ModuleLayout) -> HolePlan:
    """Clearance holes everywhere; the pivot counterbore of the layout's pivot screw.

    The pivot's shank runs in its bearing (``Fit.pivot_clearance_mm``, a running fit
    smaller than ``Fit.fastener_gap_mm``), so the bearing is measured opened to the
    fastener gap (plus 0.05 mm for the polygons' facets): the rest of the pivot screw
    keeps the full gap.
    """
    fit = layout.fit
    bearing = max(fit.pivot_clearance_mm, fit.fastener_gap_mm + 0.05)
    return HolePlan(
        connector_hole_mm=fit.clearance_diameter(CONNECTOR_SCREW_MM),
        pivot_tap_mm=fit.pivot_screw_diameter_mm - 2 * fit.pivot_grip_mm,
        pivot_recess_diameter_mm=fit.pivot_head_diameter_mm + 2 * fit.head_clearance_mm,
        pivot_recess_depth_mm=fit.pivot_head_height_mm + fit.head_recess_mm,
        pivot_bearing_mm=fit.pivot_screw_diameter_mm + 2 * bearing,
        tab_slot_radius_mm=layout.servo.hole_radius_mm,
    )
