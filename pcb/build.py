"""``hormodular build`` stage: check the board and export its manufacturing files."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from hormodular.build import Artifact
from hormodular.pcb.export import export_board
from hormodular.progress import progress


def build(out: Path, *, json_lines: bool = False) -> list[Artifact]:
    """ERC + DRC of the committed KiCad project and every export, into ``out/pcb``.

    Raises:
        PcbError: ERC or DRC found violations (listed), or kicad-cli failed.
    """
    with progress(total=1, description="pcb", json_lines=json_lines) as bar:
        result = export_board(Path(out) / "pcb", render_size=STAGE_RENDER_SIZE)
        summaries: dict[str, Any] = {"erc": result.erc.summary(), "drc": result.drc.summary()}
        bar.update(stage="pcb", **summaries, fab=result.fab.summary())
    return [Artifact(f.path, f.description) for f in result.files]


#: Render size (px) in the build stage: small enough to keep the stage fast.
STAGE_RENDER_SIZE = 600
