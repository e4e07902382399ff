"""build_parts, the CLI and the build stage: files, parts.json schema, determinism."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import trimesh

from hormodular.cad import build_parts, load_pcb, load_servo
from hormodular.cli import main

PART_KEYS = {
    "name": str,
    "file": str,
    "volume_mm3": float,
    "mass_g": float,
    "bbox_mm": list,
    "triangles": int,
    "watertight": bool,
    "is_volume": bool,
    "bodies": int,
    "min_wall_mm": float,
}
MODULE_KEYS = ("cross_section_mm", "length_mm", "axis_to_end_mm", "side_connector_offset_mm")


@pytest.fixture(scope="module")
def futaba_build(tmp_path_factory) -> tuple[Path, dict]:
    out = tmp_path_factory.mktemp("futaba")
    return out, build_parts(load_servo("futaba3003s"), load_pcb("skymega"), out)


def test_files_and_parts_json_schema(futaba_build):
    out, document = futaba_build
    on_disk = json.loads((out / "parts.json").read_text(encoding="utf-8"))
    assert on_disk == document
    assert document["servo"] == "futaba3003s" and document["pcb"] == "skymega"
    names = [p["name"] for p in document["parts"]]
    assert names == ["lower", "upper-round", "upper-2-arm", "upper-4-arm", "upper-6-arm"]
    for part in document["parts"]:
        for key, kind in PART_KEYS.items():
            assert isinstance(part[key], kind), (part["name"], key)
        assert len(part["bbox_mm"]) == 3
        mesh = trimesh.load(out / part["file"])
        assert len(mesh.faces) == part["triangles"]
        assert mesh.is_watertight
        assert mesh.volume == pytest.approx(part["volume_mm3"], rel=1e-3)
        # PLA 1.24 g/cm³ at 75 % solid (docs/cad.md).
        assert part["mass_g"] == pytest.approx(part["volume_mm3"] / 1000 * 1.24 * 0.75, rel=1e-3)
        assert part["watertight"] and part["is_volume"] and part["bodies"] == 1
        assert part["min_wall_mm"] >= 1.2
    for key in MODULE_KEYS:
        assert isinstance(document["module"][key], float)
    assert document["module"]["cross_section_mm"] == 55.0
    assert document["module"]["screw_count"] == 5
    assert set(document["collision"]) == {"lower", "upper"}
    for files in document["collision"].values():
        assert files
        for file in files:
            piece = trimesh.load(out / file)
            assert piece.is_convex and len(piece.faces) <= 200
    assembly = trimesh.load(out / "assembly.stl")
    # Both halves and the servo in assembly pose: 55 x 82.6 x 55 mm.
    assert assembly.extents == pytest.approx([55.0, 82.635, 55.0], abs=0.01)


def test_repeated_builds_are_byte_identical(futaba_build, tmp_path):
    out, _ = futaba_build
    again = tmp_path / "again"
    build_parts(load_servo("futaba3003s"), load_pcb("skymega"), again)
    first = sorted(p.relative_to(out) for p in out.rglob("*") if p.is_file())
    second = sorted(p.relative_to(again) for p in again.rglob("*") if p.is_file())
    assert first == second
    # 5 printable parts, assembly, parts.json, 7 collision pieces, 10 visual meshes
    # (lower, servo, and an upper half and a horn per horn variant).
    assert len(first) == 24
    for relative in first:
        assert (out / relative).read_bytes() == (again / relative).read_bytes(), relative


def test_cli_build_json_and_servo_file(tmp_path, capsys):
    servo_file = tmp_path / "my.yaml"
    text = (
        Path(__file__).resolve().parents[2] / "cad" / "data" / "servos" / "towerpro-sg90.yaml"
    ).read_text(encoding="utf-8")
    servo_file.write_text(text.replace("name: towerpro-sg90", "name: my-sg90"), encoding="utf-8")
    code = main(
        ["cad", "build", "--servo-file", str(servo_file), "--out", str(tmp_path / "o"), "--json"]
    )
    assert code == 0
    document = json.loads(capsys.readouterr().out)
    assert document["servo"] == "my-sg90" and document["pcb"] == "skymega-mini"
    assert (tmp_path / "o" / "upper-4-arm.stl").is_file()


def test_cli_reports_a_bad_servo_field(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    text = (
        Path(__file__).resolve().parents[2] / "cad" / "data" / "servos" / "futaba3003s.yaml"
    ).read_text(encoding="utf-8")
    bad.write_text(text.replace("width_mm: 7.5", "width_mm: -7.5"), encoding="utf-8")
    code = main(["cad", "build", "--servo-file", str(bad), "--out", str(tmp_path / "o")])
    assert code == 2
    assert f"hormodular: error: {bad}: tabs.width_mm: must be positive" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_cli_servos_and_bench(capsys):
    assert main(["cad", "servos", "--json"]) == 0
    listing = json.loads(capsys.readouterr().out)
    assert [s["name"] for s in listing["servos"]] == ["futaba3003s", "towerpro-sg90"]
    assert listing["servos"][0]["horns"] == ["round", "2-arm", "4-arm", "6-arm"]
    assert main(["cad", "bench", "--json", "--repeats", "1"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["servo"] == "futaba3003s"
    assert 0.0 < result["build_s"] < 2.0


def test_build_stage_writes_every_builtin_servo(build_dir):
    from hormodular.cad.build import build

    parts_files = [build_dir / "cad" / s / "parts.json" for s in ("futaba3003s", "towerpro-sg90")]
    if not all(p.is_file() for p in parts_files):
        artifacts = build(build_dir)
        assert [a.path.name for a in artifacts] == ["futaba3003s", "towerpro-sg90"]
    for path in parts_files:
        document = json.loads(path.read_text(encoding="utf-8"))
        assert document["servo"] == path.parent.name
        # Each servo on its own default board (digest: the SG90 module has the mini board).
        boards = {"futaba3003s": "skymega", "towerpro-sg90": "skymega-mini"}
        assert document["pcb"] == boards[document["servo"]]
        assert (path.parent / "lower.stl").is_file()


def test_visual_meshes_are_in_assembly_pose(futaba_build):
    out, document = futaba_build
    lower = trimesh.load(out / document["visual"]["lower"])
    upper = trimesh.load(out / document["visual"]["upper-round"])
    # Module frame: back face of the lower half at y = -41.3, front of the upper at +41.3.
    assert lower.bounds[0][1] == pytest.approx(-41.3, abs=0.5)
    assert upper.bounds[1][1] == pytest.approx(41.3, abs=0.5)
    assert lower.bounds[0][0] == pytest.approx(-27.5, abs=1e-3)
    assert upper.bounds[1][2] == pytest.approx(27.5, abs=1e-3)


def test_cli_build_with_a_board_file(tmp_path, capsys):
    board = tmp_path / "board.yaml"
    board.write_text(
        "name: wide\nside_mm: 51.0\nthickness_mm: 1.6\nholes:\n"
        "  - {x_mm: 20.0, y_mm: 20.0, diameter_mm: 3.0}\n",
        encoding="utf-8",
    )
    code = main(
        [
            "cad",
            "build",
            "--servo",
            "futaba3003s",
            "--pcb-file",
            str(board),
            "--out",
            str(tmp_path / "o"),
            "--json",
        ]
    )
    assert code == 0
    document = json.loads(capsys.readouterr().out)
    # Cross-section = board + 2 × 1.5 mm (digest: PCB side + 3 mm).
    assert document["pcb"] == "wide" and document["module"]["cross_section_mm"] == 54.0
    lower = trimesh.load(tmp_path / "o" / "visual" / "lower.stl")
    # The board's own hole at (20, 20) is drilled through the lower base as well (it
    # keeps a printable wall to the Ø3.4 connector hole at (15, 15)).
    hits = lower.ray.intersects_any(
        [[20.0, -50.0, 20.0], [20.0, -50.0, 14.0]], [[0.0, 1.0, 0.0], [0.0, 1.0, 0.0]]
    )
    assert hits.tolist() == [False, True]


def test_too_detailed_collision_piece_fails_the_build_and_writes_nothing(tmp_path, monkeypatch):
    import hormodular.cad.export as export
    from hormodular.cad import PrintabilityError

    monkeypatch.setattr(export, "MAX_COLLISION_FACES", 20)  # the Futaba pieces have up to 108
    out = tmp_path / "out"
    with pytest.raises(PrintabilityError) as caught:
        build_parts(load_servo("futaba3003s"), load_pcb("skymega"), out)
    assert caught.value.field == "collision"
    assert "at most 20" in caught.value.message
    assert not out.exists()


def test_building_another_servo_into_the_folder_replaces_the_old_parts(futaba_build, tmp_path):
    import shutil

    out = tmp_path / "parts"
    shutil.copytree(futaba_build[0], out)
    (out / "notes.txt").write_text("mine", encoding="utf-8")  # not the command's: kept
    (out / "visual" / "my-render.stl").write_bytes(b"solid mine\nendsolid mine\n")
    assert main(["cad", "build", "--servo", "towerpro-sg90", "--out", str(out)]) == 0
    document = json.loads((out / "parts.json").read_text(encoding="utf-8"))
    assert document["servo"] == "towerpro-sg90"
    listed = {p["file"] for p in document["parts"]} | {"assembly.stl", "parts.json"}
    listed |= {f for pieces in document["collision"].values() for f in pieces}
    listed |= set(document["visual"].values())
    on_disk = {str(p.relative_to(out)) for p in out.rglob("*") if p.is_file()}
    # The Futaba's round and 6-arm horns (which the SG90 lacks) are gone.
    assert on_disk == listed | {"notes.txt", "visual/my-render.stl"}
    assert not (out / "upper-round.stl").exists() and not (out / "upper-6-arm.stl").exists()
