"""Build stage ``sim``: a URDF per bundled robot and built-in servo, loadable by PyBullet."""

from __future__ import annotations

import pytest

from hormodular.cad import builtin_servos
from hormodular.robots import bundled_robot_names


@pytest.mark.slow
def test_the_stage_writes_every_robot_for_every_servo(build_dir):
    from hormodular.sim.build import build
    from hormodular.sim.bullet import import_pybullet, quiet_stdout

    folder = build_dir / "sim" / "urdf"
    if not folder.is_dir():  # run alone: build here (make test built it already)
        artifacts = build(build_dir)
        urdf_folders = {a.path.name for a in artifacts if a.path.parent == folder}
        assert urdf_folders == set(builtin_servos())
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
