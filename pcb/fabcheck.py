"""Check the fab package as a board house reads it: gerbonara, not KiCad, opens every file.

:func:`check_fab_package` opens ``hormodular-fab.zip`` with gerbonara (Gerber, Excellon and
IPC-D-356 readers), reads ``pos.csv`` as a CSV and compares the files with each other and
with two independent references: the board of the CAD description
(:func:`hormodular.cad.load_pcb`) and the schematic's netlist (``kicad-cli sch export
netlist``, :func:`schematic_netlist`). It shares no code with the writer
(:mod:`hormodular.pcb.fab`, KiKit); findings are plain sentences in :class:`FabReport`.

What it checks (tolerance 0.05 mm unless said):

- the zip holds both copper, mask, silk and paste layers, Edge.Cuts, both Excellon files,
  the job file and the IPC-D-356 netlist; the job file lists only files in the zip and
  states the outline's size;
- Edge.Cuts closes into the CAD board: size, corner radius (by area), centre at the origin
  (the documented frame), and the CAD mounting holes among the non-plated drills;
- every drill hit and every copper object lies inside the outline;
- every plated drill hit meets the centre of a pad or via flash on both outer copper
  layers, and that flash surrounds the hole (annular ring);
- every IPC-D-356 test point meets a flash on each side it names, through-hole points
  meet a drill of their diameter;
- the IPC-D-356 netlist has the schematic's pads (reference, pin) and nets;
- every ``pos.csv`` row names a schematic part, and its centre lies within the hull of
  that part's pads on the side it states.
"""

from __future__ import annotations

import csv
import json
import math
import subprocess
import tempfile
import warnings
import xml.etree.ElementTree as ET
import zipfile
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from gerbonara import LayerStack
from gerbonara.ipc356 import Netlist
from gerbonara.layers import identify_file
from gerbonara.utils import MM
from shapely.geometry import LineString, Point, Polygon
from shapely.geometry.base import BaseGeometry
from shapely.ops import polygonize, unary_union

from hormodular.cad import Pcb
from hormodular.pcb.errors import PcbError
from hormodular.pcb.fabgeometry import arc_points, dark_shapes, object_shape, primitive_shape
from hormodular.pcb.kicad import run_kicad

#: Largest distance (mm) at which two files' points count as the same point.
TOLERANCE_MM = 0.05
#: Columns ``pos.csv`` must have; a tuple lists the names accepted for one column.
POS_COLUMNS: tuple[tuple[str, ...], ...] = (
    ("Designator",), ("Val", "Comment"), ("Package", "Footprint"),
    ("Mid X",), ("Mid Y",), ("Rotation",), ("Layer",),
)  # fmt: skip
#: IPC-D-356 net names are at most 14 characters (columns 4-17 of a test record).
IPC_NET_NAME_CHARS = 14
#: The layers a board house needs, as gerbonara names them.
REQUIRED_LAYERS = tuple(
    (side, use) for side in ("top", "bottom") for use in ("copper", "mask", "silk", "paste")
)
MAX_LISTED = 8
#: Copper may cross the outline by this much (arc polylines, Gerber resolution), mm.
INSIDE_TOLERANCE_MM = 0.005
#: Copper-to-edge distance board houses ask for at a routed edge (JLCPCB, PCBWay: 0.2-0.3).
MIN_EDGE_CLEARANCE_MM = 0.2


@dataclass(frozen=True)
class BoardSpec:
    """The board the fab files must describe (mm, holes relative to the board centre)."""

    width_mm: float
    height_mm: float
    corner_radius_mm: float
    holes: tuple[tuple[float, float, float], ...]  # (x, y, diameter)

    @classmethod
    def from_pcb(cls, pcb: Pcb) -> BoardSpec:
        """The square board of the CAD description."""
        return cls(pcb.side_mm, pcb.side_mm, pcb.corner_radius_mm, tuple(pcb.holes))


