"""Servo and board descriptions: built-ins, user files, and one error per bad field."""

from __future__ import annotations

import copy
import re
from pathlib import Path

import pytest
import yaml

from hormodular.cad import (
    PcbSpecError,
    ServoSpecError,
    builtin_pcbs,
    builtin_servos,
    load_pcb,
    load_servo,
)


def _futaba_mapping() -> dict:
    """A complete, valid servo file mapping (Futaba values from the digest)."""
    return {
        "name": "test-servo",
        "body": {"width_mm": 20.5, "length_mm": 40.5, "height_mm": 37.7},
        "tabs": {"height_mm": 26.6, "length_mm": 20.0, "width_mm": 7.5, "thickness_mm": 4.0},
        "holes": {"count": 4, "radius_mm": 2.25, "x_mm": 5.0, "y_mm": 3.0},
        "shaft": {"height_mm": 4.3, "radius_mm": 3.0, "y_mm": 30.0},
        "horn_distance_mm": 4.2,
        "mass_g": 37.2,
        "stall_torque_nm": 0.4,
        "no_load_speed_rad_s": 4.55,
        "horns": [
            {
                "name": "round",
                "arms": 0,
                "top_height_mm": 2.2,
                "top_radius_mm": 10.5,
                "hub_height_mm": 4.1,
                "hub_radius_mm": 4.05,
            },
            {
                "name": "2-arm",
                "arms": 2,
                "top_height_mm": 2.2,
                "top_radius_mm": 6.25,
                "hub_height_mm": 4.1,
                "hub_radius_mm": 4.05,
                "arm_length_mm": 16.5,
                "arm_tip_radius_mm": 2.5,
            },
        ],
    }


def _write(tmp_path: Path, data: dict, name: str = "servo.yaml") -> Path:
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    return path


def test_builtins_are_listed_and_load_with_digest_values():
    assert builtin_servos() == ["futaba3003s", "towerpro-sg90"]
    assert builtin_pcbs() == ["skymega", "skymega-mini"]
    futaba = load_servo("futaba3003s")
    # Digest table: 20.5 x 40.5 x 37.7, tabs 26.6/20/7.5/4, holes 4 x r2.25 at ±5, 3.
    assert (futaba.body_width_mm, futaba.body_length_mm, futaba.body_height_mm) == (
        20.5,
        40.5,
        37.7,
    )
    assert (
        futaba.tab_height_mm,
        futaba.tab_length_mm,
        futaba.tab_width_mm,
        futaba.tab_thickness_mm,
    ) == (26.6, 20.0, 7.5, 4.0)
    assert (futaba.hole_count, futaba.hole_radius_mm, futaba.hole_x_mm) == (4, 2.25, 5.0)
    assert (futaba.shaft_height_mm, futaba.shaft_radius_mm, futaba.shaft_y_mm) == (4.3, 3, 30)
    assert futaba.horn("round").top_radius_mm == 10.5
    assert futaba.horn_names[0] == "round" and len(futaba.horns) == 4
    sg90 = load_servo("towerpro-sg90")
    assert sg90.horn_names == ["1-arm", "2-arm", "4-arm"]
    assert sg90.mass_g == 9.0
    skymega = load_pcb("skymega")
    assert skymega.side_mm == 52.0
    assert sorted(skymega.holes) == sorted(
        (x, y, 3.0) for x in (-15.0, 15.0) for y in (-15.0, 15.0)
    )
    assert skymega.corner_radius_mm == pytest.approx(52 / 20)
    assert load_pcb("skymega-mini").side_mm == 35.0


def test_servo_dataclasses_are_frozen():
    servo = load_servo("futaba3003s")
    with pytest.raises(AttributeError):
        servo.mass_g = 1.0
    with pytest.raises(AttributeError):
        load_pcb("skymega").side_mm = 1.0


def test_servo_file_yaml_and_toml(tmp_path):
    servo = load_servo(_write(tmp_path, _futaba_mapping()))
    assert servo.name == "test-servo" and servo.horn_names == ["round", "2-arm"]
    toml = tmp_path / "s.toml"
    toml.write_text(
        'name = "toml-servo"\nhorn_distance_mm = 4.2\nmass_g = 37.2\nstall_torque_nm = 0.4\n'
        "no_load_speed_rad_s = 4.55\n"
        "[body]\nwidth_mm = 20.5\nlength_mm = 40.5\nheight_mm = 37.7\n"
        "[tabs]\nheight_mm = 26.6\nlength_mm = 20.0\nwidth_mm = 7.5\nthickness_mm = 4.0\n"
        "[holes]\ncount = 4\nradius_mm = 2.25\nx_mm = 5.0\ny_mm = 3.0\n"
        "[shaft]\nheight_mm = 4.3\nradius_mm = 3.0\ny_mm = 30.0\n"
        '[[horns]]\nname = "round"\narms = 0\ntop_height_mm = 2.2\ntop_radius_mm = 10.5\n'
        "hub_height_mm = 4.1\nhub_radius_mm = 4.05\n",
        encoding="utf-8",
    )
    assert load_servo(toml).name == "toml-servo"


