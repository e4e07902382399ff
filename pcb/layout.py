"""Build the routed ``.kicad_pcb`` with KiCad's ``pcbnew`` Python module.

Run as ``python -m hormodular.pcb.layout BOARD.kicad_pcb`` with ``pcbnew`` on the path
(:func:`hormodular.pcb.project.generate` does that): places the project-library footprints
as the circuit says, draws the outline and holes of the CAD PCB, routes with
:mod:`hormodular.pcb.router`, pours the bottom ground plane and saves. KIIDs come from a
seeded generator so the file is the same on every run.
"""

from __future__ import annotations

import logging
import math
import sys
import time
from pathlib import Path
from typing import Any

from shapely.geometry import box
from shapely.ops import unary_union

from hormodular.pcb.circuit import NO_CONNECT, Circuit, Part, Pour, load_circuit
from hormodular.pcb.library import LIBRARY, MOUNTING_HOLE, library_symbol, symbol_pins
from hormodular.pcb.outline import COPPER_EDGE_CLEARANCE_MM, BoardOutline, board_outline
from hormodular.pcb.router import BOTTOM, TOP, Hole, Pad, Region, Router, RouteResult, Rules
from hormodular.pcb.schematic import stable_uuid
from hormodular.pcb.silkscreen import place_labels, place_references

log = logging.getLogger("hormodular.pcb")

#: Board centre on KiCad's page (mm); board +y (up) is KiCad -y.
ORIGIN = (100.0, 100.0)
GROUND = "GND"
KIID_SEED = 20140613
#: Clearance of every pour to other nets (mm).
POUR_CLEARANCE_MM = 0.3


def to_kicad(x_mm: float, y_mm: float) -> tuple[float, float]:
    """Board frame (origin centre, y up) to KiCad page coordinates (y down)."""
    return ORIGIN[0] + x_mm, ORIGIN[1] - y_mm


def _point(pcbnew: Any, x: float, y: float) -> Any:
    return pcbnew.VECTOR2I(pcbnew.FromMM(x), pcbnew.FromMM(y))


def _outline(pcbnew: Any, board: Any, outline: BoardOutline) -> None:
    """Edge.Cuts: four straight edges and four quarter arcs of the corner radius."""
    half, r = outline.side_mm / 2, outline.corner_radius_mm
    cx, cy = ORIGIN
    inner = half - r
    corners = [(1, -1), (1, 1), (-1, 1), (-1, -1)]  # KiCad frame (y down): TR, BR, BL, TL
    diagonal = math.sqrt(0.5)

    def add(shape: Any) -> None:
        shape.SetLayer(pcbnew.Edge_Cuts)
        shape.SetWidth(pcbnew.FromMM(0.1))
        board.Add(shape)

    for i, (sx, sy) in enumerate(corners):
        centre = (cx + sx * inner, cy + sy * inner)
        arc = pcbnew.PCB_SHAPE(board, pcbnew.SHAPE_T_ARC)
        arc.SetArcGeometry(
            _point(pcbnew, centre[0] + sx * r, centre[1]),
            _point(pcbnew, centre[0] + sx * r * diagonal, centre[1] + sy * r * diagonal),
            _point(pcbnew, centre[0], centre[1] + sy * r),
        )
        add(arc)
        nx, ny = corners[(i + 1) % 4]
        line = pcbnew.PCB_SHAPE(board, pcbnew.SHAPE_T_SEGMENT)
        if sx == nx:  # vertical edge
            line.SetStart(_point(pcbnew, cx + sx * half, cy + sy * inner))
            line.SetEnd(_point(pcbnew, cx + sx * half, cy + ny * inner))
        else:
            line.SetStart(_point(pcbnew, cx + sx * inner, cy + sy * half))
            line.SetEnd(_point(pcbnew, cx + nx * inner, cy + sy * half))
        add(line)


def _set_fields(pcbnew: Any, footprint: Any, part: Part) -> None:
    for name, value in (
        ("MPN", part.mpn),
        ("Manufacturer", part.manufacturer),
        ("BOM line", part.bom_line),
    ):
        field = pcbnew.PCB_FIELD(footprint, footprint.GetNextFieldId(), name)
        field.SetText(value)
        field.SetVisible(False)
        field.SetLayer(pcbnew.F_Fab)
        footprint.AddField(field)
    if footprint.HasFieldByName("Description"):
        footprint.GetFieldByName("Description").SetText(part.description)