@dataclass(frozen=True)
class SchematicNetlist:
    """Nets of a schematic: net name -> its pins as ``(reference, pin)``."""

    nets: dict[str, frozenset[tuple[str, str]]]
    references: frozenset[str]

    @property
    def pins(self) -> frozenset[tuple[str, str]]:
        """Every connected or flagged pin of every part."""
        return frozenset(pin for pins in self.nets.values() for pin in pins)


def schematic_netlist(schematic: Path) -> SchematicNetlist:
    """The netlist of ``schematic`` by ``kicad-cli sch export netlist`` (KiCad XML).

    Raises:
        PcbError: kicad-cli failed or wrote no readable netlist.
    """
    with tempfile.TemporaryDirectory(prefix="hormodular-netlist-") as folder:
        out = Path(folder) / "netlist.xml"
        result = run_kicad(
            ["sch", "export", "netlist", "--format", "kicadxml", "-o", str(out), str(schematic)]
        )
        try:
            root = ET.parse(out).getroot()
        except (OSError, ET.ParseError) as error:
            raise PcbError(
                f"no netlist from kicad-cli: {result.stderr.strip() or error}",
                source=str(schematic),
            ) from error
    nets = {
        net.get("name", ""): frozenset((n.get("ref", ""), n.get("pin", "")) for n in net)
        for net in root.iter("net")
    }
    references = frozenset(comp.get("ref", "") for comp in root.iter("comp"))
    return SchematicNetlist(nets, references)


@dataclass(frozen=True)
class Hole:
    """One drill hit (mm): centre, diameter, and its shape (a slot is a stroked line)."""

    x: float
    y: float
    diameter: float
    shape: BaseGeometry


@dataclass(frozen=True)
class Pad:
    """One flash on a copper layer (mm)."""

    x: float
    y: float
    shape: BaseGeometry


@dataclass
class FabReport:
    """What :func:`check_fab_package` found: ``problems`` (empty when fine) and counts."""

    problems: list[str] = field(default_factory=list)
    counts: dict[str, int] = field(default_factory=dict)
    #: Findings a board house would query but that do not make the files wrong.
    warnings: list[str] = field(default_factory=list)
    #: Smallest distance from any copper to the board edge (mm).
    edge_clearance_mm: float = math.inf

    @property
    def ok(self) -> bool:
        """True when no check failed."""
        return not self.problems

    def summary(self) -> str:
        """One line: the verdict and what was read."""
        read = ", ".join(f"{v} {k}" for k, v in self.counts.items())
        verdict = "ok" if self.ok else f"{len(self.problems)} problem(s)"
        return f"fab check (gerbonara): {verdict}; {read}"

    def _many(self, what: str, items: list[str]) -> None:
        if items:
            shown = "; ".join(items[:MAX_LISTED])
            more = f"; ... and {len(items) - MAX_LISTED} more" if len(items) > MAX_LISTED else ""
            self.problems.append(f"{len(items)} {what}: {shown}{more}")


def _fmt(x: float, y: float) -> str:
    return f"({x:.3f}, {y:.3f})"


def _holes(excellon: Any) -> list[Hole]:  # gerbonara objects are untyped
    holes = []
    for obj in excellon.objects:
        shape = object_shape(obj)
        prims = list(obj.to_primitives(MM))
        prim = prims[0]
        if hasattr(prim, "r"):
            holes.append(Hole(prim.x, prim.y, 2 * prim.r, shape))
        else:  # a slot: a line with round ends
            mid = ((prim.x1 + prim.x2) / 2, (prim.y1 + prim.y2) / 2)
            holes.append(Hole(mid[0], mid[1], prim.width, shape))
    return holes


def _pads(layer: Any) -> list[Pad]:
    pads = []
    for obj in layer.objects:
        if type(obj).__name__ == "Flash" and obj.polarity_dark:
            flash = obj.converted(MM)
            pads.append(Pad(flash.x, flash.y, object_shape(obj)))
    return pads


def _nearest(pads: list[Pad], x: float, y: float) -> tuple[Pad | None, float]:
    if not pads:
        return None, math.inf
    centres = np.array([(p.x, p.y) for p in pads])
    distances = np.hypot(centres[:, 0] - x, centres[:, 1] - y)
    best = int(np.argmin(distances))
    return pads[best], float(distances[best])


