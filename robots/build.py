"""Build stage ``robots``: the bundled robots, validated, and the conventions picture.

Writes to ``out/robots/``: ``<robot>.yaml`` for every bundled robot and the picture of
docs/robots.md. The gait tables and the hormone pictures are the ``controller`` stage's.
"""

from __future__ import annotations

import json
from pathlib import Path

from hormodular.build import Artifact
from hormodular.fileio import write_text_atomic
from hormodular.robots.diagram import draw_conventions
from hormodular.robots.library import bundled_robot_names, load_robot
from hormodular.robots.native import robot_to_yaml


def build(out: Path, *, json_lines: bool = False) -> list[Artifact]:
    """Validate and write every bundled robot; redraw the conventions picture.

    A robot that does not validate stops the build with its error.
    """
    folder = out / "robots"
    artifacts = []
    for name in bundled_robot_names():
        robot = load_robot(name)
        path = write_text_atomic(folder / f"{name}.yaml", robot_to_yaml(robot))
        artifacts.append(
            Artifact(path, f"robot {name}: {robot.module_count} modules, validated tree")
        )
        _progress(json_lines, robot=name, path=path)
    artifacts.extend(_pictures(folder))
    return artifacts


def _progress(json_lines: bool, **fields: object) -> None:
    if json_lines:
        print(json.dumps({"stage": "robots", **{k: str(v) for k, v in fields.items()}}), flush=True)


def _pictures(folder: Path) -> list[Artifact]:
    conventions = draw_conventions(folder / "robots-conventions.png")
    return [
        Artifact(
            conventions, "connector/axis conventions picture (docs/img/robots-conventions.png)"
        )
    ]
