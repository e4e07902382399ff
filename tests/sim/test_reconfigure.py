"""Live reconfiguration: scenario files, ghost modules, latency and speeds, the CLI."""

from __future__ import annotations

import argparse
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

from hormodular.cli import build_parser
from hormodular.controller import FrequencyTable, ModularRobot, discover
from hormodular.controller.role_table import bundled_role_library
from hormodular.robots import Link, load_robot
from hormodular.sim.bullet import SimulatedRobot
from hormodular.sim.errors import SimError
from hormodular.sim.reconfigure import (
    GHOST_MASS_FACTOR,
    TRANSIENT_S,
    ReconfigurableRobot,
    components,
    run_scenario,
    sub_robot,
)
from hormodular.sim.reconfigure_cli import register_beyond
from hormodular.sim.scenario import (
    ScenarioError,
    bundled_scenario_names,
    load_scenario,
    parse_scenario,
)

REPO = Path(__file__).resolve().parents[2]
FRONT_LIMB = Link(0, 0, 7, 2)  # quad: head front -> module 7 back
SHORT = """
name: short
robot: MultiDof-9-quad
time_s: 7
detached_at_start: [{module: 0, connector: front}]
events:
  - {time_s: 2.5, attach: {module: 0, connector: front}}
  - {time_s: 5, detach: {module: 7, connector: back}}
"""


# ------------------------------------------------------------------ scenario files
def test_bundled_scenarios_load():
    assert set(bundled_scenario_names()) == {
        "eleven-two-loses-a-foot",
        "quad-loses-right-limb",
        "tripod-quad-tripod",
    }
    scenario = load_scenario("tripod-quad-tripod")
    assert scenario.robot.name == "MultiDof-9-quad" and scenario.time_s == 30.0
    assert scenario.detached_at_start == (FRONT_LIMB,)
    assert [(e.time_s, e.action, e.link) for e in scenario.events] == [
        (10.0, "attach", FRONT_LIMB),
        (20.0, "detach", FRONT_LIMB),
    ]
    assert scenario.protocol == "general" and scenario.imu_noise_deg is None


def test_a_link_is_named_by_either_end():
    scenario = parse_scenario(SHORT)
    assert scenario.events[1].link == FRONT_LIMB


@pytest.mark.parametrize(
    ("old", "new", "field"),
    [
        ("time_s: 7", "time_s: -1", "time_s"),
        ("name: short", "nmae: short", "nmae"),
        ("name: short", "name: short\nprotocol: hormones", "protocol"),
        ("robot: MultiDof-9-quad", "robot: no-such-robot", "robot"),
        # module 1 has no link on its right connector
        (
            "{module: 7, connector: back}",
            "{module: 1, connector: right}",
            "events[1].detach",
        ),
        ("connector: back}}", "connector: up}}", "events[1].detach"),
        ("time_s: 5,", "time_s: 9,", "events[1]"),  # after the end
        ("time_s: 5,", "time_s: 2,", "events[1]"),  # out of order
        ("attach:", "detach:", "events[0]"),  # detaching an open link
        # the right limb is open at the start, so the front one is mated: cannot attach
        ("connector: front}]", "connector: right}]", "events[0]"),
    ],
)
def test_bad_scenarios_name_the_field(old, new, field):
    assert old in SHORT
    with pytest.raises(ScenarioError) as error:
        parse_scenario(SHORT.replace(old, new), source="bad.yaml")
    assert error.value.field == field and error.value.source == "bad.yaml"


def test_unknown_scenario_lists_the_bundled_ones():
    with pytest.raises(ScenarioError, match="tripod-quad-tripod"):
        load_scenario("no-such-scenario")
    with pytest.raises(ScenarioError, match="not valid YAML"):
        parse_scenario("robot: [")