def _outline_polygon(layer: Any) -> Polygon | None:
    strokes = []
    for obj in layer.objects:
        for prim in obj.to_primitives(MM):
            if hasattr(prim, "cx"):
                strokes.append(
                    LineString(arc_points(prim.x1, prim.y1, prim.x2, prim.y2,
                                          prim.cx, prim.cy, prim.clockwise))
                )  # fmt: skip
            elif hasattr(prim, "x1"):
                strokes.append(LineString([(prim.x1, prim.y1), (prim.x2, prim.y2)]))
            else:  # a flashed or filled shape on the profile layer: take its boundary
                filled = primitive_shape(prim)
                assert isinstance(filled, Polygon)  # one flash or region: one polygon
                strokes.append(filled.exterior)
    # Snap the stroke ends to a 1 um grid so touching ends join.
    snapped = [LineString(np.round(np.asarray(s.coords), 3)) for s in strokes]
    faces = sorted(polygonize(unary_union(snapped)), key=lambda p: p.area, reverse=True)
    if not faces:
        return None
    board = faces[0]
    cutouts = [f for f in faces[1:] if board.contains(f.representative_point())]
    return Polygon(board.exterior, [c.exterior for c in cutouts if board.contains(c)])


def _check_outline(report: FabReport, board: Polygon, spec: BoardSpec, npth: list[Hole]) -> None:
    tol = TOLERANCE_MM
    min_x, min_y, max_x, max_y = board.bounds
    width, height = max_x - min_x, max_y - min_y
    cx, cy = (min_x + max_x) / 2, (min_y + max_y) / 2
    if abs(width - spec.width_mm) > tol or abs(height - spec.height_mm) > tol:
        report.problems.append(
            f"Edge.Cuts outline is {width:.3f} x {height:.3f} mm, the board is "
            f"{spec.width_mm} x {spec.height_mm} mm"
        )
    if math.hypot(cx, cy) > tol:
        report.problems.append(
            f"Edge.Cuts outline is centred at {_fmt(cx, cy)}, not at the origin (the board "
            "centre is the origin of every fab file)"
        )
    outer = Polygon(board.exterior)
    expected_area = spec.width_mm * spec.height_mm - (4 - math.pi) * spec.corner_radius_mm**2
    if abs(outer.area - expected_area) > tol * outer.length:
        report.problems.append(
            f"Edge.Cuts encloses {outer.area:.1f} mm^2; a {spec.width_mm} x {spec.height_mm} mm "
            f"board with {spec.corner_radius_mm} mm corners has {expected_area:.1f} mm^2"
        )
    found = [(h.x - cx, h.y - cy, h.diameter) for h in npth]
    for interior in board.interiors:  # holes drawn on Edge.Cuts
        ring = Polygon(interior)
        centre = ring.centroid
        found.append((centre.x - cx, centre.y - cy, 2 * math.sqrt(ring.area / math.pi)))
    missing = [
        f"Ø{d} at {_fmt(x, y)}"
        for x, y, d in spec.holes
        if not any(math.hypot(fx - x, fy - y) <= tol and abs(fd - d) <= tol for fx, fy, fd in found)
    ]
    report._many("mounting hole(s) of the board missing from the non-plated drills", missing)


def _check_inside(
    report: FabReport, board: Polygon, holes: list[Hole], copper: dict[str, list[BaseGeometry]]
) -> None:
    inside = board.buffer(INSIDE_TOLERANCE_MM)
    outside = [
        f"Ø{h.diameter:.2f} at {_fmt(h.x, h.y)}" for h in holes if not inside.contains(h.shape)
    ]
    report._many("drill hit(s) outside the Edge.Cuts outline", outside)
    for side, shapes in copper.items():
        stray = []
        for shape in shapes:
            if not shape.is_empty and not inside.contains(shape):
                x0, y0, x1, y1 = shape.bounds
                stray.append(f"object spanning {_fmt(x0, y0)}-{_fmt(x1, y1)}")
        report._many(f"{side} copper object(s) outside the Edge.Cuts outline", stray)
        edge = board.boundary
        report.edge_clearance_mm = min(
            [report.edge_clearance_mm, *(edge.distance(s) for s in shapes if not s.is_empty)]
        )
    if report.edge_clearance_mm < MIN_EDGE_CLEARANCE_MM:
        report.warnings.append(
            f"copper comes within {report.edge_clearance_mm:.3f} mm of the board edge; board "
            f"houses ask for at least {MIN_EDGE_CLEARANCE_MM} mm"
        )