def _create_nets(pcbnew: Any, board: Any, circuit: Circuit) -> tuple[dict, dict]:
    """Board nets, plus one ``unconnected-(...)`` net per unused pin as KiCad's update makes.

    Returns ``(nets by name, {reference: {pad number: net name}})``.
    """
    nets: dict[str, Any] = {}
    pad_nets = {part.reference: dict(part.pins) for part in circuit.parts}
    names = list(circuit.nets())
    for part in circuit.parts:
        pin_names = {pin.number: pin.name for pin in symbol_pins(library_symbol(part.symbol))}
        for number, net_name in part.pins.items():
            if net_name == NO_CONNECT:
                label = pin_names.get(number, "~")
                middle = f"-{label}" if label != "~" else ""
                unconnected = f"unconnected-({part.reference}{middle}-Pad{number})"
                pad_nets[part.reference][number] = unconnected
                names.append(unconnected)
    for name in names:
        nets[name] = pcbnew.NETINFO_ITEM(board, name)
        board.Add(nets[name])
    return nets, pad_nets


def _place(pcbnew: Any, board: Any, circuit: Circuit, outline: BoardOutline, pretty: str) -> None:
    """Add every part's footprint (nets on its pads) and the mounting holes."""
    nets, pad_nets = _create_nets(pcbnew, board, circuit)
    # Library loading may use worker threads, which would draw KIIDs in a random order: load
    # every footprint first, then seed the generator and give each part a fresh duplicate.
    library: dict[str, Any] = {}
    for name in sorted({p.footprint_name for p in circuit.parts} | {MOUNTING_HOLE}):
        library[name] = pcbnew.FootprintLoad(pretty, name)
        if library[name] is None:
            raise RuntimeError(f"footprint {name} missing from {pretty}")
    pcbnew.KIID.SeedGenerator(KIID_SEED + 1)
    for part in circuit.parts:
        fp = library[part.footprint_name].Duplicate()
        fp.SetFPID(pcbnew.LIB_ID(LIBRARY, part.footprint_name))
        fp.SetReference(part.reference)
        fp.SetValue(part.value)
        _set_fields(pcbnew, fp, part)
        fp.SetPath(pcbnew.KIID_PATH(f"/{stable_uuid('symbol', part.reference)}"))
        fp.SetSheetname("Root")
        fp.SetSheetfile(f"{Path(board.GetFileName()).stem or 'hormodular'}.kicad_sch")
        board.Add(fp)
        fp.SetOrientationDegrees(part.rotation_deg)
        fp.SetPosition(_point(pcbnew, *to_kicad(part.x_mm, part.y_mm)))
        for pad in fp.Pads():
            number = pad.GetNumber()
            if number in pad_nets[part.reference]:
                pad.SetNet(nets[pad_nets[part.reference][number]])
    for i, (x, y, _d) in enumerate(outline.holes):
        hole = library[MOUNTING_HOLE].Duplicate()
        hole.SetFPID(pcbnew.LIB_ID(LIBRARY, MOUNTING_HOLE))
        hole.SetReference(f"H{i + 1}")
        board.Add(hole)
        hole.SetPosition(_point(pcbnew, *to_kicad(x, y)))


def _router_inputs(
    pcbnew: Any, board: Any, keepout_radius_mm: float
) -> tuple[list[Pad], list[Hole]]:
    """Pads and holes for the router; a hole blocks its whole keepout (copper edge outside)."""
    pads: list[Pad] = []
    holes: list[Hole] = []
    for fp in board.GetFootprints():
        for pad in fp.Pads():
            pos = pad.GetPosition()
            x, y = pcbnew.ToMM(pos.x), pcbnew.ToMM(pos.y)
            if pad.GetAttribute() == pcbnew.PAD_ATTRIB_NPTH:
                holes.append(Hole(x, y, keepout_radius_mm - Rules().clearance))
                continue
            if not (pad.IsOnLayer(pcbnew.F_Cu) or pad.IsOnLayer(pcbnew.B_Cu)):
                continue  # paste-only pads
            layers = tuple(
                layer
                for layer, kid in ((TOP, pcbnew.F_Cu), (BOTTOM, pcbnew.B_Cu))
                if pad.IsOnLayer(kid)
            )
            box = pad.GetBoundingBox()
            half_w = pcbnew.ToMM(box.GetWidth()) / 2
            half_h = pcbnew.ToMM(box.GetHeight()) / 2
            circle = pad.GetShape(pcbnew.F_Cu) == pcbnew.PAD_SHAPE_CIRCLE
            pads.append(
                Pad(
                    net=pad.GetNetname(),
                    x=x,
                    y=y,
                    half_w=half_w,
                    half_h=half_h,
                    layers=layers,
                    radius=half_w if circle else 0.0,
                    name=f"{fp.GetReference()}.{pad.GetNumber()}",
                )
            )
    return pads, holes


