"""ModularRobot against the kinematic interface, and the open-loop runner."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from hormodular.controller import (
    ControllerError,
    FrequencyTable,
    GaitParameters,
    GaitTable,
    GaitTableError,
    KinematicRobotInterface,
    ModularRobot,
    ProtocolName,
    SinusoidalOscillator,
    bundled_frequency_table,
    bundled_gait_tables,
    oscillators_for,
    run_open_loop,
)
from hormodular.controller.role_table import GaitTables
from hormodular.robots import load_robot

# Thesis table 7.2, module 4 (final ID 83523); frequency of configuration 1 (bundled).
LEG_4 = (33.67, 39.82, 112.13)
TRIPOD_HZ = 1.26509


def _sine(a: float, o: float, phi: float, hz: float, t: float) -> float:
    return max(-90.0, min(90.0, a * math.sin(2 * math.pi * hz * t + math.radians(phi)) + o))


def test_tripod_switches_to_its_gait_after_discovery() -> None:
    robot = load_robot("MultiDof-7-tripod")
    interface = KinematicRobotInterface(robot.joint_count, record=True)
    controller = ModularRobot(robot, interface, bundled_gait_tables(), bundled_frequency_table())
    with pytest.warns(UserWarning, match="clamped"):  # module 1 breaks |O| + A <= 90
        run = controller.run(1.0)
    assert run.configuration_id == 1
    assert run.ids[4] == 83523
    assert run.discovery_periods == 5
    assert run.missing == {}
    assert run.distance_m is None
    assert run.duration_s == pytest.approx(1.0)
    assert len(interface.history) == 50
    for t, angles in interface.history:
        if t < 0.5 - 1e-9:
            assert angles[4] == 0.0  # leg 4 learns its ID at period 5 (t = 0.5 s)
        else:
            assert angles[4] == pytest.approx(_sine(*LEG_4, TRIPOD_HZ, t), abs=1e-9)


def test_single_table_and_missing_ids_hold_zero() -> None:
    robot = load_robot("Test-2")
    interface = KinematicRobotInterface(2, record=True)
    table = GaitTable({83506: GaitParameters(60, 0, 0)})
    controller = ModularRobot(robot, interface, table, FrequencyTable({0: 0.5}), t_step=0.05)
    run = controller.run(0.5)
    assert run.missing == {1: 78896}
    assert run.configuration_id is None
    t, angles = interface.history[-1]
    assert angles[1] == 0.0
    assert angles[0] == pytest.approx(60 * math.sin(2 * math.pi * 0.5 * t))


def test_invalid_timing() -> None:
    robot = load_robot("Test-2")
    with pytest.raises(ControllerError, match="multiple"):
        ModularRobot(robot, KinematicRobotInterface(2), GaitTable(), FrequencyTable(), t_step=0.03)
    with pytest.raises(ControllerError, match="joints"):
        ModularRobot(robot, KinematicRobotInterface(3), GaitTable(), FrequencyTable())


def test_oscillators_for_uses_final_ids() -> None:
    robot = load_robot("MultiDof-9-quad")
    oscillators = oscillators_for(robot, bundled_gait_tables(), 1.0)
    # Thesis table 7.3: module 8 has final ID 83521 -> A 13.53, O -2.05, Φ 109.63.
    assert oscillators[8] == SinusoidalOscillator(13.53, -2.05, 109.63, 1.0)
    assert oscillators[7] == SinusoidalOscillator(38.37, 14.89, 155.58, 1.0)
    without_leg_8 = {k: v for k, v in bundled_gait_tables()[2].entries.items() if k != 83521}
    with pytest.raises(GaitTableError, match="83521"):
        oscillators_for(robot, GaitTable(without_leg_8), 1.0)


def test_run_open_loop_drives_each_joint() -> None:
    interface = KinematicRobotInterface(2, record=True)
    oscillators = [SinusoidalOscillator(30, 60, 90, 1 / 3), SinusoidalOscillator(10, 0, 0, 1.0)]
    run_open_loop(interface, oscillators, 0.3, t_step=0.015)
    assert len(interface.history) == 20
    for k, (t, angles) in enumerate(interface.history):
        assert t == pytest.approx(k * 0.015)
        assert angles[0] == pytest.approx(60 + 30 * math.cos(2 * math.pi * k / 200))
        assert angles[1] == pytest.approx(10 * math.sin(2 * math.pi * k * 0.015))
    assert interface.time() == pytest.approx(0.3)
    with pytest.raises(ControllerError):
        run_open_loop(interface, oscillators[:1], 1.0)


@pytest.mark.parametrize("name", ["MultiDof-7-tripod", "MultiDof-9-quad", "MultiDof-11-2"])
def test_general_protocol_drives_the_same_gait(name: str) -> None:
    from hormodular.controller.role_table import bundled_role_library

    robot = load_robot(name)
    runs = {}
    cases: tuple[tuple[ProtocolName, GaitTables], ...] = (
        ("thesis", bundled_gait_tables()),
        ("general", bundled_role_library()),
    )
    for protocol, tables in cases:
        interface = KinematicRobotInterface(robot.joint_count, record=True)
        controller = ModularRobot(
            robot, interface, tables, bundled_frequency_table(), protocol=protocol
        )
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            run = controller.run(1.5)
        assert run.missing == {}
        runs[protocol] = (run, interface.history)
    thesis, general = runs["thesis"], runs["general"]
    assert general[0].discovery_periods <= thesis[0].discovery_periods
    assert general[0].signature is not None and thesis[0].signature is None
    settled = 0.1 * thesis[0].discovery_periods
    for (t, a), (u, b) in zip(thesis[1], general[1], strict=True):
        assert t == u
        if t >= settled - 1e-9:
            assert a == pytest.approx(b, abs=1e-12)


def test_unknown_signature_falls_back_to_the_safe_gait(caplog: pytest.LogCaptureFixture) -> None:
    from hormodular.controller.role_table import bundled_role_library

    robot = load_robot("Kusanagi-3")
    interface = KinematicRobotInterface(3, record=True)
    controller = ModularRobot(
        robot, interface, bundled_role_library(), bundled_frequency_table(), protocol="general"
    )
    with caplog.at_level("WARNING", logger="hormodular.controller"):
        run = controller.run(1.0)
    assert run.signature is not None and run.signature in caplog.text
    assert "safe gait" in caplog.text
    assert set(run.missing) == {0, 1, 2}
    assert all(angles == [0.0, 0.0, 0.0] for _, angles in interface.history)


class _NoisyImu(KinematicRobotInterface):
    """The kinematic robot with an IMU: the file's orientations plus a few degrees of noise."""

    def __init__(self, robot, seed: int):
        super().__init__(robot.joint_count)
        rng = np.random.default_rng(seed)
        self.readings = [
            tuple(float(a + rng.normal(0, 3.0)) for a in m.orientation_deg) for m in robot.modules
        ]

    def module_orientations(self):
        return list(self.readings)


