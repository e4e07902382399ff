"""Build plates: lay printed parts out on the bed, write each plate as 3MF, draw it.

Parts keep the print orientation the CAD chose (base down, :func:`print_pose`); on
the bed they may turn by 90° about z. Packing is first-fit decreasing on shelves
(rows): parts sorted by depth, each put in the first row with room, else a new row,
else a new plate. Parts are ``spacing`` apart and ``margin`` from the bed's edges
(room for the skirt).
"""

from __future__ import annotations

import io
import re
import uuid
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh

from hormodular.cad.errors import PrintProfileError
from hormodular.fileio import write_bytes_atomic

_UUID = re.compile(rb'p:UUID="[0-9a-f-]{36}"')
_OBJECT = re.compile(rb'<object id="(\d+)" name="([^"]+)"')
_NAMESPACE = uuid.UUID("6f1b8a70-6d6f-4f6c-9a0e-686f726d6f64")
#: The colours of docs/cad.md's pictures: lower half grey, upper halves orange (and more).
LOWER_COLOUR = "#6a6a6a"
UPPER_COLOURS = ("#f07818", "#2f5fa8", "#3a9a5b", "#b03a7a")


@dataclass(frozen=True)
class Placement:
    """One copy of a part on a plate: its lower-left corner (mm) and a 90° turn."""

    part: str
    copy: int
    x_mm: float
    y_mm: float
    turned: bool


@dataclass(frozen=True)
class Plate:
    """The placements of one build plate."""

    index: int
    placements: tuple[Placement, ...]

    @property
    def part_names(self) -> list[str]:
        """One name per placed copy, in placement order."""
        return [p.part for p in self.placements]


def pack(
    footprints: dict[str, tuple[float, float]],
    counts: dict[str, int],
    *,
    bed_mm: tuple[float, float],
    spacing_mm: float,
    margin_mm: float = 0.0,
    source: str | None = None,
) -> list[Plate]:
    """Lay ``counts[name]`` copies of each part (``footprints[name]`` = x, y size in mm)
    on as few plates as first-fit-decreasing shelves manage.

    Raises:
        PrintProfileError: a part does not fit the bed in either turn (names the part,
            its size and the bed).
    """
    usable = (bed_mm[0] - 2 * margin_mm, bed_mm[1] - 2 * margin_mm)
    sizes: dict[str, tuple[float, float, bool]] = {}
    for name, (sx, sy) in footprints.items():
        options = [(sx, sy, False), (sy, sx, True)]
        fitting = [o for o in options if o[0] <= usable[0] + 1e-9 and o[1] <= usable[1] + 1e-9]
        if not fitting:
            raise PrintProfileError(
                f"part {name} ({sx:.1f} x {sy:.1f} mm on the bed) does not fit the "
                f"{bed_mm[0]:g} x {bed_mm[1]:g} mm bed"
                + (f" ({usable[0]:g} x {usable[1]:g} mm inside the skirt)" if margin_mm else ""),
                source=source,
                field="bed_shape",
            )
        # Shallow rows pack tighter: prefer the turn with the smaller depth.
        sizes[name] = min(fitting, key=lambda o: (o[1], o[2]))
    order = sorted(
        (name for name in counts for _ in range(counts[name])),
        key=lambda n: (-sizes[n][1], -sizes[n][0], n),
    )
    plates: list[list[list]] = []  # plate -> rows [y, depth, x_next, placements]
    copies: dict[str, int] = {}
    for name in order:
        width, depth, turned = sizes[name]
        copies[name] = copies.get(name, 0) + 1
        placed = False
        for rows in plates:
            for row in rows:
                if row[2] + width <= usable[0] + 1e-9 and depth <= row[1] + 1e-9:
                    row[3].append(Placement(name, copies[name], row[2], row[0], turned))
                    row[2] += width + spacing_mm
                    placed = True
                    break
            if not placed:
                top = rows[-1][0] + rows[-1][1] + spacing_mm
                if top + depth <= usable[1] + 1e-9:
                    rows.append(
                        [
                            top,
                            depth,
                            width + spacing_mm,
                            [Placement(name, copies[name], 0.0, top, turned)],
                        ]
                    )
                    placed = True
            if placed:
                break
        if not placed:
            plates.append(
                [
                    [
                        0.0,
                        depth,
                        width + spacing_mm,
                        [Placement(name, copies[name], 0.0, 0.0, turned)],
                    ]
                ]
            )
    result = []
    for index, rows in enumerate(plates, start=1):
        placements = [p for row in rows for p in row[3]]
        # Centre the occupied area on the bed.
        high_x = max(p.x_mm + sizes[p.part][0] for p in placements)
        high_y = max(p.y_mm + sizes[p.part][1] for p in placements)
        shift = ((bed_mm[0] - high_x) / 2, (bed_mm[1] - high_y) / 2)
        result.append(
            Plate(
                index,
                tuple(
                    Placement(p.part, p.copy, p.x_mm + shift[0], p.y_mm + shift[1], p.turned)
                    for p in placements
                ),
            )
        )
    return result


def placed_mesh(mesh: trimesh.Trimesh, placement: Placement) -> trimesh.Trimesh:
    """``mesh`` (print pose, any xy) moved to its placement on the bed."""
    moved = mesh.copy()
    if placement.turned:
        moved.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 0, 1]))
    low = moved.bounds[0]
    moved.apply_translation([placement.x_mm - low[0], placement.y_mm - low[1], -low[2]])
    return moved


