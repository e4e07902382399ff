"""Write a robot's build guide folder: the page, its pictures and files, and the PDF.

Everything is written into a hidden folder beside ``DIR`` and moved into place at the
end (:func:`hormodular.fileio.staged_folder`): a failed run leaves nothing half-written
and an older guide untouched. Inputs (robot, servo, board, Chromium, print plan) are
checked before anything is written.
"""

from __future__ import annotations

import json
import os
import shutil
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hormodular.bom.catalog import load_catalog
from hormodular.bom.render import render
from hormodular.bom.report import bom_report
from hormodular.cad import REPYModule
from hormodular.cad.errors import SlicerError
from hormodular.cad.export import build_parts
from hormodular.cad.printplan import print_plan as make_plan
from hormodular.cad.slicer import find_slicer
from hormodular.fileio import staged_folder, write_text_atomic
from hormodular.guide.errors import GuideError
from hormodular.robots import bundled_robot_names, load_robot
from hormodular.sim.assembly import assemble
from hormodular.sim.gaits import default_gait
from hormodular.sim.geometry import geometry_for

#: Files of the guide's folder, besides the pictures and the CAD/print folders.
PAGE, PDF, PRINT_PAGE = "index.html", "guide.pdf", ".print.html"


@dataclass(frozen=True)
class GuideResult:
    """What :func:`write_guide` wrote."""

    page: Path
    pdf: Path
    steps: int
    connections: int
    print_source: str


def write_guide(
    robot: str | os.PathLike[str],
    servo: Any,
    pcb: Any,
    out: str | os.PathLike[str],
    *,
    servo_arg: str | None = None,
    print_plan: Path | None = None,
    slice_parts: bool = True,
    catalog: Path | None = None,
    on_step: Callable[[str], None] | None = None,
) -> GuideResult:
    """Write the build guide of ``robot`` (bundled name or file) into ``out``.

    Args:
        servo, pcb: the CAD's :class:`~hormodular.cad.Servo` and :class:`~hormodular.cad.Pcb`.
        servo_arg: what the BOM prices (a built-in servo name or a servo file), default
            ``servo.name``.
        print_plan: an existing ``hormodular cad print`` folder (or its print.json) of this
            robot and servo, copied into the guide instead of slicing.
        slice_parts: slice a print plan with PrusaSlicer when it is installed (else, or
            when False, the print figures are the CAD's estimates).
        catalog: the BOM's parts catalog (default: bundled).
        on_step: called with a short description as each stage starts.

    Raises:
        HormodularError: unknown robot or servo, a servo without a price, Chromium
            missing, a print plan of another robot; nothing is written then.
    """
    from hormodular.guide.pdf import find_chromium
    from hormodular.guide.wiring import robot_wiring

    step = on_step or (lambda _text: None)
    model = load_robot(robot)
    chromium = find_chromium()
    robot_wiring(model.joint_count)  # refuses robots the boards cannot drive
    prices = load_catalog(catalog)
    prices.servo_item(servo.name)  # an unpriced servo fails before anything is written
    plan_document = _read_plan(print_plan, model.name, servo.name) if print_plan else None
    slicer = None
    if plan_document is None and slice_parts:
        slicer = _slicer_or_none()

    with staged_folder(out) as work:
        robot_arg = _robot_arg(robot, model, work)
        step("CAD parts")

        module = REPYModule(servo, pcb)
        parts_json = build_parts(servo, pcb, work / "parts", module=module)
        if plan_document is not None and print_plan is not None:
            source = Path(print_plan)
            shutil.copytree(source if source.is_dir() else source.parent, work / "print")
        elif slicer is not None:
            step("print plan (PrusaSlicer)")

            plan_document = make_plan(robot, servo, pcb, work / "print")
        step("bill of materials")
        report = _bom(model, robot, servo_arg or servo.name, work, prices, plan_document)
        gait = _write_gait(model, work)
        from hormodular.guide.content import gather

        content = gather(model, robot_arg, module, parts_json, plan_document, report, gait)
        step("pictures")
        pictures = _pictures(model, module, servo, pcb, content, work)
        step("page and PDF")
        from hormodular.guide.page import page_sections, render_page
        from hormodular.guide.pdf import print_to_pdf

        assets = work / "assets"
        assets.mkdir()
        shutil.copyfile(Path(__file__).parent / "static" / "guide.css", assets / "guide.css")
        write_text_atomic(work / PAGE, render_page(content, pictures))
        printable = write_text_atomic(
            work / PRINT_PAGE, render_page(content, pictures, for_print=True)
        )
        print_to_pdf(chromium, printable, work / PDF)
        printable.unlink()
    target = Path(out)
    steps = len(page_sections(content, pictures))
    return GuideResult(
        target / PAGE, target / PDF, steps, len(content.joinings), content.printing.source
    )


