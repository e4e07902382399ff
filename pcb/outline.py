"""The board outline and mounting holes, taken from the CAD PCB description.

``hormodular.cad.load_pcb("skymega")`` (``cad/data/pcbs/skymega.yaml``) is the one source of
truth for the board's size, corner radius and holes; the KiCad board is drawn from it and a
test compares the two.
"""

from __future__ import annotations

from dataclasses import dataclass

from hormodular.cad import load_pcb  # the CAD side's board catalogue

#: Copper keeps this far from the board edge (pours included); fab houses ask for 0.2-0.3 mm.
COPPER_EDGE_CLEARANCE_MM = 0.3

#: Name of the board in the CAD PCB catalogue.
CAD_PCB_NAME = "skymega"


@dataclass(frozen=True)
class BoardOutline:
    """A square board with rounded corners, centred on the origin (mm)."""

    name: str
    side_mm: float
    thickness_mm: float
    corner_radius_mm: float
    holes: tuple[tuple[float, float, float], ...]  # (x_mm, y_mm, diameter_mm), y up

    @property
    def hole_diameter_mm(self) -> float:
        """The diameter shared by every mounting hole."""
        diameters = {d for _, _, d in self.holes}
        if len(diameters) != 1:
            raise ValueError(f"mounting holes of several diameters {sorted(diameters)}")
        return diameters.pop()


def board_outline() -> BoardOutline:
    """The SkyMega board outline from the CAD PCB description (``hormodular.cad``)."""
    pcb = load_pcb(CAD_PCB_NAME)
    return BoardOutline(
        name=pcb.name,
        side_mm=float(pcb.side_mm),
        thickness_mm=float(pcb.thickness_mm),
        corner_radius_mm=float(pcb.corner_radius_mm),
        holes=tuple((float(x), float(y), float(d)) for x, y, d in pcb.holes),
    )
