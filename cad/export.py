"""Writing a module's printable files: STLs, collision pieces, assembly and parts.json.

``parts.json`` (schema of issue #3, plus extra keys)::

    {"servo", "pcb",
     "parts": [{"name": "lower" | "upper-<horn>", "file", "volume_mm3", "mass_g",
                "bbox_mm": [x, y, z], "triangles", "watertight", "is_volume",
                "bodies", "min_wall_mm", "print_bbox_mm"}],
     "module": {"cross_section_mm", "length_mm", "axis_to_end_mm",
                "side_connector_offset_mm", "hinge_height_mm", "hinge_origin_mm",
                "hinge_axis", "connectors": {...}, "screw_count", "servo_mass_g", ...},
     "collision": {"lower": [files], "upper": [files]},
     "visual": {"lower": file, "servo": file, "upper-<horn>": file}, "material": {...}}

``bbox_mm`` is measured in assembly pose; ``print_bbox_mm`` as placed on the bed.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np
import trimesh
from manifold3d import Manifold

from hormodular.cad import parts
from hormodular.cad.checks import measure, require_printable, require_servo_fit
from hormodular.cad.errors import PrintabilityError
from hormodular.cad.layout import MIN_WALL_MM, PLA_DENSITY_G_CM3, PRINT_SOLID_FRACTION
from hormodular.cad.module import CONNECTOR_NAMES, REPYModule
from hormodular.cad.pcb import Pcb
from hormodular.cad.servo import Servo
from hormodular.fileio import write_bytes_atomic, write_json_atomic

MAX_COLLISION_FACES = 200


def print_pose(solid: Manifold, *, base_at_negative_y: bool) -> Manifold:
    """Lay a half on the bed: its base's outer face on z = 0, centred on x = y = 0."""
    turned = solid.rotate([90.0 if base_at_negative_y else -90.0, 0.0, 0.0])
    low, high = np.array(turned.bounding_box()[:3]), np.array(turned.bounding_box()[3:])
    centre = (low + high) / 2
    return turned.translate([-centre[0], -centre[1], -low[2]])


def stl_bytes(mesh: trimesh.Trimesh) -> bytes:
    """Binary STL with a fixed header (reproducible bytes)."""
    data = bytearray(trimesh.exchange.stl.export_stl(mesh))
    header = b"hormodular cad"
    data[: len(header)] = header
    return bytes(data)