def _board_xy(x: float, y: float) -> tuple[float, float]:
    """KiCad page coordinates back to the board frame."""
    return x - ORIGIN[0], ORIGIN[1] - y


def _in_pour(circuit: Circuit, pad: Pad) -> bool:
    return any(p.contains(*_board_xy(pad.x, pad.y)) for p in circuit.pours_of(pad.net))


def net_members(circuit: Circuit, net: str, pads: list[Pad]) -> list[Pad]:
    """The pads the router must join for ``net``, in the order it joins them.

    A net with a pour needs tracks only to its pads outside the pour, joined to the pour
    through its nearest pad inside. Passives (R, C, D) come last, so they end up as stubs
    off the tree, never on the path between a connector and its loads.
    """
    members = [p for p in pads if p.net == net]
    inside = [p for p in members if _in_pour(circuit, p)]
    if inside:
        outside = [p for p in members if p not in inside]
        if not outside:
            return []
        anchor = min(inside, key=lambda p: min(math.hypot(p.x - q.x, p.y - q.y) for q in outside))
        members = [anchor, *outside]
    return sorted(members, key=lambda p: p.name[:1] in ("R", "C", "D"))


def _regions(circuit: Circuit) -> list[Region]:
    regions = []
    for pour in circuit.pours:
        if pour.layer != "F.Cu":
            continue
        for x0, y0, x1, y1 in pour.rects:
            kx0, ky1 = to_kicad(x0, y0)
            kx1, ky0 = to_kicad(x1, y1)
            regions.append(Region(pour.net, kx0, ky0, kx1, ky1, pour.admits))
    return regions


def _route_order(circuit: Circuit, pads: list[Pad]) -> list[str]:
    """Wide (supply) nets first, then the others by the size of their bounding box."""
    by_net: dict[str, list[Pad]] = {}
    for pad in pads:
        if pad.net and pad.net != GROUND and net_members(circuit, pad.net, pads):
            by_net.setdefault(pad.net, []).append(pad)

    def key(net: str) -> tuple[float, float, str]:
        ps = by_net[net]
        span = (max(p.x for p in ps) - min(p.x for p in ps)) + (
            max(p.y for p in ps) - min(p.y for p in ps)
        )
        return (-circuit.track_width_mm(net), span, net)

    return sorted(by_net, key=key)


#: Routing passes: after a pass with failures, the failed nets go first in the next one.
ROUTING_PASSES = 6


def _route_pass(
    circuit: Circuit, outline: BoardOutline, pads: list[Pad], holes: list[Hole], order: list[str]
) -> RouteResult:
    router = Router(
        origin=ORIGIN,
        side=outline.side_mm,
        corner_radius=outline.corner_radius_mm,
        pads=pads,
        holes=holes,
        rules=Rules(),
        regions=_regions(circuit),
        open_nets=(GROUND,),
    )
    result = RouteResult()
    for pad in pads:
        if pad.net == GROUND and pad.layers == (TOP,):
            router.connect_to_plane(pad, circuit.track_width_mm(GROUND), result)
    for net in order:
        router.route_net(net, net_members(circuit, net, pads), circuit.track_width_mm(net), result)
    return result


def route(
    circuit: Circuit, outline: BoardOutline, pads: list[Pad], holes: list[Hole]
) -> RouteResult:
    """Route every net: ground pads to plane vias first, then the nets in :func:`_route_order`.

    A pass that leaves connections unrouted is repeated from scratch with the failed nets
    moved to the front (a deterministic rip-up of everything), up to ``ROUTING_PASSES``
    times; nets that failed in earlier passes stay in front, behind the newest failures.
    The last pass's result is returned.
    """
    base = _route_order(circuit, pads)
    order = base
    front: list[str] = []
    result = RouteResult()
    for attempt in range(ROUTING_PASSES):
        result = _route_pass(circuit, outline, pads, holes, order)
        if not result.failed:
            break
        failed = list(dict.fromkeys(entry.split(":", 1)[0] for entry in result.failed))
        log.warning("pass %d: unrouted %s; retrying them first", attempt + 1, ", ".join(failed))
        front = failed + [net for net in front if net not in failed]
        order = front + [net for net in base if net not in front]
    return result


