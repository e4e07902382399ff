"""Check the KiCad project and export everything a board house and an assembler need.

:func:`export_board` runs ERC and DRC (failing with the violations listed), then the fab
package (:mod:`hormodular.pcb.fab`: Gerbers, Excellon, job file, IPC-D-356, placement and
assembly BOM, zipped), checks it with gerbonara (:mod:`hormodular.pcb.fabcheck`, failing
with the problems listed), and writes the grouped parts list, the schematic PDF, KiCad's top
and bottom renders, the same two sides drawn from the Gerbers, and a STEP model. The work
happens in a copy of the project in a temporary
folder (kicad-cli leaves caches next to the files it reads) and the finished folder replaces
the output folder in one rename, so a failed run never leaves a half-written export.
"""

from __future__ import annotations

import json
import logging
import os
import shutil
import tempfile
import time
from dataclasses import asdict, dataclass
from pathlib import Path

from hormodular.cad import load_pcb
from hormodular.pcb.errors import PcbError
from hormodular.pcb.fab import ZIP_NAME, write_fab_package
from hormodular.pcb.fabcheck import BoardSpec, FabReport, check_fab_package, schematic_netlist
from hormodular.pcb.fabimages import write_fab_images
from hormodular.pcb.kicad import CheckReport, read_report, run_drc, run_erc, run_kicad
from hormodular.pcb.outline import CAD_PCB_NAME
from hormodular.pcb.project import PROJECT_DIR, PROJECT_NAME

log = logging.getLogger("hormodular.pcb")

BOM_FIELDS = "Reference,Value,Footprint,MPN,Manufacturer,BOM line,${QUANTITY}"
BOM_LABELS = "Reference,Value,Footprint,MPN,Manufacturer,BOM line,Quantity"


@dataclass(frozen=True)
class ExportedFile:
    """One output file and what it is for."""

    path: Path
    description: str


@dataclass(frozen=True)
class BoardExport:
    """The result of :func:`export_board`."""

    out_dir: Path
    files: tuple[ExportedFile, ...]
    erc: CheckReport
    drc: CheckReport
    seconds: float
    #: What gerbonara found in the fab package (problems stop the export; warnings stay).
    fab: FabReport


def _check(report: CheckReport) -> None:
    if not report.clean:
        lines = [str(v) for v in (*report.violations, *report.unconnected, *report.parity)]
        shown = "\n  ".join(lines[:50])
        more = f"\n  ... and {len(lines) - 50} more" if len(lines) > 50 else ""
        raise PcbError(f"{report.summary()}:\n  {shown}{more}", source=str(report.report_path.name))


def _run(args: list[str], what: str) -> None:
    result = run_kicad(args)
    if result.returncode != 0:
        raise PcbError(f"kicad-cli {what} failed: {(result.stderr or result.stdout).strip()}")


def export_board(
    out_dir: Path,
    *,
    project_dir: Path = PROJECT_DIR,
    render_size: int = 1200,
) -> BoardExport:
    """Check the project and write every manufacturing output into ``out_dir``.

    Raises:
        PcbError: ERC or DRC found problems (listed in the message; the JSON reports are
            kept in ``out_dir/reports``) or a kicad-cli export failed.
    """
    start = time.perf_counter()
    out_dir = Path(out_dir)
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.", dir=out_dir.parent))
    try:
        project = work / "project"
        shutil.copytree(project_dir, project)
        stage = work / "out"
        reports = stage / "reports"
        reports.mkdir(parents=True)
        sch = project / f"{PROJECT_NAME}.kicad_sch"
        pcb = project / f"{PROJECT_NAME}.kicad_pcb"
        erc = run_erc(sch, reports / "erc.json")
        drc = run_drc(pcb, reports / "drc.json")
        try:
            _check(erc)
            _check(drc)
        except PcbError:
            _keep_reports(reports, out_dir)
            raise
        files, fab_check = _exports(sch, pcb, stage, render_size)
        files.insert(0, ExportedFile(reports / "drc.json", "DRC report (JSON)"))
        files.insert(0, ExportedFile(reports / "erc.json", "ERC report (JSON)"))
        summary = {
            "erc": erc.summary(),
            "drc": drc.summary(),
            "fab": fab_check.summary(),
            "files": [
                {"path": str(f.path.relative_to(stage)), "description": f.description}
                for f in files
            ],
        }
        (stage / "summary.json").write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
        if out_dir.exists():
            shutil.rmtree(out_dir)
        os.replace(stage, out_dir)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    moved = tuple(ExportedFile(out_dir / f.path.relative_to(stage), f.description) for f in files)
    return BoardExport(
        out_dir=out_dir,
        files=moved,
        erc=_moved(erc, stage, out_dir),
        drc=_moved(drc, stage, out_dir),
        seconds=time.perf_counter() - start,
        fab=fab_check,
    )


