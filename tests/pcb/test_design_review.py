"""Design review of the committed board, read with KiCad's pcbnew API (not our generator).

Each check returns the problems it finds; every check also runs on a copy of the board that
was broken on purpose and must then report the break. Expected figures come from the
IPC-2221 formula written out here, the circuit's stated intent (servo stall current, servos
per supply, copper weight) and the ATmega328P-AU pinout.
"""

from __future__ import annotations

import math
import shutil
import sys
from pathlib import Path

import pytest

from hormodular.pcb import load_circuit
from hormodular.pcb.project import PROJECT_DIR, pcbnew_python_path, project_files

sys.path.insert(0, str(pcbnew_python_path()))
import pcbnew  # KiCad's module, found through the shim folder above

GROUND = "GND"
# ATmega328P-AU (TQFP-32) supply pins and the ground pin each pairs with (datasheet pinout):
# VCC 4/GND 3, VCC 6/GND 5, AVCC 18/GND 21, AREF 20/GND 21.
DECOUPLING = {"C3": ("4", "3"), "C4": ("6", "5"), "C5": ("18", "21"), "C15": ("20", "21")}
DECOUPLING_MAX_MM = 2.0
CRYSTAL_NETS = ("XTAL1", "XTAL2")
CRYSTAL_MAX_TRACK_MM = 5.0
SILK_MIN_HEIGHT_MM, SILK_MIN_STROKE_MM = 1.0, 0.15
LABEL_REACH_MM = 5.0  # a pin name within this distance of its pad centre (beyond housings)


def ipc2221_width_mm(current_a: float, rise_c: float, copper_oz: float) -> float:
    """External-layer IPC-2221 width: I = 0.048 dT^0.44 A^0.725, A in mil^2, 1 oz = 1.378 mil."""
    area_mil2 = (current_a / (0.048 * rise_c**0.44)) ** (1 / 0.725)
    return area_mil2 / (1.378 * copper_oz) * 0.0254


def _mm(value: float) -> float:
    return pcbnew.ToMM(value)


def _load(path: Path):
    return pcbnew.LoadBoard(str(path))


@pytest.fixture(scope="module")
def board():
    return _load(project_files(PROJECT_DIR)["pcb"])


@pytest.fixture
def board_copy(tmp_path):
    """A writable copy of the project; returns (board, path of its .kicad_pcb)."""
    project = tmp_path / "project"
    shutil.copytree(PROJECT_DIR, project)
    path = project_files(project)["pcb"]
    return _load(path), path


def _supply_widths() -> dict[str, float]:
    """Required width per supply net: stall current x servos, at the stated rise and copper."""
    circuit = load_circuit()
    electrical = circuit.electrical
    widths = {}
    for supply in electrical.supplies:
        current = electrical.stall_current_a * supply.servos
        width = ipc2221_width_mm(current, electrical.max_temperature_rise_c, electrical.copper_oz)
        widths.update({net: width for net in supply.nets})
    return widths


def _pad_in_own_pour(board, pad) -> bool:
    for zone in board.Zones():
        if zone.GetIsRuleArea() or zone.GetNetname() != pad.GetNetname():
            continue
        for layer in (pcbnew.F_Cu, pcbnew.B_Cu):
            if zone.IsOnLayer(layer) and pad.IsOnLayer(layer):
                if zone.HitTestFilledArea(layer, pad.GetPosition()):
                    return True
    return False


def _touches(track, pad) -> bool:
    layer = track.GetLayer()
    return pad.IsOnLayer(layer) and pad.GetEffectiveShape(layer).Collide(
        track.GetEffectiveShape(layer), 0
    )


def _chains(tracks) -> int:
    """How many separate paths the tracks form (tracks sharing an end are one path)."""
    groups: list[set] = []
    for track in tracks:
        ends = {(track.GetStart().x, track.GetStart().y), (track.GetEnd().x, track.GetEnd().y)}
        joined = [g for g in groups if g & ends]
        for g in joined:
            groups.remove(g)
            ends |= g
        groups.append(ends)
    return len(groups)


