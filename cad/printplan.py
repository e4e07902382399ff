"""Print plans: every printed part a robot needs, on build plates, sliced by PrusaSlicer.

``print_plan(robot, servo, pcb, out)`` writes into ``out``::

    plate-1.3mf, plate-1.gcode, plate-1.png, ...   one set per build plate
    print.json

``print.json``::

    {"robot", "servo", "pcb", "slicer": {"name", "version"}, "profile_sha256",
     "plates": [{"file", "gcode", "parts": [part name per copy], "filament_g",
                 "filament_m", "print_time_s", "picture", "supports"}],
     "parts": [{"name", "count", "filament_g", "print_time_s", "cad_mass_g",
                "supports"}],
     "total": {"filament_g", "filament_m", "print_time_s", "plates"}}

``parts`` gives one copy of each part sliced alone (what the BOM weighs);
``supports`` is null when the part prints without support material, else the
reason support was turned on (see :mod:`hormodular.cad.gcodecheck`). Everything is
written into a temporary folder beside ``out`` first and moved into place at the end,
so a failed plan leaves nothing half-written.
"""

from __future__ import annotations

import logging
import os
import shutil
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import trimesh

from hormodular.cad.errors import PrintProfileError, SlicerError
from hormodular.cad.export import print_pose
from hormodular.cad.gcodecheck import support_report
from hormodular.cad.geometry import to_trimesh
from hormodular.cad.module import REPYModule
from hormodular.cad.pcb import Pcb
from hormodular.cad.plates import Placement, Plate, pack, plate_3mf, render_plate
from hormodular.cad.printmass import printed_mass_g
from hormodular.cad.servo import Servo
from hormodular.cad.slicer import (
    Profile,
    Slicer,
    SliceResult,
    find_slicer,
    load_profile,
    model_info,
    slice_model,
)
from hormodular.fileio import replace_folder, write_bytes_atomic, write_json_atomic
from hormodular.robots import load_robot

log = logging.getLogger("hormodular.cad")

#: The slicer's grams may differ this much from the CAD estimate before a warning.
MASS_AGREEMENT = 0.20


@dataclass(frozen=True)
class PartSlice:
    """One part sliced alone: what it costs and whether it needed support."""

    name: str
    result: SliceResult
    supports: str | None = None
    unsupported: SliceResult | None = None


def robot_part_counts(robot: Any, servo: Servo) -> dict[str, int]:
    """Printed parts of ``robot`` (a :class:`hormodular.robots.Robot`): per module one
    lower half and one upper half for the horn it uses (the servo's default horn;
    robot files do not name horns)."""
    counts: dict[str, int] = {"lower": 0}
    default = servo.horns[0].name
    for spec in robot.modules:
        horn = getattr(spec, "horn", None) or default
        counts["lower"] += 1
        counts[f"upper-{horn}"] = counts.get(f"upper-{horn}", 0) + 1
    return counts


def part_meshes(module: REPYModule, names: list[str]) -> dict[str, tuple[trimesh.Trimesh, float]]:
    """``name -> (mesh in print pose, CAD mass g)`` for ``lower`` / ``upper-<horn>``.

    The CAD mass is :func:`hormodular.cad.printmass.printed_mass_g` of the part as
    laid on the bed (perimeters, solid layers and infill as the profile slices them).
    """
    meshes = {}
    for name in names:
        if name == "lower":
            solid, lower = module.lower(), True
        else:
            solid, lower = module.upper(name.removeprefix("upper-")), False
        laid = print_pose(solid, base_at_negative_y=lower)
        meshes[name] = (to_trimesh(laid), printed_mass_g(laid))
    return meshes