# ------------------------------------------------------------ robot bookkeeping
def test_the_robot_is_the_largest_group_and_equals_the_tripod():
    quad, tripod = load_robot("MultiDof-9-quad"), load_robot("MultiDof-7-tripod")
    mated = [k for k in quad.links if k != FRONT_LIMB]
    groups = components(9, mated)
    assert groups == [[0, 1, 2, 3, 4, 5, 6], [7, 8]]
    alone = sub_robot(quad, groups[0], mated, name="rest")
    for protocol in ("thesis", "general"):
        assert (
            discover(alone, protocol=protocol).to_json()["modules"]
            == (discover(tripod, protocol=protocol).to_json()["modules"])
        )
    assert components(3, []) == [[0], [1], [2]]


# ---------------------------------------------------------------------- physics
@pytest.mark.slow
def test_ghosts_weigh_nothing_and_touch_nothing():
    quad = load_robot("MultiDof-9-quad")
    sim = ReconfigurableRobot(quad, ghosts=[7, 8])
    try:
        p, cid = sim._p, sim.client
        ghost_links = {sim._body_links[(m, h)] for m in (7, 8) for h in ("lower", "upper")}
        # Straight ghost limb hangs off the tripod's head at ground level: no contacts.
        contacts = p.getContactPoints(bodyA=sim.body, physicsClientId=cid)
        assert not [c for c in contacts if c[3] in ghost_links or c[4] in ghost_links]
        for link in ghost_links:
            original = sim._original_dynamics[link][0]
            mass = p.getDynamicsInfo(sim.body, link, physicsClientId=cid)[0]
            assert mass == pytest.approx(original * GHOST_MASS_FACTOR)
        sim.set_ghosts([])
        assert sim.ghosts == frozenset()
        assert sim._masses.sum() == pytest.approx(
            sum(d[0] for d in sim._original_dynamics.values())
        )
        sim.advance(0.5)  # plugged in: the limb rests on the ground like the quad's
        contacts = p.getContactPoints(bodyA=sim.body, bodyB=sim._ground, physicsClientId=cid)
        assert any(c[3] in ghost_links for c in contacts)
    finally:
        sim.close()


@pytest.mark.slow
def test_a_ghost_limb_does_not_change_the_tripod_walk():
    """The quad with its front limb as a ghost walks like the tripod itself."""
    speeds = []
    for name, ghosts in (("MultiDof-7-tripod", []), ("MultiDof-9-quad", [7, 8])):
        robot = load_robot(name)
        sim = ReconfigurableRobot(robot, ghosts=ghosts) if ghosts else SimulatedRobot(robot)
        controller = ModularRobot(
            robot, sim, bundled_role_library(), FrequencyTable({}), protocol="general"
        )
        if ghosts:
            controller.detach(0, 0)
        run = controller.run(4.0)
        sim.close()
        assert run.distance_m is not None
        speeds.append(100.0 * run.distance_m / 4.0)
    assert speeds[1] == pytest.approx(speeds[0], rel=0.25)


@pytest.mark.slow
def test_short_tripod_quad_tripod_is_detected_within_the_thesis_bound():
    run = run_scenario(parse_scenario(SHORT))
    assert not run.failed
    assert [p.configuration for p in run.phases] == [
        "MultiDof-7-tripod",
        "MultiDof-9-quad",
        "MultiDof-7-tripod",
    ]
    assert [len(p.modules) for p in run.phases] == [7, 9, 7]
    assert all(p.recognised and not p.safe_gait for p in run.phases)
    for event in run.events:
        # Thesis: the quad and the tripod are (re)discovered within 4 periods = 400 ms.
        assert event.bound_s == 0.4
        assert 0.0 < event.latency_s <= 0.4 and event.within_bound
    for phase in run.phases:
        assert phase.speed_cm_s > 0.0 and math.isfinite(phase.speed_cm_s)
    assert run.events[0].speed_after_cm_s == run.phases[1].speed_cm_s
    assert TRANSIENT_S < 2.5