def _drop(data: dict, section: str, key: str) -> None:
    del data[section][key]


# (field named in the error, how to break a valid file)
BAD_SERVO_FIELDS = [
    ("name", lambda d: d.update(name="Bad Name!")),
    ("body.width_mm", lambda d: d["body"].update(width_mm=-20.5)),
    ("body.length_mm", lambda d: _drop(d, "body", "length_mm")),
    ("body.height_mm", lambda d: d["body"].update(height_mm="tall")),
    ("body.depth_mm", lambda d: d["body"].update(depth_mm=3.0)),
    ("tabs.height_mm", lambda d: d["tabs"].update(height_mm=36.0)),
    ("tabs.length_mm", lambda d: d["tabs"].update(length_mm=5.0)),
    ("tabs.width_mm", lambda d: d["tabs"].update(width_mm=0.0)),
    ("tabs.thickness_mm", lambda d: d["tabs"].update(thickness_mm=-4.0)),
    ("holes.count", lambda d: d["holes"].update(count=3)),
    ("holes.radius_mm", lambda d: d["holes"].update(radius_mm=0.0)),
    ("holes.y_mm", lambda d: d["holes"].update(y_mm=6.5)),
    ("holes.x_mm", lambda d: d["holes"].update(x_mm=9.0)),
    ("shaft.radius_mm", lambda d: d["shaft"].update(radius_mm=11.0)),
    ("shaft.y_mm", lambda d: d["shaft"].update(y_mm=45.0)),
    ("shaft.height_mm", lambda d: _drop(d, "shaft", "height_mm")),
    ("horn_distance_mm", lambda d: d.update(horn_distance_mm=-1.0)),
    ("mass_g", lambda d: d.update(mass_g=0)),
    ("stall_torque_nm", lambda d: d.update(stall_torque_nm="strong")),
    ("no_load_speed_rad_s", lambda d: d.pop("no_load_speed_rad_s")),
    ("horns", lambda d: d.update(horns=[])),
    ("horns[0].hub_height_mm", lambda d: d["horns"][0].update(hub_height_mm=5.0)),
    ("horns[0].top_radius_mm", lambda d: d["horns"][0].update(top_radius_mm=3.0)),
    ("horns[1].arm_length_mm", lambda d: d["horns"][1].pop("arm_length_mm")),
    ("horns[1].arms", lambda d: d["horns"][1].update(arms=-2)),
    ("horns[1].name", lambda d: d["horns"][1].update(name="round")),
    ("colour", lambda d: d.update(colour="black")),
]


@pytest.mark.parametrize(
    ("field", "breaker"), BAD_SERVO_FIELDS, ids=[f for f, _ in BAD_SERVO_FIELDS]
)
def test_each_bad_servo_field_gets_its_own_error(tmp_path, field, breaker):
    data = copy.deepcopy(_futaba_mapping())
    breaker(data)
    path = _write(tmp_path, data)
    with pytest.raises(ServoSpecError) as caught:
        load_servo(path)
    assert caught.value.field == field
    assert caught.value.source == str(path)
    assert field in caught.value.message


def test_bad_servo_fields_are_all_distinct():
    fields = [f for f, _ in BAD_SERVO_FIELDS]
    assert len(set(fields)) == len(fields)


def test_unknown_servo_and_unreadable_files(tmp_path):
    with pytest.raises(ServoSpecError, match="unknown servo"):
        load_servo("no-such-servo")
    with pytest.raises(ServoSpecError, match="cannot read"):
        load_servo(tmp_path / "missing.yaml")
    broken = tmp_path / "broken.yaml"
    broken.write_text("name: [unclosed\n", encoding="utf-8")
    with pytest.raises(ServoSpecError, match="not valid YAML"):
        load_servo(broken)
    listed = tmp_path / "list.yaml"
    listed.write_text("- 1\n- 2\n", encoding="utf-8")
    with pytest.raises(ServoSpecError, match="mapping"):
        load_servo(listed)


def _board() -> dict:
    return {
        "name": "b",
        "side_mm": 40.0,
        "thickness_mm": 1.6,
        "holes": [{"x_mm": 15.0, "y_mm": 15.0, "diameter_mm": 3.0}],
    }