def _slicer_or_none() -> Any:

    try:
        return find_slicer()
    except SlicerError:
        return None


def _read_plan(path: Path, robot: str, servo: str) -> dict[str, Any]:
    """The print.json of an existing plan, checked to be of this robot and servo."""
    file = path / "print.json" if path.is_dir() else path
    try:
        document = json.loads(file.read_text(encoding="utf-8"))
    except (OSError, ValueError) as error:
        raise GuideError(f"not a print plan: {error}", source=str(file)) from None
    for field, expected in (("robot", robot), ("servo", servo)):
        if document.get(field) != expected:
            raise GuideError(
                f"the print plan is of {document.get(field)!r}, not {expected!r}",
                source=str(file),
                field=field,
            )
    return document


def _robot_arg(robot: str | os.PathLike[str], model: Any, work: Path) -> str:
    """How the guide's commands name the robot: its bundled name, or a copy of its file."""

    if os.fspath(robot) in bundled_robot_names():
        return model.name
    source = Path(robot)
    name = f"robot{source.suffix.lower()}"
    shutil.copyfile(source, work / name)
    return name


def _bom(model, robot, servo_arg, work: Path, catalog, plan) -> Any:

    report = bom_report(
        os.fspath(robot),
        servo=servo_arg,
        catalog=catalog,
        parts_json=work / "parts" / "parts.json",
        print_plan=work / "print" if plan is not None else None,
    )
    write_text_atomic(work / "bom.html", render(report, "html"))
    write_text_atomic(work / "bom.csv", render(report, "csv"))
    return report


def _write_gait(model: Any, work: Path) -> tuple[str, str, float]:
    """Write the robot's default gait table beside the page: (description, file, Hz)."""

    description, table, frequency = default_gait(model)
    if description.startswith("thesis:"):
        words = "the thesis' evolved gait (bundled gait table)"
    else:
        words = (
            f"no evolved gait is bundled for this robot, so the snake wave ({description}: "
            "amplitude 60°, offset 0°, phase step 120°); evolve a better one with "
            "hormodular evolve run"
        )
    table.write(work / "gait.txt")
    return words, "gait.txt", float(frequency)


def _pictures(model, module, servo, pcb, content, work: Path):
    from hormodular.guide import pictures as draw
    from hormodular.guide.page import Pictures

    folder = work / "img"
    folder.mkdir()
    exploded = draw.render_exploded(module, folder / "module-exploded.png")
    draw.crop_all([exploded], draw.content_box(exploded))
    placed = draw.placed_module_meshes(assemble(model, geometry_for(servo, pcb=pcb)), module)
    limits = draw.robot_limits(placed)
    finished = draw.render_robot_so_far(
        placed, [], sorted(placed), folder / "robot.png", limits=limits
    )
    steps = []
    built = [content.root]
    for joining in content.joinings:
        child = joining.connection.child
        path = folder / f"step-{joining.connection.step}.png"
        steps.append(draw.render_robot_so_far(placed, built, [child], path, limits=limits))
        built.append(child)
    draw.crop_all([finished, *steps], draw.content_box(finished))
    return Pictures(
        exploded=f"img/{exploded.name}",
        robot=f"img/{finished.name}",
        steps=tuple(f"img/{p.name}" for p in steps),
    )
