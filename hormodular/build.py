"""``hormodular build``: regenerate every artifact the project knows how to make.

Each stage is a module with ``build(out: Path, *, json_lines: bool) -> list[Artifact]``
that writes below ``out/<stage>/``; the packages declare their stages in their
``entries`` tables (:mod:`hormodular.registry`). Stages run in data-flow order, so a
later stage (the BOM) may read what an earlier one (CAD, PCB) wrote into the same ``out``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from hormodular import registry


@dataclass(frozen=True)
class Artifact:
    """One file (or folder) a build stage wrote, with a one-line description."""

    path: Path
    description: str


def available_stages() -> list[str]:
    """Short names (``robots``, ``cad``...) of every stage, in data-flow order."""
    return [stage.name for stage in registry.stages()]


def check_stages(names: list[str]) -> None:
    """Refuse to start when a stage of ``names`` needs an extra that is not installed.

    Raises:
        MissingExtraError: the first such stage, with the extra to install.
    """
    for stage in registry.stages():
        absent = registry.missing_extra(stage.extra) if stage.name in names else None
        if absent is not None and stage.extra is not None:
            raise registry.MissingExtraError(f"stage {stage.name}", stage.extra, absent)


def run_stage(stage: str, out: Path, *, json_lines: bool = False) -> list[Artifact]:
    """Run one stage by short name and return what it wrote.

    Raises:
        RegistryError: no stage has that name.
    """
    stages = {s.name: s for s in registry.stages()}
    if stage not in stages:
        raise registry.RegistryError(f"unknown stage {stage!r}; known: {', '.join(stages)}")
    module = registry.load(stages[stage])
    return list(module.build(out, json_lines=json_lines))