@pytest.mark.slow
def test_an_unknown_configuration_falls_back_to_the_safe_gait():
    """The quad without its right limb has no gait table: every joint holds 0 degrees."""
    text = """
robot: MultiDof-9-quad
time_s: 2
detached_at_start: [{module: 0, connector: right}]
"""
    phase = run_scenario(parse_scenario(text)).phases[0]
    assert phase.configuration is None and phase.modules == (0, 1, 3, 4, 6, 7, 8)
    assert phase.recognised and phase.safe_gait == phase.modules
    # Joints at 0: the robot rests (its centre of mass moves less than 1 mm in 1 s).
    assert phase.speed_cm_s < 0.1


# -------------------------------------------------------------------------- CLI
def _sim_subparsers(
    parser: argparse.ArgumentParser,
) -> argparse._SubParsersAction[argparse.ArgumentParser]:
    def sub(p):
        return next(a for a in p._actions if isinstance(a, argparse._SubParsersAction))

    return sub(sub(parser).choices["sim"])


def _run_cli(argv: list[str]) -> int:
    """Parse as ``hormodular`` does, with the commands of this folder added."""
    parser = build_parser()
    register_beyond(_sim_subparsers(parser))  # no-op once the lead wires it in
    args = parser.parse_args(argv)
    return args.func(args)


