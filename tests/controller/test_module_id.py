"""Module IDs (eq. 5.1): the thesis' worked examples and the digest's table."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from hormodular.cli import main
from hormodular.controller import (
    ControllerError,
    Orientation,
    decode_module_id,
    id_from_notation,
    id_to_notation,
    module_id,
    relative_orientation,
    topology_ids,
)
from hormodular.robots import load_robot

# Reference digest, "The three configurations".
DIGEST_TOPOLOGY_IDS = {
    "MultiDof-7-tripod": [31466, 80628, 80339, 80917, 80052, 80052, 80052],
    "MultiDof-9-quad": [31464, 80628, 80339, 80917, 80052, 80052, 80052, 80050, 80052],
    "MultiDof-11-2": [31466, 80628, 80339, 80917, 70056, 82651, 83229] + [80052] * 4,
}


def test_unconnected_module() -> None:
    assert module_id({}) == 16 + 16 * 17 + 16 * 289 + 16 * 4913 == 83520


def test_thesis_two_module_examples() -> None:
    # Fig. 5.9c: front on back, 180 deg -> (2 + 2·4) + 16·(17 + 17² + 17³).
    assert module_id({0: (2, 2)}) == 83514
    # Fig. 5.10d: left on back, 270 deg.
    assert module_id({3: (2, 3)}) == 73694
    # Fig. 6.1: module 0 front on module 1 back, both (0, 0, 0).
    assert module_id({0: (2, 0)}) == 83506
    assert module_id({2: (0, 0)}) == 78896


def test_fig_6_2_from_orientations() -> None:
    head = Orientation(0, 0, 180)
    neighbours = {
        1: (2, Orientation(270, 0, 90)),
        2: (2, Orientation(0, 90, 0)),
        3: (2, Orientation(90, 0, 270)),
    }
    connections = {
        c: (remote_connector, relative_orientation(c, head, orientation))
        for c, (remote_connector, orientation) in neighbours.items()
    }
    assert connections == {1: (2, 3), 2: (2, 1), 3: (2, 1)}
    assert module_id(connections) == 31466


@pytest.mark.parametrize("name", list(DIGEST_TOPOLOGY_IDS))
def test_configuration_topology_ids(name: str) -> None:
    ids = topology_ids(load_robot(name))
    assert [ids[i] for i in range(len(ids))] == DIGEST_TOPOLOGY_IDS[name]


def _shapes(path: Path) -> list[int]:
    import xml.etree.ElementTree as ElementTree

    root = ElementTree.parse(path).getroot()
    return [int(m.find("IDs/Shape").text) for m in root.findall("Module")]


@pytest.mark.parametrize("name", list(DIGEST_TOPOLOGY_IDS))
def test_shape_values_of_the_original_files(reference_dir: Path, name: str) -> None:
    path = reference_dir / "robots" / f"{name}.xml"
    ids = topology_ids(load_robot(path))
    assert [ids[i] for i in range(len(ids))] == _shapes(path)


def test_notation() -> None:
    assert id_from_notation("((L,90), X, (R, 270), X)") == 82644
    assert id_to_notation(82644) == "((L,90), X, (R,270), X)"
    assert id_from_notation("((B,180), X, X, X)") == 83514
    assert decode_module_id(31466) == {0: None, 1: (2, 3), 2: (2, 1), 3: (2, 1)}
    for bad in ("(X, X, X)", "((Q,90), X, X, X)", "((L,45), X, X, X)", "L,90"):
        with pytest.raises(ControllerError):
            id_from_notation(bad)
    with pytest.raises(ControllerError):
        decode_module_id(83521)


def test_id_command(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["id", "((L,90), X, (R, 270), X)"]) == 0
    assert capsys.readouterr().out.strip() == "82644"
    assert main(["id", "((L,90), X, (Z, 270), X)"]) == 2
    assert "unknown connector" in capsys.readouterr().err


def test_id_command_takes_the_leg_ids_discover_prints(capsys: pytest.CaptureFixture[str]) -> None:
    from hormodular.controller import discover

    result = discover(load_robot("MultiDof-7-tripod"), protocol="thesis")
    legs = sorted(m.id for m in result.modules if m.role == "leg")
    assert legs == [83522, 83523, 83524]  # 83521 + the head's connectors 1, 2, 3
    for leg in legs:
        assert main(["id", str(leg), "--json"]) == 0
        shown = json.loads(capsys.readouterr().out)
        assert shown == {"id": leg, "notation": None, "leg_limb": leg - 83521}
    assert main(["id", "83523"]) == 0
    assert capsys.readouterr().out.startswith("leg of limb 2 ")
    assert main(["id", "83526"]) == 2
    assert "nor a leg's final ID (83521..83525)" in capsys.readouterr().err
