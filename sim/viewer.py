"""The 3-D web viewer: a robot's model for three.js and static replay pages.

:func:`viewer_model` describes a robot as the viewer draws it: the rigid bodies of the
URDF (two halves per module, frames at the hinge points, world-aligned at zero joint
angles), the kinematic tree (fixed links and revolute hinges with their signed axes) and
the CAD's visual meshes as base64 binary STL. :func:`write_viewer_page` writes a folder
that opens from the file system: ``index.html``, the vendored three.js bundle, the
viewer script and ``assets/replay.js`` (the model and a :class:`Recording` as a script:
pages opened from ``file://`` may not fetch local files).
"""

from __future__ import annotations

import base64
import functools
import html
import json
import shutil
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from hormodular.sim.errors import SimError
from hormodular.sim.recording import Recording

if TYPE_CHECKING:
    from hormodular.robots import Robot
    from hormodular.sim.geometry import ServoChoice

#: The viewer's files inside the package (three.js bundle, licence, viewer script, style).
STATIC_DIR = Path(__file__).parent / "static" / "viewer"
#: Files a page needs, copied into ``DIR/assets/``.
ASSET_FILES = ("three.bundle.min.js", "three-LICENSE.txt", "viewer.js", "viewer.css")
_COLOURS = {"lower": "#2b2b2b", "upper": "#ff6600"}


def viewer_tree(robot: Robot, servo: ServoChoice = "futaba3003s") -> dict[str, Any]:
    """The robot's bodies and kinematic tree for the viewer (no meshes; small JSON).

    Returns:
        ``{"robot", "servo", "root_module", "bodies": [{"module", "half", "origin",
        "rotation"}], "joints": [{"parent", "child", "kind", "axis", "module"}],
        "lowest_z"}``: ``origin`` (m) is a body frame's world position at zero angles,
        ``rotation`` the module's 3 × 3 rotation (row-major, module frame → world),
        ``parent``/``child`` index ``bodies``; ``lowest_z`` the lowest collision vertex
        at zero angles relative to the root's origin (a base pose for recordings
        without one).
    """
    from hormodular.sim.assembly import assemble
    from hormodular.sim.geometry import geometry_for

    assembly = assemble(robot, geometry_for(servo))
    bodies = assembly.bodies()
    index = {body: k for k, body in enumerate(bodies)}
    hinge = assembly.geometry.hinge_origin_m
    return {
        "robot": assembly.name,
        "servo": assembly.geometry.servo_name,
        "root_module": int(assembly.root[0]),
        "hinge_origin": _floats(hinge),
        "bodies": [
            {
                "module": int(module),
                "half": half,
                "origin": _floats(assembly.body_origin((module, half))),
                "rotation": _floats(assembly.modules[module].rotation.reshape(-1)),
            }
            for module, half in bodies
        ],
        "joints": [
            {
                "parent": index[joint.parent],
                "child": index[joint.child],
                "kind": joint.kind,
                "axis": _floats(joint.axis_world),
                "module": int(joint.module),
            }
            for joint in assembly.joints
        ],
        "lowest_z": float(
            assembly.collision_vertices_world()[:, 2].min() - assembly.body_origin(assembly.root)[2]
        ),
    }


@functools.lru_cache(maxsize=4)
def viewer_meshes(servo: ServoChoice = "futaba3003s") -> dict[str, Any]:
    """``{"meshes": {half: base64 binary STL}, "colours": {half: "#rrggbb"}}`` of a servo's
    modules: the print meshes the CAD writes (module frame, metres)."""
    from hormodular.sim.geometry import HALVES, geometry_for, stl_data

    geometry = geometry_for(servo)
    meshes = {}
    for half in HALVES:
        data = stl_data(geometry.half(half).visual)
        meshes[half] = base64.b64encode(data).decode("ascii")
    return {"meshes": meshes, "colours": dict(_COLOURS)}


def viewer_model(robot: Robot, servo: ServoChoice = "futaba3003s") -> dict[str, Any]:
    """:func:`viewer_tree` plus :func:`viewer_meshes`: everything the viewer draws."""
    return {**viewer_tree(robot, servo), **viewer_meshes(servo)}


def check_recording_fits(model: dict[str, Any], recording: Recording, *, source: str) -> None:
    """Raise :class:`SimError` when ``recording`` is not of ``model``'s robot."""
    modules = len({body["module"] for body in model["bodies"]})
    if recording.joint_count != modules:
        raise SimError(
            f"the recording has {recording.joint_count} joints but {model['robot']} has "
            f"{modules} modules",
            source=source,
            field="joint_count",
        )
    if recording.root_module != model["root_module"]:
        raise SimError(
            f"the recording's base is module {recording.root_module}, the model's is "
            f"module {model['root_module']}",
            source=source,
            field="root_module",
        )


def write_viewer_page(
    out_dir: Path, model: dict[str, Any], recording: Recording, *, title: str | None = None
) -> Path:
    """Write a static replay page into ``out_dir``; return the path of ``index.html``.

    The folder holds ``index.html`` and ``assets/`` (three.js bundle and its licence,
    viewer script and style, ``replay.js`` with the data). Classic scripts only, so the
    page works from ``file://`` as well as from any web server.
    """
    from hormodular.fileio import write_text_atomic

    check_recording_fits(model, recording, source=str(out_dir))
    out_dir = Path(out_dir)
    assets = out_dir / "assets"
    assets.mkdir(parents=True, exist_ok=True)
    for name in ASSET_FILES:
        shutil.copyfile(STATIC_DIR / name, assets / name)
    data = {"model": model, "recording": recording.to_json()}
    payload = json.dumps(data, separators=(",", ":"), allow_nan=False)
    write_text_atomic(assets / "replay.js", f"window.HORMODULAR_REPLAY = {payload};\n")
    heading = title or f"{recording.robot} ({recording.engine})"
    page = _PAGE.format(title=html.escape(heading))
    return write_text_atomic(out_dir / "index.html", page)


_PAGE = """<!doctype html>
<html lang="en">
<head>
  <meta charset="utf-8">
  <meta name="viewport" content="width=device-width, initial-scale=1">
  <title>{title} · hormodular viewer</title>
  <link rel="icon" href="data:,">
  <link rel="stylesheet" href="assets/viewer.css">
</head>
<body class="hv-page">
<h1>{title}</h1>
<div id="viewer" class="hv-viewer"></div>
<script src="assets/three.bundle.min.js"></script>
<script src="assets/viewer.js"></script>
<script src="assets/replay.js"></script>
<script>
  window.hormodularViewer = HormodularViewer.mount(
    document.getElementById("viewer"), window.HORMODULAR_REPLAY);
</script>
</body>
</html>
"""


def _floats(values: Sequence[float] | np.ndarray) -> list[float]:
    return [round(float(v) + 0.0, 9) for v in np.asarray(values, float).reshape(-1)]