def check_supply_copper(board) -> list[str]:
    """Supply nets: tracks >= the IPC-2221 width; pads in a pour or on a wide track (passives
    only as stubs: a single track)."""
    widths = _supply_widths()
    problems = []
    tracks = [t for t in board.GetTracks() if t.GetClass() == "PCB_TRACK"]
    for track in tracks:
        need = widths.get(track.GetNetname())
        if need is not None and _mm(track.GetWidth()) < need - 1e-6:
            problems.append(f"{track.GetNetname()} track {_mm(track.GetWidth()):.2f} < {need:.2f}")
    for fp in board.GetFootprints():
        for pad in fp.Pads():
            if pad.GetNetname() not in widths or _pad_in_own_pour(board, pad):
                continue
            touching = [
                t for t in tracks if t.GetNetname() == pad.GetNetname() and _touches(t, pad)
            ]
            name = f"{fp.GetReference()}.{pad.GetNumber()}"
            if not touching:
                problems.append(f"{name} neither poured nor tracked")
            elif fp.GetReference()[0] in "RCD" and _chains(touching) > 1:
                # a passive on the trunk would carry the servo current through its small pad
                problems.append(f"{name} is on the trunk ({_chains(touching)} paths), not a stub")
    return problems


def _holes(board) -> list[tuple[float, float, float]]:
    return [
        (pad.GetPosition().x, pad.GetPosition().y, pad.GetDrillSize().x / 2)
        for fp in board.GetFootprints()
        for pad in fp.Pads()
        if pad.GetAttribute() == pcbnew.PAD_ATTRIB_NPTH
    ]


def check_hole_keepouts(board) -> list[str]:
    """No copper of any net (pads, tracks, vias, pours, either layer) within the keepout."""
    radius = pcbnew.FromMM(load_circuit().electrical.mounting_hole_keepout_mm / 2)
    problems = []
    for x, y, _r in _holes(board):
        centre = pcbnew.VECTOR2I(int(x), int(y))
        for layer in (pcbnew.F_Cu, pcbnew.B_Cu):
            pads = [p for fp in board.GetFootprints() for p in fp.Pads() if p.IsOnLayer(layer)]
            items = [
                (f"{p.GetParentFootprint().GetReference()}.{p.GetNumber()}", p)
                for p in pads
                if p.GetAttribute() != pcbnew.PAD_ATTRIB_NPTH
            ]
            items += [
                (f"{t.GetNetname()} {t.GetClass()}", t)
                for t in board.GetTracks()
                if t.IsOnLayer(layer)
            ]
            for name, item in items:
                if item.GetEffectiveShape(layer).Collide(centre, radius - 1):
                    problems.append(f"{name} within the keepout at {_mm(x) - 100:+.0f}")
            for zone in board.Zones():
                if not zone.GetIsRuleArea() and zone.IsOnLayer(layer):
                    if zone.GetFilledPolysList(layer).Collide(centre, radius - 1):
                        problems.append(f"pour {zone.GetZoneName()} within the keepout")
    return problems


def _pad_gap_mm(a, b) -> float:
    """Copper edge-to-edge distance of two (axis-aligned) pads, from their bounding boxes."""
    ba, bb = a.GetBoundingBox(), b.GetBoundingBox()
    dx = max(ba.GetX() - bb.GetRight(), bb.GetX() - ba.GetRight(), 0)
    dy = max(ba.GetY() - bb.GetBottom(), bb.GetY() - ba.GetBottom(), 0)
    return _mm(math.hypot(dx, dy))


def check_decoupling(board) -> list[str]:
    """Each decoupling cap: its supply pad and its ground pad within 2 mm of their MCU pins."""
    mcu = board.FindFootprintByReference("U1")
    problems = []
    for cap_ref, (supply_pin, ground_pin) in DECOUPLING.items():
        cap = board.FindFootprintByReference(cap_ref)
        for pin_number in (supply_pin, ground_pin):
            pin = mcu.FindPadByNumber(pin_number)
            pads = [p for p in cap.Pads() if p.GetNetname() == pin.GetNetname()]
            if not pads:
                problems.append(f"{cap_ref} has no pad on {pin.GetNetname()}")
                continue
            gap = _pad_gap_mm(pads[0], pin)
            if gap > DECOUPLING_MAX_MM:
                problems.append(f"{cap_ref} {gap:.2f} mm from U1 pin {pin_number}")
    return problems


