"""The general protocol: signatures, roles, the diameter + 2 bound, thesis equivalence.

networkx is the independent oracle for isomorphism, diameter and tree centres.
"""

from __future__ import annotations

import json

import networkx as nx
import numpy as np
import pytest

from hormodular.cli import main
from hormodular.controller import (
    ModuleState,
    Orientation,
    OrientationError,
    bundled_gait_table,
    discover,
    relative_orientation,
)
from hormodular.controller.role_table import bundled_role_library
from hormodular.robots import Link, Robot, load_robot
from hormodular.robots.random_tree import random_robot, renumbered

THESIS = ["MultiDof-7-tripod", "MultiDof-9-quad", "MultiDof-11-2"]


def _labelled_graph(robot: Robot) -> nx.DiGraph:
    """Both directions of every link, labelled (local connector, remote connector, rel)."""
    graph: nx.DiGraph[int] = nx.DiGraph()
    graph.add_nodes_from(range(robot.module_count))
    orientation = {m.index: Orientation(*m.orientation_deg) for m in robot.modules}
    for link in robot.links:
        for a, ca, b, cb in (
            (link.module, link.connector, link.remote_module, link.remote_connector),
            (link.remote_module, link.remote_connector, link.module, link.connector),
        ):
            rel = relative_orientation(ca, orientation[a], orientation[b])
            graph.add_edge(a, b, label=(ca, cb, rel))
    return graph


def _same_assembly(first: Robot, second: Robot) -> bool:
    return nx.is_isomorphic(
        _labelled_graph(first),
        _labelled_graph(second),
        edge_match=lambda x, y: x["label"] == y["label"],
    )


def _mutated(robot: Robot, rng: np.random.Generator) -> Robot:
    """Move the last module to another connector of its parent (or another remote one)."""
    last = robot.links[-1]
    used = set(robot.neighbours(last.module)) - {last.connector}
    free = [c for c in range(4) if c not in used and c != last.connector]
    if free and rng.random() < 0.5:
        moved = Link(last.module, int(rng.choice(free)), last.remote_module, last.remote_connector)
    else:
        moved = Link(
            last.module, last.connector, last.remote_module, (last.remote_connector + 1) % 4
        )
    from hormodular.robots.random_tree import quarter_turn_orientations

    # Re-orient the moved module so the faces still face each other.
    normals = np.array([[0, 1, 0], [1, 0, 0], [0, -1, 0], [-1, 0, 0]])
    outward = robot.modules[moved.module].rotation @ normals[moved.connector]
    angles = next(
        a
        for a, r in quarter_turn_orientations()
        if np.allclose(r @ normals[moved.remote_connector], -outward)
    )
    modules = list(robot.modules)
    modules[moved.remote_module] = type(modules[0])(moved.remote_module, *angles)
    return Robot(robot.name, tuple(modules), (*robot.links[:-1], moved))


def test_signature_invariant_under_renumbering_and_roles_follow_modules() -> None:
    rng = np.random.default_rng(11)
    for trial in range(15):
        count = int(rng.integers(1, 31))
        robot = random_robot(count, rng)
        permutation = [int(i) for i in rng.permutation(count)]
        first = discover(robot, protocol="general")
        second = discover(renumbered(robot, permutation), protocol="general")
        assert first.signature == second.signature, trial
        for module in first.modules:
            twin = second.modules[permutation[module.index]]
            assert (twin.role_id, twin.id, twin.role) == (module.role_id, module.id, module.role)


def test_signatures_match_the_isomorphism_oracle() -> None:
    rng = np.random.default_rng(5)
    equal = different = 0
    for _ in range(60):
        count = int(rng.integers(2, 7))
        first = random_robot(count, rng)
        permutation = [int(i) for i in rng.permutation(count)]
        others = [random_robot(count, rng), _mutated(first, rng), renumbered(first, permutation)]
        for other in others:
            same = _same_assembly(first, other)
            signatures_equal = (
                discover(first, protocol="general").signature
                == discover(other, protocol="general").signature
            )
            assert signatures_equal == same
            equal += same
            different += not same
    assert equal >= 60 and different >= 60  # both outcomes were exercised


