"""Write a robot's MuJoCo model (MJCF) from its assembly, the same one the URDF comes from.

One MuJoCo body per group of module halves bolted together (their combined CAD mass
properties, as in the merged URDF); the hinges are the only joints, the root body
floats (a free joint). Body frames are world-aligned at each group's hinge point, like
the URDF's links, so the zero pose is the robot file's pose. Each half collides with
the CAD's convex pieces as they are: MuJoCo adds no margin, so, unlike PyBullet's
meshes, they are not inset.

Self-collision: MuJoCo never checks geoms of one body (the halves bolted together) and,
by default, not a body against its parent (a hinge's two sides). That skips the same
pairs as the merged PyBullet model; when the sweep of ``hormodular.sim.merging`` cannot
prove that those pairs never touch, every such pair of halves gets an explicit contact
``<pair>``, so the model is exact either way.

The servo is the same P-loop as PyBullet's: commanded speed = gain x (target - angle),
clamped to the no-load speed, reached with at most the stall torque. A MuJoCo position
actuator with ``kp = gain * kv`` and the force limited to the stall torque gives
``force = kv (gain * (ctrl - angle) - speed)``: a stiff velocity loop (``kv`` =
:data:`SERVO_KV_NM_S`, solved implicitly by ``implicitfast``) on the commanded speed.
``ctrl`` is the target itself, or, while an error exceeds what the no-load speed
allows, ``angle + clip(error)`` (set by the engine, see
:class:`hormodular.sim.mujoco_engine.MujocoRobot`). The joint carries the motor's
reflected inertia (``armature``: the stall torque brings it to the no-load speed in
:data:`MOTOR_TIME_CONSTANT_S`), without which a force-limited actuator on a 36 g half
cannot be stepped stably at 4 ms.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from scipy.spatial.transform import Rotation

from hormodular.fileio import write_bytes_atomic, write_text_atomic
from hormodular.sim.assembly import Assembly, BodyKey, assemble
from hormodular.sim.bullet import cached_urdf
from hormodular.sim.geometry import HALVES, ModuleGeometry, stl_data
from hormodular.sim.inertia import Inertial, combine
from hormodular.sim.merging import hidden_pairs, merging_is_exact
from hormodular.sim.urdf import link_groups, link_name
from hormodular.sim.urdf import num_text as _num
from hormodular.sim.urdf import vector_text as _vec

if TYPE_CHECKING:
    from hormodular.robots import Robot
    from hormodular.sim.geometry import PcbChoice, ServoChoice
    from hormodular.sim.settings import SimSettings

MESH_FOLDER = "meshes"
#: Name of the free joint of the root body.
ROOT_JOINT = "root"
#: Time (s) in which the stall torque brings the motor's reflected inertia (the joint's
#: armature) to the no-load speed: short against the P-loop's 1 / 8.3 s, long enough
#: for a stable 4 ms step.
MOTOR_TIME_CONSTANT_S = 0.01
#: Velocity-loop gain of the servo actuator (N·m·s/rad): the joint reaches the
#: commanded speed within a few steps (tests/sim/test_mujoco.py), like PyBullet's
#: velocity constraint.
SERVO_KV_NM_S = 0.2


@dataclass(frozen=True)
class MjcfPhysics:
    """The numerical settings an MJCF file carries (SI units).

    Attributes:
        time_step_s: fixed physics step.
        iterations: largest number of constraint-solver iterations.
        tolerance: the solver stops when the cost improves by less than this.
        friction: Coulomb friction of the ground and every robot geom.
        cone: friction cone, ``"elliptic"`` or ``"pyramidal"``.
        impratio: friction-to-normal impedance ratio (elliptic cone).
        noslip_iterations: extra no-slip solver iterations (0 = off).
        servo_p_gain: commanded joint speed per radian of error (1/s).
    """

    time_step_s: float = 0.004
    iterations: int = 100
    tolerance: float = 1e-8
    friction: float = 0.5
    cone: str = "elliptic"
    impratio: float = 1.0
    noslip_iterations: int = 0
    servo_p_gain: float = 8.3

    @classmethod
    def from_settings(cls, settings: SimSettings) -> MjcfPhysics:
        """The MuJoCo fields of a ``SimSettings``."""
        return cls(
            time_step_s=settings.mujoco_time_step_s,
            iterations=settings.mujoco_iterations,
            tolerance=settings.mujoco_tolerance,
            friction=settings.friction,
            cone=settings.mujoco_cone,
            impratio=settings.mujoco_impratio,
            noslip_iterations=settings.mujoco_noslip_iterations,
            servo_p_gain=settings.servo_p_gain,
        )


def mesh_name(half: str, piece: int) -> str:
    """MJCF mesh asset name of one collision piece of a half."""
    return f"{half}_piece_{piece}"


_COLOURS = {"lower": "0.15 0.15 0.15 1", "upper": "1.0 0.4 0.0 1"}


def mesh_assets(geometry: ModuleGeometry, *, with_visuals: bool = False) -> dict[str, bytes]:
    """Relative mesh path -> STL bytes of every collision piece (and print mesh)."""
    files: dict[str, bytes] = {}
    for half in HALVES:
        if with_visuals:
            visual = geometry.half(half).visual
            files[f"{MESH_FOLDER}/{geometry.servo_name}_{half}_print.stl"] = stl_data(visual)
        for k, piece in enumerate(geometry.half(half).collision):
            path = f"{MESH_FOLDER}/{geometry.servo_name}_{mesh_name(half, k)}.stl"
            files[path] = stl_data(piece)
    return files


def mjcf_text(
    assembly: Assembly,
    physics: MjcfPhysics | None = None,
    *,
    exact_merge: bool = True,
    with_visuals: bool = False,
    merged: bool = True,
) -> str:
    """The MJCF document of an assembly on a ground plane (meshes relative to the file).

    Args:
        assembly: the placed robot.
        physics: step, solver, friction and servo settings written into the file.
        exact_merge: whether the pairs a parent-child filter skips were proven never
            to touch (``hormodular.sim.merging``); False adds them as explicit pairs.
        with_visuals: add the print meshes, a light and a chequered floor (for
            rendering; the collision pieces are then hidden).
        merged: one body per bolted group (default); False: one body per half, the
            bolted ones without a joint (MuJoCo welds them to their parent and filters
            their contacts as one body's), so one half's mass can be changed alone.
    """
    physics = physics or MjcfPhysics()
    geometry = assembly.geometry
    root = ET.Element("mujoco", model=assembly.name)
    root.append(
        ET.Comment(
            f" hormodular: {len(assembly.modules)} modules, servo {geometry.servo_name}; one "
            "body per bolted group, frames world-aligned at each hinge, zero pose = robot "
            "file pose "
        )
    )
    ET.SubElement(root, "compiler", angle="radian", autolimits="true", meshdir=".")
    ET.SubElement(
        root,
        "option",
        timestep=_num(physics.time_step_s),
        iterations=str(physics.iterations),
        tolerance=_num(physics.tolerance),
        integrator="implicitfast",
        cone=physics.cone,
        impratio=_num(physics.impratio),
        noslip_iterations=str(physics.noslip_iterations),
        gravity="0 0 -9.81",
    )
    default = ET.SubElement(root, "default")
    # condim 3: sliding friction only, as PyBullet's (no torsional or rolling friction).
    ET.SubElement(default, "geom", condim="3", friction=f"{_num(physics.friction)} 0 0")
    asset = ET.SubElement(root, "asset")
    for path in mesh_assets(geometry, with_visuals=with_visuals):
        name = Path(path).stem.removeprefix(f"{geometry.servo_name}_")
        ET.SubElement(asset, "mesh", name=name, file=path)
    world = ET.SubElement(root, "worldbody")
    ground = ET.SubElement(world, "geom", name="ground", type="plane", size="0 0 1")
    if with_visuals:
        ET.SubElement(
            asset,
            "texture",
            name="tiles",
            type="2d",
            builtin="checker",
            rgb1="0.85 0.86 0.82",
            rgb2="0.55 0.60 0.55",
            width="64",
            height="64",
        )
        # 10 cm tiles: the texture (2 x 2 tiles) repeats 5 times a metre.
        ET.SubElement(
            asset, "material", name="floor", texture="tiles", texrepeat="5 5", texuniform="true"
        )
        ground.set("size", "3 3 1")
        ground.set("material", "floor")
        ET.SubElement(world, "light", pos="0.4 -0.6 2", dir="-0.2 0.3 -1", directional="true")
    armature = geometry.stall_torque_nm * MOTOR_TIME_CONSTANT_S / geometry.no_load_speed_rad_s
    groups = link_groups(assembly, merged=merged)
    head = {body: members[0] for members in groups.values() for body in members}
    members_of = {members[0]: members for members in groups.values()}
    elements: dict[BodyKey, ET.Element] = {}
    root_body = members_of[assembly.root][0]
    elements[root_body] = _add_body(
        world, assembly, members_of[root_body], assembly.body_origin(root_body), with_visuals
    )
    elements[root_body].insert(0, ET.Element("freejoint", name=ROOT_JOINT))
    for joint in assembly.joints:
        if joint.kind != "revolute" and joint.child not in members_of:
            continue  # bolted into its parent's body
        parent = head[joint.parent]
        offset = assembly.body_origin(joint.child) - assembly.body_origin(parent)
        body = _add_body(elements[parent], assembly, members_of[joint.child], offset, with_visuals)
        elements[joint.child] = body
        if joint.kind != "revolute":
            continue  # a body without a joint: welded to its parent
        ET.SubElement(
            body,
            "joint",
            name=joint.name,
            type="hinge",
            axis=_vec(np.round(joint.axis_world, 12)),
            range=f"{_num(-math.pi / 2)} {_num(math.pi / 2)}",
            armature=_num(armature),
        )
        _order_children(body)
    if not exact_merge:
        _add_hidden_pairs(root, assembly)
    actuators = ET.SubElement(root, "actuator")
    torque = _num(geometry.stall_torque_nm)
    # In the order MuJoCo numbers the hinges (depth-first through the bodies), so that
    # actuator k drives the k-th hinge coordinate after the free joint's seven.
    for hinge in world.iter("joint"):
        ET.SubElement(
            actuators,
            "position",
            name=hinge.get("name", "").replace("joint", "servo"),
            joint=hinge.get("name", ""),
            kp=_num(physics.servo_p_gain * SERVO_KV_NM_S),
            kv=_num(SERVO_KV_NM_S),
            forcerange=f"-{torque} {torque}",
        )
    ET.indent(root)
    return ET.tostring(root, encoding="unicode") + "\n"


def _add_body(
    parent: ET.Element,
    assembly: Assembly,
    members: list[BodyKey],
    offset: np.ndarray,
    with_visuals: bool,
) -> ET.Element:
    """A body made of ``members`` (bolted together), framed at the first one's hinge."""
    geometry = assembly.geometry
    frame = assembly.body_origin(members[0])
    body = ET.SubElement(parent, "body", name=link_name(members[0]), pos=_vec(offset))
    inertials: list[Inertial] = []
    geoms = []
    for member in members:
        rotation = assembly.modules[member[0]].rotation
        mesh_origin = assembly.body_origin(member) - frame - rotation @ geometry.hinge_origin_m
        inertials.append(geometry.half(member[1]).inertial.rotated(rotation, mesh_origin))
        quat = Rotation.from_matrix(rotation).as_quat(scalar_first=True)
        for k in range(len(geometry.half(member[1]).collision)):
            geoms.append((member, k, _vec(mesh_origin), _vec(np.round(quat, 15))))
    inertial = combine(inertials)
    i = inertial.inertia_kg_m2
    ET.SubElement(
        body,
        "inertial",
        pos=_vec(inertial.com_m),
        mass=_num(inertial.mass_kg),
        fullinertia=_vec([i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2]]),
    )
    for member, k, pos, geom_quat in geoms:
        geom = ET.SubElement(
            body,
            "geom",
            name=f"{link_name(member)}_{k}",
            type="mesh",
            mesh=mesh_name(member[1], k),
            pos=pos,
            quat=geom_quat,
        )
        if with_visuals:
            geom.set("group", "3")  # hidden by the default renderer
            if k == 0:
                ET.SubElement(
                    body,
                    "geom",
                    type="mesh",
                    mesh=f"{member[1]}_print",
                    pos=pos,
                    quat=geom_quat,
                    contype="0",
                    conaffinity="0",
                    mass="0",
                    rgba=_COLOURS[member[1]],
                )
    return body