def _add_copper(pcbnew: Any, board: Any, result: RouteResult) -> None:
    nets = {
        n: board.FindNet(n) for n in {t.net for t in result.tracks} | {v.net for v in result.vias}
    }
    for t in result.tracks:
        track = pcbnew.PCB_TRACK(board)
        track.SetStart(_point(pcbnew, t.x1, t.y1))
        track.SetEnd(_point(pcbnew, t.x2, t.y2))
        track.SetWidth(pcbnew.FromMM(t.width))
        track.SetLayer(pcbnew.F_Cu if t.layer == TOP else pcbnew.B_Cu)
        track.SetNet(nets[t.net])
        board.Add(track)
    for v in result.vias:
        via = pcbnew.PCB_VIA(board)
        via.SetPosition(_point(pcbnew, v.x, v.y))
        via.SetWidth(pcbnew.FromMM(v.diameter))
        via.SetDrill(pcbnew.FromMM(v.drill))
        via.SetNet(nets[v.net])
        board.Add(via)


def _zone_outline(pcbnew: Any, zone: Any, rings: list[list[tuple[float, float]]]) -> None:
    poly = zone.Outline()
    for ring in rings:
        poly.NewOutline()
        for x, y in ring:
            poly.Append(pcbnew.FromMM(x), pcbnew.FromMM(y))


def _pour_rings(pour: Pour) -> list[list[tuple[float, float]]]:
    """The pour's rectangles merged into polygons (KiCad coordinates, open rings)."""
    shape = unary_union([box(*r) for r in pour.rects])
    polygons = list(getattr(shape, "geoms", [shape]))
    return [[to_kicad(x, y) for x, y in list(p.exterior.coords)[:-1]] for p in polygons]


def _pours(pcbnew: Any, board: Any, circuit: Circuit) -> None:
    """The circuit's copper pours, connected solidly to their pads (SMD parts only)."""
    for priority, pour in enumerate(circuit.pours, start=1):
        zone = pcbnew.ZONE(board)
        zone.SetLayer(pcbnew.F_Cu if pour.layer == "F.Cu" else pcbnew.B_Cu)
        zone.SetNet(board.FindNet(pour.net))
        zone.SetZoneName(pour.name)
        zone.SetAssignedPriority(priority)
        _zone_outline(pcbnew, zone, _pour_rings(pour))
        zone.SetLocalClearance(pcbnew.FromMM(POUR_CLEARANCE_MM))
        zone.SetMinThickness(pcbnew.FromMM(0.25))
        zone.SetPadConnection(pcbnew.ZONE_CONNECTION_FULL)
        zone.SetIslandRemovalMode(pcbnew.ISLAND_REMOVAL_MODE_ALWAYS)
        board.Add(zone)


def _keepouts(pcbnew: Any, board: Any, circuit: Circuit, outline: BoardOutline) -> None:
    """Rule areas around the mounting holes: no track, via or pour on either layer.

    Pads are kept out by the ``mounting hole keepout`` design rule (hole clearance), which
    also covers every other copper item, so DRC reports anything inside either way.
    """
    steps = 48
    # the polygon circumscribes the keepout circle, so no copper comes inside it
    radius = circuit.electrical.mounting_hole_keepout_mm / 2 / math.cos(math.pi / steps) + 0.01
    for x, y, _diameter in outline.holes:
        keepout = pcbnew.ZONE(board)
        keepout.SetIsRuleArea(True)
        keepout.SetDoNotAllowCopperPour(True)
        keepout.SetDoNotAllowTracks(True)
        keepout.SetDoNotAllowVias(True)
        keepout.SetDoNotAllowPads(False)  # the hole itself; other pads: the DRU rule
        keepout.SetDoNotAllowFootprints(False)
        keepout.SetLayerSet(pcbnew.LSET.AllCuMask())
        keepout.SetZoneName(f"screw keepout {x:+g},{y:+g}")
        hx, hy = to_kicad(x, y)
        ring = [
            (
                hx + radius * math.cos(2 * math.pi * k / steps),
                hy + radius * math.sin(2 * math.pi * k / steps),
            )
            for k in range(steps)
        ]
        _zone_outline(pcbnew, keepout, [ring])
        board.Add(keepout)


def _inset_outline_ring(outline: BoardOutline, inset_mm: float) -> list[tuple[float, float]]:
    """The board's rounded square shrunk by ``inset_mm`` (KiCad coordinates, open ring).

    The plane's own outline keeps it off the edge: the zone filler run from a script has no
    DRC engine loaded, so it ignores the board's copper-to-edge clearance.
    """
    half = outline.side_mm / 2
    radius = outline.corner_radius_mm
    square = box(-half, -half, half, half).buffer(-radius).buffer(radius - inset_mm, quad_segs=8)
    cx, cy = ORIGIN
    return [(cx + x, cy + y) for x, y in list(square.exterior.coords)[:-1]]


