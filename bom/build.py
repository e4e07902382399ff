"""``hormodular build`` stage: cost reports for every bundled robot and built-in servo.

Writes ``out/bom/<robot>/<servo>.{json,md,csv,html}`` (catalog pricing),
``out/bom/<robot>/thesis.{json,md}`` (appendix A pricing) and ``out/bom/summary.json``.
Printed-part masses are PrusaSlicer's grams from the print stage's plan
``out/print/MultiDof-7-tripod/<servo>/print.json`` when it is there (the same halves
for every robot), else the CAD estimate from ``out/cad/<servo>/parts.json`` (the CAD
is built once per servo when that is missing too).
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any

from hormodular.bom.catalog import Catalog, load_catalog
from hormodular.bom.compose import THESIS_SERVO, CadFacts
from hormodular.bom.errors import BomError
from hormodular.bom.money import format_money
from hormodular.bom.render import FORMATS, render
from hormodular.bom.report import BomReport, build_report
from hormodular.bom.sources import (
    builtin_servos,
    bundled_robots,
    cad_facts,
    plan_facts,
    robot_facts,
)
from hormodular.build import Artifact
from hormodular.fileio import write_json_atomic, write_text_atomic
from hormodular.progress import progress

log = logging.getLogger("hormodular.bom")

#: The robot whose print plan ``hormodular build``'s print stage writes.
PLAN_ROBOT = "MultiDof-7-tripod"


def build(out: Path, *, json_lines: bool = False) -> list[Artifact]:
    """Write every report below ``out / "bom"`` and return what was written."""
    catalog = load_catalog()
    robots = bundled_robots()
    servos = [s for s in _cad_servos() if _priced(catalog, s)]
    cads = {s: _facts(out, s) for s in servos}
    folder = out / "bom"
    artifacts: list[Artifact] = []
    summary: list[dict[str, Any]] = []
    with progress(total=len(robots), description="bom", json_lines=json_lines) as bar:
        for name in robots:
            facts = robot_facts(name)
            for servo in servos:
                report = build_report(facts, servo=servo, catalog=catalog, cad=cads[servo])
                for fmt in FORMATS:
                    path = folder / name / f"{servo}.{fmt}"
                    write_text_atomic(path, render(report, fmt))
                    artifacts.append(
                        Artifact(path, f"{name} with {servo}: {fmt} cost report (catalog)")
                    )
                summary.append(_summary_row(report))
            thesis = build_report(facts, servo=THESIS_SERVO, pricing="thesis", catalog=catalog)
            for fmt in ("json", "md"):
                path = folder / name / f"thesis.{fmt}"
                write_text_atomic(path, render(thesis, fmt))
                artifacts.append(Artifact(path, f"{name}: {fmt} cost report (thesis pricing)"))
            summary.append(_summary_row(thesis))
            bar.update(robot=name)
    path = folder / "summary.json"
    write_json_atomic(path, {"currency": catalog.currency, "reports": summary})
    artifacts.append(Artifact(path, "total cost of every robot, servo and pricing"))
    return artifacts


def _facts(out: Path, servo: str) -> CadFacts:
    """The CAD facts of ``servo``, weighed by the build's print plan when there is one."""
    cad = cad_facts(servo, parts_json=out / "cad" / servo / "parts.json")
    plan = out / "print" / PLAN_ROBOT / servo / "print.json"
    if plan.is_file():
        return plan_facts(cad, plan)
    log.info("no print plan at %s: printed halves weighed by the CAD estimate", plan)
    return cad


def _cad_servos() -> list[str]:
    """The CAD's servos; none (thesis reports only, with a warning) without hormodular.cad."""
    try:
        return builtin_servos()
    except BomError as error:
        log.warning("no catalog-priced reports (they need the CAD masses): %s", error.message)
        return []


def _priced(catalog: Catalog, servo: str) -> bool:
    """True when the catalog prices ``servo``; a CAD servo without a price is skipped
    with a warning here (``tests/bom`` fails on it, naming the servo)."""
    try:
        catalog.servo_item(servo)
    except BomError as error:
        log.warning("no cost report for servo %s: %s", servo, error.message)
        return False
    return True


def _summary_row(report: BomReport) -> dict[str, Any]:
    return {
        "robot": report.robot,
        "servo": report.servo,
        "pricing": report.pricing,
        "modules": report.module_count,
        "boards": report.board_count,
        "total": format_money(report.total),
    }
