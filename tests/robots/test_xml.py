"""The reader for the original XML robot files."""

from __future__ import annotations

from pathlib import Path

import pytest

from hormodular.robots import RobotFileError, load_robot


def test_tripod_xml(reference_dir: Path) -> None:
    robot = load_robot(reference_dir / "robots" / "MultiDof-7-tripod.xml")
    assert robot.name == "MultiDof-7-tripod"
    assert robot.module_count == 7
    assert len(robot.links) == 6  # each connection is written twice in the file
    # Module 2: <Roll>-90</Roll> <Pitch>0</Pitch> <Yaw>90</Yaw>, normalised to [0, 360).
    assert robot.modules[2].orientation_deg == (270.0, 0.0, 90.0)
    assert robot.neighbours(0) == {1: (2, 2), 2: (1, 2), 3: (3, 2)}
    assert robot.metadata["serialPort"] == "/dev/ttyUSB0"


def test_padded_test_robot(reference_dir: Path) -> None:
    robot = load_robot(reference_dir / "test" / "Test_robot2.xml")
    assert robot.module_count == 2
    assert robot.neighbours(0) == {0: (1, 2)}
    assert robot.neighbours(1) == {2: (0, 0)}
    assert robot.metadata["serialPort"] == "/dev/ttyUSB0"


def test_capitalised_connector_names_and_missing_orientation(reference_dir: Path) -> None:
    robot = load_robot(reference_dir / "robots" / "Test_robot.xml")
    assert robot.neighbours(0) == {0: (1, 2)}
    assert robot.modules[0].orientation_deg == (0.0, 0.0, 0.0)


def test_malformed_kusanagi_is_rejected(reference_dir: Path) -> None:
    path = reference_dir / "robots" / "Kusanagi-2.xml"
    with pytest.raises(RobotFileError) as caught:
        load_robot(path)
    error = caught.value
    assert error.source == str(path)
    assert "malformed XML" in error.problem and "</Module>" in error.problem
    assert error.field is not None and error.field.startswith("line ")


@pytest.mark.parametrize("name", ["MultiDof-7-tripod", "MultiDof-9-quad", "MultiDof-11-2"])
def test_bundled_equals_original_xml(reference_dir: Path, name: str) -> None:
    bundled = load_robot(name)
    original = load_robot(reference_dir / "robots" / f"{name}.xml")
    assert bundled.modules == original.modules
    assert set(bundled.links) == set(original.links)


def test_xml_errors_name_the_module(tmp_path: Path) -> None:
    path = tmp_path / "bad.xml"
    path.write_text(
        '<ModularRobot name="bad"><Module><Joint>0</Joint><Connections>'
        '<top connectedTo="1" connector="back"/></Connections></Module>'
        "<Module><Joint>1</Joint></Module></ModularRobot>"
    )
    with pytest.raises(RobotFileError) as caught:
        load_robot(path)
    assert caught.value.field == "Module[0].Connections.top"
