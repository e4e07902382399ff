"""Each joint's collision-free range with the others at zero (the fastener audit)."""

from __future__ import annotations

import json

import pytest

from hormodular.cad import load_servo
from hormodular.cli import main
from hormodular.robots import load_robot
from hormodular.sim.joint_ranges import joint_ranges


@pytest.mark.slow
def test_the_legs_of_multidof_11_2_limit_joint_1_as_the_audit_found():
    ranges = {
        r.joint: r for r in joint_ranges(load_robot("MultiDof-11-2"), load_servo("futaba3003s"))
    }
    # The fastener audit: bending joint 1 alone makes modules 7 and 9 collide from
    # ±33°. Only joint 1 is limited; every other joint swings its full ±90°.
    limited = {name for name, r in ranges.items() if (r.lower_deg, r.upper_deg) != (-90, 90)}
    assert limited == {"joint1"}
    joint1 = ranges["joint1"]
    assert 28 <= -joint1.lower_deg <= 36 and 28 <= joint1.upper_deg <= 36
    stoppers = {module for pair in joint1.stopped_by for name in pair for module in [name]}
    assert any(name.startswith(("m7_", "m9_")) for name in stoppers)


@pytest.mark.slow
def test_a_straight_snake_swings_every_joint_fully(capsys):
    # Two straight chains meeting at one bent hinge cannot touch: full range everywhere.
    assert main(["robots", "--check", "Kusanagi-3", "--sweep", "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["name"] == "Kusanagi-3" and len(record["joints"]) == 3
    for joint in record["joints"]:
        assert (joint["lower_deg"], joint["upper_deg"]) == (-90.0, 90.0)
        assert joint["stopped_by"] == [None, None]
