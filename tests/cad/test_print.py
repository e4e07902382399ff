"""Print plans: plate layout, the PrusaSlicer profile, slicing checks and ``cad print``.

Slicing tests need PrusaSlicer (Debian ``prusa-slicer``, installed by
scripts/install-system-deps.sh) and are marked slow. Expected grams come from a hand
derivation (a block, below), not from our output.
"""

from __future__ import annotations

import contextlib
import io
import json
import re
import shlex
import shutil
import subprocess
from pathlib import Path

import pytest
import trimesh
from manifold3d import Manifold
from PIL import Image

from hormodular.cad import load_pcb, load_servo
from hormodular.cad.errors import PrintProfileError, SlicerError
from hormodular.cad.gcodecheck import support_report
from hormodular.cad.module import REPYModule
from hormodular.cad.plates import pack
from hormodular.cad.printmass import printed_mass_g
from hormodular.cad.printplan import part_meshes, robot_part_counts, slice_part
from hormodular.cad.slicer import (
    builtin_profile,
    find_slicer,
    load_profile,
    parse_duration,
    parse_summary,
)
from hormodular.cli import main
from hormodular.robots import load_robot

needs_slicer = pytest.mark.skipif(
    shutil.which("prusa-slicer") is None, reason="PrusaSlicer (Debian prusa-slicer) missing"
)
PLAN_KEYS = {"robot", "servo", "pcb", "slicer", "profile_sha256", "plates", "parts", "total"}
PLATE_KEYS = {"file", "gcode", "parts", "filament_g", "filament_m", "print_time_s"}
PART_KEYS = {"name", "count", "filament_g", "print_time_s"}
TOTAL_KEYS = {"filament_g", "filament_m", "print_time_s", "plates"}

# A hand derivation of what the profile deposits for a 20 x 20 x 10 mm block (50
# layers of 0.2 mm): 3 bottom + 3 top layers solid, 6 x 400 mm² x 0.2 mm = 480 mm³;
# each of the 44 layers between has 3 perimeters, 0.45 mm wide and 0.407 mm apart
# (PrusaSlicer's spacing, 0.45 - 0.2 (1 - pi/4)): a shell 0.225 + 2.5 x 0.407 =
# 1.243 mm deep, 400 - 17.515² = 93.2 mm², and 20 % of the 306.8 mm² inside:
# 44 x 0.2 x (93.2 + 61.4) = 1360.5 mm³. 1840.5 mm³ x 1.24 g/cm³ = 2.28 g.
BLOCK_HAND_G = 2.28


def test_a_robot_needs_one_lower_and_one_upper_per_module():
    counts = robot_part_counts(load_robot("MultiDof-7-tripod"), load_servo("futaba3003s"))
    assert counts == {"lower": 7, "upper-round": 7}
    counts = robot_part_counts(load_robot("MultiDof-11-2"), load_servo("towerpro-sg90"))
    assert counts == {"lower": 11, "upper-1-arm": 11}


def test_shelf_packing_on_a_220_mm_bed():
    # 55 mm squares, 5 mm apart, 7 mm kept for the skirt: 206 mm usable, so 3 per row
    # (3 x 55 + 2 x 5 = 175 mm; a 4th needs 235 mm) and 3 rows: 9 per plate.
    plates = pack(
        {"a": (55.0, 55.0)}, {"a": 14}, bed_mm=(220.0, 220.0), spacing_mm=5.0, margin_mm=7.0
    )
    assert [len(p.placements) for p in plates] == [9, 5]
    for plate in plates:
        boxes = [(p.x_mm, p.y_mm, p.x_mm + 55.0, p.y_mm + 55.0) for p in plate.placements]
        for x0, y0, x1, y1 in boxes:
            assert 7.0 - 1e-9 <= x0 and x1 <= 213.0 + 1e-9 and 7.0 - 1e-9 <= y0 and y1 <= 213.0
        for i, a in enumerate(boxes):
            for b in boxes[i + 1 :]:
                gap = max(b[0] - a[2], a[0] - b[2], b[1] - a[3], a[1] - b[3])
                assert gap >= 5.0 - 1e-9


def test_a_part_wider_than_the_bed_is_named_with_its_size():
    with pytest.raises(PrintProfileError) as caught:
        pack({"lower": (55.0, 60.3)}, {"lower": 1}, bed_mm=(50.0, 50.0), spacing_mm=5.0)
    assert "lower" in caught.value.message and "55.0 x 60.3 mm" in caught.value.message
    assert "50 x 50 mm bed" in caught.value.message