def test_every_module_agrees_and_roles_are_unique() -> None:
    rng = np.random.default_rng(2)
    for _ in range(25):
        robot = random_robot(int(rng.integers(1, 31)), rng)
        result = discover(robot, protocol="general")
        assert result.signature is not None  # None would mean modules disagree
        roles = [m.role_id for m in result.modules]
        assert len(set(roles)) == robot.module_count
        assert sorted(m.id for m in result.modules) == list(range(robot.module_count))
        (head,) = result.heads
        graph = nx.Graph([(link.module, link.remote_module) for link in robot.links])
        graph.add_nodes_from(range(robot.module_count))
        assert head in nx.center(graph)
        for m in result.modules:
            expected = "leg" if graph.degree(m.index) == 1 and m.index != head else "body"
            assert m.role == ("head" if m.index == head else expected)


def test_discovery_within_diameter_plus_two_periods() -> None:
    rng = np.random.default_rng(1234)
    worst_margin = -100
    for _ in range(50):
        robot = random_robot(int(rng.integers(1, 31)), rng)
        graph = nx.Graph([(link.module, link.remote_module) for link in robot.links])
        graph.add_nodes_from(range(robot.module_count))
        bound = nx.diameter(graph) + 2
        result = discover(robot, protocol="general", max_periods=2 * bound + 4)
        assert result.converged
        assert result.periods <= bound
        worst_margin = max(worst_margin, result.periods - bound)
    # Stronger, as argued in docs/hormones.md: a module's view is complete after its
    # eccentricity, so nothing changes after the diameter.
    assert worst_margin <= -2


@pytest.mark.parametrize("name", THESIS)
def test_thesis_configurations_same_roles_and_gaits(name: str) -> None:
    robot = load_robot(name)
    thesis = discover(robot, protocol="thesis")
    general = discover(robot, protocol="general")
    assert [m.role for m in general.modules] == [m.role for m in thesis.modules]
    assert general.configuration_id == thesis.configuration_id
    assert [m.topology_id for m in general.modules] == [m.topology_id for m in thesis.modules]
    table = bundled_role_library()[general.signature]
    by_id = bundled_gait_table(name)
    for a, b in zip(thesis.modules, general.modules, strict=True):
        assert table.lookup(b.role_id) == by_id.lookup(a.id)


#: Top-level keys of ``discover --json`` under the general protocol (issue 11's schema).
GENERAL_JSON_KEYS = ["robot", "protocol", "configuration_id", "periods", "signature", "modules"]