def _check_plated(report: FabReport, plated: list[Hole], pads: dict[str, list[Pad]]) -> None:
    for side, side_pads in pads.items():
        off, no_ring = [], []
        for hole in plated:
            pad, distance = _nearest(side_pads, hole.x, hole.y)
            where = f"Ø{hole.diameter:.2f} at {_fmt(hole.x, hole.y)}"
            if pad is None or distance > TOLERANCE_MM:
                off.append(f"{where} (nearest flash {distance:.3f} mm away)")
            elif not pad.shape.buffer(1e-3).contains(hole.shape):
                no_ring.append(where)
        report._many(f"plated drill hit(s) on no pad or via flash of the {side} copper", off)
        report._many(f"plated hole(s) larger than their {side} copper flash", no_ring)


@dataclass(frozen=True)
class _Record:
    reference: str | None
    pin: str | None
    net: str | None
    x: float
    y: float
    hole_mm: float | None
    plated: bool | None
    sides: tuple[str, ...]


def _records(netlist: Netlist) -> list[_Record]:
    records = []
    for r in netlist.test_records:
        sides = {0: ("top", "bottom"), 1: ("top",), 2: ("bottom",)}.get(r.access_layer, ("bottom",))
        hole = MM(r.hole_dia, r.unit) if r.hole_dia else None
        records.append(
            _Record(None if r.is_via else r.ref_des, None if r.is_via else r.pin, r.net_name,
                    MM(r.x, r.unit), MM(r.y, r.unit), hole, r.is_plated, sides)
        )  # fmt: skip
    return records


def _check_ipc_geometry(
    report: FabReport, records: list[_Record], pads: dict[str, list[Pad]], holes: list[Hole]
) -> None:
    off_pad, off_drill = [], []
    for record in records:
        name = f"{record.reference or 'via'} {record.pin or ''} at {_fmt(record.x, record.y)}"
        # Non-plated holes (mounting holes) carry no copper to test.
        for side in record.sides if record.plated is not False else ():
            _pad, distance = _nearest(pads[side], record.x, record.y)
            if distance > TOLERANCE_MM:
                off_pad.append(f"{name} ({side}, nearest flash {distance:.3f} mm away)")
        if record.hole_mm:
            match = [
                h for h in holes
                if math.hypot(h.x - record.x, h.y - record.y) <= TOLERANCE_MM
                and abs(h.diameter - record.hole_mm) <= TOLERANCE_MM
            ]  # fmt: skip
            if not match:
                off_drill.append(f"{name} Ø{record.hole_mm:.2f}")
    report._many("IPC-D-356 test point(s) on no copper flash", off_pad)
    report._many("IPC-D-356 through-hole point(s) with no drill hit", off_drill)


