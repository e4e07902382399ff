"""Every bad-input case of the native format gives an error naming file, module and field."""

from __future__ import annotations

from pathlib import Path

import pytest

from hormodular.robots import RobotFileError, load_robot

GOOD_MODULES = """
modules:
- {index: 0, roll: 0, pitch: 0, yaw: 0}
- {index: 1, roll: 0, pitch: 0, yaw: 0}
- {index: 2, roll: 0, pitch: 0, yaw: 0}
"""


def _write(tmp_path: Path, text: str, name: str = "robot.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def _error(path: Path) -> RobotFileError:
    with pytest.raises(RobotFileError) as caught:
        load_robot(path)
    assert str(path) in caught.value.message
    return caught.value


def test_minimal_chain_loads(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        GOOD_MODULES
        + """links:
- {module: 0, connector: front, remote_module: 1, remote_connector: back}
- {module: 1, connector: front, remote_module: 2, remote_connector: back}
""",
    )
    robot = load_robot(path)
    assert robot.name == "robot"
    assert robot.neighbours(1) == {0: (2, 2), 2: (0, 0)}
    assert robot.source == str(path)


def test_unknown_connector_name(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        GOOD_MODULES
        + """links:
- {module: 0, connector: top, remote_module: 1, remote_connector: back}
- {module: 1, connector: front, remote_module: 2, remote_connector: back}
""",
    )
    error = _error(path)
    assert "top" in error.problem and "front" in error.problem
    assert error.field == "links[0].connector"


def test_link_to_missing_module(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        GOOD_MODULES
        + """links:
- {module: 0, connector: front, remote_module: 7, remote_connector: back}
""",
    )
    error = _error(path)
    assert "missing module 7" in error.problem
    assert error.field == "links[0] (module 0).remote_module"


def test_connector_used_twice(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        GOOD_MODULES
        + """links:
- {module: 0, connector: front, remote_module: 1, remote_connector: back}
- {module: 0, connector: front, remote_module: 2, remote_connector: back}
""",
    )
    error = _error(path)
    assert "connector used twice" in error.problem
    assert "module 0 connector front" in error.problem
    assert error.field == "links[1] (module 0)"


def test_contradictory_reverse_link(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        GOOD_MODULES
        + """links:
- {module: 0, connector: front, remote_module: 1, remote_connector: back}
- {module: 1, connector: back, remote_module: 0, remote_connector: left}
- {module: 1, connector: front, remote_module: 2, remote_connector: back}
""",
    )
    error = _error(path)
    assert "contradictory reverse link" in error.problem
    assert error.field == "links[1] (module 1)"


def test_consistent_reverse_link_is_kept_once(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        GOOD_MODULES
        + """links:
- {module: 0, connector: front, remote_module: 1, remote_connector: back}
- {module: 1, connector: back, remote_module: 0, remote_connector: front}
- {module: 1, connector: front, remote_module: 2, remote_connector: back}
""",
    )
    assert len(load_robot(path).links) == 2


def test_disconnected_robot(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        GOOD_MODULES
        + """links:
- {module: 0, connector: front, remote_module: 1, remote_connector: back}
""",
    )
    error = _error(path)
    assert "disconnected" in error.problem and "[2]" in error.problem
    assert error.field == "links"


def test_cycle_is_rejected(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        GOOD_MODULES
        + """links:
- {module: 0, connector: front, remote_module: 1, remote_connector: back}
- {module: 1, connector: front, remote_module: 2, remote_connector: back}
- {module: 2, connector: front, remote_module: 0, remote_connector: back}
""",
    )
    error = _error(path)
    assert "cycle" in error.problem and "tree" in error.problem
    assert error.field == "module 2.front"


def test_two_links_between_the_same_modules_are_a_cycle(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        GOOD_MODULES
        + """links:
- {module: 0, connector: front, remote_module: 1, remote_connector: back}
- {module: 0, connector: left, remote_module: 1, remote_connector: right}
- {module: 1, connector: front, remote_module: 2, remote_connector: back}
""",
    )
    assert "cycle" in _error(path).problem


def test_orientation_not_multiple_of_90(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        """modules:
- {index: 0}
- {index: 1, roll: 0, pitch: 45, yaw: 0}
links:
- {module: 0, connector: front, remote_module: 1, remote_connector: back}
""",
    )
    error = _error(path)
    assert "45" in error.problem and "multiple of 90" in error.problem
    assert error.field == "modules[1].pitch"


def test_nearly_90_is_refused_and_printed_as_written(tmp_path: Path) -> None:
    # A near miss must not print as "90 deg is not a multiple of 90 deg".
    path = _write(
        tmp_path,
        """modules:
- {index: 0}
- {index: 1, yaw: 90.0000001}
links:
- {module: 0, connector: front, remote_module: 1, remote_connector: back}
""",
    )
    error = _error(path)
    assert error.problem == "orientation 90.0000001 deg is not a multiple of 90 deg"
    assert error.field == "modules[1].yaw"


def test_duplicate_module_index(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        """modules:
- {index: 0}
- {index: 0}
""",
    )
    error = _error(path)
    assert "duplicate module index 0" in error.problem
    assert error.field == "modules[1]"


def test_indices_must_be_contiguous(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        """modules:
- {index: 0}
- {index: 2}
links:
- {module: 0, connector: front, remote_module: 2, remote_connector: back}
""",
    )
    error = _error(path)
    assert "missing [1]" in error.problem


def test_unknown_keys_and_self_link(tmp_path: Path) -> None:
    typo = _write(tmp_path, "modules:\n- {index: 0, rol: 90}\n", "typo.yaml")
    assert "rol" in _error(typo).problem
    self_link = _write(
        tmp_path,
        "modules:\n- {index: 0}\nlinks:\n"
        "- {module: 0, connector: front, remote_module: 0, remote_connector: back}\n",
        "self.yaml",
    )
    assert "itself" in _error(self_link).problem


def test_malformed_yaml_names_line(tmp_path: Path) -> None:
    path = _write(tmp_path, "modules:\n- {index: 0\n")
    error = _error(path)
    assert "not valid YAML" in error.problem
    assert error.field is not None and error.field.startswith("line ")


def test_unknown_name_and_missing_file(tmp_path: Path) -> None:
    with pytest.raises(RobotFileError, match="MultiDof-7-tripod"):
        load_robot("No-such-robot")
    with pytest.raises(RobotFileError, match="no such file"):
        load_robot(tmp_path / "absent.yaml")
    other = _write(tmp_path, "x", "robot.toml")
    with pytest.raises(RobotFileError, match=r"\.toml"):
        load_robot(other)


def test_metadata_values_must_be_text(tmp_path: Path) -> None:
    path = _write(tmp_path, "metadata: {origin: [a, b]}\nmodules: [{index: 0}]\n")
    error = _error(path)
    assert error.field == "metadata.origin" and "text" in error.problem
    ok = _write(tmp_path, "metadata: {origin: lab, year: 2014}\nmodules: [{index: 0}]\n", "ok.yaml")
    assert dict(load_robot(ok).metadata) == {"origin": "lab", "year": "2014"}
