"""The guide's pictures, drawn from the CAD meshes with the project's part renderer.

:func:`hormodular.cad.render.render_meshes` (matplotlib, no OpenGL) draws the exploded
module (:func:`hormodular.cad.pictures.exploded_meshes`) and, for every connection, the
robot as far as it is built: the modules placed before in pale colours, the new module
in the module colours (dark lower half, orange upper half). All robot pictures share one
camera and one frame, the finished robot's, so the robot grows in place from step to step.
"""

from __future__ import annotations

import io
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np

from hormodular.cad.pictures import LOWER_COLOUR, UPPER_COLOUR, exploded_meshes
from hormodular.cad.render import render_meshes
from hormodular.fileio import write_bytes_atomic

#: Colours of the modules placed in earlier steps.
PLACED_LOWER = "#b4b4b4"
PLACED_UPPER = "#e3d3bf"
#: Robot pictures: pixels, camera, triangle size.
ROBOT_PX = 1000
ROBOT_ELEVATION_DEG = 28.0
ROBOT_AZIMUTH_DEG = -58.0
ROBOT_EDGE_MM = 8.0
#: White margin kept around the robot when the pictures are cropped.
MARGIN_PX = 12


def placed_module_meshes(assembly: object, module: object) -> dict[int, tuple[object, object]]:
    """``{index: (lower, upper)}`` meshes of every module in world coordinates (mm).

    ``assembly`` is a :class:`hormodular.sim.assembly.Assembly` (poses in metres),
    ``module`` the :class:`hormodular.cad.REPYModule` all modules are built from.
    """
    lower, upper = module.lower_mesh(), module.upper_mesh()  # type: ignore[attr-defined]  # a REPYModule
    placed = {}
    for pose in assembly.modules:  # type: ignore[attr-defined]  # an Assembly
        transform = np.eye(4)
        transform[:3, :3] = pose.rotation
        transform[:3, 3] = np.asarray(pose.position_m) * 1000.0
        halves = []
        for mesh in (lower, upper):
            copy = mesh.copy()
            copy.apply_transform(transform)
            halves.append(copy)
        placed[int(pose.index)] = (halves[0], halves[1])
    return placed


def robot_limits(placed: dict[int, tuple[object, object]]) -> tuple[np.ndarray, np.ndarray]:
    """The box around every module: the frame all robot pictures share."""
    corners = np.array([mesh.bounds for pair in placed.values() for mesh in pair])  # type: ignore[attr-defined]  # trimesh
    return corners[:, 0].min(axis=0), corners[:, 1].max(axis=0)


def render_robot_so_far(
    placed: dict[int, tuple[object, object]],
    before: Iterable[int],
    new: Iterable[int],
    path: Path,
    *,
    limits: tuple[np.ndarray, np.ndarray],
) -> Path:
    """Draw the modules ``before`` (pale) and ``new`` (module colours) into ``path``."""
    meshes = []
    for index in before:
        lower, upper = placed[index]
        meshes += [(lower, PLACED_LOWER), (upper, PLACED_UPPER)]
    for index in new:
        lower, upper = placed[index]
        meshes += [(lower, LOWER_COLOUR), (upper, UPPER_COLOUR)]
    return render_meshes(
        meshes,  # type: ignore[arg-type]  # (trimesh, colour) pairs
        path,
        elevation_deg=ROBOT_ELEVATION_DEG,
        azimuth_deg=ROBOT_AZIMUTH_DEG,
        size_px=ROBOT_PX,
        max_edge_mm=ROBOT_EDGE_MM,
        limits_mm=limits,
    )


def render_exploded(module: object, path: Path) -> Path:
    """The exploded module with every fastener (the picture of docs/cad.md)."""
    return render_meshes(
        exploded_meshes(module),  # type: ignore[arg-type]  # a REPYModule
        path,
        size_px=800,
        azimuth_deg=-55.0,
    )


def content_box(path: Path, *, margin_px: int = MARGIN_PX) -> tuple[int, int, int, int]:
    """``(left, top, right, bottom)`` of the picture's non-white pixels plus a margin."""
    from PIL import Image

    with Image.open(path) as image:
        pixels = np.asarray(image.convert("RGB"))
    ys, xs = np.nonzero((pixels < 250).any(axis=2))
    height, width = pixels.shape[:2]
    if not len(xs):
        return (0, 0, width, height)
    return (
        max(int(xs.min()) - margin_px, 0),
        max(int(ys.min()) - margin_px, 0),
        min(int(xs.max()) + 1 + margin_px, width),
        min(int(ys.max()) + 1 + margin_px, height),
    )


def crop_all(paths: Sequence[Path], box: tuple[int, int, int, int]) -> None:
    """Crop every picture to the same ``box`` (rewritten atomically)."""
    from PIL import Image

    for path in paths:
        with Image.open(path) as image:
            cropped = image.convert("RGB").crop(box)
        out = io.BytesIO()
        cropped.save(out, format="PNG", optimize=True)
        write_bytes_atomic(path, out.getvalue())