def test_general_discover_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["discover", "MultiDof-11-2", "--protocol", "general", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert list(document) == GENERAL_JSON_KEYS
    assert document["protocol"] == "general"
    assert document["configuration_id"] == 0
    assert document["periods"] <= 6 + 2  # diameter of MultiDof-11-2 is 6
    head = [m for m in document["modules"] if m["role"] == "head"]
    assert head == [{"index": 1, "topology_id": 80628, "id": 0, "role": "head", "role_id": "H"}]
    assert len({m["role_id"] for m in document["modules"]}) == 11


def _two_general_modules(tolerance_deg: float) -> list[ModuleState]:
    """Module 0's front on module 1's back; module 1's IMU reads 20 deg of pitch."""
    from hormodular.controller.general_module import GeneralModule

    modules = [
        GeneralModule(Orientation(), tolerance_deg=tolerance_deg, label="module 0"),
        GeneralModule(Orientation(0, 20, 0), tolerance_deg=tolerance_deg, label="module 1"),
    ]
    modules[0].connectors[0].connect(modules[1].connectors[2])
    for _ in range(3):
        for module in modules:
            module.process_hormones()
        for module in modules:
            for connector in module.connectors:
                connector.send()
    return [m.state for m in modules]


def test_general_module_uses_its_tolerance() -> None:
    # 20 deg off a quarter turn: inside the default 30 deg, outside a 10 deg tolerance.
    states = _two_general_modules(30.0)
    assert [s.topology_id for s in states] == [83506, 78896]  # as if both read (0, 0, 0)
    with pytest.raises(OrientationError, match="module"):
        _two_general_modules(10.0)


# ---------------------------------------------------------------- the default protocol
def _role_ids_from_links(robot: Robot, head: int) -> dict[int, str]:
    """Role IDs as docs/hormones.md defines them, walked from ``head`` over the links."""
    letters = "FRBL"
    roles = {head: "H"}
    frontier = [head]
    while frontier:
        index = frontier.pop()
        for connector, (remote, _) in robot.neighbours(index).items():
            if remote not in roles:
                roles[remote] = f"{roles[index]}/{letters[connector]}"
                frontier.append(remote)
    return roles


def test_the_general_protocol_is_the_default() -> None:
    from hormodular.controller import DEFAULT_PROTOCOL, HormoneNetwork
    from hormodular.controller.concurrent import ConcurrentSettings, run_concurrent
    from hormodular.controller.trace import trace_discovery

    robot = load_robot("MultiDof-7-tripod")
    assert DEFAULT_PROTOCOL == "general"
    result = discover(robot)
    assert result.protocol == "general" and result == discover(robot, protocol="general")
    assert HormoneNetwork(robot).protocol == "general"
    # The thesis digest: module 0 is the tripod's head.
    assert {m.index: m.role_id for m in result.modules} == _role_ids_from_links(robot, 0)
    assert trace_discovery(robot, 6)[-1].events[0].role_id == "H"
    concurrent = run_concurrent(robot, settings=ConcurrentSettings(duration_s=1.0, seed=1))
    assert concurrent.reference_keys[0] == (result.signature, "H")


@pytest.mark.parametrize(
    ("name", "head", "configuration"),
    [
        ("MultiDof-7-tripod", 0, 1),
        ("MultiDof-9-quad", 0, 2),
        ("MultiDof-11-2", 1, 0),
    ],
)
def test_discover_command_reports_the_general_protocol_by_default(
    name: str, head: int, configuration: int, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["discover", name]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith(f"{name}: protocol general, configuration {configuration}, ")
    # The signature is the one in the header of the robot's shipped role-table file.
    shipped = {t.robot: t.signature for t in bundled_role_library().values()}
    assert lines[1] == f"signature {shipped[name]}"
    assert lines[2].split() == ["module", "topology", "id", "role", "role_id"]
    robot = load_robot(name)
    rows = [line.split() for line in lines[3:]]
    assert [int(row[0]) for row in rows] == list(range(robot.module_count))
    assert {int(row[0]): row[4] for row in rows} == _role_ids_from_links(robot, head)
    assert [row[3] for row in rows if row[4] == "H"] == ["head"]


def test_discover_command_names_a_signature_without_a_shipped_table(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["discover", "Kusanagi-3"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("Kusanagi-3: protocol general, configuration -, ")
    assert lines[1].startswith("signature g1-") and lines[1].endswith("(no shipped role table)")
    # A 3-module snake: the middle module is the tree centre.
    roles = {int(line.split()[0]): line.split()[-1] for line in lines[3:]}
    assert roles == _role_ids_from_links(load_robot("Kusanagi-3"), 1)


def test_discover_json_defaults_to_the_general_schema(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["discover", "MultiDof-9-quad", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert list(document) == GENERAL_JSON_KEYS
    assert document["protocol"] == "general" and document["configuration_id"] == 2
    assert all(
        list(m) == ["index", "topology_id", "id", "role", "role_id"] for m in document["modules"]
    )
    assert main(["discover", "MultiDof-9-quad", "--json", "--protocol", "thesis"]) == 0
    thesis = json.loads(capsys.readouterr().out)
    assert "signature" not in thesis and all("role_id" not in m for m in thesis["modules"])


def test_discover_trace_of_the_general_protocol(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["discover", "MultiDof-7-tripod", "--trace"]) == 0
    text = capsys.readouterr().out
    assert "tree(" in text and "ping" not in text and "leg on" not in text
    assert "now head, id 0, configuration 1, role H" in text
