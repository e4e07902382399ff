"""Silkscreen of the board: pin names, power-input marks and reference designators.

Runs inside the layout child process (KiCad's ``pcbnew`` module is passed in). Every text
is ``TEXT_HEIGHT_MM`` high with a ``TEXT_STROKE_MM`` stroke, the common fab minimum (the
design rules make DRC check it). Coordinates are KiCad page mm (y down).
"""

from __future__ import annotations

from typing import Any

from hormodular.pcb.circuit import Circuit
from hormodular.pcb.outline import BoardOutline
from hormodular.pcb.router import RouteResult

#: Silkscreen text height and stroke (mm).
TEXT_HEIGHT_MM = 1.0
TEXT_STROKE_MM = 0.15
#: Gap between a pad and its pin name (mm).
LABEL_GAP_MM = 0.3
#: Widest name written across a row of 2.54 mm pins; longer ones read along the pin (mm).
MAX_ROW_LABEL_WIDTH_MM = 2.0
#: Board centre on KiCad's page (the layout's origin).
ORIGIN = (100.0, 100.0)

Box = tuple[float, float, float, float]


def _box(pcbnew: Any, box: Any, grow: float = 0.0) -> Box:
    x0, y0 = pcbnew.ToMM(box.GetX()), pcbnew.ToMM(box.GetY())
    return (
        x0 - grow,
        y0 - grow,
        x0 + pcbnew.ToMM(box.GetWidth()) + grow,
        y0 + pcbnew.ToMM(box.GetHeight()) + grow,
    )


def _overlap(a: Box, b: Box) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def _point(pcbnew: Any, x: float, y: float) -> Any:
    return pcbnew.VECTOR2I(pcbnew.FromMM(x), pcbnew.FromMM(y))


def _style(pcbnew: Any, text: Any) -> None:
    text.SetTextSize(pcbnew.VECTOR2I(pcbnew.FromMM(TEXT_HEIGHT_MM), pcbnew.FromMM(TEXT_HEIGHT_MM)))
    text.SetTextThickness(pcbnew.FromMM(TEXT_STROKE_MM))
    text.SetKeepUpright(True)


def _board_text(pcbnew: Any, board: Any, value: str, x: float, y: float, angle: float) -> Any:
    text = pcbnew.PCB_TEXT(board)
    text.SetText(value)
    text.SetLayer(pcbnew.F_SilkS)
    _style(pcbnew, text)
    text.SetTextAngleDegrees(angle)
    text.SetPosition(_point(pcbnew, x, y))
    board.Add(text)
    return text


def place_labels(pcbnew: Any, board: Any, circuit: Circuit, outline: BoardOutline) -> None:
    """Pin names beside the pads of every part with ``pin_labels``, then the free texts.

    A name sits ``LABEL_GAP_MM`` beyond the part's pads and silkscreen outline on its label
    side; a name beside a row of pins (side ``above``/``below``) wider than
    ``MAX_ROW_LABEL_WIDTH_MM`` reads vertically so it fits the 2.54 mm pitch.
    """
    footprints = {fp.GetReference(): fp for fp in board.GetFootprints()}
    for part in circuit.parts:
        if not part.pin_labels:
            continue
        fp = footprints[part.reference]
        pads = {pad.GetNumber(): pad for pad in fp.Pads() if pad.GetNumber()}
        silk = [
            _box(pcbnew, item.GetBoundingBox())
            for item in fp.GraphicalItems()
            if item.GetLayer() == pcbnew.F_SilkS
        ]
        sides = part.label_side.split("+")
        for number, name in zip(sorted(pads, key=int), part.pin_labels, strict=False):
            pad = pads[number]
            side = sides[(int(number) + 1) % len(sides)] if len(sides) > 1 else sides[0]
            pad_box = _box(pcbnew, pad.GetBoundingBox())
            cx, cy = (pad_box[0] + pad_box[2]) / 2, (pad_box[1] + pad_box[3]) / 2
            if silk:  # beyond the part's own silkscreen outline
                pad_box = (
                    min(pad_box[0], *(o[0] for o in silk)),
                    min(pad_box[1], *(o[1] for o in silk)),
                    max(pad_box[2], *(o[2] for o in silk)),
                    max(pad_box[3], *(o[3] for o in silk)),
                )
            text = _board_text(pcbnew, board, name, cx, cy, 0)
            box = _box(pcbnew, text.GetBoundingBox())
            if side in ("above", "below") and box[2] - box[0] > MAX_ROW_LABEL_WIDTH_MM:
                text.SetTextAngleDegrees(90)  # reads along the pin, fits the pitch
                box = _box(pcbnew, text.GetBoundingBox())
            half_w, half_h = (box[2] - box[0]) / 2, (box[3] - box[1]) / 2
            x, y = {
                "left": (pad_box[0] - LABEL_GAP_MM - half_w, cy),
                "right": (pad_box[2] + LABEL_GAP_MM + half_w, cy),
                "above": (cx, pad_box[1] - LABEL_GAP_MM - half_h),
                "below": (cx, pad_box[3] + LABEL_GAP_MM + half_h),
            }[side]
            text.SetPosition(_point(pcbnew, x, y))
    for item in circuit.silk_texts:
        _board_text(pcbnew, board, item.text, ORIGIN[0] + item.x_mm, ORIGIN[1] - item.y_mm,
                    item.rotation_deg)  # fmt: skip


