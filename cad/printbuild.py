"""``hormodular build`` stage ``print``: the print plan of :data:`PLAN_ROBOT` for every
built-in servo into ``out/print/<robot>/<servo>/`` (sliced by PrusaSlicer; the stage
warns and writes nothing when PrusaSlicer is not installed)."""

from __future__ import annotations

import json
import logging
from pathlib import Path

from hormodular.build import Artifact

log = logging.getLogger("hormodular.cad")

#: The robot whose print plan the build writes.
PLAN_ROBOT = "MultiDof-7-tripod"


def build(out: Path, *, json_lines: bool = False) -> list[Artifact]:
    """Slice :data:`PLAN_ROBOT` for every built-in servo on its default board."""
    from hormodular.cad.errors import SlicerError
    from hormodular.cad.pcb import load_pcb
    from hormodular.cad.printplan import print_plan
    from hormodular.cad.servo import builtin_servos, load_servo
    from hormodular.cad.slicer import find_slicer

    try:
        find_slicer()
    except SlicerError as error:
        log.warning("no print plans: %s", error.message)
        return []
    artifacts = []
    for name in builtin_servos():
        servo = load_servo(name)
        folder = plan_folder(out, name)
        document = print_plan(PLAN_ROBOT, servo, load_pcb(servo.default_pcb), folder)
        total = document["total"]
        if json_lines:
            print(json.dumps({"stage": "print", "robot": PLAN_ROBOT, "servo": name} | total))
        artifacts.append(
            Artifact(
                folder,
                f"{PLAN_ROBOT} with {name}: {total['plates']} plate(s), "
                f"{total['filament_g']:.0f} g, {total['print_time_s'] / 3600:.1f} h (PrusaSlicer)",
            )
        )
    return artifacts


def plan_folder(out: Path, servo: str, robot: str = PLAN_ROBOT) -> Path:
    """Where the build writes the print plan of ``robot`` with ``servo``."""
    return out / "print" / robot / servo
