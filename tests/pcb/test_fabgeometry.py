"""The shapes the fab check builds from gerbonara's primitives, against hand calculation."""

from __future__ import annotations

import math

import pytest
from gerbonara import graphic_primitives as gp

from hormodular.cad import load_pcb
from hormodular.pcb import PcbError
from hormodular.pcb.fabcheck import BoardSpec, SchematicNetlist, check_fab_package
from hormodular.pcb.fabgeometry import arc_points, primitive_shape


def test_arc_points_follow_the_direction_asked():
    # a quarter circle of radius 2 counter-clockwise, three quarters clockwise
    ccw = arc_points(2, 0, 0, 2, 0, 0, clockwise=False)
    cw = arc_points(2, 0, 0, 2, 0, 0, clockwise=True)
    for points in (ccw, cw):
        assert all(math.hypot(x, y) == pytest.approx(2) for x, y in points)
    assert all(x >= -1e-9 and y >= -1e-9 for x, y in ccw)
    assert min(y for _, y in cw) == pytest.approx(-2, abs=0.01)


def test_primitive_areas_match_hand_calculation():
    assert primitive_shape(gp.Circle(0, 0, 1.5)).area == pytest.approx(math.pi * 1.5**2, rel=1e-3)
    rectangle = primitive_shape(gp.Rectangle(1, 1, 2, 0.5, math.pi / 6))
    assert rectangle.area == pytest.approx(1.0) and rectangle.centroid.x == pytest.approx(1)
    # a 0.2 mm line 3 mm long with round ends
    line = primitive_shape(gp.Line(0, 0, 3, 0, 0.2))
    assert line.area == pytest.approx(3 * 0.2 + math.pi * 0.1**2, rel=1e-3)


def test_unreadable_package_is_a_clear_error(tmp_path):
    bad = tmp_path / "hormodular-fab.zip"
    bad.write_text("not a zip")
    board = BoardSpec.from_pcb(load_pcb("skymega"))
    with pytest.raises(PcbError, match="gerbonara cannot read the fab package"):
        check_fab_package(
            bad, tmp_path / "pos.csv", board=board, netlist=SchematicNetlist({}, frozenset())
        )
