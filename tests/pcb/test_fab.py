"""The fab package read by gerbonara (not KiCad), and the checker failing on tampered copies."""

from __future__ import annotations

import csv
import re
import shutil
import zipfile
from collections.abc import Callable
from pathlib import Path

import pytest

from hormodular.cad import load_pcb
from hormodular.pcb import board_bom
from hormodular.pcb.fabcheck import (
    BoardSpec,
    FabReport,
    SchematicNetlist,
    check_fab_package,
    schematic_netlist,
)
from hormodular.pcb.project import PROJECT_DIR, project_files

pytestmark = pytest.mark.slow


@pytest.fixture(scope="session")
def netlist() -> SchematicNetlist:
    """The schematic's nets, from ``kicad-cli sch export netlist``."""
    return schematic_netlist(project_files(PROJECT_DIR)["sch"])


@pytest.fixture(scope="session")
def board() -> BoardSpec:
    """The board of the CAD description."""
    return BoardSpec.from_pcb(load_pcb("skymega"))


def _fab(board_export) -> Path:
    return board_export.out_dir / "fab"


def _check(fab: Path, board: BoardSpec, netlist: SchematicNetlist) -> FabReport:
    archive, pos = fab / "hormodular-fab.zip", fab / "pos.csv"
    return check_fab_package(archive, pos, board=board, netlist=netlist)


def _tampered(fab: Path, tmp_path: Path, member: str, edit: Callable[[str], str]) -> Path:
    """A copy of the fab folder whose zip has ``member`` (a name suffix) rewritten."""
    copy = tmp_path / "fab"
    copy.mkdir()
    shutil.copy2(fab / "pos.csv", copy / "pos.csv")
    with (
        zipfile.ZipFile(fab / "hormodular-fab.zip") as source,
        zipfile.ZipFile(copy / "hormodular-fab.zip", "w") as target,
    ):
        names = [n for n in source.namelist() if n.endswith(member)]
        assert len(names) == 1, (member, source.namelist())
        for name in source.namelist():
            text = source.read(name).decode()
            target.writestr(name, edit(text) if name == names[0] else text)
    return copy


def test_zip_holds_the_files_a_board_house_reads(board_export):
    names = zipfile.ZipFile(_fab(board_export) / "hormodular-fab.zip").namelist()
    suffixes = {Path(n).suffix for n in names}
    # Protel extensions: copper, mask, silk, paste top/bottom, and the board outline
    assert {".gtl", ".gbl", ".gts", ".gbs", ".gto", ".gbo", ".gtp", ".gbp", ".gm1"} <= suffixes
    assert {n for n in names if n.endswith(".drl")} == {"hormodular-PTH.drl", "hormodular-NPTH.drl"}
    assert "hormodular.gbrjob" in names and "hormodular.ipc" in names
    assert zipfile.ZipFile(_fab(board_export) / "hormodular-fab.zip").testzip() is None


def test_fab_package_passes_the_independent_check(board_export, board, netlist, board_file_vias):
    report = _check(_fab(board_export), board, netlist)
    assert report.ok, "\n".join(report.problems)
    # counted from the parts: 2 power connectors x 2, 8 servo headers x 3, FTDI 6,
    # Bluetooth 6 (HC-05/06 carrier order), I2C 4, ICSP 6, slide switch 3 pins + 2 mounting
    # lugs; plus the vias
    assert report.counts["plated hits"] == 2 * 2 + 8 * 3 + 6 + 6 + 4 + 6 + 3 + 2 + board_file_vias
    assert report.counts["non-plated hits"] == len(load_pcb("skymega").holes)
    assert report.counts["IPC pads"] == len(netlist.pins)
    assert report.counts["IPC nets"] == len(netlist.nets)
    assert report.counts["placements"] == len(netlist.references)
    # pcb build ran the same check and kept its report
    assert board_export.fab.ok and board_export.fab.counts == report.counts


def _shift_x(text: str, dx: float) -> str:
    return re.sub(r"^X(-?[\d.]+)Y", lambda m: f"X{float(m[1]) + dx:.3f}Y", text, flags=re.M)