def _check_ipc_nets(report: FabReport, records: list[_Record], expected: SchematicNetlist) -> None:
    ipc_net: dict[tuple[str, str], str | None] = {}
    for record in records:
        if record.reference and record.pin:
            ipc_net[(record.reference, record.pin)] = record.net
    pins = expected.pins
    report._many(
        "schematic pin(s) missing from the IPC-D-356 netlist",
        [f"{r}.{p}" for r, p in sorted(pins - set(ipc_net))],
    )
    report._many(
        "IPC-D-356 pad(s) that are no schematic pin",
        [f"{r}.{p}" for r, p in sorted(set(ipc_net) - pins)],
    )
    owner: dict[str | None, str] = {}
    wrong = []
    for name, net_pins in sorted(expected.nets.items()):
        found = {ipc_net[pin] for pin in net_pins if pin in ipc_net}
        if not found:
            wrong.append(f"{name} has no pad in the IPC-D-356 netlist")
            continue
        if len(found) != 1 or None in found:
            wrong.append(f"{name} is split over IPC nets {sorted(map(str, found))}")
            continue
        ipc_name = found.pop()
        if ipc_name in owner:
            wrong.append(f"{name} and {owner[ipc_name]} share the IPC net {ipc_name}")
        owner[ipc_name] = name
        if len(name) <= IPC_NET_NAME_CHARS and str(ipc_name).upper() != name.upper():
            wrong.append(f"{name} is called {ipc_name} in the IPC-D-356 netlist")
    report._many("net(s) that differ between schematic and IPC-D-356 netlist", wrong)
    via_nets = {r.net for r in records if r.reference is None}
    report._many("via net(s) that are no schematic net", sorted(map(str, via_nets - set(owner))))
    report.counts["IPC pads"] = len(ipc_net)
    report.counts["IPC nets"] = len(owner)


def _pos_rows(report: FabReport, pos: Path) -> list[tuple[str, float, float, str]]:
    try:
        with pos.open(newline="", encoding="utf-8") as stream:
            reader = csv.DictReader(stream)
            rows = list(reader)
            header = reader.fieldnames or []
    except OSError as error:
        report.problems.append(f"cannot read {pos.name}: {error}")
        return []
    columns = []
    for names in POS_COLUMNS:
        found = [n for n in names if n in header]
        if not found:
            report.problems.append(f"{pos.name} has no column {' or '.join(names)}")
            return []
        columns.append(found[0])
    parsed = []
    for number, row in enumerate(rows, start=2):
        side = {"t": "top", "top": "top", "b": "bottom", "bottom": "bottom"}.get(
            row[columns[6]].strip().lower()
        )
        try:
            x = float(row[columns[3]].removesuffix("mm"))
            y = float(row[columns[4]].removesuffix("mm"))
            float(row[columns[5]])
        except ValueError:
            report.problems.append(f"{pos.name} line {number}: position or rotation not a number")
            continue
        if side is None:
            report.problems.append(f"{pos.name} line {number}: layer {row[columns[6]]!r}")
            continue
        parsed.append((row[columns[0]], x, y, side))
    return parsed


def _check_pos(
    report: FabReport,
    pos: Path,
    records: list[_Record],
    pads: dict[str, list[Pad]],
    expected: SchematicNetlist,
) -> None:
    rows = _pos_rows(report, pos)
    named = {row[0] for row in rows}
    report._many("schematic part(s) missing from pos.csv", sorted(expected.references - named))
    report._many("pos.csv part(s) not in the schematic", sorted(named - expected.references))
    by_reference: dict[str, list[_Record]] = defaultdict(list)
    for record in records:
        if record.reference:
            by_reference[record.reference].append(record)
    astray = []
    for reference, x, y, side in rows:
        shapes = []
        for record in by_reference.get(reference, []):
            if side in record.sides:
                pad, distance = _nearest(pads[side], record.x, record.y)
                if pad is not None and distance <= TOLERANCE_MM:
                    shapes.append(pad.shape)
        if not shapes:
            astray.append(f"{reference} ({side}: no pads there)")
        elif not unary_union(shapes).convex_hull.buffer(1e-3).contains(Point(x, y)):
            astray.append(f"{reference} at {_fmt(x, y)} ({side})")
    report._many("pick-and-place centre(s) outside the part's pads", astray)
    report.counts["placements"] = len(rows)


