"""``hormodular build``: regenerate every artifact the project knows how to make.

Each stage is a module with ``build(out: Path, *, json_lines: bool) -> list[Artifact]``
that writes below ``out/<stage>/``; a stage is named by its folder (``cad`` for
``hormodular.cad.build``) unless :data:`STAGE_NAMES` names it. Stages run in data-flow
order, so a later stage (the BOM) may read what an earlier one (CAD, PCB) wrote into
the same ``out``.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from pathlib import Path

from hormodular.importable import module_exists

#: Build stages in data-flow order.
BUILD_STAGES: tuple[str, ...] = (
    "hormodular.schemabuild",
    "hormodular.robots.build",
    "hormodular.cad.build",
    "hormodular.cad.printbuild",
    "hormodular.sim.build",
    "hormodular.firmware.build",
    "hormodular.pcb.build",
    "hormodular.bom.build",
    "hormodular.guide.build",
    "hormodular.evolve.build",
)

#: Stages that are not their folder's ``build`` module.
STAGE_NAMES: dict[str, str] = {
    "hormodular.cad.printbuild": "print",
    "hormodular.schemabuild": "schemas",
}


@dataclass(frozen=True)
class Artifact:
    """One file (or folder) a build stage wrote, with a one-line description."""

    path: Path
    description: str


def available_stages() -> list[str]:
    """Short names (``robots``, ``cad``...) of the stages present in this install."""
    return [_short(name) for name in BUILD_STAGES if module_exists(name)]


def _short(module: str) -> str:
    return STAGE_NAMES.get(module, module.split(".")[1])


def run_stage(stage: str, out: Path, *, json_lines: bool = False) -> list[Artifact]:
    """Run one stage by short name and return what it wrote."""
    modules = {_short(name): name for name in BUILD_STAGES}
    module = importlib.import_module(modules.get(stage, f"hormodular.{stage}.build"))
    return list(module.build(out, json_lines=json_lines))