TAMPERS = {
    # every plated hole 1 mm to the right: off its pads on both sides, and off the IPC points
    "drill shifted 1 mm": (
        "-PTH.drl",
        lambda text: _shift_x(text, 1.0),
        ["plated drill hit(s) on no pad or via flash of the top copper",
         "plated drill hit(s) on no pad or via flash of the bottom copper",
         "IPC-D-356 through-hole point(s) with no drill hit"],
    ),
    # the mounting holes 1 mm off: no longer the CAD board's
    "mounting holes shifted 1 mm": (
        "NPTH.drl",
        lambda text: _shift_x(text, 1.0),
        ["mounting hole(s) of the board missing from the non-plated drills"],
    ),
    # a net renamed on one pad: the schematic net is split
    "IPC net renamed": (
        ".ipc",
        lambda text: re.sub(r"^(327)SERVO1 ", r"\1SERVO9 ", text, count=1, flags=re.M),
        ["net(s) that differ between schematic and IPC-D-356 netlist"],
    ),
}  # fmt: skip


@pytest.mark.parametrize("name", sorted(TAMPERS))
def test_tampered_package_fails_the_check(name, board_export, board, netlist, tmp_path):
    member, edit, expected = TAMPERS[name]
    report = _check(_tampered(_fab(board_export), tmp_path, member, edit), board, netlist)
    found = [p.split(":")[0] for p in report.problems]
    for what in expected:
        assert any(what in f for f in found), (what, report.problems)


def test_placement_on_the_wrong_side_or_off_its_pads_fails(board_export, board, netlist, tmp_path):
    fab = _fab(board_export)
    copy = tmp_path / "fab"
    copy.mkdir()
    shutil.copy2(fab / "hormodular-fab.zip", copy / "hormodular-fab.zip")
    rows = list(csv.DictReader((fab / "pos.csv").open()))
    rows[0]["Layer"] = "B"  # an SMD part said to sit on the bottom
    rows[1]["Mid X"] = str(float(rows[1]["Mid X"]) + 3.0)  # 3 mm beside its pads
    with (copy / "pos.csv").open("w", newline="") as stream:
        writer = csv.DictWriter(stream, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    report = _check(copy, board, netlist)
    problem = next(p for p in report.problems if p.startswith("2 pick-and-place centre(s)"))
    assert rows[0]["Designator"] in problem and rows[1]["Designator"] in problem


def test_assembly_files_have_the_columns_assembly_services_read(board_export):
    fab = _fab(board_export)
    pos = next(csv.reader((fab / "pos.csv").open()))
    assert pos == ["Designator", "Val", "Package", "Mid X", "Mid Y", "Rotation", "Layer"]
    rows = list(csv.DictReader((fab / "bom.csv").open()))
    columns = ["Comment", "Designator", "Footprint", "Quantity", "Manufacturer", "MPN"]
    assert list(rows[0]) == columns
    exported = {(r["Designator"], r["Comment"], r["MPN"], int(r["Quantity"])) for r in rows}
    assert exported == {(p.reference, p.value, p.mpn, p.quantity) for p in board_bom()}


def test_pictures_drawn_from_the_gerbers(board_export):
    for side in ("top", "bottom"):
        png = board_export.out_dir / "docs" / f"hormodular-fab-{side}.png"
        assert png.read_bytes().startswith(b"\x89PNG")


def test_copper_keeps_clear_of_the_board_edge(board_export):
    assert not board_export.fab.warnings
    assert board_export.fab.edge_clearance_mm >= 0.2


def test_board_whose_fab_frame_is_off_centre_fails_the_build(tmp_path, capsys):
    from hormodular.cli import main

    project = tmp_path / "project"
    shutil.copytree(PROJECT_DIR, project)
    board_file = project / "hormodular.kicad_pcb"
    text = board_file.read_text()
    assert text.count("(aux_axis_origin 100 100)") == 1
    # ERC and DRC do not look at the drill/aux origin; the fab files all move with it
    board_file.write_text(text.replace("(aux_axis_origin 100 100)", "(aux_axis_origin 90 100)"))
    out = tmp_path / "out"
    status = main(["pcb", "build", "--project", str(project), "--out", str(out)])
    error = capsys.readouterr().err
    assert status == 2
    assert "hormodular: error: hormodular-fab.zip: fab check (gerbonara): 1 problem(s)" in error
    assert "Edge.Cuts outline is centred at (10.000, 0.000), not at the origin" in error
    assert not (out / "fab").exists()
