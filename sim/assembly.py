"""Place every module of a robot in the world and choose the kinematic tree.

Each module's world rotation comes from the robot file (the "IMU" angles,
``ModuleSpec.rotation``); its position follows from the links: the two mating
connector faces coincide. The rigid bodies are the module halves; the tree starts at
the most central module's lower half, follows the hinge inside a module (revolute) and the links
between modules (fixed). Everything is described at zero joint angles.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from hormodular.sim.errors import SimError
from hormodular.sim.geometry import HALVES, ModuleGeometry

if TYPE_CHECKING:
    from hormodular.robots import Robot

#: A rigid body of the assembly: (module index, "lower" | "upper").
BodyKey = tuple[int, str]
_TOL = 1e-6


@dataclass(frozen=True)
class PlacedModule:
    """A module's pose at zero joint angles: world point = ``rotation @ p + position_m``."""

    index: int
    rotation: np.ndarray
    position_m: np.ndarray

    def to_world(self, point: np.ndarray) -> np.ndarray:
        """A module-frame point (m) in world coordinates."""
        return self.rotation @ np.asarray(point, float) + self.position_m


@dataclass(frozen=True)
class TreeJoint:
    """One edge of the kinematic tree.

    Attributes:
        parent, child: the bodies it joins.
        kind: ``"revolute"`` (a module's hinge) or ``"fixed"`` (a link between modules).
        name: ``joint<i>`` for hinges, ``link_<a>c<x>_<b>c<y>`` for links.
        axis_world: (3,) hinge axis in world coordinates, signed so that a positive
            angle turns the module's upper half relative to its lower half (revolute only).
        module: the module whose hinge this is (revolute), else ``-1``.
    """

    parent: BodyKey
    child: BodyKey
    kind: str
    name: str
    axis_world: np.ndarray
    module: int


@dataclass(frozen=True)
class Assembly:
    """A robot's rigid bodies placed in the world at zero joint angles (metres).

    Attributes:
        name: robot name.
        geometry: the module type every module is an instance of.
        modules: one :class:`PlacedModule` per module index.
        joints: tree edges in breadth-first order from :attr:`root`.
        root: the body the tree starts at (the most central module's lower half).
    """

    name: str
    geometry: ModuleGeometry
    modules: tuple[PlacedModule, ...]
    joints: tuple[TreeJoint, ...]
    root: BodyKey

    def body_origin(self, body: BodyKey) -> np.ndarray:
        """World position of a body's frame: the module's hinge point (both halves)."""
        return self.modules[body[0]].to_world(self.geometry.hinge_origin_m)

    def bodies(self) -> list[BodyKey]:
        """All bodies, root first, in tree order."""
        return [self.root, *(joint.child for joint in self.joints)]

    def hinge_axes_world(self) -> list[np.ndarray]:
        """(3,) world hinge axis of each module at zero angles, index = module."""
        return [m.rotation @ self.geometry.hinge_axis for m in self.modules]

    def collision_vertices_world(self) -> np.ndarray:
        """(n, 3) float: every collision-mesh vertex of every body, world frame."""
        points = []
        for module in self.modules:
            for half in HALVES:
                for mesh in self.geometry.half(half).collision:
                    vertices = np.asarray(mesh.vertices, float)
                    points.append(vertices @ module.rotation.T + module.position_m)
        return np.concatenate(points)