def check_crystal(board) -> list[str]:
    """Crystal nets: top layer only, no via, at most 5 mm of track each, in a ground guard."""
    problems = []
    for net in CRYSTAL_NETS:
        items = [t for t in board.GetTracks() if t.GetNetname() == net]
        if any(t.GetClass() == "PCB_VIA" for t in items):
            problems.append(f"{net} has a via")
        if any(t.GetLayer() != pcbnew.F_Cu for t in items):
            problems.append(f"{net} leaves the top layer")
        length = sum(_mm(t.GetLength()) for t in items if t.GetClass() == "PCB_TRACK")
        if length > CRYSTAL_MAX_TRACK_MM:
            problems.append(f"{net} is {length:.1f} mm long")
    crystal = board.FindFootprintByReference("Y1")
    guards = [
        z for z in board.Zones()
        if z.GetNetname() == GROUND and z.IsOnLayer(pcbnew.F_Cu) and not z.GetIsRuleArea()
    ]  # fmt: skip
    for pad in crystal.Pads():
        if not any(z.Outline().Contains(pad.GetPosition()) for z in guards):
            problems.append(f"Y1.{pad.GetNumber()} outside a top ground guard")
    return problems


def _silk_texts(board) -> list:
    texts = [d for d in board.GetDrawings() if d.GetClass() == "PCB_TEXT"]
    for fp in board.GetFootprints():
        texts += [f for f in fp.GetFields() if f.IsVisible()]
        texts += [g for g in fp.GraphicalItems() if g.GetClass() == "PCB_TEXT"]
    return [t for t in texts if t.GetLayer() in (pcbnew.F_SilkS, pcbnew.B_SilkS)]


def check_silkscreen(board) -> list[str]:
    """Silk text >= 1.0 mm high with >= 0.15 mm stroke; every designator on a silk layer."""
    problems = []
    for text in _silk_texts(board):
        height, stroke = _mm(text.GetTextHeight()), _mm(text.GetTextThickness())
        if height < SILK_MIN_HEIGHT_MM - 1e-6 or stroke < SILK_MIN_STROKE_MM - 1e-6:
            problems.append(f"{text.GetText()!r} {height:.2f} mm / {stroke:.2f} mm")
    for fp in board.GetFootprints():
        if fp.GetReference().startswith("H"):
            continue  # drilled holes, not parts
        ref = fp.Reference()
        if not ref.IsVisible() or ref.GetLayer() not in (pcbnew.F_SilkS, pcbnew.B_SilkS):
            problems.append(f"{fp.GetReference()} designator not on the silkscreen")
    return problems


PLANE_MIN_COVERAGE = 0.75  # share of the board the bottom ground plane must cover


def check_ground_plane(board) -> list[str]:
    """The bottom is a ground plane: one piece, covering most of the board."""
    planes = [
        z
        for z in board.Zones()
        if not z.GetIsRuleArea() and z.GetNetname() == GROUND and z.IsOnLayer(pcbnew.B_Cu)
    ]
    if not planes:
        return ["no ground plane on B.Cu"]
    fill = planes[0].GetFilledPolysList(pcbnew.B_Cu)
    area = fill.Area() / 1e12  # nm^2 -> mm^2
    board_area = _mm(board.GetBoardEdgesBoundingBox().GetWidth()) ** 2
    problems = []
    if fill.OutlineCount() != 1:
        problems.append(f"ground plane in {fill.OutlineCount()} pieces")
    if area < PLANE_MIN_COVERAGE * board_area:
        problems.append(f"ground plane covers {area / board_area:.0%} of the board")
    return problems


