"""Fasteners as CAD parts (the fastener audit), checked independently of the code that places them.

The fastener solids are rebuilt here from the parts.json entries alone (plain
manifold3d cylinders and hexagons, sized from the entry and from ISO dimensions
typed in below), turned with the hinge in sampled steps (not the planner's hull
sweep) and intersected with every part of the other link; the standard lengths and
thread cores are the ISO 888 / ISO 1478 values, not the project's table.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from manifold3d import Manifold

from hormodular.cad import REPYModule, load_pcb, load_servo
from hormodular.cad.parts import horn_solid

from .solids import cylinder_along, diameter, entry_solid

#: ISO 888 preferred lengths (mm) of metric screws up to 30 mm, ISO 1478 of ST screws.
ISO_888_LENGTHS = {3, 4, 5, 6, 8, 10, 12, 14, 16, 20, 25, 30}
ISO_1478_LENGTHS = {4.5, 6.5, 9.5, 13, 16, 19, 22, 25}
#: ISO 1478 thread core (minor) diameters and pitches of ST screws; ISO 261 pitches.
ST_CORE_MM = {"ST2.2": 1.63, "ST2.9": 2.18}
PITCH_MM = {"M2": 0.4, "M2.5": 0.45, "M3": 0.5, "ST2.2": 0.8, "ST2.9": 1.1}
ENTRY_KEYS = {
    "name",
    "kind",
    "size",
    "length_mm",
    "head_diameter_mm",
    "head_height_mm",
    "link",
    "origin_mm",
    "axis",
    "self_tapping",
    "nut",
    "washer",
}
SWEEP_DEG = range(-90, 91, 6)


@pytest.fixture
def built(module_build):
    module, _, document = module_build
    return module, document


def _module_box(module: REPYModule) -> Manifold:
    """Everything inside the module's outline (connector screws reach into the partner)."""
    s, a, half = module.side_connector_offset_mm, module.axis_to_end_mm, module.cross_section_mm
    half_x = max(s, half / 2)
    return Manifold.cube([2 * half_x, 2 * a, half]).translate([-half_x, -a, -half / 2])


def test_parts_json_lists_every_fastener_position_in_the_issue_schema(built):
    module, document = built
    entries = document["fasteners"]
    servo = module.servo
    names = [e["name"] for e in entries]
    # Tab screws: one per tab hole of the servo; one pivot; four per connector face.
    assert sum(n.startswith("tab-") for n in names) == servo.hole_count
    assert names.count("pivot") == 1
    for connector in range(4):
        assert sum(e.get("connector") == connector for e in entries) == 4
    for entry in entries:
        assert ENTRY_KEYS <= set(entry) <= ENTRY_KEYS | {"connector"}, entry["name"]
        assert entry["link"] in ("lower", "upper")
        assert np.linalg.norm(entry["axis"]) == pytest.approx(1.0)
        assert len(entry["origin_mm"]) == 3
        lengths = ISO_1478_LENGTHS if entry["self_tapping"] else ISO_888_LENGTHS
        assert entry["length_mm"] in lengths, entry
        assert entry["self_tapping"] == entry["size"].startswith("ST")
        if entry["self_tapping"]:
            assert entry["nut"] is None
        if entry["nut"] is not None:
            assert set(entry["nut"]) == {"size", "across_flats_mm", "height_mm", "origin_mm"}
            assert entry["nut"]["size"] == entry["size"]


def test_tab_screws_pass_the_servo_tab_holes(built):
    module, document = built
    for entry in document["fasteners"]:
        if entry["name"].startswith("tab-"):
            # The servo's own tab hole (Futaba Ø4.5, SG90 Ø2.2) must pass the screw.
            assert diameter(entry["size"]) <= 2 * module.servo.hole_radius_mm
            assert entry["nut"] is not None


