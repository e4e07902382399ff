"""Checks that a URDF written by :mod:`hormodular.sim.urdf` is physically sound."""

from __future__ import annotations

import itertools
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from hormodular.sim.inertia import inertia_problem

#: Overlap (m) beyond which two bodies count as intersecting (meshes meet face to face).
PENETRATION_TOLERANCE_M = 2e-4


def inertial_problems(urdf_path: Path) -> list[str]:
    """Links whose mass is not positive or whose inertia tensor is not physical."""
    problems = []
    for link in ET.parse(urdf_path).getroot().iter("link"):
        name = link.get("name")
        inertial = link.find("inertial")
        if inertial is None:
            problems.append(f"link {name}: no <inertial>")
            continue
        mass_element, inertia_element = inertial.find("mass"), inertial.find("inertia")
        if mass_element is None or inertia_element is None:
            problems.append(f"link {name}: <inertial> without <mass> or <inertia>")
            continue
        mass = float(mass_element.get("value", "nan"))
        if not mass > 0:
            problems.append(f"link {name}: mass {mass} is not positive")
        i = {k: float(v) for k, v in inertia_element.attrib.items()}
        tensor = np.array(
            [
                [i["ixx"], i["ixy"], i["ixz"]],
                [i["ixy"], i["iyy"], i["iyz"]],
                [i["ixz"], i["iyz"], i["izz"]],
            ]
        )
        problem = inertia_problem(tensor)
        if problem:
            problems.append(f"link {name}: inertia {problem}")
    return problems


def yourdfpy_problems(urdf_path: Path) -> list[str]:
    """What yourdfpy's validator reports (empty when the file is valid)."""
    import yourdfpy

    model = yourdfpy.URDF.load(
        str(urdf_path),
        build_scene_graph=False,
        load_meshes=False,
        mesh_dir=str(Path(urdf_path).parent),
    )
    return [] if model.validate() else ["yourdfpy: URDF does not validate"]


def self_intersections(urdf_path: Path) -> list[tuple[str, str, float]]:
    """Pairs of non-adjacent links that overlap in the zero pose: ``(a, b, depth_m)``.

    PyBullet pads every convex shape by a 1 mm margin, and links with several shapes
    ignore a margin change, so the URDF's shapes are read back from PyBullet and
    re-created one per body with no margin; their contact points give true depths.
    """
    from hormodular.sim.bullet import scratch_body

    with scratch_body(urdf_path) as (p, client, body):
        names = {-1: p.getBodyInfo(body, physicsClientId=client)[0].decode()}
        parent = {}
        for j in range(p.getNumJoints(body, physicsClientId=client)):
            info = p.getJointInfo(body, j, physicsClientId=client)
            names[j] = info[12].decode()
            parent[j] = info[16]
        pieces = {link: _exact_pieces(p, client, body, link) for link in names}
        found = []
        for a, b in itertools.combinations(sorted(names), 2):
            if parent.get(b) == a or parent.get(a) == b:
                continue  # joined by a joint: they touch by design
            depth = 0.0
            for shape_a in pieces[a]:
                for shape_b in pieces[b]:
                    points = p.getClosestPoints(shape_a, shape_b, 0.0, physicsClientId=client)
                    depth = min([depth, *(pt[8] for pt in points)])
            if depth < -PENETRATION_TOLERANCE_M:
                found.append((names[a], names[b], float(depth)))
        return found


def _exact_pieces(p, client: int, body: int, link: int) -> list[int]:
    """One static body per collision mesh of ``link``, placed as loaded, margin 0."""
    if link == -1:
        frame_pos, frame_orn = p.getBasePositionAndOrientation(body, physicsClientId=client)
    else:
        state = p.getLinkState(body, link, physicsClientId=client)
        frame_pos, frame_orn = state[0], state[1]  # the link's inertial frame
    bodies = []
    for shape in p.getCollisionShapeData(body, link, physicsClientId=client):
        _, _, kind, scale, filename, local_pos, local_orn = shape[:7]
        if kind != p.GEOM_MESH:
            continue
        position, orientation = p.multiplyTransforms(
            frame_pos, frame_orn, local_pos, local_orn, physicsClientId=client
        )
        collision = p.createCollisionShape(
            p.GEOM_MESH, fileName=filename.decode(), meshScale=scale, physicsClientId=client
        )
        piece = p.createMultiBody(
            0,
            collision,
            basePosition=position,
            baseOrientation=orientation,
            physicsClientId=client,
        )
        p.changeDynamics(piece, -1, collisionMargin=0.0, physicsClientId=client)
        bodies.append(piece)
    return bodies


def urdf_problems(urdf_path: Path) -> list[str]:
    """Every problem found by the checks above (empty list = valid)."""
    problems = inertial_problems(urdf_path) + yourdfpy_problems(urdf_path)
    problems += [
        f"links {a} and {b} intersect by {-depth * 1000:.2f} mm in the zero pose"
        for a, b, depth in self_intersections(urdf_path)
    ]
    return problems