# Names a builder looks for next to each connector pin (from the connectors' pinouts).
PIN_NAMES = {
    "J1": ["+", "-"], "J2": ["+", "-"],
    **{f"J{k}": ["S", "+", "-"] for k in range(3, 11)},
    "J11": ["GND", "CTS", "5V", "RXI", "TXO", "DTR"],
    "J12": ["MI", "5V", "SCK", "MO", "RST", "GND"],
    "J13": ["GND", "5V", "SDA", "SCL"],
    "J14": ["ST", "RX", "TX", "GND", "VCC", "EN"],
}  # fmt: skip


def check_connector_labels(board) -> list[str]:
    """Every connector pin has its name on the top silkscreen beside it; inputs state a voltage."""
    texts = [t for t in board.GetDrawings() if t.GetClass() == "PCB_TEXT"]
    texts = [t for t in texts if t.GetLayer() == pcbnew.F_SilkS]
    problems = []
    for ref, names in PIN_NAMES.items():
        fp = board.FindFootprintByReference(ref)
        for number, name in enumerate(names, start=1):
            pad = fp.FindPadByNumber(str(number))
            near = [
                t for t in texts
                if t.GetText() == name
                and _mm((t.GetPosition() - pad.GetPosition()).EuclideanNorm()) <= LABEL_REACH_MM
            ]  # fmt: skip
            if not near:
                problems.append(f"{ref}.{number} has no {name!r} beside it")
    for ref in ("J1", "J2"):
        centre = board.FindFootprintByReference(ref).GetPosition()
        voltage = [
            t for t in texts
            if "V" in t.GetText() and _mm((t.GetPosition() - centre).EuclideanNorm()) <= 12
        ]  # fmt: skip
        if not voltage:
            problems.append(f"{ref} has no voltage printed near it")
    return problems


CHECKS = [check_supply_copper, check_hole_keepouts, check_decoupling, check_crystal,
          check_silkscreen, check_connector_labels, check_ground_plane]  # fmt: skip


@pytest.mark.parametrize("check", CHECKS, ids=lambda c: c.__name__)
def test_committed_board_passes(board, check):
    assert check(board) == []


def test_ipc2221_formula_matches_the_chart():
    # IPC-2221 chart values: 1 A, 10 C rise, 1 oz outer layer -> 12 mil (0.30 mm);
    # the review: 0.6 mm in 1 oz carries ~2.2 A for a 20 C rise
    assert ipc2221_width_mm(1.0, 10, 1.0) == pytest.approx(0.305, abs=0.01)
    assert ipc2221_width_mm(2.2, 20, 1.0) == pytest.approx(0.6, abs=0.03)
    from hormodular.pcb import ipc2221

    assert ipc2221.track_width_mm(4.0, temperature_rise_c=20, copper_oz=1.0) == pytest.approx(
        ipc2221_width_mm(4.0, 20, 1.0)
    )
    assert ipc2221.temperature_rise_c(4.0, width_mm=0.6, copper_oz=1.0) == pytest.approx(75, abs=1)


def _find_track(board, net: str):
    tracks = [t for t in board.GetTracks() if t.GetClass() == "PCB_TRACK"]
    return next(t for t in tracks if t.GetNetname() == net)


def _hole_at(board, x_mm: float, y_mm: float):
    return next(
        p.GetPosition() for fp in board.GetFootprints() for p in fp.Pads()
        if p.GetAttribute() == pcbnew.PAD_ATTRIB_NPTH
        and abs(_mm(p.GetPosition().x) - 100 - x_mm) < 0.01
        and abs(100 - _mm(p.GetPosition().y) - y_mm) < 0.01
    )  # fmt: skip


def _break_supply(board) -> None:
    _find_track(board, "VSERVO_A").SetWidth(pcbnew.FromMM(0.6))


def _break_supply_through_passive(board) -> None:
    pad = board.FindFootprintByReference("C11").FindPadByNumber("1")
    track = pcbnew.PCB_TRACK(board)
    track.SetStart(pad.GetPosition())
    track.SetEnd(pad.GetPosition() + pcbnew.VECTOR2I(0, pcbnew.FromMM(3)))
    track.SetWidth(pcbnew.FromMM(1.4))
    track.SetLayer(pcbnew.F_Cu)
    track.SetNet(board.FindNet("VSERVO_B"))
    board.Add(track)


