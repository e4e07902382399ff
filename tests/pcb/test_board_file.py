"""The committed board file: outline and holes from the CAD PCB, copper on the right layers."""

from __future__ import annotations

import math

import pytest

from hormodular.pcb import load_circuit, sexpr
from hormodular.pcb.layout import ORIGIN
from hormodular.pcb.project import PROJECT_DIR, project_files


@pytest.fixture(scope="module")
def board():
    return sexpr.parse(project_files(PROJECT_DIR)["pcb"].read_text())


def _xy(item, key):
    node = sexpr.find(item, key)
    return float(node[1]), float(node[2])


# reference digest: SkyMega board 52 x 52 mm, corner radius side/20, holes 3 mm at (+-15, +-15)
DIGEST_SIDE_MM = 52.0
DIGEST_HOLES = [(x, y, 3.0) for x in (-15.0, 15.0) for y in (-15.0, 15.0)]


def test_outline_matches_the_digest(board):
    edges = [
        item
        for kind in ("gr_line", "gr_arc")
        for item in sexpr.find_all(board, kind)
        if sexpr.find(item, "layer")[1] == "Edge.Cuts"
    ]
    points = [_xy(e, k) for e in edges for k in ("start", "end")]
    xs, ys = [p[0] for p in points], [p[1] for p in points]
    assert max(xs) - min(xs) == pytest.approx(DIGEST_SIDE_MM)
    assert max(ys) - min(ys) == pytest.approx(DIGEST_SIDE_MM)
    assert (max(xs) + min(xs)) / 2 == pytest.approx(ORIGIN[0])
    arcs = [e for e in edges if e[0] == "gr_arc"]
    assert len(arcs) == 4
    for arc in arcs:
        (x0, y0), (x1, y1) = _xy(arc, "start"), _xy(arc, "end")
        # a quarter circle's chord is r * sqrt(2)
        chord = math.hypot(x1 - x0, y1 - y0)
        assert chord == pytest.approx(DIGEST_SIDE_MM / 20 * math.sqrt(2))


def test_mounting_holes_match_the_digest(board):
    holes = []
    for footprint in sexpr.find_all(board, "footprint"):
        fx, fy = _xy(footprint, "at")
        for pad in sexpr.find_all(footprint, "pad"):
            if pad[2] == "np_thru_hole":
                drill = float(sexpr.find(pad, "drill")[1])
                holes.append((round(fx - ORIGIN[0], 3), round(ORIGIN[1] - fy, 3), drill))
    assert sorted(holes) == sorted(DIGEST_HOLES)


def test_board_file_equals_the_cad_pcb_class(board):
    from hormodular.cad import load_pcb

    pcb = load_pcb("skymega")
    general = sexpr.find(board, "general")
    assert float(sexpr.find(general, "thickness")[1]) == pytest.approx(pcb.thickness_mm)
    edges = [
        item
        for item in sexpr.find_all(board, "gr_line")
        if sexpr.find(item, "layer")[1] == "Edge.Cuts"
    ]
    xs = [_xy(e, k)[0] for e in edges for k in ("start", "end")]
    assert max(xs) - min(xs) == pytest.approx(pcb.side_mm)
    holes = [
        (round(_xy(fp, "at")[0] - ORIGIN[0], 3), round(ORIGIN[1] - _xy(fp, "at")[1], 3),
         float(sexpr.find(pad, "drill")[1]))
        for fp in sexpr.find_all(board, "footprint")
        for pad in sexpr.find_all(fp, "pad")
        if pad[2] == "np_thru_hole"
    ]  # fmt: skip
    assert sorted(holes) == sorted(tuple(h) for h in pcb.holes)


def test_routing_on_top_with_a_bottom_ground_plane(board):
    segments = sexpr.find_all(board, "segment")
    top = [s for s in segments if sexpr.find(s, "layer")[1] == "F.Cu"]
    bottom = [s for s in segments if sexpr.find(s, "layer")[1] == "B.Cu"]

    def length(segment) -> float:
        return math.dist(_xy(segment, "start"), _xy(segment, "end"))

    # the bottom carries only short jumpers (the plane's coverage: test_design_review)
    assert sum(map(length, bottom)) < 0.25 * sum(map(length, top))
    assert max(map(length, bottom)) < 10.0
    zones = sexpr.find_all(board, "zone")
    planes = [
        z for z in zones if sexpr.find(z, "net_name") and sexpr.find(z, "net_name")[1] == "GND"
    ]
    planes = [z for z in planes if sexpr.find(z, "layer") and sexpr.find(z, "layer")[1] == "B.Cu"]
    assert len(planes) == 1  # (the top has a small ground guard around the crystal)
    assert sexpr.find(planes[0], "filled_polygon") is not None  # filled for DRC and Gerbers
    widths = {float(sexpr.find(s, "width")[1]) for s in segments}
    assert min(widths) >= 0.25


def _properties(item) -> dict[str, str]:
    return {str(p[1]): str(p[2]) for p in sexpr.find_all(item, "property")}


def test_every_part_carries_value_footprint_mpn_and_bom_line(board):
    circuit = load_circuit()
    schematic = sexpr.parse(project_files(PROJECT_DIR)["sch"].read_text())
    symbols = {
        _properties(s)["Reference"]: _properties(s) for s in sexpr.find_all(schematic, "symbol")
    }
    footprints = {
        _properties(f)["Reference"]: (_properties(f), str(f[1]))
        for f in sexpr.find_all(board, "footprint")
    }
    for part in circuit.parts:
        fields = symbols[part.reference]
        assert fields["Value"] == part.value
        assert fields["Footprint"] == f"hormodular:{part.footprint_name}"
        assert fields["MPN"] == part.mpn
        line = f"thesis A.1 {part.thesis_line}" if part.thesis_line else "added (not in the thesis)"
        assert fields["BOM line"] == line
        board_fields, lib_id = footprints[part.reference]
        assert lib_id == fields["Footprint"]
        assert board_fields["MPN"] == part.mpn and board_fields["Value"] == part.value
        assert board_fields["BOM line"] == fields["BOM line"]
    # the only footprints without a symbol are the four drilled holes
    assert set(footprints) - set(symbols) == {"H1", "H2", "H3", "H4"}
