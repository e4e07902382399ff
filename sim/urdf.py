"""Write a robot's URDF from its assembly: two links per module, shared meshes.

Link frames are world-aligned and sit on the module's hinge point at zero joint angles,
so the file describes the robot exactly as it rests in the robot file (no base
rotation needed when loading) and fixed joints are pure translations. Meshes are in
the module frame (metres) and written once per servo; each link places them with its
``<origin>``.
"""

from __future__ import annotations

import hashlib
import math
import warnings
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from scipy.spatial.transform import Rotation

from hormodular.fileio import write_bytes_atomic, write_text_atomic
from hormodular.sim.assembly import Assembly, BodyKey, assemble
from hormodular.sim.geometry import HALVES, ModuleGeometry, stl_data
from hormodular.sim.inertia import combine

if TYPE_CHECKING:
    from hormodular.robots import Robot
    from hormodular.sim.geometry import PcbChoice, ServoChoice

_COLOURS = {"lower": "0.15 0.15 0.15 1", "upper": "1.0 0.4 0.0 1"}
MESH_FOLDER = "meshes"
_MESH_FILES: dict[int, tuple[ModuleGeometry, dict[str, Any]]] = {}


def link_name(body: BodyKey) -> str:
    """URDF link name of a body: ``m<i>_lower`` / ``m<i>_upper``."""
    return f"m{body[0]}_{body[1]}"


#: Collision geometry of a URDF: the CAD's convex pieces, or one hull per half (fast).
COLLISION_MODES = ("pieces", "hull")


def mesh_files(geometry: ModuleGeometry) -> dict[str, Any]:
    """Relative mesh path -> ``trimesh.Trimesh`` for one module type.

    Per half: the print mesh (visual), the CAD's convex collision pieces, and their
    common convex hull (one collision shape per half), each collision mesh inset by
    PyBullet's 1 mm convex margin so that the padded shape PyBullet collides is the
    CAD's (``hormodular.sim.inset``).
    """
    import trimesh

    from hormodular.sim.inset import inset_convex

    cached = _MESH_FILES.get(id(geometry))
    if cached is not None and cached[0] is geometry:
        return cached[1]
    files: dict[str, Any] = {}
    for half in HALVES:
        part = geometry.half(half)
        files[f"{MESH_FOLDER}/{geometry.servo_name}_{half}.stl"] = part.visual
        for k, piece in enumerate(part.collision):
            files[f"{MESH_FOLDER}/{geometry.servo_name}_{half}_collision_{k}.stl"] = inset_convex(
                piece
            )
        merged = trimesh.util.concatenate(list(part.collision))
        assert isinstance(merged, trimesh.Trimesh)  # meshes concatenate to a mesh
        hull = inset_convex(merged.convex_hull)
        files[f"{MESH_FOLDER}/{geometry.servo_name}_{half}_hull.stl"] = hull
    _MESH_FILES[id(geometry)] = (geometry, files)
    return files


def write_meshes(geometry: ModuleGeometry, out_dir: Path) -> list[Path]:
    """Write the module meshes below ``out_dir`` unless identical files are there."""
    written = []
    for relative, mesh in mesh_files(geometry).items():
        data = stl_data(mesh)
        target = out_dir / relative
        if not target.exists() or _digest(target.read_bytes()) != _digest(data):
            write_bytes_atomic(target, data)
        written.append(target)
    return written


def urdf_text(assembly: Assembly, *, collision: str = "pieces", merged: bool = False) -> str:
    """The URDF document for an assembly (meshes referenced relative to the file).

    ``collision="pieces"`` uses the CAD's convex pieces; ``"hull"`` one convex hull per
    half: fewer contacts, faster, and checked against the pieces by ``sim bench``.
    ``merged=True`` writes one link per group of halves bolted together (named after
    the half the group's hinge enters), with the group's combined mass properties, and
    only the hinges as joints: the simulator's fast model (``hormodular.sim.merging``).
    The files ``urdf build`` writes keep two links per module.
    """
    if collision not in COLLISION_MODES:
        raise ValueError(f"collision must be one of {COLLISION_MODES}")
    geometry = assembly.geometry
    root = ET.Element("robot", name=assembly.name)
    layout = "one link per bolted group" if merged else "link frames world-aligned"
    root.append(
        ET.Comment(
            f" hormodular: {len(assembly.modules)} modules, servo {geometry.servo_name}; "
            f"{layout} at each hinge, zero pose = robot file pose "
        )
    )
    for half in HALVES:
        material = ET.SubElement(root, "material", name=half)
        ET.SubElement(material, "color", rgba=_COLOURS[half])
    files = mesh_files(geometry)
    groups = link_groups(assembly, merged)
    for members in groups.values():
        _add_link(root, assembly, members, files, collision)
    head = {body: members[0] for members in groups.values() for body in members}
    for joint in assembly.joints:
        if merged and joint.kind == "fixed":
            continue
        element = ET.SubElement(root, "joint", name=joint.name, type=joint.kind)
        ET.SubElement(element, "parent", link=link_name(head[joint.parent]))
        ET.SubElement(element, "child", link=link_name(head[joint.child]))
        # A link's frame is its head body's; a hinge's child is always a head.
        offset = assembly.body_origin(joint.child) - assembly.body_origin(head[joint.parent])
        ET.SubElement(element, "origin", xyz=_vec(offset), rpy="0 0 0")
        if joint.kind == "revolute":
            ET.SubElement(element, "axis", xyz=_vec(np.round(joint.axis_world, 12)))
            ET.SubElement(
                element,
                "limit",
                lower=_num(-math.pi / 2),
                upper=_num(math.pi / 2),
                effort=_num(geometry.stall_torque_nm),
                velocity=_num(geometry.no_load_speed_rad_s),
            )
    ET.indent(root)
    return '<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def link_groups(assembly: Assembly, merged: bool) -> dict[int, list[BodyKey]]:
    """Model links as lists of bodies, in tree order; the first body gives the frame.

    Separate links: one body each. Merged: the bodies bolted together, headed by the
    one the tree enters the group through (a hinge's child, or the root).
    """
    if not merged:
        return {i: [body] for i, body in enumerate(assembly.bodies())}
    from hormodular.sim.merging import rigid_groups

    group = rigid_groups(assembly)
    result: dict[int, list[BodyKey]] = {}
    for body in assembly.bodies():
        result.setdefault(group[body], []).append(body)
    return result


