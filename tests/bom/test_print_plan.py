"""The BOM weighs printed halves with PrusaSlicer's grams from a print plan, else the CAD."""

from __future__ import annotations

import json
import shutil
from decimal import Decimal
from pathlib import Path

import pytest

from hormodular.bom.build import build
from hormodular.bom.catalog import load_catalog
from hormodular.bom.report import bom_report
from hormodular.cli import main


def _plan(path: Path, *, servo: str = "futaba3003s") -> Path:
    # A print.json as `hormodular cad print` writes it; grams and times are the issue's
    # hand measurements in PrusaSlicer 2.5.0 (lower 25.6 g 3 h 00, upper 34.2 g 3 h 05).
    plan = {
        "robot": "MultiDof-7-tripod",
        "servo": servo,
        "pcb": "skymega",
        "slicer": {"name": "PrusaSlicer", "version": "2.5.0"},
        "profile_sha256": "0" * 64,
        "plates": [],
        "parts": [
            {"name": "lower", "count": 7, "filament_g": 25.6, "print_time_s": 10800.0},
            {"name": "upper-round", "count": 7, "filament_g": 34.2, "print_time_s": 11100.0},
        ],
        "total": {"filament_g": 418.6, "filament_m": 140.0, "print_time_s": 153300, "plates": 2},
    }
    path.write_text(json.dumps(plan), encoding="utf-8")
    return path


def test_a_print_plan_prices_the_halves_by_the_slicers_grams(tmp_path, parts_json) -> None:
    plan = _plan(tmp_path / "print.json")
    catalog = load_catalog()
    report = bom_report("MultiDof-7-tripod", parts_json=parts_json["futaba3003s"], print_plan=plan)
    lines = {line["item"].split(" (estimate)")[0]: line for line in report.to_json()["lines"]}
    # 25.6 g and 34.2 g of PLA at the catalog's price per kg.
    lower = lines["Lower half (lower, 25.6 g PLA)"]
    upper = lines["Upper half (upper-round, 34.2 g PLA)"]
    price = catalog.filament.price_per_kg
    assert Decimal(lower["unit_price"]) == pytest.approx(
        price * Decimal("0.0256"), abs=Decimal("0.006")
    )
    assert Decimal(upper["unit_price"]) == pytest.approx(
        price * Decimal("0.0342"), abs=Decimal("0.006")
    )
    notes = " ".join(report.notes)
    assert "printed-part masses: slicer (PrusaSlicer 2.5.0 print plan" in notes
    # 7 modules x (3 h 00 + 3 h 05) = 42.6 h.
    assert "3 h 00 min" in notes and "3 h 05 min" in notes and "42.6 h for 7 modules" in notes
    printed = report.to_json()["printed_parts"]
    assert printed["mass_source"] == "slicer" and printed["print_time_s"] == 7 * 21900


def test_without_a_plan_the_cad_estimate_is_used_and_said(parts_json) -> None:
    report = bom_report("MultiDof-7-tripod", parts_json=parts_json["futaba3003s"])
    assert "printed-part masses: CAD estimate" in " ".join(report.notes)
    assert report.to_json()["printed_parts"]["mass_source"] == "cad"
    assert report.to_json()["printed_parts"]["print_time_s"] is None


def test_a_plan_for_another_servo_is_refused(tmp_path, parts_json, capsys) -> None:
    plan = _plan(tmp_path / "print.json", servo="towerpro-sg90")
    arguments = ["bom", "report", "Test-2", "--parts-json", str(parts_json["futaba3003s"])]
    assert main([*arguments, "--print-plan", str(plan)]) == 2
    err = capsys.readouterr().err
    assert "print.json: servo: the print plan is for servo 'towerpro-sg90'" in err
    assert main([*arguments, "--print-plan", str(tmp_path / "missing.json")]) == 2
    assert "missing.json: --print-plan: no such file" in capsys.readouterr().err


def test_slice_without_prusaslicer_falls_back_to_the_cad(parts_json, monkeypatch, tmp_path):
    monkeypatch.setenv("PATH", str(tmp_path))
    report = bom_report("Test-2", parts_json=parts_json["futaba3003s"], slice_parts=True)
    assert "printed-part masses: CAD estimate" in " ".join(report.notes)


def test_the_build_stage_reads_the_print_stages_plan(tmp_path: Path, parts_json) -> None:
    for servo, path in parts_json.items():
        target = tmp_path / "cad" / servo / "parts.json"
        target.parent.mkdir(parents=True)
        shutil.copy(path, target)
    folder = tmp_path / "print" / "MultiDof-7-tripod" / "futaba3003s"
    folder.mkdir(parents=True)
    _plan(folder / "print.json")
    build(tmp_path)
    futaba = json.loads((tmp_path / "bom" / "Kusanagi-2" / "futaba3003s.json").read_text())
    sg90 = json.loads((tmp_path / "bom" / "Kusanagi-2" / "towerpro-sg90.json").read_text())
    assert futaba["printed_parts"]["mass_source"] == "slicer"
    assert futaba["printed_parts"]["lower_g"] == 25.6
    assert sg90["printed_parts"]["mass_source"] == "cad"
