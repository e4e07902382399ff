"""The order a person assembles a robot in: one connection per link of the robot file.

The build starts from the robot's central module (:func:`hormodular.robots.layout.central_module`,
the simulators' root) and walks the tree depth first, a module's connectors in index
order (front, right, back, left), so each limb is finished before the next one starts
and every step joins a new module to one already placed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hormodular.controller.orientation import Orientation, relative_orientation
from hormodular.robots.layout import central_module
from hormodular.robots.model import Robot

#: Where a module's top (+Z) can point in another module's frame: axis, sign -> words.
_UP_WORDS = {
    (0, 1): "its top toward module {p}'s right connector",
    (0, -1): "its top toward module {p}'s left connector",
    (1, 1): "its top toward module {p}'s front connector",
    (1, -1): "its top toward module {p}'s back connector",
    (2, 1): "the same way up as module {p}",
    (2, -1): "upside down relative to module {p}",
}


@dataclass(frozen=True)
class Connection:
    """One step of the build: module ``child`` joins module ``parent`` (already placed).

    Attributes:
        step: 1-based position in the build order.
        parent, parent_connector: the placed module and its connector (0 front, 1
            right, 2 back, 3 left).
        child, child_connector: the new module and the connector that meets it.
        relative_orientation: the child's relative orientation seen on the parent's
            connector, 0..3 quarter turns (thesis 3.3.12; what the hormone controller
            measures).
        child_up_in_parent: the child's +Z (top) in the parent's module frame, a unit
            axis (three integers).
        depth: links between the child and the root module.
    """

    step: int
    parent: int
    parent_connector: int
    child: int
    child_connector: int
    relative_orientation: int
    child_up_in_parent: tuple[int, int, int]
    depth: int

    @property
    def orientation_words(self) -> str:
        """Which way the new module's top points, in the placed module's frame."""
        axis = int(np.argmax(np.abs(self.child_up_in_parent)))
        sign = 1 if self.child_up_in_parent[axis] > 0 else -1
        return _UP_WORDS[(axis, sign)].format(p=self.parent)


def build_order(robot: Robot) -> tuple[int, tuple[Connection, ...]]:
    """The root module and one :class:`Connection` per link, in build order.

    Every module but the root appears exactly once as a child, and each connection's
    parent is the root or an earlier connection's child.
    """

    specs = {int(m.index): m for m in robot.modules}
    root = central_module(robot)
    placed = {root}
    depth = {root: 0}
    steps: list[Connection] = []

    def orientation(index: int) -> Orientation:
        spec = specs[index]
        return Orientation(spec.roll_deg, spec.pitch_deg, spec.yaw_deg)

    def visit(module: int) -> None:
        for connector, (remote, remote_connector) in robot.neighbours(module).items():
            if remote in placed:
                continue
            placed.add(remote)
            depth[remote] = depth[module] + 1
            up = specs[module].rotation.T @ specs[remote].rotation @ np.array([0.0, 0.0, 1.0])
            up_x, up_y, up_z = (int(np.rint(v)) for v in up)
            steps.append(
                Connection(
                    step=len(steps) + 1,
                    parent=module,
                    parent_connector=int(connector),
                    child=remote,
                    child_connector=int(remote_connector),
                    relative_orientation=relative_orientation(
                        int(connector), orientation(module), orientation(remote)
                    ),
                    child_up_in_parent=(up_x, up_y, up_z),
                    depth=depth[remote],
                )
            )
            visit(remote)

    visit(root)
    return root, tuple(steps)