def _candidates(court: Box) -> list[tuple[float, float, float]]:
    """Text centres (and angles) around a courtyard, nearest first."""
    cx, cy = (court[0] + court[2]) / 2, (court[1] + court[3]) / 2
    spots: list[tuple[float, float, float]] = [(cx, cy, 0)]  # inside big parts
    for gap in (0.15, 0.6, 1.1):
        for along in (0.0, -0.5, 0.5, -1.0, 1.0):
            x = cx + along * (court[2] - court[0]) / 2
            y = cy + along * (court[3] - court[1]) / 2
            spots += [
                (x, court[1] - gap - 0.6, 0),
                (x, court[3] + gap + 0.6, 0),
                (court[0] - gap - 0.6, y, 90),
                (court[2] + gap + 0.6, y, 90),
                (court[0] - gap - 1.4, y, 0),
                (court[2] + gap + 1.4, y, 0),
            ]
    return spots


def place_references(
    pcbnew: Any, board: Any, outline: BoardOutline, result: RouteResult
) -> list[str]:
    """Put each reference on the top silkscreen next to its part, clear of pads and texts.

    Tries spots around the courtyard; a reference that fits nowhere on the top goes to the
    bottom silkscreen under its part (mirrored, clear of the through-hole pads there), so
    every designator stays visible. Returns the references on the bottom.
    """
    parts = [fp for fp in board.GetFootprints() if not fp.GetReference().startswith("H")]
    pads = [
        _box(pcbnew, pad.GetBoundingBox(), 0.2)
        for fp in board.GetFootprints()
        for pad in fp.Pads()
        if pad.IsOnLayer(pcbnew.F_Mask)
    ]
    bottom_pads = [
        _box(pcbnew, pad.GetBoundingBox(), 0.2)
        for fp in board.GetFootprints()
        for pad in fp.Pads()
        if pad.IsOnLayer(pcbnew.B_Mask)
    ]
    courts = {
        fp.GetReference(): _box(pcbnew, fp.GetCourtyard(pcbnew.F_CrtYd).BBox()) for fp in parts
    }
    silk = [
        _box(pcbnew, item.GetBoundingBox(), 0.15)
        for fp in board.GetFootprints()
        for item in fp.GraphicalItems()
        if item.GetLayer() == pcbnew.F_SilkS
    ]
    silk += [
        _box(pcbnew, item.GetBoundingBox(), 0.15)
        for item in board.GetDrawings()
        if item.GetLayer() == pcbnew.F_SilkS
    ]
    half = outline.side_mm / 2 - 0.6
    holes = [(ORIGIN[0] + x, ORIGIN[1] - y, d / 2 + 0.4) for x, y, d in outline.holes]
    placed: list[Box] = []
    placed_bottom: list[Box] = []
    on_bottom: list[str] = []

    def free(box: Box, copper: list[Box], taken: list[Box], graphics: list[Box]) -> bool:
        inside = all(abs(v - o) < half for v, o in zip(box, ORIGIN * 2, strict=True))
        clear_holes = all(
            not _overlap(box, (hx - r, hy - r, hx + r, hy + r)) for hx, hy, r in holes
        )
        return (
            inside
            and clear_holes
            and not any(_overlap(box, p) for p in copper)
            and not any(_overlap(box, g) for g in graphics)
            and not any(_overlap(box, t) for t in taken)
        )

    for fp in sorted(parts, key=lambda f: f.GetReference()):
        ref = fp.Reference()
        _style(pcbnew, ref)
        court = courts[fp.GetReference()]
        for x, y, angle in _candidates(court):
            ref.SetTextAngleDegrees(angle)
            ref.SetPosition(_point(pcbnew, x, y))
            box = _box(pcbnew, ref.GetBoundingBox(), 0.1)
            if free(box, pads, placed, silk):
                placed.append(box)
                break
        else:
            ref.SetLayer(pcbnew.B_SilkS)
            ref.SetMirrored(True)
            cx, cy = (court[0] + court[2]) / 2, (court[1] + court[3]) / 2
            for x, y, angle in [(cx, cy, 0), (cx, cy, 90), *_candidates(court)]:
                ref.SetTextAngleDegrees(angle)
                ref.SetPosition(_point(pcbnew, x, y))
                box = _box(pcbnew, ref.GetBoundingBox(), 0.1)
                if free(box, bottom_pads, placed_bottom, []):
                    placed_bottom.append(box)
                    break
            on_bottom.append(fp.GetReference())
    return on_bottom