def plate_3mf(
    meshes: dict[str, trimesh.Trimesh], plate: Plate, *, supports: frozenset[str] = frozenset()
) -> bytes:
    """The plate as a 3MF file: one object per placed copy, named ``<part>-<copy>``.

    trimesh writes the 3MF core model; its random UUIDs are replaced by name-based
    ones so the same plate always gives the same bytes. PrusaSlicer's per-object
    settings file (``Metadata/Slic3r_PE_model.config``) turns support material on for
    the copies of the parts in ``supports`` only.
    """
    scene = trimesh.Scene()
    faces: dict[str, int] = {}
    for placement in plate.placements:
        name = f"{placement.part}-{placement.copy}"
        mesh = placed_mesh(meshes[placement.part], placement)
        faces[name] = len(mesh.faces)
        scene.add_geometry(mesh, geom_name=name, node_name=name)
    data = trimesh.exchange.threemf.export_3MF(scene)
    counter = iter(range(1_000_000))
    out = io.BytesIO()
    with (
        zipfile.ZipFile(io.BytesIO(data)) as source,
        zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as target,
    ):
        ids: dict[str, str] = {}
        for info in source.infolist():
            body = source.read(info.filename)
            if info.filename.endswith(".model"):
                body = _UUID.sub(
                    lambda _m: f'p:UUID="{uuid.uuid5(_NAMESPACE, str(next(counter)))}"'.encode(),
                    body,
                )
                ids |= {n.decode(): i.decode() for i, n in _OBJECT.findall(body)}
            _write_entry(target, info.filename, body)
        config = _prusa_config(ids, faces, plate, supports)
        _write_entry(target, "Metadata/Slic3r_PE_model.config", config.encode())
    return out.getvalue()


def _write_entry(archive: zipfile.ZipFile, name: str, body: bytes) -> None:
    entry = zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0))
    entry.compress_type = zipfile.ZIP_DEFLATED
    archive.writestr(entry, body)


def _prusa_config(
    ids: dict[str, str], faces: dict[str, int], plate: Plate, supports: frozenset[str]
) -> str:
    """PrusaSlicer's per-object metadata: name, one volume, support material on/off."""
    lines = ['<?xml version="1.0" encoding="UTF-8"?>', "<config>"]
    for placement in plate.placements:
        name = f"{placement.part}-{placement.copy}"
        lines += [
            f' <object id="{ids[name]}" instances_count="1">',
            f'  <metadata type="object" key="name" value="{name}"/>',
            '  <metadata type="object" key="support_material" '
            f'value="{1 if placement.part in supports else 0}"/>',
            f'  <volume firstid="0" lastid="{faces[name] - 1}">',
            f'   <metadata type="volume" key="name" value="{name}"/>',
            "  </volume>",
            " </object>",
        ]
    return "\n".join([*lines, "</config>", ""])


def render_plate(
    meshes: dict[str, trimesh.Trimesh],
    plate: Plate,
    bed_mm: tuple[float, float],
    path: Path,
    *,
    title: str,
    size_px: int = 520,
) -> Path:
    """A PNG of the plate seen from above: the bed, each part shaded by its faces'
    slope (lit from the front-left) and labelled ``<part>-<copy>``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.colors as mcolors
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection

    uppers = sorted({p.part for p in plate.placements} - {"lower"})
    colour = {name: UPPER_COLOURS[i % len(UPPER_COLOURS)] for i, name in enumerate(uppers)}
    colour["lower"] = LOWER_COLOUR
    light = np.array([-0.4, -0.5, 0.77])
    light /= np.linalg.norm(light)
    dpi = 100
    figure = plt.figure(figsize=(size_px / dpi, size_px / dpi), dpi=dpi)
    axes = figure.add_axes((0.02, 0.02, 0.96, 0.9))
    axes.add_patch(plt.Rectangle((0, 0), *bed_mm, facecolor="#e4e4e4", edgecolor="#888888"))
    for placement in plate.placements:
        mesh = placed_mesh(meshes[placement.part], placement)
        up = mesh.face_normals[:, 2] > 1e-6
        triangles = mesh.triangles[up]
        order = np.argsort(triangles[:, :, 2].mean(axis=1))  # higher faces drawn last
        shade = 0.45 + 0.55 * np.clip(mesh.face_normals[up][order] @ light, 0.0, 1.0)
        base = np.array(mcolors.to_rgb(colour[placement.part]))
        colours = np.clip(base[None, :] * shade[:, None], 0.0, 1.0)
        axes.add_collection(
            PolyCollection(
                triangles[order][:, :, :2], facecolors=colours, edgecolors=colours, linewidths=0.2
            )
        )
        centre = mesh.bounds.mean(axis=0)
        axes.text(
            centre[0],
            mesh.bounds[0][1] - 1.0,
            f"{placement.part}-{placement.copy}",
            ha="center",
            va="top",
            fontsize=6,
        )
    axes.set_xlim(-2, bed_mm[0] + 2)
    axes.set_ylim(-6, bed_mm[1] + 2)
    axes.set_aspect("equal")
    axes.set_axis_off()
    figure.suptitle(title, fontsize=9)
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=dpi, metadata={"Software": None})
    plt.close(figure)
    return write_bytes_atomic(path, buffer.getvalue())
