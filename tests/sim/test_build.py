"""Build stage ``sim``: a URDF (PyBullet loads it) and an MJCF (MuJoCo compiles it) per
bundled robot and built-in servo."""

from __future__ import annotations

import pytest

from hormodular.cad import builtin_servos
from hormodular.robots import bundled_robot_names


@pytest.mark.slow
def test_the_stage_writes_every_robot_for_every_servo(build_dir):
    from hormodular.sim.build import build
    from hormodular.sim.bullet import import_pybullet, quiet_stdout

    folder = build_dir / "sim" / "urdf"
    if not folder.is_dir() or not (build_dir / "sim" / "mjcf").is_dir():  # run alone
        artifacts = build(build_dir)
        folders = {(a.path.parent.name, a.path.name) for a in artifacts if a.path.is_dir()}
        assert {(kind, servo) for kind in ("urdf", "mjcf") for servo in builtin_servos()} <= folders
    p = import_pybullet()
    with quiet_stdout():
        client = p.connect(p.DIRECT)
    try:
        for servo in builtin_servos():
            for robot in bundled_robot_names():
                path = folder / servo / f"{robot}.urdf"
                body = p.loadURDF(str(path), physicsClientId=client)
                assert p.getNumJoints(body, physicsClientId=client) >= 1
    finally:
        p.disconnect(client)
    from hormodular.sim.mujoco_engine import import_mujoco

    mujoco = import_mujoco()
    for servo in builtin_servos():
        for robot in bundled_robot_names():
            path = build_dir / "sim" / "mjcf" / servo / f"{robot}.xml"
            assert mujoco.MjModel.from_xml_path(str(path)).nu >= 1


@pytest.mark.slow
def test_the_stage_writes_the_tripod_replay_page(build_dir):
    import json

    from hormodular.sim.build import VIEW_SECONDS, build
    from hormodular.sim.viewer import ASSET_FILES

    page = build_dir / "sim" / "view" / "tripod" / "index.html"
    if not page.exists():
        build(build_dir)
    assets = page.parent / "assets"
    assert all((assets / name).stat().st_size > 0 for name in ASSET_FILES)
    prefix = "window.HORMODULAR_REPLAY = "
    text = (assets / "replay.js").read_text()
    assert text.startswith(prefix)
    data = json.loads(text[len(prefix) :].rstrip().rstrip(";"))
    assert data["model"]["robot"] == "MultiDof-7-tripod"
    assert data["recording"]["t"][-1] == pytest.approx(VIEW_SECONDS)
    for script in ("assets/three.bundle.min.js", "assets/viewer.js", "assets/replay.js"):
        assert f'<script src="{script}"></script>' in page.read_text()