def test_durations_and_the_gcode_summary_are_read_as_prusaslicer_writes_them():
    assert parse_duration("3h 2m 28s") == 3 * 3600 + 2 * 60 + 28
    assert parse_duration("1d 0h 5m 0s") == 86400 + 300
    text = (
        "; filament used [mm] = 8467.89\n; filament used [cm3] = 20.37\n"
        "; filament used [g] = 25.26\n; total filament cost = 0.00\n"
        "; estimated printing time (normal mode) = 3h 2m 28s\n"
    )
    summary = parse_summary(text)
    assert summary is not None
    assert (summary.filament_mm, summary.filament_g, summary.print_time_s) == (
        8467.89,
        25.26,
        10948.0,
    )
    assert parse_summary("; nothing here\n") is None


def _square(x: float, y: float, size: float) -> list[str]:
    corners = [(x, y), (x + size, y), (x + size, y + size), (x, y + size), (x, y)]
    return [f"G1 X{cx:.3f} Y{cy:.3f} E1.0" for cx, cy in corners[1:]]


def _layers(*, island: bool) -> str:
    # Hand-written G-code: a 10 mm square column for 4 layers; with ``island`` a second
    # square 20 mm away appears on layer 4 with nothing under it.
    lines = ["G1 X0 Y0 F7800"]
    for layer in range(1, 5):
        lines += [f";Z:{layer * 0.2:.1f}", ";TYPE:External perimeter", "G1 X0 Y0 F7800"]
        lines += _square(0.0, 0.0, 10.0)
        if island and layer == 4:
            lines += ["G1 X30 Y0 F7800", *_square(30.0, 0.0, 10.0)]
    return "\n".join(lines) + "\n"


def test_support_check_finds_a_floating_island_and_passes_a_column(tmp_path):
    (tmp_path / "island.gcode").write_text(_layers(island=True))
    report = support_report(tmp_path / "island.gcode")
    assert report.needs_support and len(report.islands) == 1
    assert report.islands[0].z_mm == pytest.approx(0.8)
    assert report.islands[0].centre_mm[0] == pytest.approx(35.0, abs=1.0)
    assert "floating island" in (report.reason or "")
    (tmp_path / "column.gcode").write_text(_layers(island=False))
    column = support_report(tmp_path / "column.gcode")
    assert column.layers == 4 and not column.needs_support and column.reason is None


def test_the_shipped_profile_states_the_issue_settings():
    text = builtin_profile().read_text(encoding="utf-8")
    settings = dict(
        (k.strip(), v.strip())
        for k, _, v in (ln.partition("=") for ln in text.splitlines())
        if k.strip() and not k.startswith("#")
    )
    assert settings["nozzle_diameter"] == "0.4" and settings["layer_height"] == "0.2"
    assert settings["perimeters"] == "3" and settings["fill_density"] == "20%"
    assert settings["filament_diameter"] == "1.75" and settings["filament_density"] == "1.24"
    assert settings["bed_shape"] == "0x0,220x0,220x220,0x220"
    assert settings["duplicate_distance"] == "5" and settings["support_material"] == "0"
    # Every setting is documented: a comment block precedes each group of keys.
    assert text.count("\n#") >= len(settings) / 2


