"""Bundled robots, the native round trip, the CLI listing and the build stage."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from hormodular.cli import main
from hormodular.robots import bundled_robot_names, load_robot, parse_robot_yaml, robot_to_yaml
from hormodular.robots.build import build

EXPECTED_COUNTS = {
    "MultiDof-7-tripod": 7,
    "MultiDof-9-quad": 9,
    "MultiDof-11-2": 11,
    "Test-2": 2,
    "Kusanagi-2": 2,
    "Kusanagi-3": 3,
    "Kusanagi-8": 8,
}


def test_bundled_names_and_counts() -> None:
    assert bundled_robot_names() == list(EXPECTED_COUNTS)
    for name, count in EXPECTED_COUNTS.items():
        robot = load_robot(name)
        assert robot.module_count == count
        assert robot.source == f"bundled:{name}"
        assert len(robot.links) == count - 1


@pytest.mark.parametrize("count", [2, 3, 8])
def test_kusanagi_is_a_straight_pitch_pitch_chain(count: int) -> None:
    robot = load_robot(f"Kusanagi-{count}")
    assert all(m.orientation_deg == (0.0, 0.0, 0.0) for m in robot.modules)
    for i in range(count - 1):
        assert robot.neighbours(i)[0] == (i + 1, 2)  # front of i on back of i+1


@pytest.mark.parametrize("name", list(EXPECTED_COUNTS))
def test_native_round_trip(name: str) -> None:
    robot = load_robot(name)
    again = parse_robot_yaml(robot_to_yaml(robot), source="again", default_name="x")
    assert again.name == robot.name
    assert again.modules == robot.modules
    assert again.links == robot.links
    assert dict(again.metadata) == dict(robot.metadata)


def test_cli_lists_robots_as_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["robots", "--json"]) == 0
    out = capsys.readouterr().out
    assert json.loads(out) == [{"name": n, "modules": c} for n, c in EXPECTED_COUNTS.items()]


def test_cli_check_rejects_kusanagi_xml(
    reference_dir: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["robots", "--check", str(reference_dir / "robots" / "Kusanagi-2.xml")]) == 2
    assert "malformed XML" in capsys.readouterr().err


def test_build_writes_every_bundled_robot(tmp_path: Path) -> None:
    artifacts = build(tmp_path)
    written = {a.path.name for a in artifacts}
    assert {f"{n}.yaml" for n in EXPECTED_COUNTS} <= written
    for name in EXPECTED_COUNTS:
        again = load_robot(tmp_path / "robots" / f"{name}.yaml")
        assert again.modules == load_robot(name).modules
    picture = tmp_path / "robots" / "robots-conventions.png"
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert picture.stat().st_size < 300_000
    # docs/ shows exactly what the build draws (refresh: copy from build/robots/).
    shown = Path(__file__).resolve().parents[2] / "docs" / "img" / picture.name
    assert picture.read_bytes() == shown.read_bytes(), f"docs/img/{picture.name} is stale"


def test_cli_check_warns_about_faces_that_do_not_face(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], caplog: pytest.LogCaptureFixture
) -> None:
    path = tmp_path / "front-to-front.yaml"
    path.write_text(
        "modules:\n- {index: 0}\n- {index: 1}\nlinks:\n"
        "- {module: 0, connector: front, remote_module: 1, remote_connector: front}\n"
    )
    with caplog.at_level("WARNING", logger="hormodular.robots"):
        assert main(["robots", "--check", str(path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == {"name": "front-to-front", "modules": 2}
    assert "do not face each other" in caplog.text
