"""``hormodular build`` stage ``guide``: the build guide of :data:`GUIDE_ROBOT`.

Written into ``out/guide/<robot>/`` with the Futaba servo; the print figures come from
the print stage's plan (``out/print/<robot>/futaba3003s``) when the build made one, else
the CAD estimates. Skipped with a warning when Chromium is not installed.
"""

from __future__ import annotations

import json
import logging
from pathlib import Path

from hormodular.build import Artifact
from hormodular.cad.pcb import load_pcb
from hormodular.cad.printbuild import plan_folder
from hormodular.cad.servo import load_servo

log = logging.getLogger("hormodular.guide")

#: The robot whose guide the build writes, and its servo.
GUIDE_ROBOT = "MultiDof-7-tripod"
GUIDE_SERVO = "futaba3003s"


def build(out: Path, *, json_lines: bool = False) -> list[Artifact]:
    """Write the guide of :data:`GUIDE_ROBOT` into ``out/guide/<robot>/``."""
    from hormodular.guide.errors import GuideError
    from hormodular.guide.pdf import find_chromium
    from hormodular.guide.writer import write_guide

    try:
        find_chromium()
    except GuideError as error:
        log.warning("no build guide: %s", error.message)
        return []
    servo = load_servo(GUIDE_SERVO)
    plan = plan_folder(out, GUIDE_SERVO, GUIDE_ROBOT)
    result = write_guide(
        GUIDE_ROBOT,
        servo,
        load_pcb(servo.default_pcb),
        out / "guide" / GUIDE_ROBOT,
        print_plan=plan if (plan / "print.json").is_file() else None,
        slice_parts=False,
    )
    if json_lines:
        print(
            json.dumps(
                {"stage": "guide", "robot": GUIDE_ROBOT, "steps": result.steps}
                | {"print_figures": result.print_source}
            )
        )
    return [
        Artifact(result.page, f"build guide of {GUIDE_ROBOT}: {result.steps} steps"),
        Artifact(result.pdf, f"build guide of {GUIDE_ROBOT} as PDF"),
    ]
