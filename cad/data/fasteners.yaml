# Standard fasteners the CAD may choose from (mm), the sizes and lengths sold in
# ordinary hardware assortments. Dimensions are the standards' maximum (nominal)
# head and nut sizes, so a check that passes with them passes with any real part.
#
# screws: one entry per (kind, size). `kind` names the standard:
#   iso7380  hexagon socket button head (ISO 7380-1)
#   iso4762  hexagon socket head cap screw (ISO 4762)
#   iso7045  pan head, cross recess (ISO 7045)
#   iso7049  self-tapping screw, pan head, cross recess (ISO 7049, thread ISO 1478)
# `pitch_mm` is the thread pitch; `core_mm` the thread's root (minor) diameter.
screws:
  - {kind: iso7380, size: M3, diameter_mm: 3.0, pitch_mm: 0.5, core_mm: 2.39, head_diameter_mm: 5.7, head_height_mm: 1.65, lengths_mm: [4, 5, 6, 8, 10, 12, 16, 20, 25, 30]}
  - {kind: iso4762, size: M2, diameter_mm: 2.0, pitch_mm: 0.4, core_mm: 1.51, head_diameter_mm: 3.8, head_height_mm: 2.0, lengths_mm: [3, 4, 5, 6, 8, 10, 12, 16, 20]}
  - {kind: iso4762, size: M2.5, diameter_mm: 2.5, pitch_mm: 0.45, core_mm: 1.95, head_diameter_mm: 4.5, head_height_mm: 2.5, lengths_mm: [4, 5, 6, 8, 10, 12, 16, 20, 25]}
  - {kind: iso4762, size: M3, diameter_mm: 3.0, pitch_mm: 0.5, core_mm: 2.39, head_diameter_mm: 5.5, head_height_mm: 3.0, lengths_mm: [4, 5, 6, 8, 10, 12, 14, 16, 20, 25, 30]}
  - {kind: iso7045, size: M2, diameter_mm: 2.0, pitch_mm: 0.4, core_mm: 1.51, head_diameter_mm: 4.0, head_height_mm: 1.6, lengths_mm: [3, 4, 5, 6, 8, 10, 12, 16, 20]}
  - {kind: iso7045, size: M2.5, diameter_mm: 2.5, pitch_mm: 0.45, core_mm: 1.95, head_diameter_mm: 5.0, head_height_mm: 1.75, lengths_mm: [3, 4, 5, 6, 8, 10, 12, 16, 20, 25]}
  - {kind: iso7045, size: M3, diameter_mm: 3.0, pitch_mm: 0.5, core_mm: 2.39, head_diameter_mm: 5.6, head_height_mm: 2.1, lengths_mm: [4, 5, 6, 8, 10, 12, 16, 20, 25, 30]}
  - {kind: iso7049, size: ST2.2, diameter_mm: 2.2, pitch_mm: 0.8, core_mm: 1.63, head_diameter_mm: 4.0, head_height_mm: 1.6, lengths_mm: [4.5, 6.5, 9.5, 13, 16]}
  - {kind: iso7049, size: ST2.9, diameter_mm: 2.9, pitch_mm: 1.1, core_mm: 2.18, head_diameter_mm: 5.6, head_height_mm: 2.4, lengths_mm: [6.5, 9.5, 13, 16, 19, 22, 25]}
# Hexagon nuts, ISO 4032 (style 1): width across flats and height.
nuts:
  - {size: M2, across_flats_mm: 4.0, height_mm: 1.6}
  - {size: M2.5, across_flats_mm: 5.0, height_mm: 2.0}
  - {size: M3, across_flats_mm: 5.5, height_mm: 2.4}
# Plain washers, ISO 7089 (normal series): inner and outer diameter, thickness.
washers:
  - {size: M2, inner_mm: 2.2, outer_mm: 5.0, thickness_mm: 0.3}
  - {size: M2.5, inner_mm: 2.7, outer_mm: 6.0, thickness_mm: 0.5}
  - {size: M3, inner_mm: 3.2, outer_mm: 7.0, thickness_mm: 0.5}
