"""Hardware lines come from the CAD's fastener list (the fastener audit), each saying where from."""

from __future__ import annotations

import json
from collections import Counter

import pytest

from hormodular.bom import bom_report
from hormodular.bom.compose import RobotFacts, link_fasteners
from hormodular.bom.errors import BomError
from hormodular.bom.sources import cad_facts_from_parts


def _screw_id(entry: dict) -> str:
    return f"{entry['kind']}-{entry['size'].lower()}x{entry['length_mm']:g}"


@pytest.mark.parametrize("servo", ["futaba3003s", "towerpro-sg90"])
def test_hardware_lines_count_the_cad_fasteners_of_the_robot(servo, parts_json):
    report = bom_report("MultiDof-7-tripod", servo=servo, parts_json=parts_json[servo])
    entries = json.loads(parts_json[servo].read_text())["fasteners"]
    # MultiDof-7-tripod (robot file): 7 modules; links right-back, back-back, left-back
    # and three front-back.
    faces = Counter({0: 3, 1: 1, 2: 1, 3: 1})
    expected: Counter[str] = Counter()
    for entry in entries:
        times = 7 if entry.get("connector") is None else faces[entry["connector"]]
        expected[_screw_id(entry)] += times
    got: Counter[str] = Counter()
    for line in report.priced.lines:
        if line.item_id.startswith(("iso7380-", "iso4762-", "iso7045-", "iso7049-")):
            got[line.item_id] += int(line.quantity)
            # Each line names the CAD positions its count comes from.
            assert "CAD fasteners" in line.basis
    assert got == expected


def test_a_link_between_two_faces_without_a_back_is_refused(parts_json):
    data = json.loads(parts_json["futaba3003s"].read_text())
    cad = cad_facts_from_parts(data, servo="futaba3003s", source="parts.json")
    robot = RobotFacts("odd", 2, 1, 2, links=((0, 1),))
    from hormodular.bom.catalog import load_catalog

    with pytest.raises(BomError) as caught:
        link_fasteners(robot, cad, load_catalog())
    assert "back face" in caught.value.message