BAD_PCB_FIELDS = [
    ("side_mm", lambda d: d.update(side_mm=-1)),
    ("thickness_mm", lambda d: d.pop("thickness_mm")),
    ("corner_radius_mm", lambda d: d.update(corner_radius_mm=30.0)),
    ("holes", lambda d: d.update(holes=[])),
    ("holes[0].x_mm", lambda d: d["holes"][0].update(x_mm=19.5)),
    ("holes[0].diameter_mm", lambda d: d["holes"][0].update(diameter_mm=0)),
]


@pytest.mark.parametrize(("field", "breaker"), BAD_PCB_FIELDS, ids=[f for f, _ in BAD_PCB_FIELDS])
def test_each_bad_pcb_field_gets_its_own_error(tmp_path, field, breaker):
    data = copy.deepcopy(_board())
    breaker(data)
    path = _write(tmp_path, data, "board.yaml")
    with pytest.raises(PcbSpecError) as caught:
        load_pcb(path)
    assert caught.value.field == field


def test_pcb_file_default_corner_radius(tmp_path):
    board = load_pcb(_write(tmp_path, _board(), "board.yaml"))
    assert board.corner_radius_mm == pytest.approx(40.0 / 20)
    with pytest.raises(PcbSpecError, match="unknown board"):
        load_pcb("nope")


def test_package_import_stays_light():
    import subprocess
    import sys

    code = (
        "import sys, hormodular.cad, hormodular.cad.cli; "
        "from hormodular.cad import load_servo, Fit; load_servo('futaba3003s'); "
        "print('manifold3d' in sys.modules, 'trimesh' in sys.modules)"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert result.stdout.split() == ["False", "False"]


def test_a_misspelt_key_is_named_with_the_field_it_was_meant_to_be(tmp_path):
    data = copy.deepcopy(_futaba_mapping())
    data["body"]["widht_mm"] = data["body"].pop("width_mm")
    with pytest.raises(ServoSpecError) as caught:
        load_servo(_write(tmp_path, data))
    assert caught.value.field == "body.widht_mm"
    assert "did you mean width_mm?" in caught.value.message
    assert "missing" in caught.value.message  # one problem, not a second "width_mm missing"


def test_every_field_problem_of_a_file_is_reported_at_once(tmp_path):
    data = copy.deepcopy(_futaba_mapping())
    data["body"]["widht_mm"] = data["body"].pop("width_mm")
    data["mass_g"] = -1
    data["shaft"]["colour"] = "red"
    del data["holes"]
    data["horns"][0]["arms"] = "two"
    with pytest.raises(ServoSpecError) as caught:
        load_servo(_write(tmp_path, data))
    message = caught.value.message
    assert "5 problems" in message
    for field in ("body.widht_mm", "mass_g", "shaft.colour", "holes", "horns[0].arms"):
        assert f"{field}: " in message, field
    assert "known: height_mm, radius_mm, y_mm" in message  # colour has no close match
    assert "holes.count" not in message  # a missing section's fields are not listed again


@pytest.mark.parametrize("side_mm", [30.0, 40.0])  # the connector square; the plates
def test_a_board_too_small_names_the_side_that_would_do(tmp_path, side_mm):
    from hormodular.cad import CadError, layout_for

    servo = load_servo("futaba3003s")
    board = {**_board(), "side_mm": side_mm}
    board["holes"] = [{"x_mm": 10.0, "y_mm": 10.0, "diameter_mm": 3.0}]
    with pytest.raises(CadError) as caught:
        layout_for(servo, load_pcb(_write(tmp_path, board, "small.yaml")))
    match = re.search(r"side_mm (\d+\.\d) would be enough", caught.value.message)
    assert caught.value.field == "side_mm" and match, caught.value.message
    enough = float(match.group(1))
    assert enough > side_mm

    def check_failed(side: float) -> str | None:
        """Which size check refuses a board of ``side`` mm (None: it makes a module)."""
        try:
            layout_for(servo, load_pcb(_write(tmp_path, {**board, "side_mm": side}, "b.yaml")))
        except CadError as error:
            return "connector" if "connector square" in error.message else "plates"
        return None

    # The suggestion is the smallest board, to 0.1 mm, that passes this check.
    refused = check_failed(side_mm)
    assert check_failed(enough) != refused
    assert check_failed(round(enough - 0.1, 1)) == refused


def test_a_relative_default_pcb_is_relative_to_the_servo_file(tmp_path, monkeypatch):
    folder = tmp_path / "hardware"
    folder.mkdir()
    _write(folder, _board(), "my-board.yaml")
    servo = load_servo(_write(folder, {**_futaba_mapping(), "default_pcb": "my-board.yaml"}))
    assert servo.default_pcb == str(folder / "my-board.yaml")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)  # not where the board file is
    assert load_pcb(servo.default_pcb).name == "b"
    assert load_servo("futaba3003s").default_pcb == "skymega"  # names stay names