def test_thread_engagement_rules_hold_from_the_entries_alone(built):
    module, document = built
    layout = module.layout
    for entry in document["fasteners"]:
        name, d = entry["name"], diameter(entry["size"])
        axis = np.array(entry["axis"])
        tip = np.array(entry["origin_mm"]) + axis * entry["length_mm"]
        if entry["nut"] is not None:
            # The tip reaches at least the nut's outer face.
            far_face = np.array(entry["nut"]["origin_mm"]) + axis * entry["nut"]["height_mm"]
            assert np.dot(tip - far_face, axis) >= -1e-6, name
        elif entry["self_tapping"]:
            # Length cut into the receiving wall (from the face inward), less one pitch.
            face = np.array(module.connector_frames()[entry["connector"]].origin_mm)
            into_wall = np.dot(tip - face, axis)
            if entry["connector"] == 1:
                wall = module.side_connector_offset_mm - layout.horn_ear_x_mm[0]
            elif entry["connector"] == 3:
                wall = layout.upper_pivot_ear_x_mm[1] + module.side_connector_offset_mm
            else:
                wall = layout.wall_mm
            engaged = min(into_wall, wall) - PITCH_MM[entry["size"]]
            assert engaged >= 1.0 * d - 1e-6, (name, engaged)
        else:
            assert name == "pivot"
            threaded = layout.upper_pivot_ear_x_mm[1] - entry["origin_mm"][0]
            assert threaded >= 3 * PITCH_MM[entry["size"]] - 1e-6


def test_fastener_solids_swept_with_the_hinge_touch_no_other_part(built):
    module, document = built
    servo = module.servo_solid()
    horns = [horn_solid(module.layout, module.servo.horn(h)) for h in module.horns]
    links = {
        "lower": module.lower() + servo,
        "upper": module.upper(),
    }
    for horn in horns:
        links["upper"] = links["upper"] + horn
    box = _module_box(module)
    entries = document["fasteners"]
    turns = _nut_turns(module, entries)
    solids = {e["name"]: entry_solid(e, nut_turn=turns[e["name"]]) ^ box for e in entries}
    targets = {}
    for link, target in links.items():
        for other in entries:
            if other["link"] == link:
                target = target + solids[other["name"]]
        targets[link] = target
    worst = math.inf
    for entry in entries:
        solid = solids[entry["name"]]
        others = targets["upper" if entry["link"] == "lower" else "lower"]
        for angle in SWEEP_DEG:
            # The fastener turns with its link: the upper half by +angle about X.
            turn = float(angle) if entry["link"] == "upper" else -float(angle)
            moved = solid.rotate([turn, 0.0, 0.0])
            overlap = (moved ^ others).volume()
            assert overlap < 1e-3, (entry["name"], angle, overlap)
            if entry["name"] != "pivot":  # the pivot's shank runs in its bearing
                worst = min(worst, moved.min_gap(others, 1.0))
    # The planner demands 0.2 mm over the continuous sweep; sampled it is at least that.
    assert worst >= 0.2 - 1e-3


def _own_shank_radius(entry: dict) -> float:
    if entry["self_tapping"]:
        # The thread cuts into its pilot; its core must fit the pilot hole.
        return ST_CORE_MM[entry["size"]] / 2 - 0.03
    if entry["name"] == "pivot":
        return diameter(entry["size"]) / 2 - 0.25  # threads into its tapped hole
    return diameter(entry["size"]) / 2 - 0.03


def _nut_turns(module: REPYModule, entries: list[dict]) -> dict[str, float]:
    """A turn of each nut (degrees, 0..55) at which it touches only its own hole's faces.

    A hexagon nut can be turned on its screw before it is tightened; some must be (a
    tab nut has 0.25 mm beside the servo body with its flats toward it).
    """
    own = {"lower": module.lower() + module.servo_solid(), "upper": module.upper()}
    box = _module_box(module)
    turns = {}
    for entry in entries:
        turns[entry["name"]] = 0.0
        if entry["nut"] is None:
            continue
        for turn in range(0, 60, 5):
            solid = entry_solid(entry, shank_radius=_own_shank_radius(entry), nut_turn=turn) ^ box
            if (solid ^ own[entry["link"]]).volume() < 0.01:
                turns[entry["name"]] = float(turn)
                break
        else:
            raise AssertionError(f"{entry['name']}: no turn of the nut fits")
    return turns


def test_fasteners_touch_only_their_own_holes_at_zero_angle(built):
    module, document = built
    own = {"lower": module.lower() + module.servo_solid(), "upper": module.upper()}
    box = _module_box(module)
    turns = _nut_turns(module, document["fasteners"])
    for entry in document["fasteners"]:
        solid = (
            entry_solid(entry, shank_radius=_own_shank_radius(entry), nut_turn=turns[entry["name"]])
            ^ box
        )
        # Head, nut and washer only sit on faces; the shank only fills its own hole.
        overlap = (solid ^ own[entry["link"]]).volume()
        assert overlap < 0.01, (entry["name"], overlap)