@pytest.mark.slow
def test_cli_reconfigure_json_and_errors(tmp_path, capsys):
    scenario = tmp_path / "short.yaml"
    quick = SHORT.replace("time_s: 7", "time_s: 4").replace("2.5", "1.5").replace("5,", "3,")
    scenario.write_text(quick, encoding="utf-8")
    assert _run_cli(["sim", "reconfigure", str(scenario), "--protocol", "thesis", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["protocol"] == "thesis"
    assert [e["action"] for e in result["events"]] == ["attach", "detach"]
    # The thesis protocol makes two heads when the limb joins a running tripod
    # (docs/hormones.md): the quad is never recognised; losing the limb is.
    assert [p["recognised"] for p in result["phases"]] == [True, False, True]
    assert [e["within_bound"] for e in result["events"]] == [False, True]
    with pytest.raises(SimError):
        _run_cli(["sim", "reconfigure", str(tmp_path / "missing.yaml")])
    with pytest.raises(SystemExit) as refused:  # checked while parsing (hormodular.argtypes)
        _run_cli(["sim", "reconfigure", str(scenario), "--imu-noise", "-2"])
    assert refused.value.code == 2


@pytest.mark.slow
def test_cli_sim_run_general_protocol_with_imu(capsys):
    argv = ["sim", "run", "MultiDof-7-tripod", "--controller", "hormone", "--time", "1.5"]
    assert _run_cli([*argv, "--protocol", "general", "--imu-noise", "3", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert (
        result["signature"]
        == discover(load_robot("MultiDof-7-tripod"), protocol="general").signature
    )
    assert result["safe_gait"] == [] and result["configuration_id"] == 1
    assert result["ids"] == {
        str(k): v
        for k, v in discover(load_robot("MultiDof-7-tripod"), protocol="general").ids.items()
    }
    # An exact IMU reads the file's orientations: the same episode as without it.
    plain = [*argv[:-2], "--time", "1", "--json"]
    assert _run_cli(plain) == 0  # the default protocol, general
    from_file = json.loads(capsys.readouterr().out)
    assert _run_cli([*plain, "--imu-noise", "0"]) == 0
    from_imu = json.loads(capsys.readouterr().out)
    assert from_imu["distance_m"] == from_file["distance_m"] and from_imu["ids"] == from_file["ids"]
    with pytest.raises(SimError):
        _run_cli(["sim", "run", "Kusanagi-3", "--protocol", "general", "--time", "1"])


@pytest.mark.slow
def test_doc_example_output(capsys):
    """docs/reconfigure.md's console example: same tables (wall time aside)."""
    text = (REPO / "docs" / "reconfigure.md").read_text(encoding="utf-8")
    block = re.search(r"```console\n\$ (hormodular [^\n]+)\n(.*?)```", text, re.S)
    assert block is not None
    command, shown = block.group(1).split()[1:], block.group(2).splitlines()
    assert _run_cli(command) == 0
    printed = capsys.readouterr().out.splitlines()
    assert len(printed) == len(shown)
    for got, want in zip(printed[1:], shown[1:], strict=True):
        assert got.split() == want.split()
    assert printed[0].split(" in ")[0] == shown[0].split(" in ")[0]
    assert np.isfinite(float(printed[0].split(" in ")[1].split()[0]))


@pytest.mark.slow
def test_reconfigurable_robot_keeps_the_interface_contract():
    from hormodular.controller.interface_contract import check_robot_interface
    from hormodular.sim.settings import SimSettings

    made = []

    def factory():
        # Kusanagi-3 with its last module a ghost: 3 joints, one of them weightless.
        made.append(
            ReconfigurableRobot(
                load_robot("Kusanagi-3"), ghosts=[2], settings=SimSettings(settle_s=0.3)
            )
        )
        return made[-1]

    try:
        check_robot_interface(factory, reach_tolerance_deg=3.0)
        assert made[0].ghosts == frozenset({2})  # reset re-applies the ghosts
        made[0].reset()
        assert made[0].ghosts == frozenset({2})
        assert len(made[0].module_orientations()) == 3
    finally:
        for sim in made:
            sim.close()


def test_bad_scenario_is_a_one_line_error_through_the_main_command(monkeypatch, tmp_path, capsys):
    import hormodular.sim.cli as sim_cli
    from hormodular.cli import main

    original = sim_cli.register

    def wired(subparsers):  # what the lead's one-line wiring does
        original(subparsers)
        sim = subparsers.choices["sim"]
        register_beyond(next(a for a in sim._actions if isinstance(a, argparse._SubParsersAction)))

    monkeypatch.setattr(sim_cli, "register", wired)
    bad = tmp_path / "bad.yaml"
    bad.write_text(SHORT.replace("time_s: 5,", "time_s: 9,"), encoding="utf-8")
    assert main(["sim", "reconfigure", str(bad)]) == 2
    error = capsys.readouterr().err.strip()
    assert (
        error
        == f"hormodular: error: {bad}: events[1]: event at 9.0 s is not before the end (7.0 s)"
    )


@pytest.mark.slow
def test_cli_sim_run_a_user_role_table_makes_an_unknown_robot_walk(tmp_path, capsys):
    from hormodular.controller.role_table import role_table_from_gait_table
    from hormodular.sim.gaits import wave_gait

    robot = load_robot("Kusanagi-3")
    table = role_table_from_gait_table(robot, wave_gait(robot, 60.0, 0.0, 120.0), 1.0)
    table.write(tmp_path / "kusanagi-3.txt")
    argv = ["sim", "run", "Kusanagi-3", "--controller", "hormone", "--protocol", "general"]
    argv += ["--time", "1", "--json"]
    assert _run_cli(argv) == 0
    without = json.loads(capsys.readouterr().out)
    assert without["safe_gait"] == [0, 1, 2] and without["signature"] == table.signature
    assert _run_cli([*argv, "--role-table", str(tmp_path)]) == 0
    walking = json.loads(capsys.readouterr().out)
    assert walking["safe_gait"] == []
    # Joints held at 0 leave the snake where it lay; the wave moves it.
    assert without["distance_m"] < 1e-4 < walking["distance_m"]
    thesis = ["sim", "run", "Kusanagi-3", "--controller", "hormone", "--protocol", "thesis"]
    with pytest.raises(SimError, match="general protocol"):
        _run_cli([*thesis, "--time", "1", "--role-table", str(tmp_path)])
    # The default protocol is the general one: the role table is used without --protocol.
    default = ["sim", "run", "Kusanagi-3", "--controller", "hormone", "--time", "1", "--json"]
    assert _run_cli([*default, "--role-table", str(tmp_path)]) == 0
    assert json.loads(capsys.readouterr().out)["distance_m"] == walking["distance_m"]
