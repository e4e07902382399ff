"""Recordings: base pose + joint angles reproduce each engine's robot, and the file format.

The check is independent of our code: yourdfpy's forward kinematics of the URDF file, posed
with a recorded frame, must put the robot's centre of mass (the URDF's inertials) where the
engine measured it at that moment.
"""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np
import pytest
import yourdfpy
from scipy.spatial.transform import Rotation

from hormodular.cli import main
from hormodular.robots import load_robot
from hormodular.sim.episode import ENGINES, evaluate_gait
from hormodular.sim.errors import SimError
from hormodular.sim.gaits import default_gait, wave_gait
from hormodular.sim.recording import load_recording, write_recording
from hormodular.sim.urdf import build_urdf


def _centre_of_mass_by_urdf(urdf: yourdfpy.URDF, base: np.ndarray, joints_deg: np.ndarray):
    """World centre of mass from a base pose ``[x, y, z, qx, qy, qz, qw]`` and joint angles."""
    cfg = {f"joint{i}": np.radians(a) for i, a in enumerate(joints_deg)}
    urdf.update_cfg(cfg)
    world = np.eye(4)
    world[:3, :3] = Rotation.from_quat(base[3:]).as_matrix()
    world[:3, 3] = base[:3]
    total, moment = 0.0, np.zeros(3)
    for name, link in urdf.link_map.items():
        pose = world @ urdf.get_transform(name, urdf.base_link)
        com = pose[:3, :3] @ link.inertial.origin[:3, 3] + pose[:3, 3]
        total += link.inertial.mass
        moment += link.inertial.mass * com
    return moment / total


@pytest.mark.slow
@pytest.mark.parametrize(
    "engine,robot_name", [*((e, "Kusanagi-2") for e in ENGINES), ("bullet", "MultiDof-7-tripod")]
)
def test_recorded_frames_pose_the_engines_robot(engine, robot_name, tmp_path):
    robot = load_robot(robot_name)
    if robot_name == "Kusanagi-2":
        table, frequency = wave_gait(robot, 60, 0, 120), 1.0
    else:
        _, table, frequency = default_gait(robot)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        episode = evaluate_gait(robot, table, frequency, time_s=2.0, engine=engine, record_fps=25)
    recording = episode.recording
    assert recording is not None and recording.base is not None
    assert len(recording.t) == 51 and recording.t[-1] == pytest.approx(2.0)
    assert np.ptp(recording.joints_deg) > 20  # the joints moved
    # Through the file, as the viewer gets it (rounded to 0.01 mm / 0.001 deg).
    path = write_recording(tmp_path / "episode.json", recording)
    loaded = load_recording(path)
    urdf = yourdfpy.URDF.load(str(build_urdf(robot, "futaba3003s", tmp_path / "urdf")))
    assert urdf.base_link == f"m{loaded.root_module}_lower"
    errors = []
    for t, x, y, z in loaded.com:  # the engine's centre of mass, sampled at 10 Hz
        (frames,) = np.nonzero(np.isclose(loaded.t, t, atol=1e-6))
        if len(frames):
            k = frames[0]
            predicted = _centre_of_mass_by_urdf(urdf, loaded.base[k], loaded.joints_deg[k])
            errors.append(float(np.linalg.norm(predicted - [x, y, z])))
    assert len(errors) >= 10  # frames every 40 ms meet samples every 100 ms each 0.2 s
    # Within 1.5 mm: PyBullet's link positions behind the engine's centre of mass are those
    # of the previous physics step (a part moving at 0.2 m/s goes 0.8 mm in 1/240 s), and
    # the planar model's pivots are soft constraints.
    assert max(errors) < 1.5e-3, errors
    # The robot went somewhere: the base moved with the centre of mass.
    assert np.linalg.norm(loaded.base[-1, :2] - loaded.base[0, :2]) > 0.01
    if engine == "bullet":
        _check_link_frames(urdf, loaded, robot)


