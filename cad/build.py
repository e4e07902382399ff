"""``hormodular build`` stage: the parts of every built-in servo into ``out/cad/<servo>/``
and the print plan of :data:`PLAN_ROBOT` for each into ``out/print/<robot>/<servo>/``."""

from __future__ import annotations

import json
import logging
import sys
from pathlib import Path

from hormodular.build import Artifact

log = logging.getLogger("hormodular.cad")

#: The robot whose print plan the build writes (sliced once per built-in servo).
PLAN_ROBOT = "MultiDof-7-tripod"


def build(out: Path, *, json_lines: bool = False) -> list[Artifact]:
    """Build, check and write each built-in servo's module with its default board, then
    slice the print plan of :data:`PLAN_ROBOT` for each (skipped without PrusaSlicer)."""
    from hormodular.cad.export import build_parts
    from hormodular.cad.pcb import load_pcb
    from hormodular.cad.servo import builtin_servos, load_servo

    artifacts = []
    for name in builtin_servos():
        servo = load_servo(name)
        folder = out / "cad" / name
        document = build_parts(servo, load_pcb(servo.default_pcb), folder)
        if json_lines:
            print(
                json.dumps({"stage": "cad", "servo": name, "parts": len(document["parts"])}),
                file=sys.stdout,
            )
        artifacts.append(
            Artifact(
                folder,
                f"{name} module: {len(document['parts'])} printable "
                "parts, collision meshes, assembly, parts.json",
            )
        )
    return artifacts + build_print_plans(out, json_lines=json_lines)


def build_print_plans(out: Path, *, json_lines: bool = False) -> list[Artifact]:
    """Slice :data:`PLAN_ROBOT` for every built-in servo into ``out/print/``."""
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
        folder = out / "print" / PLAN_ROBOT / name
        document = print_plan(PLAN_ROBOT, servo, load_pcb(servo.default_pcb), folder)
        total = document["total"]
        if json_lines:
            print(json.dumps({"stage": "cad", "print_plan": PLAN_ROBOT, "servo": name} | total))
        artifacts.append(
            Artifact(
                folder,
                f"{PLAN_ROBOT} with {name}: print plan, {total['plates']} plates, "
                f"{total['filament_g']:.0f} g, {total['print_time_s'] / 3600:.1f} h (PrusaSlicer)",
            )
        )
    return artifacts
