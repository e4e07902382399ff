# yaml-language-server: $schema=../../../docs/schemas/board.schema.json
# SkyMega control board: 52 x 52 mm, 4 holes of 3 mm at (+-15, +-15).
name: skymega
description: SkyMega modular-robot controller board
side_mm: 52.0
thickness_mm: 1.6
corner_radius_mm: 2.6
holes:
  - {x_mm: 15.0, y_mm: 15.0, diameter_mm: 3.0}
  - {x_mm: -15.0, y_mm: 15.0, diameter_mm: 3.0}
  - {x_mm: -15.0, y_mm: -15.0, diameter_mm: 3.0}
  - {x_mm: 15.0, y_mm: -15.0, diameter_mm: 3.0}
