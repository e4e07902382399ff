"""The planar engine: a side-view pymunk model of robots whose hinges are all parallel.

Pitch-pitch chains (the thesis' Y1-style snakes) move in the vertical plane normal to
their hinge axes, so a 2-D model built from the same assembly as the URDF (masses,
centres of mass, inertia about the hinge axis, collision hulls projected onto the
plane, hinge points, servo limits) runs an order of magnitude faster than PyBullet.

Plane coordinates: ``X`` along ``u = z × a`` (``a`` = the common hinge axis, ``z`` up),
``Y`` up. A counter-clockwise pymunk angle is then a rotation about ``+a``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from hormodular.controller import RobotInterface
from hormodular.sim.assembly import Assembly, BodyKey
from hormodular.sim.errors import SimError
from hormodular.sim.inertia import combine
from hormodular.sim.recorder import SteppedEpisode
from hormodular.sim.settings import SimSettings

if TYPE_CHECKING:
    import pymunk

    from hormodular.robots import Robot
    from hormodular.sim.geometry import PcbChoice, ServoChoice

_GRAVITY = 9.81
_PARALLEL_TOLERANCE = 1e-6


def planar_axis(assembly: Assembly) -> np.ndarray:
    """The common, horizontal hinge axis of the assembly, or :class:`SimError`.

    The error names the first joint whose hinge is not parallel to joint 0's.
    """
    axes = assembly.hinge_axes_world()
    first = axes[0]
    for index, axis in enumerate(axes):
        if abs(float(axis @ first)) < 1.0 - _PARALLEL_TOLERANCE:
            raise SimError(
                f"joint {index} hinge axis {np.round(axis, 3).tolist()} is not parallel to "
                f"joint 0's {np.round(first, 3).tolist()}; the planar engine models only "
                "robots whose hinges are all parallel (pitch-pitch chains)",
                source=assembly.name,
                field=f"joint {index}",
            )
    if abs(float(first[2])) > _PARALLEL_TOLERANCE:
        raise SimError(
            "the hinge axes are not horizontal, so the robot does not move in a vertical plane",
            source=assembly.name,
            field="joint 0",
        )
    return first


class PlanarRobot(SteppedEpisode, RobotInterface):
    """A robot of REPY modules simulated in 2-D with pymunk (same interface as PyBullet's).

    Angles in degrees (0 = straight, ±90), time in s, distance in m. Each rigid group
    (module halves bolted together across a link) is one pymunk body; each hinge a pivot,
    a ±90° limit and the servo: a rotary constraint held at the target whose error
    correction is the servo model (speed = gain · error clamped to the no-load speed by
    ``max_bias``, torque at most the stall torque by ``max_force``), solved by chipmunk
    itself, so no Python runs per physics step.
    ``reset()`` rebuilds the world and settles it, so every episode starts identically.
    Not thread-safe.
    """

    engine = "planar"

    def __init__(
        self,
        robot: Robot,
        *,
        servo: ServoChoice = "futaba3003s",
        settings: SimSettings | None = None,
        pcb: PcbChoice | None = None,
        with_visuals: bool = False,
    ):
        del with_visuals  # the side view is drawn from the collision hulls
        self._set_up(robot, servo, settings, pcb)
        self.axis = planar_axis(self.assembly)
        self.u = np.cross([0.0, 0.0, 1.0], self.axis)
        self._dt = self.settings.planar_time_step_s
        self._groups = self._rigid_groups()
        self.reset()

    # -------------------------------------------------------------- model
    def _rigid_groups(self) -> dict[BodyKey, int]:
        """Body -> group index: halves joined by fixed links move as one body."""
        group = {body: k for k, body in enumerate(self.assembly.bodies())}
        for joint in self.assembly.joints:
            if joint.kind == "fixed":
                old, new = group[joint.child], group[joint.parent]
                for body, g in group.items():
                    if g == old:
                        group[body] = new
        order = {g: k for k, g in enumerate(sorted(set(group.values())))}
        return {body: order[g] for body, g in group.items()}

    def _plane(self, points: np.ndarray) -> np.ndarray:
        """(n, 3) world points -> (n, 2) plane coordinates."""
        return np.stack([points @ self.u, points[:, 2]], axis=1)

    def _build(self) -> None:
        import pymunk

        s, geometry = self.settings, self.assembly.geometry
        space = pymunk.Space()
        space.gravity = (0.0, -_GRAVITY)
        space.iterations = s.planar_solver_iterations
        lowest = float(self.assembly.collision_vertices_world()[:, 2].min())
        lift = s.drop_height_m - lowest
        dx = s.drop_jitter()[0]
        members: dict[int, list[BodyKey]] = {}
        for body, g in self._groups.items():
            members.setdefault(g, []).append(body)
        self._bodies: list[pymunk.Body] = []
        self._lateral = 0.0
        total_mass = 0.0
        for g in sorted(members):
            inertials, hulls = [], []
            for module_index, half in members[g]:
                module = self.assembly.modules[module_index]
                part = geometry.half(half)
                inertials.append(part.inertial.rotated(module.rotation, module.position_m))
                pieces = [np.asarray(mesh.vertices, float) for mesh in part.collision]
                if self.settings.collision == "hull":
                    pieces = [np.concatenate(pieces)]  # one outline per half (fast)
                for vertices in pieces:
                    world = vertices @ module.rotation.T + module.position_m
                    hulls.append(_outline(self._plane(world)))
            inertial = combine(inertials)
            com_plane = self._plane(inertial.com_m[None, :])[0]
            moment = float(self.axis @ inertial.inertia_kg_m2 @ self.axis)
            rigid = pymunk.Body(inertial.mass_kg, moment)
            rigid.position = (float(com_plane[0] + dx), float(com_plane[1] + lift))
            shapes = []
            for hull in hulls:
                shape = pymunk.Poly(
                    rigid, [tuple(v) for v in (hull - com_plane).tolist()], radius=0.0005
                )
                shape.friction = 1.0  # pymunk multiplies: robot 1 x ground = setting
                shape.elasticity = 0.0
                shapes.append(shape)
            space.add(rigid, *shapes)
            self._bodies.append(rigid)
            self._lateral += inertial.mass_kg * float(inertial.com_m @ self.axis)
            total_mass += inertial.mass_kg
        self._lateral /= total_mass
        root = self.assembly.root
        self._root_body = self._bodies[self._groups[root]]
        hinge = self._plane(self.assembly.body_origin(root)[None, :])[0] + (dx, lift)
        self._root_local = tuple((hinge - np.asarray(tuple(self._root_body.position))).tolist())
        self._root_lateral = float(self.assembly.body_origin(root) @ self.axis)
        self._masses = np.array([b.mass for b in self._bodies])
        ground = pymunk.Segment(space.static_body, (-1000.0, 0.0), (1000.0, 0.0), 0.0)
        ground.friction = s.friction
        ground.elasticity = 0.0
        space.add(ground)
        self._joints: list[tuple[pymunk.Body, pymunk.Body, float, pymunk.RotaryLimitJoint]] = []
        by_module = {}
        for joint in self.assembly.joints:
            if joint.kind != "revolute":
                continue
            a = self._bodies[self._groups[(joint.module, "lower")]]
            b = self._bodies[self._groups[(joint.module, "upper")]]
            hinge = self._plane(self.assembly.body_origin(joint.parent)[None, :])[0]
            anchor = (float(hinge[0] + dx), float(hinge[1] + lift))
            pivot = pymunk.PivotJoint(a, b, anchor)
            pivot.collide_bodies = False
            # Joint angle = sign * (angle_upper - angle_lower), sign from the axis direction.
            lower_to_upper = self.assembly.modules[joint.module].rotation @ geometry.hinge_axis
            sign = 1.0 if float(lower_to_upper @ self.axis) > 0 else -1.0
            limit = pymunk.RotaryLimitJoint(a, b, -math.pi / 2, math.pi / 2)
            limit.collide_bodies = False
            motor = pymunk.RotaryLimitJoint(a, b, 0.0, 0.0)
            motor.max_force = self.servo.stall_torque_nm
            motor.max_bias = self.servo.no_load_speed_rad_s
            # Chipmunk corrects a fraction 1 - error_bias**dt of the error per step, i.e.
            # joint speed = -ln(error_bias) * error: the servo's P-gain.
            motor.error_bias = math.exp(-self.servo.p_gain)
            motor.collide_bodies = False
            space.add(pivot, limit, motor)
            by_module[joint.module] = (a, b, sign, motor)
        self._joints = [by_module[i] for i in range(self.joint_count)]
        self._rest = [b.angle - a.angle for a, b, _, _ in self._joints]
        self._set_min, self._set_max = _limit_setters()
        self._position_of = _position_getter()
        self._body_handles = [_c_handle(body, "_body") for body in self._bodies]
        self._total_mass = float(self._masses.sum())
        self._space_step, self._space_handle = _space_stepper(space)
        self._servos = [
            (sign, rest, _c_handle(servo, "_constraint"))
            for (_, _, sign, servo), rest in zip(self._joints, self._rest, strict=True)
        ]
        self._space: pymunk.Space | None = space

    # -------------------------------------------------------- RobotInterface
    def start(self) -> None:
        """Begin an episode at the settled rest pose (same as :meth:`reset`)."""
        self.reset()

    def stop(self) -> None:
        """End the episode (nothing to release)."""

    def reset(self) -> None:
        """Rebuild the world, drop and settle the robot, clock 0, empty trajectory."""
        self._build()
        self._apply_targets([0.0] * self.joint_count)
        self._steps = 0
        self._step(round(self.settings.settle_s / self._dt))
        self._begin_episode()

    def _apply_targets(self, targets_rad: Sequence[float]) -> None:
        self._targets = list(targets_rad)
        for (sign, rest, handle), target in zip(self._servos, self._targets, strict=True):
            value = sign * target + rest
            self._set_min(handle, value)
            self._set_max(handle, value)

    def base_pose(self) -> tuple[list[float], list[float]]:
        """World pose of the root body's frame (its hinge point): ``(xyz m, xyzw)``.

        The plane point maps back to 3-D as in :meth:`centre_of_mass`; the body's pymunk
        angle is a rotation about the common hinge axis.
        """
        x, y = self._root_body.local_to_world(self._root_local)
        position = x * self.u + self._root_lateral * self.axis + np.array([0.0, 0.0, y])
        half = 0.5 * float(self._root_body.angle)
        quaternion = [*(math.sin(half) * self.axis).tolist(), math.cos(half)]
        return [float(v) for v in position], [float(v) for v in quaternion]

    # --------------------------------------------------------------- helpers
    def centre_of_mass(self) -> np.ndarray:
        """(3,) float world centre of mass (m); the lateral coordinate stays constant."""
        get, handles = self._position_of, self._body_handles
        x = y = 0.0
        for mass, handle in zip(self._masses.tolist(), handles, strict=True):
            position = get(handle)
            x += mass * position.x
            y += mass * position.y
        total = self._total_mass
        return (x / total) * self.u + self._lateral * self.axis + np.array([0.0, 0.0, y / total])

    def render_frame(self, width: int, height: int) -> np.ndarray:
        """(height, width, 3) uint8 side view, camera following the centre of mass."""
        from PIL import Image, ImageDraw

        image = Image.new("RGB", (width, height), (235, 240, 245))
        draw = ImageDraw.Draw(image)
        positions = np.array([tuple(b.position) for b in self._bodies])
        com = self._masses @ positions / float(self._masses.sum())
        extent = float(np.ptp(self.assembly.collision_vertices_world()[:, :2], axis=0).max())
        scale = 0.8 * width / max(0.3, extent)
        ground_y = int(height * 0.8)

        def to_px(x: float, y: float) -> tuple[float, float]:
            return (width / 2 + (x - com[0]) * scale, ground_y - y * scale)

        draw.rectangle([0, ground_y, width, height], fill=(150, 165, 140))
        for k in range(-50, 51):
            gx = to_px(round(com[0], 1) + 0.1 * k, 0.0)[0]
            draw.line([gx, ground_y, gx, ground_y + 6], fill=(90, 100, 85))
        colours = [(40, 40, 40), (255, 102, 0)]
        first_module: dict[int, int] = {}
        for (module, _), group in self._groups.items():
            first_module[group] = min(module, first_module.get(group, module))
        for index, body in enumerate(self._bodies):
            colour = colours[first_module[index] % 2]  # alternate along the chain
            for shape in body.shapes:
                points = [to_px(*body.local_to_world(v)) for v in shape.get_vertices()]
                draw.polygon(points, fill=colour, outline=(0, 0, 0))
        return np.asarray(image, np.uint8)

    def close(self) -> None:
        """Release the world."""
        self._space = None

    def _measured_rad(self) -> list[float]:
        return [
            sign * ((b.angle - a.angle) - rest)
            for (a, b, sign, _), rest in zip(self._joints, self._rest, strict=True)
        ]

    def _step(self, count: int) -> None:
        step, handle, dt = self._space_step, self._space_handle, self._dt
        for _ in range(count):
            step(handle, dt)
        self._steps += count


def _limit_setters():
    """Setters of a rotary limit's ``min`` and ``max``: chipmunk's C functions if present.

    pymunk's typed property wrappers cost ~3 µs per write, as much as a physics step of
    this small model; the C functions take under 1 µs. Falls back to the public
    properties if a pymunk release moves its internals (then handles are the objects).
    """
    try:
        from pymunk._chipmunk import lib

        return lib.cpRotaryLimitJointSetMin, lib.cpRotaryLimitJointSetMax
    except (ImportError, AttributeError):  # pragma: no cover - other pymunk layouts
        return (lambda c, v: setattr(c, "min", v)), (lambda c, v: setattr(c, "max", v))


def _position_getter():
    """``get(handle)`` -> a body's position (``.x``, ``.y``): chipmunk's C getter if present.

    The centre of mass is read at the trajectory rate; pymunk's ``Body.position``
    wrapper builds a ``Vec2d`` per body and call, several times the C call.
    """
    try:
        from pymunk._chipmunk import lib

        return lib.cpBodyGetPosition
    except (ImportError, AttributeError):  # pragma: no cover - other pymunk layouts
        return lambda body: body.position


def _space_stepper(space: pymunk.Space) -> tuple[Any, Any]:
    """``(step, handle)`` with ``step(handle, dt)`` advancing the space by ``dt``.

    chipmunk's ``cpSpaceStep`` directly: pymunk's ``Space.step`` wrapper (locking and
    post-step callbacks, which this model does not use) costs as much as the step.
    """
    try:
        from pymunk._chipmunk import lib

        return lib.cpSpaceStep, space._space  # chipmunk's own handle, not pymunk API
    except (ImportError, AttributeError):  # pragma: no cover - other pymunk layouts
        return (lambda s, dt: s.step(dt)), space


def _c_handle(obj: object, name: str) -> object:
    """The chipmunk handle ``_limit_setters`` expects (the object itself on fallback)."""
    try:
        from pymunk._chipmunk import lib  # noqa: F401
    except ImportError:  # pragma: no cover
        return obj
    return getattr(obj, name, obj)


def _outline(points: np.ndarray) -> np.ndarray:
    """(k, 2) counter-clockwise convex outline of (n, 2) points (pymunk wants few)."""
    from scipy.spatial import ConvexHull

    return points[ConvexHull(points).vertices]