def test_fasteners_of_one_link_leave_each_other_room(built):
    # Before the SG90 module was stretched its front-base nuts sat on the side screws
    # at y = 19.5 (4.9 and 17.9 mm³ of overlap): fasteners of one link must part too.
    module, document = built
    box = _module_box(module)
    turns = _nut_turns(module, document["fasteners"])
    solids = {
        e["name"]: entry_solid(e, nut_turn=turns[e["name"]]) ^ box for e in document["fasteners"]
    }
    entries = document["fasteners"]
    for i, first in enumerate(entries):
        for second in entries[i + 1 :]:
            if first["link"] != second["link"]:
                continue
            a, b = solids[first["name"]], solids[second["name"]]
            assert (a ^ b).volume() < 1e-3, (first["name"], second["name"])
            assert a.min_gap(b, 1.0) >= 0.2 - 1e-3, (first["name"], second["name"])


def test_every_self_tapping_thread_has_plastic_all_round(built):
    # A self-tapping screw holds only where there is plastic round its thread. The
    # rule is one diameter of full thread past the partner's wall and any washer (the
    # first pitch is not full), so over that length a 0.8 mm ring outside the thread's
    # major diameter must be solid. On the old SG90 module the side holes at y = 19.5
    # ran through the notch behind the front base: their rings were 0 % solid.
    module, document = built
    own = {"lower": module.lower(), "upper": module.upper()}
    for entry in document["fasteners"]:
        if not entry["self_tapping"] or "connector" not in entry:
            continue
        axis = np.array(entry["axis"], float)
        spacer = entry["washer"]["thickness_mm"] if entry["washer"] else 0.0
        past = spacer + module.layout.wall_mm + PITCH_MM[entry["size"]]
        start = np.array(entry["origin_mm"], float) + axis * past
        length = diameter(entry["size"])
        major = length / 2
        ring = cylinder_along(start, axis, length, major + 0.8) - cylinder_along(
            start, axis, length, major
        )
        solid = (ring ^ own[entry["link"]]).volume() / ring.volume()
        assert solid > 0.99, (entry["name"], solid)


def test_every_fastener_of_the_sg90_is_sized_for_it():
    module = REPYModule(load_servo("towerpro-sg90"), load_pcb("skymega-mini"))
    by_name = {f.name: f for f in module.fasteners()}
    # The SG90's Ø2.2 mm tab holes take M2 screws, not M3 (the fastener audit).
    assert by_name["tab-0"].screw.size == "M2"
    assert by_name["tab-1"].screw.size == "M2"


def test_the_sampled_sweep_finds_the_audit_s_colliding_connector_screw():
    # Negative control (the fastener audit): an M3×16 with a nut behind the right face
    # at y = -15 hits the servo case when the hinge turns (the audit: +8…+84°).
    module = REPYModule(load_servo("futaba3003s"))
    s = module.side_connector_offset_mm
    inner = module.layout.horn_ear_x_mm[0]
    entry = {
        "size": "M3",
        "length_mm": 16.0,
        "head_diameter_mm": 5.5,
        "head_height_mm": 3.0,
        "origin_mm": [s + module.layout.wall_mm, -15.0, -15.0],
        "axis": [-1.0, 0.0, 0.0],
        "washer": None,
        "nut": {
            "size": "M3",
            "across_flats_mm": 5.5,
            "height_mm": 2.4,
            "origin_mm": [inner, -15.0, -15.0],
        },
    }
    solid = entry_solid(entry) ^ _module_box(module)
    holder = module.lower() + module.servo_solid()
    hits = [a for a in SWEEP_DEG if (solid.rotate([float(a), 0, 0]) ^ holder).volume() > 1e-3]
    assert hits and min(abs(a) for a in hits) < 30


@pytest.mark.parametrize("servo_name", ["futaba3003s", "towerpro-sg90"])
def test_horns_and_heads_stay_below_their_connector_faces(servo_name):
    # Issue #21, item 5: the SG90 horn stood 0.17 mm proud of the right face.
    module = REPYModule(load_servo(servo_name))
    s = module.side_connector_offset_mm
    for horn in module.horns:
        top = horn_solid(module.layout, module.servo.horn(horn)).bounding_box()[3]
        assert top <= s + 1e-6, (horn, top - s)
    pivot = next(f for f in module.fasteners() if f.name == "pivot")
    head_top = pivot.origin_mm[0] - pivot.screw.head_height_mm
    assert head_top >= -s + 0.1  # sunk at least 0.1 mm below the left face