def _order_children(body: ET.Element) -> None:
    """MJCF wants a body's joints before its geoms and child bodies."""
    joints = [child for child in body if child.tag == "joint"]
    for joint in joints:
        body.remove(joint)
    for k, joint in enumerate(joints):
        body.insert(k, joint)


def _add_hidden_pairs(root: ET.Element, assembly: Assembly) -> None:
    """Explicit contact pairs for the halves a parent-child filter would skip."""
    contact = ET.SubElement(root, "contact")
    pieces = {half: len(assembly.geometry.half(half).collision) for half in HALVES}
    for pair in hidden_pairs(assembly):
        for a in range(pieces[pair.near[1]]):
            for b in range(pieces[pair.far[1]]):
                ET.SubElement(
                    contact,
                    "pair",
                    geom1=f"{link_name(pair.near)}_{a}",
                    geom2=f"{link_name(pair.far)}_{b}",
                )


def write_mjcf(assembly: Assembly, out_dir: Path, physics: MjcfPhysics | None = None) -> Path:
    """Write ``out_dir/<robot>.xml`` and the shared meshes; return the MJCF path."""
    out_dir = Path(out_dir)
    for relative, data in mesh_assets(assembly.geometry).items():
        target = out_dir / relative
        if not target.exists() or target.read_bytes() != data:
            write_bytes_atomic(target, data)
    # The sweep reads the separate-link URDF (a per-process temporary copy).
    exact = merging_is_exact(assembly, cached_urdf(assembly))
    return write_text_atomic(
        out_dir / f"{assembly.name}.xml", mjcf_text(assembly, physics, exact_merge=exact)
    )


def build_mjcf(
    robot: Robot, servo: ServoChoice, out_dir: Path, *, pcb: PcbChoice | None = None
) -> Path:
    """Build the MJCF of ``robot`` made of REPY modules around ``servo`` into ``out_dir``.

    Args:
        robot: a ``hormodular.robots.Robot``.
        servo: a ``hormodular.cad.Servo`` or a built-in servo name.
        out_dir: folder for ``<robot>.xml`` and ``meshes/`` (shared by every robot).
        pcb: a ``hormodular.cad.Pcb``; default: the board the CAD pairs with the servo.
    """
    from hormodular.sim.geometry import geometry_for

    return write_mjcf(assemble(robot, geometry_for(servo, pcb=pcb)), Path(out_dir))
