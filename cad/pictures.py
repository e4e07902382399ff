"""The pictures ``hormodular cad render`` writes: every part, the assembly, the dimensions."""

from __future__ import annotations

from pathlib import Path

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


def exploded_meshes(module: REPYModule) -> list[tuple[object, str]]:
    """Meshes of an exploded view: halves, servo, horn and every fastener, pulled apart.

    The servo is lifted out of its cavity (+Z), the upper half with its horn drawn
    off along +Y; each screw is drawn back out of its hole along its axis and each nut
    pushed off its end, both moved with the link they belong to.
    """
    import numpy as np

    from hormodular.cad.fasteners import fastener_prisms, prism_solid
    from hormodular.cad.geometry import to_trimesh, union

    side, length = module.cross_section_mm, module.length_mm
    shift = {"lower": np.zeros(3), "upper": np.array([0.0, 0.75 * length, 0.0])}
    servo = module.servo_placeholder()
    servo.apply_translation([0.0, 0.0, 1.1 * side])
    upper, horn = module.upper_mesh(), module.horn_mesh()
    upper.apply_translation(shift["upper"])
    horn.apply_translation(shift["upper"] + np.array([2.5 * side / 5, 0.0, 0.0]))
    meshes = [
        (module.lower_mesh(), LOWER_COLOUR),
        (servo, SERVO_COLOUR),
        (upper, UPPER_COLOUR),
        (horn, HORN_COLOUR),
    ]
    for fastener in module.fasteners():
        axis = np.asarray(fastener.axis)
        base = shift[fastener.link]
        if fastener.role == "servo tab":
            base = base + np.array([0.0, 0.0, 1.1 * side])  # with the servo it holds
        pieces = fastener_prisms(fastener)
        nut = pieces.pop() if fastener.nut is not None else None
        screw = to_trimesh(union([prism_solid(p, 16) for p in pieces]))
        screw.apply_translation(base - axis * SCREW_PULL_MM)
        meshes.append((screw, SCREW_COLOUR))
        if nut is not None:
            nut_mesh = to_trimesh(prism_solid(nut, 16))
            nut_mesh.apply_translation(base + axis * NUT_PULL_MM)
            meshes.append((nut_mesh, NUT_COLOUR))
    return meshes