def slice_part(
    slicer: Slicer, profile: Profile, name: str, mesh: trimesh.Trimesh, folder: Path
) -> PartSlice:
    """Slice one copy of a part alone (bed centre), check it, re-slice with support
    material when the check finds it needs it.

    Raises:
        SlicerError: PrusaSlicer rejects the part or warns (non-manifold, empty layers).
    """
    placement = Placement(
        name,
        1,
        (profile.bed_mm[0] - float(mesh.extents[0])) / 2,
        (profile.bed_mm[1] - float(mesh.extents[1])) / 2,
        False,
    )
    model = write_bytes_atomic(
        folder / f"{name}.3mf", plate_3mf({name: mesh}, Plate(0, (placement,)))
    )
    require_manifold(slicer, model, name)
    gcode = folder / f"{name}.gcode"
    plain = slice_model(slicer, profile, model, gcode, name=name)
    report = support_report(gcode)
    if not report.needs_support:
        return PartSlice(name, plain)
    log.warning("%s needs support material: %s", name, report.reason)
    with_supports = write_bytes_atomic(
        folder / f"{name}-supports.3mf",
        plate_3mf({name: mesh}, Plate(0, (placement,)), supports=frozenset({name})),
    )
    supported = slice_model(
        slicer, profile, with_supports, folder / f"{name}-supports.gcode", name=name
    )
    return PartSlice(name, supported, supports=report.reason, unsupported=plain)


def slice_module_parts(
    servo: Servo, pcb: Pcb, *, profile_path: Path | None = None
) -> dict[str, Any]:
    """Slice one lower and one default-horn upper half alone (for the BOM).

    Returns ``{"source", "parts": [{"name", "filament_g", "print_time_s"}]}``.

    Raises:
        SlicerError: PrusaSlicer missing or rejecting a part.
    """
    slicer = find_slicer()
    profile = load_profile(slicer, profile_path)
    module = REPYModule(servo, pcb)
    names = ["lower", f"upper-{servo.horns[0].name}"]
    parts = []
    with tempfile.TemporaryDirectory(prefix="hormodular-slice-") as tmp:
        for name, (mesh, _mass) in part_meshes(module, names).items():
            piece = slice_part(slicer, profile, name, mesh, Path(tmp))
            parts.append(
                {
                    "name": name,
                    "filament_g": piece.result.filament_g,
                    "print_time_s": piece.result.print_time_s,
                }
            )
    source = f"{slicer.name} {slicer.version} slice of {servo.name}, profile {profile.path.name}"
    return {"source": source, "parts": parts}


def require_manifold(slicer: Slicer, model: Path, label: str) -> None:
    """Raise SlicerError unless PrusaSlicer's ``--info`` calls every object manifold."""
    objects = model_info(slicer, model)
    if not objects:
        raise SlicerError("PrusaSlicer found no object in the file", source=label)
    for index, info in enumerate(objects, start=1):
        if info.get("manifold") != "yes":
            details = ", ".join(
                f"{k} {v}"
                for k, v in info.items()
                if k in ("open_edges", "facets_reversed", "backwards_edges")
            )
            raise SlicerError(
                f"PrusaSlicer reads object {index} as not manifold ({details or 'no details'})",
                source=label,
            )


def print_plan(
    robot: str | os.PathLike[str],
    servo: Servo,
    pcb: Pcb,
    out: str | os.PathLike[str],
    *,
    profile_path: Path | None = None,
    on_step: Callable[[dict[str, Any]], None] | None = None,
) -> dict[str, Any]:
    """Lay out, slice and write the print plan of ``robot``; return the print.json dict.

    Args:
        robot: bundled robot name or robot file.
        on_step: called after each part and plate with a small progress record.

    Raises:
        SlicerError: PrusaSlicer missing or rejecting a part (its message).
        PrintProfileError: bad profile, or a part larger than the bed.
        RobotFileError, ServoSpecError, PcbSpecError: bad input files.
    """
    slicer = find_slicer()
    profile = load_profile(slicer, profile_path)
    model = load_robot(robot)
    counts = robot_part_counts(model, servo)
    module = REPYModule(servo, pcb)
    meshes = part_meshes(module, list(counts))
    for name, (mesh, _mass) in meshes.items():
        height = float(mesh.extents[2])
        if height > profile.max_height_mm:
            raise PrintProfileError(
                f"part {name} is {height:.1f} mm tall, the printer reaches "
                f"{profile.max_height_mm:g} mm",
                source=str(profile.path),
                field="max_print_height",
            )
    footprints = {n: (float(m.extents[0]), float(m.extents[1])) for n, (m, _) in meshes.items()}
    plates = pack(
        footprints,
        counts,
        bed_mm=profile.bed_mm,
        spacing_mm=profile.spacing_mm,
        margin_mm=profile.skirt_margin_mm,
        source=str(profile.path),
    )

    target = Path(out)
    target.parent.mkdir(parents=True, exist_ok=True)
    step = on_step or (lambda _record: None)
    work = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=target.parent))
    try:
        scratch = work / ".parts"
        scratch.mkdir()
        slices: dict[str, PartSlice] = {}
        for name in counts:
            slices[name] = slice_part(slicer, profile, name, meshes[name][0], scratch)
            step({"part": name, "filament_g": slices[name].result.filament_g})
        plate_records = []
        for plate in plates:
            record = _write_plate(slicer, profile, plate, meshes, slices, work, model.name)
            plate_records.append(record)
            step({"plate": plate.index, "of": len(plates), "filament_g": record["filament_g"]})
        shutil.rmtree(scratch)
        document = _document(
            model.name, servo, pcb, slicer, profile, counts, meshes, slices, plate_records
        )
        write_json_atomic(work / "print.json", document)
        work.chmod(0o755)  # mkdtemp made it private; the plan is an ordinary folder
        replace_folder(work, target)
    except BaseException:
        shutil.rmtree(work, ignore_errors=True)
        raise
    return document


