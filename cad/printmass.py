"""What a slicer deposits: a part's printed mass from its layers, perimeters and infill.

``volume × density × 0.75`` (the simple rule in :mod:`hormodular.cad.layout`) assumes
every part is three quarters solid. A slicer does not work that way: per layer it
lays ``perimeters`` loops round every outline, closes the top and bottom
``top_solid_layers`` / ``bottom_solid_layers`` solid, fills small enclosed regions
solid too (PrusaSlicer's ``solid_infill_below_area``), and only the rest gets the
sparse ``fill_density``. Thin parts (the SG90's 2.7 mm walls) are nearly all
perimeters; thick ones mostly sparse infill. :func:`printed_mass_g` models exactly
those rules on the part's exact cross-sections (manifold3d ``slice`` and ``offset``),
so it needs no slicer and agrees with PrusaSlicer's grams within a few per cent
(docs/print.md gives the measured comparison).
"""

from __future__ import annotations

from dataclasses import dataclass

from manifold3d import CrossSection, JoinType, Manifold, OpType


@dataclass(frozen=True)
class SlicerModel:
    """The slicing rules the estimate follows; defaults are the shipped profile's.

    Attributes:
        layer_mm: layer height (``layer_height``).
        perimeters: perimeter loops per outline (``perimeters``).
        line_mm: extrusion width (PrusaSlicer's default for a 0.4 mm nozzle, 0.45 mm);
            loops lie ``line_mm - layer_mm (1 - π/4)`` apart, as PrusaSlicer spaces them.
        top_layers, bottom_layers: solid layers under a top / over a bottom surface.
        infill: sparse infill density (``fill_density``, 0..1).
        solid_below_mm2: sparse regions smaller than this are filled solid
            (``solid_infill_below_area``, PrusaSlicer's default 70 mm²).
        density_g_cm3: filament density (``filament_density``).
    """

    layer_mm: float = 0.2
    perimeters: int = 3
    line_mm: float = 0.45
    top_layers: int = 3
    bottom_layers: int = 3
    infill: float = 0.20
    solid_below_mm2: float = 70.0
    density_g_cm3: float = 1.24

    @property
    def shell_mm(self) -> float:
        """Thickness of the perimeter shell inside every outline."""
        spacing = self.line_mm - self.layer_mm * (1.0 - 3.141592653589793 / 4.0)
        return self.line_mm / 2 + (self.perimeters - 0.5) * spacing


def printed_mass_g(solid: Manifold, model: SlicerModel | None = None) -> float:
    """Grams of filament a slicer lays for ``solid`` in its print pose (bed at z = 0).

    Per layer: the outline's area is solid within ``model.shell_mm`` of its edge
    (perimeters); inside, regions that are not covered by the layers above and
    below for the top/bottom solid count, and enclosed regions smaller than
    ``solid_below_mm2``, are solid as well; the rest is sparse at ``infill``.
    """
    model = model or SlicerModel()
    low, high = solid.bounding_box()[2], solid.bounding_box()[5]
    h = model.layer_mm
    count = max(1, round((high - low) / h))
    sections = [solid.slice(low + (k + 0.5) * h) for k in range(count)]
    empty = CrossSection()
    volume = 0.0
    for k, section in enumerate(sections):
        area = section.area()
        if area <= 0:
            continue
        core = section.offset(-model.shell_mm, JoinType.Miter)
        neighbours = [
            sections[j] if 0 <= j < count else empty
            for j in [*range(k + 1, k + 1 + model.top_layers), *range(k - model.bottom_layers, k)]
        ]
        sparse = CrossSection.batch_boolean([core, *neighbours], OpType.Intersect)
        sparse_area = sum(
            piece.area() for piece in sparse.decompose() if piece.area() >= model.solid_below_mm2
        )
        volume += h * (area - (1.0 - model.infill) * sparse_area)
    return volume / 1000.0 * model.density_g_cm3