def _break_keepout(board) -> None:
    hole = _hole_at(board, -15, -15)
    via = pcbnew.PCB_VIA(board)
    via.SetPosition(pcbnew.VECTOR2I(hole.x + pcbnew.FromMM(2.6), hole.y))
    via.SetWidth(pcbnew.FromMM(0.6))
    via.SetDrill(pcbnew.FromMM(0.3))
    via.SetNet(board.FindNet("SERVO1"))
    board.Add(via)


def _break_decoupling(board) -> None:
    cap = board.FindFootprintByReference("C4")
    cap.Move(pcbnew.VECTOR2I(pcbnew.FromMM(-1.5), 0))


def _break_crystal(board) -> None:
    _find_track(board, "XTAL2").SetLayer(pcbnew.B_Cu)


def _break_silkscreen(board) -> None:
    ref = board.FindFootprintByReference("R9").Reference()
    ref.SetTextSize(pcbnew.VECTOR2I(pcbnew.FromMM(0.8), pcbnew.FromMM(0.8)))


def _break_labels(board) -> None:
    texts = [t for t in board.GetDrawings() if t.GetClass() == "PCB_TEXT"]
    label = next(t for t in texts if t.GetText() == "SDA")
    board.Remove(label)


def _break_plane(board) -> None:
    # a bottom track right across the board cuts the plane in two
    track = pcbnew.PCB_TRACK(board)
    track.SetStart(pcbnew.VECTOR2I(pcbnew.FromMM(74.2), pcbnew.FromMM(100.1)))
    track.SetEnd(pcbnew.VECTOR2I(pcbnew.FromMM(125.8), pcbnew.FromMM(100.1)))
    track.SetWidth(pcbnew.FromMM(0.25))
    track.SetLayer(pcbnew.B_Cu)
    track.SetNet(board.FindNet("SDA"))
    board.Add(track)
    pcbnew.ZONE_FILLER(board).Fill(board.Zones())


BREAKS = {
    check_supply_copper: (_break_supply, "VSERVO_A track 0.60 < 1.33"),
    check_hole_keepouts: (_break_keepout, "SERVO1 PCB_VIA within the keepout at -15"),
    check_decoupling: (_break_decoupling, "C4 "),
    check_crystal: (_break_crystal, "XTAL2 leaves the top layer"),
    check_silkscreen: (_break_silkscreen, "'R9' 0.80 mm / 0.15 mm"),
    check_connector_labels: (_break_labels, "J13.3 has no 'SDA' beside it"),
    check_ground_plane: (_break_plane, "ground plane in 2 pieces"),
}


@pytest.mark.parametrize("check", CHECKS, ids=lambda c: c.__name__)
def test_check_reports_a_broken_copy(board_copy, check):
    board, path = board_copy
    breaker, expected = BREAKS[check]
    breaker(board)
    pcbnew.SaveBoard(str(path), board)
    problems = check(_load(path))  # re-read: the check sees what the file holds
    assert any(p.startswith(expected) for p in problems), problems


def test_supply_check_reports_current_through_a_passive(board_copy):
    board, path = board_copy
    _break_supply_through_passive(board)
    pcbnew.SaveBoard(str(path), board)
    assert "C11.1 is on the trunk (2 paths), not a stub" in check_supply_copper(_load(path))


@pytest.mark.slow
def test_kicad_drc_enforces_the_design_rules(board_copy, tmp_path):
    """kicad-cli's DRC itself (with the project's .kicad_dru) fails each break."""
    from hormodular.pcb.kicad import run_drc

    board, path = board_copy
    _break_supply(board)
    _break_keepout(board)
    _break_silkscreen(board)
    pcbnew.SaveBoard(str(path), board)
    report = run_drc(path, tmp_path / "drc.json", schematic_parity=False)
    found = {(v.type, v.description) for v in report.violations}

    def reported(kind: str, rule: str) -> bool:
        return any(t == kind and rule in d for t, d in found)

    assert reported("track_width", "min width 1.4000 mm; actual 0.6000 mm"), found
    assert reported("hole_clearance", "mounting hole keepout"), found
    assert reported("text_height", "Silkscreen text size"), found