def _write_plate(
    slicer: Slicer,
    profile: Profile,
    plate: Plate,
    meshes: dict[str, tuple[trimesh.Trimesh, float]],
    slices: dict[str, PartSlice],
    work: Path,
    robot: str,
) -> dict[str, Any]:
    stem = f"plate-{plate.index}"
    plain = {name: mesh for name, (mesh, _) in meshes.items()}
    supported = frozenset(n for n, piece in slices.items() if piece.supports is not None)
    model = write_bytes_atomic(work / f"{stem}.3mf", plate_3mf(plain, plate, supports=supported))
    require_manifold(slicer, model, model.name)
    result = slice_model(slicer, profile, model, work / f"{stem}.gcode", name=model.name)
    supports = sorted({p.part for p in plate.placements} & supported)
    render_plate(
        plain,
        plate,
        profile.bed_mm,
        work / f"{stem}.png",
        title=f"{robot}, plate {plate.index}: {len(plate.placements)} parts, "
        f"{result.filament_g:.0f} g, {result.print_time_s / 3600:.1f} h",
    )
    return {
        "file": f"{stem}.3mf",
        "gcode": f"{stem}.gcode",
        "parts": plate.part_names,
        "filament_g": result.filament_g,
        "filament_m": round(result.filament_mm / 1000, 3),
        "print_time_s": result.print_time_s,
        "picture": f"{stem}.png",
        "supports": supports,
    }


def _document(
    robot: str,
    servo: Servo,
    pcb: Pcb,
    slicer: Slicer,
    profile: Profile,
    counts: dict[str, int],
    meshes: dict[str, tuple[trimesh.Trimesh, float]],
    slices: dict[str, PartSlice],
    plates: list[dict[str, Any]],
) -> dict[str, Any]:
    parts = []
    for name, count in counts.items():
        piece = slices[name]
        cad_mass = meshes[name][1]
        if (
            abs(piece.result.filament_g - cad_mass) > MASS_AGREEMENT * cad_mass
            and not piece.supports
        ):
            log.warning(
                "%s: the slicer weighs %.1f g, the CAD estimate %.1f g (more than %d %% apart)",
                name,
                piece.result.filament_g,
                cad_mass,
                round(MASS_AGREEMENT * 100),
            )
        supports = None
        if piece.supports is not None and piece.unsupported is not None:
            supports = {
                "reason": piece.supports,
                "filament_g_without": piece.unsupported.filament_g,
                "print_time_s_without": piece.unsupported.print_time_s,
            }
        parts.append(
            {
                "name": name,
                "count": count,
                "filament_g": piece.result.filament_g,
                "print_time_s": piece.result.print_time_s,
                "cad_mass_g": round(cad_mass, 3),
                "supports": supports,
            }
        )
    return {
        "robot": robot,
        "servo": servo.name,
        "pcb": pcb.name,
        "slicer": {"name": slicer.name, "version": slicer.version},
        "profile_sha256": profile.sha256,
        "plates": plates,
        "parts": parts,
        "total": {
            "filament_g": round(sum(p["filament_g"] for p in plates), 2),
            "filament_m": round(sum(p["filament_m"] for p in plates), 3),
            "print_time_s": sum(p["print_time_s"] for p in plates),
            "plates": len(plates),
        },
    }
