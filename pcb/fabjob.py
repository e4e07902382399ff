"""Write the board house's files with KiKit (its JLCPCB preset), on KiCad's ``pcbnew``.

Run as ``python -m hormodular.pcb.fabjob BOARD.kicad_pcb SCHEMATIC.kicad_sch OUT_DIR`` with
``pcbnew`` on the path (:func:`hormodular.pcb.fab.write_fab_package` does that). Writes:

- ``OUT_DIR/gerber/``: KiKit's JLCPCB Gerber set (Protel extensions, copper, mask, paste,
  silk, Edge.Cuts), the Excellon files (plated and non-plated apart) with their maps, the
  drill report and the Gerber job file. Every file uses the **drill/aux origin**, which the
  layout puts at the board centre.
- ``OUT_DIR/pos.csv``: KiKit's placement data (positions from the aux origin, y up; bottom
  rotations mirrored as JLCPCB wants) with the value and package added as columns.
- ``OUT_DIR/bom.csv``: the schematic's parts grouped by value, footprint, manufacturer and
  MPN (KiKit's grouping), one line per group.

KiKit's own CSV writers are not used for the two CSV files: its JLCPCB placement file has
no value and package columns and its BOM puts the order code in an ``LCSC`` column; the
columns here are the ones assembly services (JLCPCB, PCBWay, Seeed) read by name.
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import pcbnew  # KiCad's module, on the path of this child process only
from kikit.export import exportSettingsJlcpcb, fullGerberPlotPlan, gerberImpl
from kikit.fab.common import (
    FootprintOrientationHandling,
    collectPosData,
    extractComponents,
    naturalComponentKey,
)
from kikit.fab.pcbway import collectBom

#: Columns of ``pos.csv`` and ``bom.csv``.
POS_COLUMNS = ("Designator", "Val", "Package", "Mid X", "Mid Y", "Rotation", "Layer")
BOM_COLUMNS = ("Comment", "Designator", "Footprint", "Quantity", "Manufacturer", "MPN")


def _package(footprint: pcbnew.FOOTPRINT) -> str:
    return str(footprint.GetFPID().GetLibItemName())


def write_pos(board: pcbnew.BOARD, schematic: Path, path: Path) -> None:
    """Placement of every schematic part on ``board`` into ``path`` (mm, aux origin, y up)."""
    components = extractComponents(str(schematic))
    rows = collectPosData(
        board,
        correctionFields=["JLCPCB_CORRECTION"],
        bom=components,
        orientationHandling=FootprintOrientationHandling.MirrorBottom,
    )
    footprints = {fp.GetReference(): fp for fp in board.GetFootprints()}
    with path.open("w", newline="", encoding="utf-8") as stream:
        writer = csv.writer(stream)
        writer.writerow(POS_COLUMNS)
        for reference, x, y, side, rotation in sorted(
            rows, key=lambda row: naturalComponentKey(row[0])
        ):
            footprint = footprints[reference]
            writer.writerow(
                [reference, footprint.GetValue(), _package(footprint),
                 f"{x:.3f}", f"{y:.3f}", f"{rotation:.1f}", side]
            )  # fmt: skip


def write_bom(schematic: Path, path: Path) -> None:
    """The schematic's parts, grouped, one CSV line per group, into ``path``."""
    groups = collectBom(
        extractComponents(str(schematic)),
        manufacturerFields=["Manufacturer"],
        partNumberFields=["MPN"],
        descriptionFields=[],
        notesFields=[],
        typeFields=[],
        footprintFields=[],
        ignore=[],
    )
    lines = []
    for (value, footprint, manufacturer, mpn, _notes, _type), references in groups.items():
        references = sorted(references, key=naturalComponentKey)
        package = footprint.split(":", 1)[-1] if footprint else ""
        lines.append((references, value, package, manufacturer or "", mpn or ""))
    lines.sort(key=lambda line: naturalComponentKey(line[0][0]))
    with path.open("w", newline="", encoding="utf-8") as stream:
        writer = csv.writer(stream)
        writer.writerow(BOM_COLUMNS)
        for references, value, package, manufacturer, mpn in lines:
            writer.writerow(
                [value, ",".join(references), package, len(references), manufacturer, mpn]
            )


def main(argv: list[str]) -> int:
    """Entry point of the child process: ``BOARD SCHEMATIC OUT_DIR``."""
    board_path, schematic, out = Path(argv[0]), Path(argv[1]), Path(argv[2])
    out.mkdir(parents=True, exist_ok=True)
    settings = dict(exportSettingsJlcpcb)
    # Every file in the one frame of the board: the aux origin (board centre).
    settings["UseAuxOrigin"] = True
    # KiKit's plan less its User.Comments layer (JLCPCB's V-cut marks; this board has none).
    plan = [layer for layer in fullGerberPlotPlan if layer[0] != "CmtUser"]
    gerberImpl(str(board_path), str(out / "gerber") + "/", plot_plan=plan, settings=settings)
    board = pcbnew.LoadBoard(str(board_path))
    write_pos(board, schematic, out / "pos.csv")
    write_bom(schematic, out / "bom.csv")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
