"""Where the modules of a robot are, at zero joint angles, from links and orientations.

Module frame (CONTRACTS): +X along the hinge towards the right connector, +Y towards
the front connector, +Z up. Connector faces of the reference module (digest): front and
back at ``y = ±length/2``, right and left at ``x = ±side_offset``.
"""

from __future__ import annotations

from collections import deque

import numpy as np

from hormodular.robots.model import CONNECTOR_NAMES, Robot

#: Reference module (Futaba 3003s REPY-2.1, digest): length and side connector offset, mm.
MODULE_LENGTH_MM = 82.6354
SIDE_CONNECTOR_OFFSET_MM = 25.8177

_NORMALS = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [-1.0, 0.0, 0.0]])


def connector_offsets_mm(
    *, length_mm: float = MODULE_LENGTH_MM, side_offset_mm: float = SIDE_CONNECTOR_OFFSET_MM
) -> np.ndarray:
    """(4, 3) float: connector face centres in the module frame, mm, by connector index."""
    half = length_mm / 2
    return np.array(
        [
            [0.0, half, 0.0],
            [side_offset_mm, 0.0, 0.0],
            [0.0, -half, 0.0],
            [-side_offset_mm, 0.0, 0.0],
        ]
    )


def module_positions_mm(
    robot: Robot,
    *,
    length_mm: float = MODULE_LENGTH_MM,
    side_offset_mm: float = SIDE_CONNECTOR_OFFSET_MM,
) -> np.ndarray:
    """(n, 3) float: module centres in the world, mm, module 0 at the origin.

    Each link places the remote module so that the two connector face centres coincide.
    """
    offsets = connector_offsets_mm(length_mm=length_mm, side_offset_mm=side_offset_mm)
    positions = np.zeros((robot.module_count, 3))
    done = {0}
    queue = deque([0])
    while queue:
        index = queue.popleft()
        rotation = robot.modules[index].rotation
        for connector, (remote, remote_connector) in robot.neighbours(index).items():
            if remote in done:
                continue
            face = positions[index] + rotation @ offsets[connector]
            positions[remote] = face - robot.modules[remote].rotation @ offsets[remote_connector]
            done.add(remote)
            queue.append(remote)
    return positions


def facing_problems(robot: Robot) -> list[str]:
    """Links whose connector faces do not face each other with the given orientations.

    In a physically possible description, the outward normals of two mated connectors
    are opposite in the world frame. An empty list means every link is consistent.
    """
    problems = []
    for link in robot.links:
        local = robot.modules[link.module].rotation @ _NORMALS[link.connector]
        remote = robot.modules[link.remote_module].rotation @ _NORMALS[link.remote_connector]
        if not np.allclose(local, -remote, atol=1e-9):
            problems.append(
                f"module {link.module} {CONNECTOR_NAMES[link.connector]} faces "
                f"{np.round(local).astype(int).tolist()} but module {link.remote_module} "
                f"{CONNECTOR_NAMES[link.remote_connector]} faces "
                f"{np.round(remote).astype(int).tolist()}"
            )
    return problems


def central_module(robot: Robot) -> int:
    """The module with the fewest links to the farthest module (lowest index on ties).

    The root of the simulators' kinematic tree and of the build guide's order. Rooting a
    tree there halves the depth of a snake: PyBullet's contact Jacobians walk from the
    touching body to the root, so a shallow tree steps faster.
    """
    indices = sorted(int(m.index) for m in robot.modules)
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
