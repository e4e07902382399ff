"""Does a sliced part need support? Read PrusaSlicer's G-code layer by layer.

Each layer's extrusions (the skirt left out) are drawn on a 0.25 mm grid, one
extrusion width wide. A layer region is *supported* where the layer below has
material. Two findings make a part need support material:

- a **floating island**: a connected region of a layer (larger than
  :data:`MIN_ISLAND_MM2`) with nothing at all under it; it would be laid on air;
- a long **overhang**: extrusion farther than :data:`MAX_OVERHANG_MM` from
  material of the layer below. Bridges are excepted: PrusaSlicer's
  ``;TYPE:Bridge infill``, and an ``;TYPE:Overhang perimeter`` run (printed with
  bridge flow and full fan) that starts and ends on material of the layer below and
  spans at most :data:`MAX_BRIDGE_MM` — a perimeter strung across a slot's ceiling
  between two anchors is a bridge, not a cantilever.

The G-code is the slicer's own view of the part, so the check does not depend on
how hormodular built the mesh.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy import ndimage

CELL_MM = 0.25
#: Smaller layer regions are gap-fill specks, not parts of the model.
MIN_ISLAND_MM2 = 1.0
#: PLA closes the top of a horizontal hole or a short ledge without support: each
#: perimeter leans at most half its width out, and a ceiling arc of a few mm is
#: bridged by its perimeters. Farther than this from the layer below is an overhang.
MAX_OVERHANG_MM = 5.0
#: Longest perimeter bridge (anchor to anchor) accepted without support. PLA with
#: the profile's full fan on bridges spans this cleanly; longer ones sag.
MAX_BRIDGE_MM = 15.0

# PrusaSlicer writes every move in the plane as "G1 X.. Y.. [E..] [F..]".
_TOKEN = re.compile(
    r"^(?:;Z:([\d.]+)|;TYPE:(.*)|G1 X(-?[\d.]+) Y(-?[\d.]+)(?: E(-?[\d.]+))?)", re.M
)


@dataclass(frozen=True)
class Island:
    """A region of one layer with no material under it."""

    z_mm: float
    area_mm2: float
    centre_mm: tuple[float, float]


@dataclass(frozen=True)
class SupportReport:
    """What :func:`support_report` found in one G-code file."""

    layers: int
    islands: tuple[Island, ...] = field(default_factory=tuple)
    max_overhang_mm: float = 0.0
    overhang_z_mm: float | None = None

    @property
    def needs_support(self) -> bool:
        """True when the part has a floating island or a too long overhang."""
        return bool(self.islands) or self.max_overhang_mm > MAX_OVERHANG_MM

    @property
    def reason(self) -> str | None:
        """Why the part needs support, in words (None when it does not)."""
        reasons = []
        if self.islands:
            first = self.islands[0]
            reasons.append(
                f"{len(self.islands)} floating island(s) in the slice, the first "
                f"{first.area_mm2:.1f} mm² at z = {first.z_mm:.2f} mm with nothing under it"
            )
        if self.max_overhang_mm > MAX_OVERHANG_MM:
            reasons.append(
                f"an overhang reaching {self.max_overhang_mm:.1f} mm beyond the layer below "
                f"at z = {self.overhang_z_mm:.2f} mm (more than {MAX_OVERHANG_MM:g} mm)"
            )
        return "; ".join(reasons) or None


def read_layers(text: str) -> list[tuple[float, np.ndarray, np.ndarray]]:
    """Extrusion segments per layer: ``(z, (n, 4) float x0 y0 x1 y1, (n,) int kind)``.

    ``kind`` is 0 for ordinary extrusion, 1 for bridge infill, and ``2 + k`` for the
    segments of the k-th overhang-perimeter run of the layer (consecutive moves of
    one ``;TYPE:Overhang perimeter`` block).
    """
    layers: list[tuple[float, list[tuple[float, float, float, float]], list[int]]] = []
    x = y = 0.0
    kind = ""
    run = 1
    for match in _TOKEN.finditer(text):
        z, new_kind, mx, my, extrude = match.groups()
        if z is not None:
            layers.append((float(z), [], []))
            run = 1
        elif new_kind is not None:
            kind = new_kind.strip()
            if kind == "Overhang perimeter":
                run += 1
        else:
            nx, ny = float(mx), float(my)
            if extrude is not None and layers and not kind.startswith("Skirt"):
                if float(extrude) > 0 and (nx, ny) != (x, y):
                    layers[-1][1].append((x, y, nx, ny))
                    code = {"Bridge infill": 1, "Overhang perimeter": run}.get(kind, 0)
                    layers[-1][2].append(code)
            x, y = nx, ny
    return [
        (z, np.asarray(segs, dtype=float).reshape(-1, 4), np.asarray(kinds, dtype=int))
        for z, segs, kinds in layers
        if segs
    ]


def _bridged(segs: np.ndarray, kinds: np.ndarray, below: np.ndarray, low: np.ndarray) -> np.ndarray:
    """(n,) bool: segments that bridge: bridge infill, or an overhang-perimeter run
    anchored at both ends on the layer below and at most ``MAX_BRIDGE_MM`` long."""
    bridged = kinds == 1
    for run in np.unique(kinds[kinds >= 2]):
        members = np.flatnonzero(kinds == run)
        ends = np.array([segs[members[0], :2], segs[members[-1], 2:]])
        cells = np.floor((ends - low) / CELL_MM).astype(int)
        inside = np.all((cells >= 0) & (cells < below.shape), axis=1)
        anchored = bool(inside.all()) and bool(_near(below, cells).all())
        span = float(np.hypot(*(ends[1] - ends[0])))
        if anchored and span <= MAX_BRIDGE_MM:
            bridged[members] = True
    return bridged


def _near(grid: np.ndarray, cells: np.ndarray) -> np.ndarray:
    """(n,) bool: material of ``grid`` within one cell of each of ``cells``."""
    found = np.zeros(len(cells), dtype=bool)
    for du in (-1, 0, 1):
        for dv in (-1, 0, 1):
            u = np.clip(cells[:, 0] + du, 0, grid.shape[0] - 1)
            v = np.clip(cells[:, 1] + dv, 0, grid.shape[1] - 1)
            found |= grid[u, v]
    return found


def support_report(gcode: Path | str) -> SupportReport:
    """Check one part's G-code (sliced without supports) for islands and overhangs."""
    text = Path(gcode).read_text(encoding="utf-8", errors="replace")
    layers = read_layers(text)
    if not layers:
        return SupportReport(layers=0)
    every = np.concatenate([segs for _, segs, _ in layers])
    low = np.minimum(every[:, :2], every[:, 2:]).min(axis=0) - 1.0
    high = np.maximum(every[:, :2], every[:, 2:]).max(axis=0) + 1.0
    shape = tuple(np.ceil((high - low) / CELL_MM).astype(int) + 1)
    islands: list[Island] = []
    worst, worst_z = 0.0, None
    below: np.ndarray | None = None
    for z, segs, kinds in layers:
        grid = _draw(segs, low, shape)
        if below is not None:
            labels, count = ndimage.label(grid, structure=np.ones((3, 3)))
            touching = set(np.unique(labels[grid & below]).tolist())
            for label in range(1, count + 1):
                if label in touching:
                    continue
                cells = np.argwhere(labels == label)
                area = len(cells) * CELL_MM**2
                if area >= MIN_ISLAND_MM2:
                    centre = low + cells.mean(axis=0) * CELL_MM
                    islands.append(Island(z, area, (float(centre[0]), float(centre[1]))))
            bridge = _bridged(segs, kinds, below, low)
            hanging = grid & ~below & ~_draw(segs[bridge], low, shape)
            hanging &= np.isin(labels, list(touching - {0}))
            if hanging.any():
                reach = float(ndimage.distance_transform_edt(~below)[hanging].max()) * CELL_MM
                if reach > worst:
                    worst, worst_z = reach, z
        below = grid
    return SupportReport(
        layers=len(layers), islands=tuple(islands), max_overhang_mm=worst, overhang_z_mm=worst_z
    )


def _draw(segs: np.ndarray, low: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """Cells covered by the segments, grown by one cell (about half a 0.45 mm line)."""
    grid = np.zeros(shape, dtype=bool)
    if len(segs) == 0:
        return grid
    length = np.hypot(segs[:, 2] - segs[:, 0], segs[:, 3] - segs[:, 1])
    steps = np.maximum(2, np.ceil(length / (CELL_MM / 2)).astype(int) + 1)
    owner = np.repeat(np.arange(len(segs)), steps)
    offsets = np.arange(len(owner)) - np.repeat(np.cumsum(steps) - steps, steps)
    t = offsets / np.repeat(steps - 1, steps)
    start, end = segs[owner, :2], segs[owner, 2:]
    points = start + (end - start) * t[:, None]
    cells = np.floor((points - low) / CELL_MM).astype(int)
    grid[cells[:, 0], cells[:, 1]] = True
    grown = grid.copy()
    grown[1:] |= grid[:-1]
    grown[:-1] |= grid[1:]
    grown[:, 1:] |= grid[:, :-1]
    grown[:, :-1] |= grid[:, 1:]
    return grown