def _check_job(report: FabReport, archive: Path, board: Polygon, copper_layers: int) -> None:
    with zipfile.ZipFile(archive) as bundle:
        names = set(bundle.namelist())
        jobs = [n for n in names if n.endswith(".gbrjob")]
        if len(jobs) != 1:
            report.problems.append(f"{archive.name} holds {len(jobs)} Gerber job files, not 1")
            return
        job = json.loads(bundle.read(jobs[0]))
    listed = [entry.get("Path", "") for entry in job.get("FilesAttributes", [])]
    report._many("file(s) the job file lists but the zip lacks", sorted(set(listed) - names))
    specs = job.get("GeneralSpecs", {})
    size = specs.get("Size", {})
    min_x, min_y, max_x, max_y = board.bounds
    # The job file's size includes the outline's line width (about 0.1 mm).
    width, height = max_x - min_x, max_y - min_y
    if abs(size.get("X", 0) - width) > 0.2 or abs(size.get("Y", 0) - height) > 0.2:
        report.problems.append(f"job file size {size} differs from the outline's")
    if specs.get("LayerNumber") != copper_layers:
        report.problems.append(
            f"job file says {specs.get('LayerNumber')} copper layers, the zip has {copper_layers}"
        )


def _open_stack(archive: Path) -> LayerStack:
    return LayerStack.open(archive)


def _find_netlist(archive: Path) -> Netlist | None:
    """The IPC-D-356 member of the zip, known by its content (gerbonara's file-name rules
    know ``.d356`` and ``*ipc*356*``; board houses also take ``.ipc``)."""
    with zipfile.ZipFile(archive) as bundle:
        for name in sorted(bundle.namelist()):
            text = bundle.read(name).decode("utf-8", errors="replace")
            if identify_file(text) == "ipc356":
                return Netlist.from_string(text, filename=name)
    return None


def check_fab_package(
    archive: Path, pos: Path, *, board: BoardSpec, netlist: SchematicNetlist
) -> FabReport:
    """Read the fab zip and ``pos.csv`` with independent readers and compare (module doc).

    Raises:
        PcbError: ``archive`` is no zip gerbonara can read.
    """
    with warnings.catch_warnings():
        # KiCad's Excellon header puts G90 after the header end and its RoundRect apertures
        # carry a spare parameter; both harmless, and gerbonara warns about them.
        warnings.simplefilter("ignore")
        return _check_package(archive, pos, board, netlist)


def _check_package(
    archive: Path, pos: Path, board: BoardSpec, netlist: SchematicNetlist
) -> FabReport:
    report = FabReport()
    try:
        stack = _open_stack(archive)
    except (OSError, ValueError, zipfile.BadZipFile, subprocess.SubprocessError) as error:
        message = f"gerbonara cannot read the fab package: {error}"
        raise PcbError(message, source=str(archive)) from error
    missing = [f"{s} {u}" for s, u in REQUIRED_LAYERS if (s, u) not in stack.graphic_layers]
    missing += [] if stack.outline is not None else ["Edge.Cuts outline"]
    missing += [] if stack.drill_pth is not None else ["plated drill file"]
    missing += [] if stack.drill_npth is not None else ["non-plated drill file"]
    ipc = stack.netlist or _find_netlist(archive)
    missing += [] if ipc is not None else ["IPC-D-356 netlist"]
    report._many("file(s) missing from the fab zip", missing)
    if missing:
        return report
    outline = _outline_polygon(stack.outline)
    if outline is None:
        report.problems.append("Edge.Cuts does not close into an outline")
        return report
    plated, unplated = _holes(stack.drill_pth), _holes(stack.drill_npth)
    layers = {side: stack[f"{side} copper"] for side in ("top", "bottom")}
    pads = {side: _pads(layer) for side, layer in layers.items()}
    copper = {side: dark_shapes(layer.objects) for side, layer in layers.items()}
    records = _records(ipc)
    report.counts.update(
        {"plated hits": len(plated), "non-plated hits": len(unplated),
         "top flashes": len(pads["top"]), "bottom flashes": len(pads["bottom"]),
         "IPC records": len(records)}
    )  # fmt: skip
    _check_outline(report, outline, board, unplated)
    _check_inside(report, outline, plated + unplated, copper)
    _check_plated(report, plated, pads)
    _check_ipc_geometry(report, records, pads, plated + unplated)
    _check_ipc_nets(report, records, netlist)
    _check_pos(report, pos, records, pads, netlist)
    _check_job(report, archive, outline, copper_layers=len(layers))
    return report
