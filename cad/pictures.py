"""The pictures ``hormodular cad render`` writes: every part, the assembly, the dimensions."""

from __future__ import annotations

from pathlib import Path

import trimesh

from hormodular.cad.module import REPYModule
from hormodular.cad.render import render_meshes

LOWER_COLOUR = "#6a6a6a"
UPPER_COLOUR = "#f07818"
SERVO_COLOUR = "#2f5fa8"
HORN_COLOUR = "#e8e8e8"
SCREW_COLOUR = "#30303a"
NUT_COLOUR = "#9a9aa6"
#: Exploded view: how far (mm) screws are drawn back out of their holes, nuts off them.
SCREW_PULL_MM = 22.0
NUT_PULL_MM = 10.0


def render_module(
    module: REPYModule, out: Path, *, prefix: str = "cad-", size_px: int = 360
) -> list[Path]:
    """Write PNGs of the lower half, each upper half, the assembled module and the
    dimension figure into ``out``; return the files in that order."""
    name = module.servo.name
    files = [
        render_meshes(
            [(module.lower_mesh(), LOWER_COLOUR)],
            out / f"{prefix}{name}-lower.png",
            title=f"{name}: lower half",
            size_px=size_px,
            azimuth_deg=-130.0,
        ),
    ]
    for horn in module.horns:
        files.append(
            render_meshes(
                [(module.upper_mesh(horn), UPPER_COLOUR)],
                out / f"{prefix}{name}-upper-{horn}.png",
                title=f"{name}: upper half, {horn} horn",
                size_px=size_px,
                azimuth_deg=-20.0,
            )
        )
    files.append(
        render_meshes(
            [
                (module.lower_mesh(), LOWER_COLOUR),
                (module.upper_mesh(), UPPER_COLOUR),
                (module.servo_placeholder(), SERVO_COLOUR),
                (module.horn_mesh(), HORN_COLOUR),
            ],
            out / f"{prefix}{name}-assembly.png",
            title=f"{name}: assembled module",
            size_px=size_px,
        )
    )
    files.append(
        render_meshes(
            exploded_meshes(module),
            out / f"{prefix}{name}-exploded.png",
            title=f"{name}: exploded, with every fastener",
            size_px=size_px + 120,
            azimuth_deg=-55.0,
        )
    )
    from hormodular.cad.drawing import dimension_figure

    files.append(dimension_figure(module, out / f"{prefix}{name}-dimensions.png"))
    return files


def exploded_meshes(module: REPYModule) -> list[tuple[trimesh.Trimesh, str]]:
    """Meshes of an exploded view drawn from the assembly sequence, every fastener in it.

    Each part of :func:`hormodular.cad.assembly.assembly_sequence` is drawn back along
    its insertion path by its travel, carried with the part it goes into (the tab
    screws with the servo, the horn and the pivot screw with the upper half); the
    connector screws are drawn out of their holes along their axes with their link,
    their nuts pushed off the ends.
    """
    import numpy as np

    from hormodular.cad.assembly import assembly_sequence
    from hormodular.cad.fasteners import fastener_prisms, prism_solid
    from hormodular.cad.geometry import to_trimesh, union

    fasteners = {f.name: f for f in module.fasteners()}
    horn = module.servo.horns[0].name
    meshes: list[tuple[trimesh.Trimesh, str]] = [(module.lower_mesh(), LOWER_COLOUR)]
    offsets: dict[str, np.ndarray] = {"lower": np.zeros(3)}
    for step in assembly_sequence(module, horn):
        for move in step.moves:
            carrier = "lower"
            if move.part == f"horn-{horn}" or move.part == "pivot":
                carrier = f"upper-{horn}"
            elif move.kind == "screw":
                carrier = "servo"
            offset = offsets[carrier] - np.asarray(move.direction) * move.travel_mm
            offsets[move.part] = offset
            if move.kind == "part":
                mesh, colour = _part_mesh(module, move.part, horn)
            else:
                fastener = fasteners[move.fastener or ""]
                pieces = fastener_prisms(fastener)
                nut = pieces.pop() if fastener.nut is not None else None
                if move.kind == "nut":
                    assert nut is not None
                    mesh, colour = to_trimesh(prism_solid(nut, 16)), NUT_COLOUR
                else:
                    mesh, colour = (
                        to_trimesh(union([prism_solid(p, 16) for p in pieces])),
                        SCREW_COLOUR,
                    )
            mesh.apply_translation(offset)
            meshes.append((mesh, colour))
    link_offset = {"lower": offsets["lower"], "upper": offsets[f"upper-{horn}"]}
    for fastener in fasteners.values():
        if fastener.connector is None:
            continue
        axis = np.asarray(fastener.axis)
        pieces = fastener_prisms(fastener)
        nut = pieces.pop() if fastener.nut is not None else None
        screw = to_trimesh(union([prism_solid(p, 16) for p in pieces]))
        screw.apply_translation(link_offset[fastener.link] - axis * SCREW_PULL_MM)
        meshes.append((screw, SCREW_COLOUR))
        if nut is not None:
            nut_mesh = to_trimesh(prism_solid(nut, 16))
            nut_mesh.apply_translation(link_offset[fastener.link] + axis * NUT_PULL_MM)
            meshes.append((nut_mesh, NUT_COLOUR))
    return meshes


def _part_mesh(module: REPYModule, part: str, horn: str) -> tuple[trimesh.Trimesh, str]:
    """The mesh and colour of a non-fastener part of the assembly sequence."""
    if part == "servo":
        return module.servo_placeholder(), SERVO_COLOUR
    if part == f"horn-{horn}":
        return module.horn_mesh(horn), HORN_COLOUR
    return module.upper_mesh(horn), UPPER_COLOUR