def load_export(out_dir: Path) -> BoardExport:
    """Read back what :func:`export_board` wrote into ``out_dir`` (its ``summary.json``).

    Raises:
        PcbError: ``out_dir`` holds no finished export.
    """
    summary_path = Path(out_dir) / "summary.json"
    try:
        summary = json.loads(summary_path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as error:
        raise PcbError(f"no finished board export: {error}", source=str(summary_path)) from error
    files = tuple(
        ExportedFile(Path(out_dir) / entry["path"], entry["description"])
        for entry in summary["files"]
    )
    return BoardExport(
        out_dir=Path(out_dir),
        files=files,
        erc=read_report("erc", Path(out_dir) / "reports" / "erc.json"),
        drc=read_report("drc", Path(out_dir) / "reports" / "drc.json"),
        seconds=0.0,
        fab=_read_fab_report(Path(out_dir) / "reports" / "fabcheck.json"),
    )


def _read_fab_report(path: Path) -> FabReport:
    try:
        return FabReport(**json.loads(path.read_text(encoding="utf-8")))
    except (OSError, ValueError, TypeError) as error:
        raise PcbError(f"cannot read the fab check report: {error}", source=str(path)) from error


def _moved(report: CheckReport, stage: Path, out_dir: Path) -> CheckReport:
    return CheckReport(
        report.kind,
        report.violations,
        report.unconnected,
        report.parity,
        out_dir / report.report_path.relative_to(stage),
    )


def _keep_reports(reports: Path, out_dir: Path) -> None:
    """Leave the failing reports where the user looks for them."""
    target = out_dir / "reports"
    target.mkdir(parents=True, exist_ok=True)
    for report in reports.glob("*.json"):
        shutil.copy2(report, target / report.name)


def _exports(
    sch: Path, pcb: Path, stage: Path, render_size: int
) -> tuple[list[ExportedFile], FabReport]:
    files: list[ExportedFile] = []
    fab = stage / "fab"
    files.extend(ExportedFile(path, what) for path, what in write_fab_package(pcb, sch, fab))
    fab_check = check_fab_package(
        fab / ZIP_NAME,
        fab / "pos.csv",
        board=BoardSpec.from_pcb(load_pcb(CAD_PCB_NAME)),
        netlist=schematic_netlist(sch),
    )
    if not fab_check.ok:
        raise PcbError(
            f"{fab_check.summary()}:\n  " + "\n  ".join(fab_check.problems), source=ZIP_NAME
        )
    report = stage / "reports" / "fabcheck.json"
    report.write_text(json.dumps(asdict(fab_check), indent=2) + "\n", encoding="utf-8")
    files.append(ExportedFile(report, "fab check by gerbonara (JSON)"))
    (stage / "assembly").mkdir()
    bom = stage / "assembly" / f"{PROJECT_NAME}-bom.csv"
    _run(
        [
            "sch", "export", "bom", "--fields", BOM_FIELDS, "--labels", BOM_LABELS,
            "--group-by", "Value,Footprint,MPN", "--ref-range-delimiter", "", "-o", str(bom),
            str(sch),
        ],
        "BOM export",
    )  # fmt: skip
    files.append(ExportedFile(bom, "bill of materials, grouped, with MPN"))
    pdf = stage / "docs" / f"{PROJECT_NAME}-schematic.pdf"
    pdf.parent.mkdir()
    _run(["sch", "export", "pdf", "-o", str(pdf), str(sch)], "schematic PDF export")
    files.append(ExportedFile(pdf, "schematic (PDF)"))
    for side in ("top", "bottom"):
        png = stage / "docs" / f"{PROJECT_NAME}-{side}.png"
        _run(
            [
                "pcb", "render", "--side", side, "-w", str(render_size), "-h", str(render_size),
                "-o", str(png), str(pcb),
            ],
            f"{side} render",
        )  # fmt: skip
        files.append(ExportedFile(png, f"board render, {side} side"))
    drawn = write_fab_images(fab / ZIP_NAME, stage / "docs", size=render_size, prefix="hormodular-")
    for png in drawn:
        side = "top" if png.name.endswith("top.png") else "bottom"
        files.append(ExportedFile(png, f"board drawn from the Gerbers, {side} side"))
    step = stage / "3d" / f"{PROJECT_NAME}.step"
    step.parent.mkdir()
    _run(["pcb", "export", "step", "--drill-origin", "--force", "-o", str(step), str(pcb)], "STEP")
    files.append(ExportedFile(step, "board STEP model (board-centre origin)"))
    return files, fab_check
