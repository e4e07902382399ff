"""``hormodular build`` stage: the parts of every built-in servo into ``out/cad/<servo>/``."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from hormodular.build import Artifact


def build(out: Path, *, json_lines: bool = False) -> list[Artifact]:
    """Build, check and write each built-in servo's module with its default board."""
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
    return artifacts
