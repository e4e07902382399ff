"""Each joint's collision-free range with the other joints at zero (the fastener audit).

A robot's modules can hit each other long before a hinge reaches ±90° (in
MultiDof-11-2, bending joint 1 alone brings legs together). :func:`joint_ranges`
turns one hinge at a time in the simulator's own collision shapes (the URDF with
separate links, in a scratch PyBullet client) and reports, for each direction, the
last angle at which no link on the hinge's moving side touches a link on its fixed
side. The simulator keeps self-collision on, so these are the angles a gait can
really use.
"""

from __future__ import annotations

import math
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from hormodular.sim.assembly import Assembly, BodyKey, assemble
from hormodular.sim.geometry import geometry_for

if TYPE_CHECKING:
    from hormodular.cad import Pcb, Servo
    from hormodular.robots import Robot

#: The hinge range of a module (degrees).
LIMIT_DEG = 90.0
#: Step of the sweep (degrees); the reported limit is the last free sample.
STEP_DEG = 1.0
#: Penetration (m) above which two links count as touching (PyBullet reports
#: distances to within its contact margin).
TOUCH_M = 1e-4


@dataclass(frozen=True)
class JointRange:
    """One joint's collision-free range (degrees) and what stops it.

    Attributes:
        joint: joint name (``joint<i>``, ``i`` = module index).
        module: the module whose hinge it is.
        lower_deg, upper_deg: the range (−90 / +90 when nothing stops it).
        stopped_by: for each end, the two links that touch just past it (or ``None``).
    """

    joint: str
    module: int
    lower_deg: float
    upper_deg: float
    stopped_by: tuple[tuple[str, str] | None, tuple[str, str] | None]


def moving_side(assembly: Assembly, joint_name: str) -> set[BodyKey]:
    """Bodies that turn with the hinge ``joint_name`` (its child and everything below)."""
    children: dict[BodyKey, list[BodyKey]] = {}
    for joint in assembly.joints:
        children.setdefault(joint.parent, []).append(joint.child)
    start = next(j.child for j in assembly.joints if j.name == joint_name)
    moving, stack = {start}, [start]
    while stack:
        for child in children.get(stack.pop(), []):
            moving.add(child)
            stack.append(child)
    return moving


def joint_ranges(
    robot: Robot, servo: Servo | str, *, pcb: Pcb | str | None = None, step_deg: float = STEP_DEG
) -> list[JointRange]:
    """The collision-free range of every joint of ``robot`` built with ``servo``."""
    from hormodular.sim.bullet import scratch_body
    from hormodular.sim.urdf import link_name, write_urdf

    assembly = assemble(robot, geometry_for(servo, pcb=pcb))
    with tempfile.TemporaryDirectory(prefix="hormodular-ranges-") as tmp:
        path = write_urdf(assembly, Path(tmp))
        with scratch_body(path) as (p, client, body):
            links = {p.getBodyInfo(body, physicsClientId=client)[0].decode(): -1}
            joints = {}
            for j in range(p.getNumJoints(body, physicsClientId=client)):
                info = p.getJointInfo(body, j, physicsClientId=client)
                links[info[12].decode()] = j
                joints[info[1].decode()] = j
            result = []
            for joint in assembly.joints:
                if joint.kind != "revolute":
                    continue
                moving = moving_side(assembly, joint.name)
                fixed = [b for b in assembly.bodies() if b not in moving]
                pairs = [
                    (links[link_name(a)], links[link_name(b)], link_name(a), link_name(b))
                    for a in sorted(moving)
                    for b in sorted(fixed)
                ]
                ends = []
                for sign in (-1.0, 1.0):
                    ends.append(
                        _free_until(p, client, body, joints[joint.name], pairs, sign, step_deg)
                    )
                p.resetJointState(body, joints[joint.name], 0.0, physicsClientId=client)
                (low, low_by), (high, high_by) = ends
                result.append(JointRange(joint.name, joint.module, low, high, (low_by, high_by)))
    return result


def _free_until(p, client, body, joint, pairs, sign, step_deg):
    """Last free angle turning ``joint`` in direction ``sign``, and what stops it."""
    steps = round(LIMIT_DEG / step_deg)
    last = 0.0
    for k in range(1, steps + 1):
        angle = sign * k * step_deg
        p.resetJointState(body, joint, math.radians(angle), physicsClientId=client)
        for a, b, name_a, name_b in pairs:
            points = p.getClosestPoints(
                body, body, 0.0, linkIndexA=a, linkIndexB=b, physicsClientId=client
            )
            if any(float(point[8]) < -TOUCH_M for point in points):
                return last, (name_a, name_b)
        last = angle
    return last, None