def _add_link(
    root: ET.Element,
    assembly: Assembly,
    members: list[BodyKey],
    files: dict[str, Any],
    mode: str,
) -> None:
    """One URDF link made of ``members`` (bolted together), framed at the first one."""
    geometry = assembly.geometry
    frame = assembly.body_origin(members[0])
    link = ET.SubElement(root, "link", name=link_name(members[0]))
    inertials, shapes = [], []
    for body in members:
        rotation = assembly.modules[body[0]].rotation
        offset = assembly.body_origin(body) - frame
        # Module-frame point v sits at hinge + R (v - h) in the body's frame.
        mesh_origin = offset - rotation @ geometry.hinge_origin_m
        inertials.append(geometry.half(body[1]).inertial.rotated(rotation, mesh_origin))
        shapes.append((body[1], _vec(mesh_origin), _vec(_rpy(rotation))))
    inertial = combine(inertials)
    element = ET.SubElement(link, "inertial")
    ET.SubElement(element, "origin", xyz=_vec(inertial.com_m), rpy="0 0 0")
    ET.SubElement(element, "mass", value=_num(inertial.mass_kg))
    i = inertial.inertia_kg_m2
    ET.SubElement(
        element,
        "inertia",
        ixx=_num(i[0, 0]),
        ixy=_num(i[0, 1]),
        ixz=_num(i[0, 2]),
        iyy=_num(i[1, 1]),
        iyz=_num(i[1, 2]),
        izz=_num(i[2, 2]),
    )
    for half, xyz, rpy in shapes:
        prefix = f"{MESH_FOLDER}/{geometry.servo_name}_{half}"
        visual = ET.SubElement(link, "visual")
        ET.SubElement(visual, "origin", xyz=xyz, rpy=rpy)
        ET.SubElement(ET.SubElement(visual, "geometry"), "mesh", filename=f"{prefix}.stl")
        ET.SubElement(visual, "material", name=half)
    for half, xyz, rpy in shapes:
        prefix = f"{MESH_FOLDER}/{geometry.servo_name}_{half}"
        wanted = f"{prefix}_collision_" if mode == "pieces" else f"{prefix}_hull"
        for relative in files:
            if relative.startswith(wanted):
                collision = ET.SubElement(link, "collision")
                ET.SubElement(collision, "origin", xyz=xyz, rpy=rpy)
                ET.SubElement(ET.SubElement(collision, "geometry"), "mesh", filename=relative)


def write_urdf(assembly: Assembly, out_dir: Path) -> Path:
    """Write ``out_dir/<robot>.urdf`` and the shared meshes; return the URDF path."""
    out_dir = Path(out_dir)
    write_meshes(assembly.geometry, out_dir)
    return write_text_atomic(out_dir / f"{assembly.name}.urdf", urdf_text(assembly))


def build_urdf(
    robot: Robot, servo: ServoChoice, out_dir: Path, *, pcb: PcbChoice | None = None
) -> Path:
    """Build the URDF of ``robot`` made of REPY modules around ``servo`` into ``out_dir``.

    Args:
        robot: a ``hormodular.robots.Robot``.
        servo: a ``hormodular.cad.Servo``.
        out_dir: folder for ``<robot>.urdf`` and ``meshes/`` (shared by every robot).
        pcb: a ``hormodular.cad.Pcb``; default: the board the CAD pairs with the servo.

    Returns:
        The path of the URDF file.
    """
    from hormodular.sim.geometry import geometry_for

    return write_urdf(assemble(robot, geometry_for(servo, pcb=pcb)), Path(out_dir))


def _rpy(rotation: np.ndarray) -> np.ndarray:
    """URDF roll-pitch-yaw (fixed X, Y, Z) of a rotation; gimbal lock is harmless here."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        return Rotation.from_matrix(rotation).as_euler("xyz")


def _digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def num_text(value: float) -> str:
    """A number as the model files write it (9 significant digits)."""
    return f"{float(value):.9g}"


def vector_text(values: Sequence[float] | np.ndarray) -> str:
    """A vector as space-separated numbers (never ``-0``)."""
    return " ".join(num_text(v + 0.0) for v in np.asarray(values, float).tolist())


_num, _vec = num_text, vector_text
