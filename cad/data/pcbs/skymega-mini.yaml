# yaml-language-server: $schema=../../../docs/schemas/board.schema.json
# The small board of the SG90 module: 35 x 35 mm, holes on the same 30 x 30 mm
# square as every connector so it screws onto the module base.
name: skymega-mini
description: small square board for the SG90 module
side_mm: 35.0
thickness_mm: 1.6
corner_radius_mm: 1.75
holes:
  - {x_mm: 15.0, y_mm: 15.0, diameter_mm: 3.0}
  - {x_mm: -15.0, y_mm: 15.0, diameter_mm: 3.0}
  - {x_mm: -15.0, y_mm: -15.0, diameter_mm: 3.0}
  - {x_mm: 15.0, y_mm: -15.0, diameter_mm: 3.0}