@pytest.mark.parametrize("protocol", ["thesis", "general"])
def test_imu_orientations_give_the_same_ids(protocol: ProtocolName) -> None:
    for name in ("MultiDof-7-tripod", "MultiDof-9-quad", "MultiDof-11-2"):
        robot = load_robot(name)
        controller = ModularRobot(
            robot,
            _NoisyImu(robot, seed=len(name)),
            GaitTable(),
            FrequencyTable(),
            protocol=protocol,
            use_imu=True,
        )
        run = controller.run(1.0)
        from hormodular.controller import discover

        assert run.ids == discover(robot, protocol=protocol).ids
    with pytest.raises(ControllerError, match="use_imu"):
        ModularRobot(
            robot, KinematicRobotInterface(11), GaitTable(), FrequencyTable(), use_imu=True
        )


def test_live_attach_with_the_general_protocol_records_the_latency() -> None:
    from hormodular.controller.role_table import bundled_role_library
    from hormodular.robots import Robot

    quad = load_robot("MultiDof-9-quad")
    (front,) = [lk for lk in quad.links if lk.module == 0 and lk.connector == 0]
    apart = Robot("tripod+limb", quad.modules, tuple(lk for lk in quad.links if lk != front))
    interface = KinematicRobotInterface(9)
    controller = ModularRobot(
        apart, interface, bundled_role_library(), bundled_frequency_table(), protocol="general"
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        controller.run(2.0)
        controller.attach(front)
        run = controller.run(1.0)
    assert run.ids == {m.index: m.id for m in discover_general(quad).modules}
    assert run.missing == {}
    latency = max(c.time_s for c in controller.changes) - 2.0
    # Quad diameter 4: at most 4 + 2 periods of 100 ms after the attach.
    assert 0 < latency <= 0.6 + 1e-9


def discover_general(robot):
    from hormodular.controller import discover

    return discover(robot, protocol="general")


def test_protocol_follows_the_gait_table_unless_given() -> None:
    from hormodular.controller.role_table import bundled_role_library

    robot = load_robot("MultiDof-7-tripod")

    def protocol(tables, **options) -> str:
        interface = KinematicRobotInterface(robot.joint_count)
        return ModularRobot(robot, interface, tables, FrequencyTable(), **options).protocol

    assert protocol(bundled_role_library()) == "general"
    (tripod_table,) = [t for t in bundled_role_library().values() if t.robot == robot.name]
    assert protocol(tripod_table) == "general"
    assert protocol({}) == "general"
    # Tables keyed by module ID only fit the thesis protocol's final IDs.
    assert protocol(bundled_gait_tables()) == "thesis"
    assert protocol(bundled_gait_tables()[1]) == "thesis"
    assert protocol(GaitTable(), protocol="general") == "general"


@pytest.mark.filterwarnings("ignore::hormodular.controller.OscillatorLimitWarning")
@pytest.mark.parametrize(
    ("name", "configuration"),
    [("MultiDof-7-tripod", 1), ("MultiDof-9-quad", 2), ("MultiDof-11-2", 0)],
)
def test_oscillators_for_role_tables_match_the_thesis_tables(name: str, configuration: int) -> None:
    from hormodular.controller.role_table import bundled_role_library

    robot = load_robot(name)
    by_role = oscillators_for(robot, bundled_role_library(), 1.0)
    by_id = oscillators_for(robot, bundled_gait_tables()[configuration], 1.0)
    assert by_role == by_id


def test_oscillators_for_an_unknown_signature_or_the_wrong_protocol() -> None:
    from hormodular.controller.role_table import bundled_role_library

    with pytest.raises(ControllerError, match="no role table for signature g1-"):
        oscillators_for(load_robot("Kusanagi-3"), bundled_role_library(), 1.0)
    with pytest.raises(ControllerError, match="general protocol"):
        oscillators_for(
            load_robot("MultiDof-7-tripod"), bundled_role_library(), 1.0, protocol="thesis"
        )
