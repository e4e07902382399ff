"""kicad-cli ERC/DRC of the committed KiCad project, and what the export writes."""

from __future__ import annotations

import csv
import json
import re
import shutil
from pathlib import Path

import pytest

from hormodular.pcb import board_bom, load_circuit

pytestmark = pytest.mark.slow


def _file(export, pattern: str) -> Path:
    matches = [f.path for f in export.files if re.search(pattern, f.path.name)]
    assert len(matches) == 1, (pattern, [f.path.name for f in export.files])
    return matches[0]


def test_erc_clean(board_export):
    assert board_export.erc.clean, "\n".join(str(v) for v in board_export.erc.violations)
    report = json.loads(board_export.erc.report_path.read_text())
    assert sum(len(s["violations"]) for s in report["sheets"]) == 0


def test_drc_clean_fully_routed_and_matching_schematic(board_export):
    drc = board_export.drc
    assert not drc.violations, "\n".join(map(str, drc.violations))
    assert not drc.unconnected, "\n".join(map(str, drc.unconnected))
    assert not drc.parity, "\n".join(map(str, drc.parity))


def test_gerber_job_lists_the_two_layer_set(board_export):
    job = json.loads(_file(board_export, r"\.gbrjob$").read_text())
    functions = {f["FileFunction"] for f in job["FilesAttributes"]}
    assert {"Copper,L1,Top", "Copper,L2,Bot", "SolderMask,Top", "SolderMask,Bot",
            "Legend,Top", "Profile"} <= functions  # fmt: skip
    assert job["GeneralSpecs"]["LayerNumber"] == 2
    size = job["GeneralSpecs"]["Size"]  # outline plus the 0.1 mm edge line
    assert abs(size["X"] - 52.0) <= 0.11 and abs(size["Y"] - 52.0) <= 0.11
    for attributes in job["FilesAttributes"]:
        gerber = _file(board_export, re.escape(attributes["Path"]) + "$").read_text()
        assert gerber.startswith("%TF.GenerationSoftware") or "%FSLAX" in gerber[:2000]
        assert gerber.rstrip().endswith("M02*")


def _excellon_holes(text: str) -> list[tuple[float, float, float]]:
    tools = {m[0]: float(m[1]) for m in re.findall(r"^(T\d+)C([\d.]+)", text, re.M)}
    holes, tool = [], None
    for line in text.splitlines():
        if re.fullmatch(r"T\d+", line):
            tool = line
        elif match := re.fullmatch(r"X(-?[\d.]+)Y(-?[\d.]+)", line):
            holes.append((float(match[1]), float(match[2]), tools[tool]))
    return holes


def test_drill_file_has_the_four_mounting_holes(board_export):
    holes = _excellon_holes(_file(board_export, r"NPTH\.drl$").read_text())
    # digest: four 3 mm holes at (+-15, +-15) mm from the board centre
    assert sorted(holes) == sorted((x, y, 3.0) for x in (-15.0, 15.0) for y in (-15.0, 15.0))


def test_plated_drill_count_is_through_hole_pins_plus_vias(board_export, board_file_vias):
    holes = _excellon_holes(_file(board_export, r"-PTH\.drl$").read_text())
    # through-hole pins counted from the parts: 2 power connectors x 2, 8 servo headers x 3,
    # FTDI 6, Bluetooth 6, I2C 4, ICSP 6, slide switch 3 pins + 2 mounting lugs
    tht = 2 * 2 + 8 * 3 + 6 + 6 + 4 + 6 + 3 + 2
    assert len(holes) == tht + board_file_vias


def test_position_file_matches_placement(board_export):
    rows = list(csv.DictReader(_file(board_export, r"^pos\.csv$").open()))
    by_ref = {row["Designator"]: row for row in rows}
    circuit = load_circuit()
    assert set(by_ref) == {p.reference for p in circuit.parts}
    for part in circuit.parts:
        row = by_ref[part.reference]
        # the circuit description's board frame: mm from the centre, y up
        assert float(row["Mid X"]) == pytest.approx(part.x_mm, abs=1e-3)
        assert float(row["Mid Y"]) == pytest.approx(part.y_mm, abs=1e-3)
        assert row["Layer"] == "T"
        assert row["Val"] == part.value


def test_bom_csv_is_the_board_bom(board_export):
    rows = list(csv.DictReader(_file(board_export, r"-bom\.csv$").open()))
    exported = {(r["Reference"], r["Value"], r["MPN"], int(r["Quantity"])) for r in rows}
    expected = {(p.reference, p.value, p.mpn, p.quantity) for p in board_bom()}
    assert exported == expected


def test_other_outputs_exist_and_have_their_format(board_export):
    assert _file(board_export, r"schematic\.pdf$").read_bytes().startswith(b"%PDF")
    for side in ("top", "bottom"):
        assert _file(board_export, rf"hormodular-{side}\.png$").read_bytes().startswith(b"\x89PNG")
    assert _file(board_export, r"\.step$").read_text().startswith("ISO-10303-21")
    assert len(list(board_export.out_dir.glob("fab/gerber/*-drl_map.gbr"))) == 2


def test_failed_check_stops_the_export_and_lists_violations(tmp_path, capsys):
    from hormodular.cli import main
    from hormodular.pcb.project import PROJECT_DIR

    project = tmp_path / "project"
    shutil.copytree(PROJECT_DIR, project)
    schematic = project / "hormodular.kicad_sch"
    text = schematic.read_text()
    # drop the PWR_FLAG on VIN: the regulator's power input is then undriven
    start = text.index('(reference "#FLG2")')
    begin = text.rindex("\n\t(symbol\n", 0, start)
    end = text.index("\n\t)\n", start) + 3
    schematic.write_text(text[:begin] + text[end:])
    out = tmp_path / "out"
    status = main(["pcb", "build", "--project", str(project), "--out", str(out)])
    error = capsys.readouterr().err
    assert status == 2
    # the undriven input, and the flag's wire stub now ends in the air
    assert "hormodular: error: erc.json: ERC: 2 violation(s)" in error
    assert "power_pin_not_driven" in error and "U2 Pin 1" in error
    assert "unconnected_wire_endpoint" in error
    assert (out / "reports" / "erc.json").is_file()
    assert not (out / "fab").exists()
