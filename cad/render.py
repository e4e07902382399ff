"""Headless pictures of the parts (matplotlib, Agg backend) and the dimension figure.

matplotlib draws shaded triangles without OpenGL, so renders work on CI machines.
Faces are shaded by a fixed light direction (Lambert), drawn back to front.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import trimesh

from hormodular.fileio import write_bytes_atomic

_LIGHT = np.array([0.4, -0.5, 0.77])


def render_meshes(
    meshes: list[tuple[trimesh.Trimesh, str]],
    path: Path,
    *,
    title: str = "",
    elevation_deg: float = 24.0,
    azimuth_deg: float = -58.0,
    size_px: int = 420,
    max_edge_mm: float = 4.0,
    limits_mm: tuple[np.ndarray, np.ndarray] | None = None,
) -> Path:
    """Render coloured meshes to a PNG at ``path`` (written atomically).

    Args:
        meshes: ``(mesh, colour)`` pairs, colour a matplotlib colour string.
        path: output PNG file.
        title: caption drawn at the top.
        elevation_deg, azimuth_deg: camera direction (matplotlib convention).
        size_px: image width and height in pixels.
        max_edge_mm: triangles are split to this edge length before drawing.
        limits_mm: ``(low, high)`` corners of the box to frame (default: the meshes'
            bounds), so pictures of a growing assembly share one camera.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.colors as mcolors
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    dpi = 100
    figure = plt.figure(figsize=(size_px / dpi, size_px / dpi), dpi=dpi)
    axes = figure.add_subplot(projection="3d")
    light = _LIGHT / np.linalg.norm(_LIGHT)
    lows, highs = [], []
    for mesh, colour in meshes:
        # Small triangles sort better in matplotlib's painter's algorithm.
        vertices, faces = trimesh.remesh.subdivide_to_size(
            mesh.vertices, mesh.faces, max_edge=max_edge_mm, max_iter=12
        )
        mesh = trimesh.Trimesh(vertices=vertices, faces=faces, process=False)
        triangles = mesh.vertices[mesh.faces]
        shade = 0.35 + 0.65 * np.clip(mesh.face_normals @ light, 0.0, 1.0)
        base = np.array(mcolors.to_rgb(colour))
        colours = np.clip(base[None, :] * shade[:, None], 0.0, 1.0)
        # Edges in the face colour hide the hairline seams between triangles.
        collection = Poly3DCollection(
            triangles, facecolors=colours, edgecolors=colours, linewidths=0.3, antialiased=False
        )
        axes.add_collection3d(collection)
        lows.append(mesh.bounds[0])
        highs.append(mesh.bounds[1])
    low, high = np.min(lows, axis=0), np.max(highs, axis=0)
    if limits_mm is not None:
        low, high = np.asarray(limits_mm[0], float), np.asarray(limits_mm[1], float)
    centre, span = (low + high) / 2, float(np.max(high - low)) / 2
    axes.set_xlim(centre[0] - span, centre[0] + span)
    axes.set_ylim(centre[1] - span, centre[1] + span)
    axes.set_zlim(centre[2] - span, centre[2] + span)
    axes.set_box_aspect((1, 1, 1))
    axes.view_init(elev=elevation_deg, azim=azimuth_deg)
    axes.set_axis_off()
    if title:
        axes.set_title(title, fontsize=9)
    figure.subplots_adjust(left=0, right=1, bottom=0, top=0.95)
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=dpi, metadata={"Software": None})
    plt.close(figure)
    return write_bytes_atomic(path, buffer.getvalue())
