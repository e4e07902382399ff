"""The board's parts list and the bom/ catalog agree: every line has a price."""

from __future__ import annotations

from hormodular.bom.catalog import load_catalog
from hormodular.bom.sources import pcb_board_parts
from hormodular.pcb import board_bom

# Parts this board uses instead of the thesis' (appendix A line -> our MPN); the catalog
# prices them as the part they replace.
SUBSTITUTES = {"1.2.16": "OS102011MS2QN1", "1.2.17": "TSW-103-07-G-D"}


def test_every_board_line_is_priced_by_the_catalog():
    catalog = load_catalog()
    lines = board_bom()
    parts = pcb_board_parts(lines, catalog)  # raises naming the first unpriced line
    names = " ".join(part.name for part in parts)
    for line in lines:
        if line.thesis_line in SUBSTITUTES:
            assert line.mpn == SUBSTITUTES[line.thesis_line]
            assert f"{line.mpn} ({line.reference})" in names


def test_header_pins_fit_the_strips_the_catalog_buys():
    pins = sum(line.pins * line.quantity for line in board_bom())
    assert pins == 40  # 8 servo x 3 + FTDI 6 + I2C 4 + Bluetooth 6: two 36-pin strips