def build_parts(
    servo: Servo, pcb: Pcb, out_dir: str | os.PathLike[str], *, module: REPYModule | None = None
) -> dict[str, Any]:
    """Build, check and write every file of a module; return the parts.json dict.

    Writes ``lower.stl``, ``upper-<horn>.stl`` (print-ready), ``collision/*.stl``,
    ``assembly.stl`` (both halves, default horn, servo; assembly pose),
    ``visual/*.stl`` (each half and the servo alone in assembly pose) and
    ``parts.json`` into ``out_dir``.

    Raises:
        PrintabilityError: a part fails a check (nothing is written then).
    """
    from hormodular.cad.geometry import to_trimesh

    out = Path(out_dir)
    module = module or REPYModule(servo, pcb)
    halves: list[tuple[str, Manifold, bool]] = [("lower", module.lower(), True)]
    halves += [(f"upper-{h}", module.upper(h), False) for h in module.horns]

    files: dict[str, bytes] = {}
    records = []
    for name, solid, lower in halves:
        printed = print_pose(solid, base_at_negative_y=lower)
        mesh = to_trimesh(printed)
        report = measure(mesh, printed)
        assembly_extent = np.asarray(solid.bounding_box()[3:]) - solid.bounding_box()[:3]
        require_printable(name, report, print_bbox_mm=report.bbox_mm)
        files[f"{name}.stl"] = stl_bytes(mesh)
        records.append(
            {
                "name": name,
                "file": f"{name}.stl",
                "volume_mm3": round(report.volume_mm3, 3),
                "mass_g": round(module.part_mass_g(solid), 3),
                "bbox_mm": [round(float(v), 3) for v in assembly_extent],
                "print_bbox_mm": [round(v, 3) for v in report.bbox_mm],
                "triangles": report.triangles,
                "watertight": report.watertight,
                "is_volume": report.is_volume,
                "bodies": report.bodies,
                "min_wall_mm": round(report.min_wall_mm, 3),
            }
        )
    fit = module.fit
    fit_report = require_servo_fit(
        module.lower(),
        module.servo_solid(),
        parts.servo_body_box(
            module.layout,
            (fit.servo_width_clearance_mm - 0.02, fit.servo_length_clearance_mm - 0.02),
        ),
        clearance_mm=min(fit.servo_width_clearance_mm, fit.servo_length_clearance_mm),
    )

    collision: dict[str, list[str]] = {}
    for link, meshes in module.collision_meshes().items():
        collision[link] = []
        for index, mesh in enumerate(meshes):
            if len(mesh.faces) > MAX_COLLISION_FACES:
                raise PrintabilityError(
                    f"collision piece {index} has {len(mesh.faces)} faces "
                    f"(the simulator takes at most {MAX_COLLISION_FACES})",
                    source=link,
                    field="collision",
                )
            file = f"collision/{link}-{index}.stl"
            files[file] = stl_bytes(mesh)
            collision[link].append(file)

    assembly = trimesh.util.concatenate(
        [module.lower_mesh(), module.upper_mesh(), module.servo_placeholder()]
    )
    assert isinstance(assembly, trimesh.Trimesh)  # meshes concatenate to a mesh
    files["assembly.stl"] = stl_bytes(assembly)
    # Each half in assembly pose (module frame, mm): the simulator's visual meshes.
    visual = {"lower": "visual/lower.stl", "servo": "visual/servo.stl"}
    files[visual["lower"]] = stl_bytes(module.lower_mesh())
    files[visual["servo"]] = stl_bytes(module.servo_placeholder())
    for horn in module.horns:
        visual[f"upper-{horn}"] = f"visual/upper-{horn}.stl"
        files[visual[f"upper-{horn}"]] = stl_bytes(module.upper_mesh(horn))

    document = {
        "servo": servo.name,
        "pcb": pcb.name,
        "parts": records,
        "module": module_summary(module) | fit_report,
        "collision": collision,
        "visual": visual,
        "material": {
            "name": "PLA",
            "density_g_cm3": PLA_DENSITY_G_CM3,
            "solid_fraction": PRINT_SOLID_FRACTION,
            "min_wall_required_mm": MIN_WALL_MM,
        },
    }
    stale = _previous_outputs(out) - set(files)
    for relative, data in files.items():
        write_bytes_atomic(out / relative, data)
    write_json_atomic(out / "parts.json", document)
    for relative in sorted(stale):  # another servo's horns, pieces, visual meshes
        (out / relative).unlink(missing_ok=True)
    return document


def _previous_outputs(out: Path) -> set[str]:
    """The files an earlier ``build_parts`` listed in ``out/parts.json`` (relative paths).

    Only what that parts.json names is claimed, so files a user keeps beside the parts
    are never touched; a missing or unreadable parts.json claims nothing.
    """
    try:
        document = json.loads((out / "parts.json").read_text(encoding="utf-8"))
        names = {part["file"] for part in document.get("parts", [])}
        names |= {f for pieces in document.get("collision", {}).values() for f in pieces}
        names |= set(document.get("visual", {}).values())
    except (OSError, ValueError, TypeError, KeyError, AttributeError):
        return set()
    names.add("assembly.stl")
    inside = out.resolve()
    # A hand-edited parts.json must not reach outside the folder.
    return {n for n in names if isinstance(n, str) and (out / n).resolve().is_relative_to(inside)}


def module_summary(module: REPYModule) -> dict[str, Any]:
    """Key dimensions, frames and hardware of a module (the ``module`` key of parts.json)."""
    layout = module.layout
    frames = {}
    for index, frame in module.connector_frames().items():
        frames[str(index)] = {
            "name": CONNECTOR_NAMES[index],
            "link": frame.link,
            "origin_mm": [round(float(v), 4) for v in frame.origin_mm],
            "normal": [float(v) for v in frame.normal],
            "up": [float(v) for v in frame.up],
        }
    return {
        "cross_section_mm": round(module.cross_section_mm, 4),
        "length_mm": round(module.length_mm, 4),
        "axis_to_end_mm": round(module.axis_to_end_mm, 4),
        "side_connector_offset_mm": round(module.side_connector_offset_mm, 4),
        "hinge_height_mm": round(module.hinge_height_mm, 4),
        "hinge_origin_mm": [float(v) for v in module.hinge_origin_mm],
        "hinge_axis": [float(v) for v in module.hinge_axis],
        "wall_mm": round(layout.wall_mm, 4),
        "connectors": frames,
        "screw_count": module.screw_count,
        "left_connector_nut_traps": len(parts.nut_trap_centres(layout)),
        "servo_mass_g": module.servo.mass_g,
        "link_mass_g": {k: round(v, 3) for k, v in module.link_masses_g().items()},
        "horns": module.horns,
    }
