"""hormodular.guide: a maker's build guide for a robot, as a web page and a PDF.

``hormodular guide ROBOT --out DIR`` writes ``DIR/index.html`` (one
``<section class="step">`` per step, its pictures and files beside it) and
``DIR/guide.pdf`` (headless Chromium's print of that page), from the same sources as
everything else: the robot file (build order, connector faces, orientations), the CAD
(parts, fasteners, exploded view, renders of the robot so far), the print plan
(PrusaSlicer, when installed), the BOM, the board description (servo headers, I²C) and
the firmware commands. See docs/guide.md.
"""

from hormodular.guide.errors import GuideError
from hormodular.guide.order import Connection, build_order

__all__ = ["Connection", "GuideError", "build_order"]