def _check_link_frames(urdf: yourdfpy.URDF, loaded, robot) -> None:
    """The last frame puts every URDF link where PyBullet has it (exact up to rounding)."""
    from hormodular.sim.bullet import SimulatedRobot
    from hormodular.sim.episode import cached_simulated_robot

    sim = cached_simulated_robot(robot, engine="bullet", servo="futaba3003s", settings=None)
    assert isinstance(sim, SimulatedRobot)
    p, client, body = sim._p, sim.client, sim.body
    urdf.update_cfg({f"joint{i}": np.radians(a) for i, a in enumerate(loaded.joints_deg[-1])})
    world = np.eye(4)
    world[:3, :3] = Rotation.from_quat(loaded.base[-1, 3:]).as_matrix()
    world[:3, 3] = loaded.base[-1, :3]
    for j in range(p.getNumJoints(body, physicsClientId=client)):
        name = p.getJointInfo(body, j, physicsClientId=client)[12].decode()
        state = p.getLinkState(body, j, computeForwardKinematics=1, physicsClientId=client)
        predicted = (world @ urdf.get_transform(name, urdf.base_link))[:3, 3]
        assert np.allclose(predicted, state[4], atol=5e-5), name


def _recording_document(tmp_path: Path) -> dict:
    robot = load_robot("Kusanagi-2")
    episode = evaluate_gait(
        robot, wave_gait(robot, 60, 0, 120), 1.0, time_s=0.4, engine="planar", record_fps=25
    )
    return json.loads(write_recording(tmp_path / "good.json", episode.recording).read_text())


@pytest.mark.parametrize(
    "change,field",
    [
        ({"format": "other"}, "format"),
        ({"version": 2}, "version"),
        ({"fps": 0}, "fps"),
        ({"root_module": 5}, "root_module"),
        ({"t": "soon"}, "t"),
        ({"joints_deg": [[0.0]]}, "joints_deg"),
        ({"base": [[0, 0, 0, 0, 0, 0, 2]] * 11}, "base"),
        ({"t": [0.0] * 11}, "t"),
    ],
)
def test_bad_recordings_name_the_field(change, field, tmp_path):
    document = _recording_document(tmp_path)
    document.update(change)
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(document))
    with pytest.raises(SimError) as raised:
        load_recording(bad)
    assert raised.value.field == field and raised.value.source == str(bad)


def test_sim_run_record_writes_a_loadable_file_and_sim_view_rejects_bad_input(tmp_path, capsys):
    record = tmp_path / "walk.json"
    argv = ["sim", "run", "Kusanagi-2", "--engine", "planar", "--wave", "60,0,120"]
    assert main([*argv, "--time", "1", "--record", str(record), "--record-fps", "10"]) == 0
    loaded = load_recording(record)
    assert loaded.robot == "Kusanagi-2" and loaded.engine == "planar" and len(loaded.t) == 11
    assert loaded.t.tolist() == pytest.approx([0.1 * k for k in range(11)])
    hormone = tmp_path / "hormone.json"
    argv = ["sim", "run", "Kusanagi-2", "--engine", "planar", "--controller", "hormone"]
    assert main([*argv, "--time", "0.5", "--record", str(hormone)]) == 0
    assert load_recording(hormone).t[-1] == pytest.approx(0.5)
    capsys.readouterr()
    out = tmp_path / "page"
    not_json = tmp_path / "broken.json"
    not_json.write_text("{")
    cases = [
        (["sim", "view", "Kusanagi-2", "--recording", str(not_json)], "not a JSON recording"),
        (["sim", "view", "Kusanagi-3", "--recording", str(record)], "is of 'Kusanagi-2'"),
        (["sim", "view", "no-such-robot"], "no-such-robot"),
        (
            ["sim", "run", "Kusanagi-2", "--record", str(tmp_path / "x.json"), "--record-fps", "0"],
            "fps",
        ),
    ]
    for command, message in cases:
        assert main([*command, "--out", str(out)] if command[1] == "view" else command) == 2
        error = capsys.readouterr().err
        assert message in error and "Traceback" not in error, error
    assert not out.exists() and not (tmp_path / "x.json").exists()