def assemble(robot: Robot, geometry: ModuleGeometry) -> Assembly:
    """Place ``robot`` (a ``hormodular.robots.Robot``) built from ``geometry`` modules.

    The tree is rooted at the lower half of the most central module; the world frame
    is that module's frame translated to its origin (rotation from the robot file).

    Raises:
        SimError: two linked connectors whose faces do not meet (their world normals are
            not opposite), a connector the module does not have, or a closed loop.
    """
    name = str(robot.name)
    specs = list(robot.modules)
    if not specs:
        raise SimError("robot has no modules", source=name)
    rotations = {int(s.index): np.asarray(s.rotation, float) for s in specs}
    centre = _central_module(robot, sorted(rotations))
    positions: dict[int, np.ndarray] = {centre: np.zeros(3)}
    joints: list[TreeJoint] = []
    root: BodyKey = (centre, "lower")
    reached: set[BodyKey] = {root}
    placed_links: set[frozenset[tuple[int, int]]] = set()
    queue: deque[BodyKey] = deque([root])
    while queue:
        body = queue.popleft()
        module, half = body
        other = (module, "upper" if half == "lower" else "lower")
        if other in reached and not any(j.module == module for j in joints):
            raise SimError(
                f"closed kinematic loop: both halves of module {module} are linked to the "
                "rest of the robot (URDF needs a tree)",
                source=name,
            )
        if other not in reached:
            axis = rotations[module] @ geometry.hinge_axis
            # Positive angle turns upper relative to lower; reversed when upper is parent.
            sign = 1.0 if half == "lower" else -1.0
            joints.append(TreeJoint(body, other, "revolute", f"joint{module}", sign * axis, module))
            reached.add(other)
            queue.append(other)
        for connector, (remote, remote_connector) in sorted(robot.neighbours(module).items()):
            local = _connector(geometry, name, module, connector)
            if local.half != half:
                continue
            far = _connector(geometry, name, remote, remote_connector)
            child: BodyKey = (remote, far.half)
            key = frozenset({(module, int(connector)), (remote, int(remote_connector))})
            if key in placed_links:
                continue  # the reverse direction of a link already placed
            if child in reached:
                raise SimError(
                    f"closed kinematic loop through module {module} connector {connector} "
                    f"and module {remote} connector {remote_connector} (URDF needs a tree)",
                    source=name,
                )
            _check_faces_meet(
                name, rotations, module, connector, local, remote, remote_connector, far
            )
            positions[remote] = (
                positions[module]
                + rotations[module] @ local.origin_m
                - rotations[remote] @ far.origin_m
            )
            link_name = f"link_m{module}c{connector}_m{remote}c{remote_connector}"
            joints.append(TreeJoint(body, child, "fixed", link_name, np.zeros(3), -1))
            placed_links.add(key)
            reached.add(child)
            queue.append(child)
    missing = sorted(set(rotations) - set(positions))
    if missing:
        raise SimError(f"modules {missing} are not connected to module {centre}", source=name)
    placed = tuple(PlacedModule(i, rotations[i], positions[i]) for i in sorted(rotations))
    return Assembly(name, geometry, placed, tuple(joints), root)


def _central_module(robot: Robot, indices: list[int]) -> int:
    """The module with the fewest links to the farthest module (lowest index on ties).

    Rooting the tree there halves the depth of a snake: PyBullet's contact Jacobians
    walk from the touching body to the root, so a shallow tree steps faster.
    """
    best, best_depth = indices[0], len(indices) + 1
    for start in indices:
        depth = {start: 0}
        queue = deque([start])
        while queue:
            module = queue.popleft()
            for remote, _ in robot.neighbours(module).values():
                if remote not in depth:
                    depth[remote] = depth[module] + 1
                    queue.append(remote)
        eccentricity = max(depth.values()) if len(depth) == len(indices) else len(indices)
        if eccentricity < best_depth:
            best, best_depth = start, eccentricity
    return best


def _connector(geometry: ModuleGeometry, name: str, module: int, connector: int):
    try:
        return geometry.connectors[int(connector)]
    except KeyError:
        raise SimError(f"module {module} has no connector {connector}", source=name) from None


def _check_faces_meet(name, rotations, module, connector, local, remote, remote_connector, far):
    n_local = rotations[module] @ local.normal
    n_remote = rotations[remote] @ far.normal
    if not np.allclose(n_local, -n_remote, atol=1e-6):
        raise SimError(
            f"connector {connector} of module {module} faces {np.round(n_local, 3).tolist()} "
            f"but connector {remote_connector} of module {remote} faces "
            f"{np.round(n_remote, 3).tolist()}; the orientations in the robot file cannot "
            "both be right",
            source=name,
            field=f"module {module}",
        )
