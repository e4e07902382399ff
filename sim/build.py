"""Build stage ``sim``: the URDF and MJCF of every bundled robot for every built-in servo.

Writes ``out/sim/urdf/<servo>/<robot>.urdf`` and ``out/sim/mjcf/<servo>/<robot>.xml``
with the module meshes shared in each folder's ``meshes/``. The models come from the
CAD modules (computed here, so the stage does not depend on the ``cad`` stage's files).
Also the 3-D replay page of the tripod's default gait, ``out/sim/view/tripod/index.html``
(as ``hormodular sim view MultiDof-7-tripod --out ...``).
"""

from __future__ import annotations

import json
from pathlib import Path

from hormodular.build import Artifact


def build(out: Path, *, json_lines: bool = False) -> list[Artifact]:
    """Write the URDFs and MJCFs and return one artifact per servo folder."""
    from hormodular.cad import builtin_servos, load_servo
    from hormodular.robots import bundled_robot_names, load_robot
    from hormodular.sim.errors import SimError
    from hormodular.sim.mjcf import build_mjcf
    from hormodular.sim.urdf import build_urdf

    artifacts = []
    robots = [load_robot(name) for name in bundled_robot_names()]
    for servo_name in builtin_servos():
        servo = load_servo(servo_name)
        folder = Path(out) / "sim" / "urdf" / servo_name
        mjcf_folder = Path(out) / "sim" / "mjcf" / servo_name
        written = []
        for robot in robots:
            try:
                written.append(build_urdf(robot, servo, folder))
                build_mjcf(robot, servo, mjcf_folder)
            except SimError as error:  # e.g. a robot the modules cannot assemble
                raise SimError(f"{servo_name}: {error.problem}", source=robot.name) from None
            if json_lines:
                print(json.dumps({"stage": "sim", "servo": servo_name, "robot": robot.name}))
        artifacts.append(
            Artifact(folder, f"URDF of {len(written)} robots with {servo_name} modules")
        )
        artifacts.append(
            Artifact(mjcf_folder, f"MJCF of {len(written)} robots with {servo_name} modules")
        )
    artifacts.append(_tripod_view(Path(out) / "sim" / "view" / "tripod"))
    if json_lines:
        print(json.dumps({"stage": "sim", "view": str(artifacts[-1].path)}))
    return artifacts


#: Simulated seconds of the replay page ``hormodular build`` writes (``sim view``'s default).
VIEW_SECONDS = 10.0


def _tripod_view(folder: Path) -> Artifact:
    """The replay page of MultiDof-7-tripod walking its default gait (PyBullet)."""
    import warnings

    from hormodular.robots import load_robot
    from hormodular.sim.episode import evaluate_gait
    from hormodular.sim.gaits import default_gait
    from hormodular.sim.recording import DEFAULT_FPS
    from hormodular.sim.viewer import viewer_model, write_viewer_page

    robot = load_robot("MultiDof-7-tripod")
    _, table, frequency = default_gait(robot)
    with warnings.catch_warnings():  # the thesis gait clamps |O| + A > 90 deg: known
        warnings.simplefilter("ignore")
        episode = evaluate_gait(
            robot, table, frequency, time_s=VIEW_SECONDS, record_fps=DEFAULT_FPS
        )
    assert episode.recording is not None  # record_fps was given
    page = write_viewer_page(folder, viewer_model(robot), episode.recording)
    return Artifact(page, f"3-D replay page of {robot.name}, {VIEW_SECONDS:.0f} s (sim view)")