@needs_slicer
def test_unknown_profile_keys_are_refused_by_name(tmp_path, capsys):
    profile = tmp_path / "typo.ini"
    profile.write_text(builtin_profile().read_text() + "infil_density = 20%\n")
    with pytest.raises(PrintProfileError, match="infil_density"):
        load_profile(find_slicer(), profile)
    out = tmp_path / "plan"
    assert main(["cad", "print", "Test-2", "--profile", str(profile), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "infil_density" in err and "unknown setting" in err and len(err.splitlines()) == 1
    assert not out.exists()


@needs_slicer
def test_a_bed_too_small_fails_naming_part_size_and_bed(tmp_path, capsys):
    profile = tmp_path / "small.ini"
    text = builtin_profile().read_text().replace("220x0,220x220,0x220", "50x0,50x50,0x50")
    profile.write_text(text)
    out = tmp_path / "plan"
    assert main(["cad", "print", "Test-2", "--profile", str(profile), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "part lower" in err and "55.0 x 55.0 mm" in err and "50 x 50 mm bed" in err
    assert not out.exists()


def test_without_prusaslicer_one_line_names_the_package(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("PATH", str(tmp_path))  # an empty folder: no prusa-slicer on PATH
    out = tmp_path / "plan"
    assert main(["cad", "print", "Test-2", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Debian package prusa-slicer" in err
    assert "Traceback" not in err and not out.exists()


@needs_slicer
@pytest.mark.slow
def test_a_part_the_slicer_rejects_fails_with_its_message(tmp_path, capsys, monkeypatch):
    # Two boxes with a 10 mm gap in one object: PrusaSlicer warns "Empty layer between".
    low = trimesh.creation.box((10, 10, 10))
    low.apply_translation((0, 0, 5))
    high = trimesh.creation.box((10, 10, 10))
    high.apply_translation((0, 0, 25))
    gap = trimesh.util.concatenate([low, high])

    def broken(module, names):
        return {name: (gap, 1.0) for name in names}

    monkeypatch.setattr("hormodular.cad.printplan.part_meshes", broken)
    out = tmp_path / "plan"
    assert main(["cad", "print", "Test-2", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "Empty layer between" in err and "PrusaSlicer rejected" in err
    assert not out.exists() and [p.name for p in tmp_path.iterdir()] == []


@pytest.fixture(scope="module")
def sliced_parts(tmp_path_factory) -> dict[tuple[str, str], tuple]:
    """(servo, part) -> (PartSlice, CAD mass g) for every part of every built-in servo."""
    from hormodular.cad.servo import builtin_servos

    slicer = find_slicer()
    profile = load_profile(slicer)
    found = {}
    for servo_name in builtin_servos():
        servo = load_servo(servo_name)
        module = REPYModule(servo, load_pcb(servo.default_pcb))
        names = ["lower", *(f"upper-{h}" for h in module.horns)]
        folder = tmp_path_factory.mktemp(f"slice-{servo_name}")
        for name, (mesh, mass) in part_meshes(module, names).items():
            found[(servo_name, name)] = (slice_part(slicer, profile, name, mesh, folder), mass)
    return found


@needs_slicer
@pytest.mark.slow
def test_a_block_slices_to_the_hand_derived_grams_and_so_does_the_cad_model(tmp_path):
    block = trimesh.creation.box((20.0, 20.0, 10.0))
    block.apply_translation((0.0, 0.0, 5.0))
    slicer = find_slicer()
    piece = slice_part(slicer, load_profile(slicer), "block", block, tmp_path)
    assert piece.supports is None
    # PrusaSlicer lays a little more than the rules above: the skirt loop, infill lines
    # overlapping the perimeters by a quarter width and anchored to them (2.42 g,
    # +6 %, PrusaSlicer 2.5.0 on 2026-12-22). The model claims ±8 %.
    assert piece.result.filament_g == pytest.approx(BLOCK_HAND_G, rel=0.08)
    solid = Manifold.cube([20.0, 20.0, 10.0])
    assert printed_mass_g(solid) == pytest.approx(BLOCK_HAND_G, rel=0.01)


@needs_slicer
@pytest.mark.slow
def test_every_part_slices_and_says_why_it_needs_support(sliced_parts):
    # slice_part raises SlicerError on any PrusaSlicer warning or a non-manifold
    # object; here each part either prints without support or carries the reason.
    assert len(sliced_parts) == 9
    for (servo, name), (piece, _) in sliced_parts.items():
        assert piece.result.filament_g > 0, (servo, name)
        if piece.supports is not None:
            assert "floating island" in piece.supports or "overhang" in piece.supports
            assert piece.unsupported is not None
            assert piece.result.filament_g > piece.unsupported.filament_g
    # Every part of both built-in servos prints without support.
    assert {key for key, (piece, _) in sliced_parts.items() if piece.supports} == set()


@needs_slicer
@pytest.mark.slow
@pytest.mark.parametrize(
    "servo,name",
    [
        ("futaba3003s", "lower"),
        ("futaba3003s", "upper-round"),
        ("futaba3003s", "upper-2-arm"),
        ("futaba3003s", "upper-4-arm"),
        ("futaba3003s", "upper-6-arm"),
        ("towerpro-sg90", "lower"),
        ("towerpro-sg90", "upper-1-arm"),
        ("towerpro-sg90", "upper-2-arm"),
        ("towerpro-sg90", "upper-4-arm"),
    ],
)
def test_slicer_grams_agree_with_the_cad_estimate_within_20_percent(sliced_parts, servo, name):
    piece, cad_mass = sliced_parts[(servo, name)]
    plain = piece.unsupported or piece.result
    assert plain.filament_g == pytest.approx(cad_mass, rel=0.20)


DOC = Path(__file__).resolve().parents[2] / "docs" / "print.md"
DOC_COMMAND = "hormodular cad print Test-2 --servo towerpro-sg90 --out build/print/Test-2"


@pytest.fixture(scope="module")
def sg90_plan(tmp_path_factory) -> tuple[Path, str]:
    """The doc's example run (Test-2 with the SG90) in a fresh folder: (out, stdout)."""
    cwd = tmp_path_factory.mktemp("doc")
    out = io.StringIO()
    with contextlib.chdir(cwd), contextlib.redirect_stdout(out):
        assert main(shlex.split(DOC_COMMAND)[1:]) == 0
    return cwd / "build" / "print" / "Test-2", out.getvalue()


def _numbers(line: str) -> list[float]:
    return [float(v) for v in re.findall(r"\d+(?:\.\d+)?", line)]


@needs_slicer
@pytest.mark.slow
def test_the_doc_example_prints_what_the_page_shows(sg90_plan):
    _, printed = sg90_plan
    block = re.search(r"```console\n\$ (.*?)\n(.*?)```", DOC.read_text(), flags=re.S)
    assert block and block.group(1) == DOC_COMMAND
    expected, got = block.group(2).splitlines(), printed.splitlines()
    assert len(got) == len(expected)
    for want, have in zip(expected, got, strict=True):
        # PrusaSlicer's estimate moves by a second or two between runs (threads).
        assert re.sub(r"[\d.]+", "#", have) == re.sub(r"[\d.]+", "#", want)
        assert _numbers(have) == pytest.approx(_numbers(want), rel=0.01, abs=1)


@needs_slicer
@pytest.mark.slow
def test_cad_print_writes_plates_prusaslicer_reads_and_print_json(sg90_plan):
    out, _ = sg90_plan
    document = json.loads((out / "print.json").read_text())
    assert PLAN_KEYS <= set(document) and document["slicer"]["name"] == "PrusaSlicer"
    assert document["slicer"]["version"].startswith("2.")
    assert document["robot"] == "Test-2" and document["pcb"] == "skymega-mini"
    assert {p["name"]: p["count"] for p in document["parts"]} == {"lower": 2, "upper-1-arm": 2}
    assert all(PART_KEYS <= set(p) for p in document["parts"])
    assert set(document["total"]) == TOTAL_KEYS and document["total"]["plates"] == 1
    plate = document["plates"][0]
    assert PLATE_KEYS <= set(plate)
    assert sorted(plate["parts"]) == ["lower", "lower", "upper-1-arm", "upper-1-arm"]
    # PrusaSlicer itself reads the 3MF: four manifold objects inside the 220 mm bed.
    info = subprocess.run(
        ["prusa-slicer", "--info", str(out / plate["file"])],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    assert info.count("manifold = yes") == 4
    for key in ("min_x", "max_x", "min_y", "max_y"):
        values = [float(v) for v in re.findall(rf"^{key} = (-?[\d.]+)", info, re.M)]
        assert len(values) == 4 and all(0 <= v <= 220 for v in values)
    # The grams and time are the G-code's own summary.
    gcode = (out / plate["gcode"]).read_text()
    grams = float(re.search(r"^; total filament used \[g\] = ([\d.]+)", gcode, re.M).group(1))
    assert plate["filament_g"] == grams == document["total"]["filament_g"]
    # Nothing on the plate needs support material.
    assert plate["supports"] == [] and ";TYPE:Support material" not in gcode
    assert Image.open(out / "plate-1.png").size == (520, 520)
    assert sorted(p.name for p in out.iterdir()) == [
        "plate-1.3mf",
        "plate-1.gcode",
        "plate-1.png",
        "print.json",
    ]


def test_slicer_error_is_a_cad_error():
    from hormodular.cad.errors import CadError

    assert issubclass(SlicerError, CadError) and issubclass(PrintProfileError, CadError)


def test_the_print_stage_runs_after_cad_and_before_the_bom(tmp_path, monkeypatch):
    from hormodular.build import available_stages, run_stage

    stages = available_stages()
    assert stages.index("cad") < stages.index("print") < stages.index("bom")
    monkeypatch.setenv("PATH", str(tmp_path))  # without PrusaSlicer the stage writes nothing
    assert run_stage("print", tmp_path / "build") == []
    assert not (tmp_path / "build").exists()