def _ground_plane(pcbnew: Any, board: Any, outline: BoardOutline) -> None:
    """The bottom ground plane (whole board; keepouts and clearances carve it)."""
    zone = pcbnew.ZONE(board)
    zone.SetLayer(pcbnew.B_Cu)
    zone.SetNet(board.FindNet(GROUND))
    zone.SetZoneName("GND plane")
    _zone_outline(pcbnew, zone, [_inset_outline_ring(outline, COPPER_EDGE_CLEARANCE_MM)])
    zone.SetLocalClearance(pcbnew.FromMM(POUR_CLEARANCE_MM))
    zone.SetMinThickness(pcbnew.FromMM(0.25))
    # wide spokes: a servo header's ground pin returns up to the stall current of its servo
    zone.SetThermalReliefGap(pcbnew.FromMM(0.4))
    zone.SetThermalReliefSpokeWidth(pcbnew.FromMM(0.8))
    zone.SetPadConnection(pcbnew.ZONE_CONNECTION_THERMAL)
    zone.SetIslandRemovalMode(pcbnew.ISLAND_REMOVAL_MODE_ALWAYS)
    board.Add(zone)


def _solid_supply_pads(pcbnew: Any, board: Any, circuit: Circuit) -> None:
    """The supply connectors' ground pins join the plane solidly (no thermal relief)."""
    connectors = {s.connector for s in circuit.electrical.supplies}
    for fp in board.GetFootprints():
        if fp.GetReference() in connectors:
            for pad in fp.Pads():
                if pad.GetNetname() == GROUND:
                    pad.SetLocalZoneConnection(pcbnew.ZONE_CONNECTION_FULL)


def _settings(pcbnew: Any, board: Any, circuit: Circuit, outline: BoardOutline) -> None:
    board.SetCopperLayerCount(2)
    title = board.GetTitleBlock()
    title.SetTitle(circuit.title)
    title.SetRevision(circuit.revision)
    title.SetCompany("hormodular")
    ds = board.GetDesignSettings()
    ds.SetBoardThickness(pcbnew.FromMM(outline.thickness_mm))
    # drill/place origin at the board centre: drill and position files use the board frame
    ds.SetAuxOrigin(_point(pcbnew, *ORIGIN))
    ds.SetGridOrigin(_point(pcbnew, *ORIGIN))
    ds.m_CopperEdgeClearance = pcbnew.FromMM(COPPER_EDGE_CLEARANCE_MM)


def build_board(path: Path, circuit: Circuit | None = None) -> RouteResult:
    """Write the routed board to ``path`` (the project folder must hold ``hormodular.pretty``)."""
    import pcbnew  # KiCad's module: only on the path in the layout child process

    circuit = circuit or load_circuit()
    outline = board_outline()
    board = pcbnew.NewBoard(str(path))
    _settings(pcbnew, board, circuit, outline)
    pcbnew.KIID.SeedGenerator(KIID_SEED)
    _outline(pcbnew, board, outline)
    _place(pcbnew, board, circuit, outline, str(path.parent / f"{LIBRARY}.pretty"))
    _solid_supply_pads(pcbnew, board, circuit)
    pads, holes = _router_inputs(pcbnew, board, circuit.electrical.mounting_hole_keepout_mm / 2)
    start = time.perf_counter()
    result = route(circuit, outline, pads, holes)
    log.warning(
        "routed %d tracks, %d vias in %.1f s; failed: %s",
        len(result.tracks),
        len(result.vias),
        time.perf_counter() - start,
        ", ".join(result.failed) or "none",
    )
    _add_copper(pcbnew, board, result)
    place_labels(pcbnew, board, circuit, outline)
    on_back = place_references(pcbnew, board, outline, result)
    log.warning("references on the bottom silkscreen: %s", ", ".join(on_back) or "none")
    _pours(pcbnew, board, circuit)
    _keepouts(pcbnew, board, circuit, outline)
    _ground_plane(pcbnew, board, outline)
    pcbnew.ZONE_FILLER(board).Fill(board.Zones())
    pcbnew.SaveBoard(str(path), board)
    return result


def main(argv: list[str]) -> int:
    """Entry point of the layout child process: ``BOARD.kicad_pcb [--allow-unrouted]``."""
    logging.basicConfig(level=logging.INFO, format="%(message)s", stream=sys.stderr)
    result = build_board(Path(argv[0]).resolve())
    if result.failed and "--allow-unrouted" not in argv:
        print("unrouted: " + "; ".join(result.failed), file=sys.stderr)
        return 3
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
