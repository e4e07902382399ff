"""When merging a robot's bolted halves into one PyBullet body is exact.

PyBullet's ``URDF_MERGE_FIXED_LINKS`` joins the links a fixed joint bolts together,
which halves the bodies of a REPY robot and doubles the stepping speed
(``docs/performance.md``). Self-collision with ``EXCLUDE_PARENT`` then skips every pair
of links on the two sides of a hinge, not only the hinge's own two halves (which never
collide in either model). Those extra pairs turn about one hinge only, so one sweep of
that hinge over its range tells whether they can ever meet: when none comes within
reach, merging changes nothing but the speed. :func:`merging_is_exact` runs the sweep
(once per robot and module type per process) and the simulator merges only then.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hormodular.sim.assembly import Assembly, BodyKey, TreeJoint

#: How far past its ±90° limits a hinge is swept (PyBullet's limits are soft).
SWEEP_LIMIT_DEG = 95.0
#: Sweep step (degrees); the clearance demanded covers the motion between samples.
SWEEP_STEP_DEG = 1.0
#: Step (degrees) of the fine sweep around the coarse sweep's close approaches.
FINE_STEP_DEG = 0.05
#: Clearance (m) demanded beyond the motion between samples.
MIN_CLEARANCE_M = 2e-5

_VERDICTS: dict[tuple[str, int, int], bool] = {}


@dataclass(frozen=True, eq=False)
class HiddenPair:
    """Two links that a merged model no longer checks, and the hinge between them.

    Attributes:
        hinge: the revolute joint whose two rigid groups the links belong to.
        near: a link on the hinge's parent side.
        far: a link on the hinge's child side.
    """

    hinge: TreeJoint
    near: BodyKey
    far: BodyKey


@dataclass(frozen=True, eq=False)
class PairClearance:
    """The closest two hidden links come over the sweep of their hinge.

    Attributes:
        pair: the links and their hinge.
        clearance_m: smallest distance found (negative: they overlap at some angle;
            ``inf``: never within the distance the sweep looks at).
        needed_m: what it must exceed to rule contact out between samples.
        angle_deg: hinge angle of the closest approach.
    """

    pair: HiddenPair
    clearance_m: float
    needed_m: float
    angle_deg: float

    @property
    def safe(self) -> bool:
        """True when the two links can never touch."""
        return self.clearance_m > self.needed_m


def rigid_groups(assembly: Assembly) -> dict[BodyKey, int]:
    """Body -> index of the group of bodies bolted together by fixed joints."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    bodies = assembly.bodies()
    index = {body: i for i, body in enumerate(bodies)}
    fixed = [(index[j.parent], index[j.child]) for j in assembly.joints if j.kind == "fixed"]
    rows = [a for a, _ in fixed]
    cols = [b for _, b in fixed]
    graph = coo_matrix(
        (np.ones(len(fixed), int), (np.asarray(rows, int), np.asarray(cols, int))),
        shape=(len(bodies), len(bodies)),
    )
    _, labels = connected_components(graph, directed=False)
    return {body: int(labels[index[body]]) for body in bodies}


def hidden_pairs(assembly: Assembly) -> list[HiddenPair]:
    """Every pair a merged model stops checking that the separate-link model checks."""
    group = rigid_groups(assembly)
    by_group: dict[int, list[BodyKey]] = {}
    for body, index in group.items():
        by_group.setdefault(index, []).append(body)
    pairs = []
    for joint in assembly.joints:
        if joint.kind != "revolute":
            continue
        for near in sorted(by_group[group[joint.parent]]):
            for far in sorted(by_group[group[joint.child]]):
                if (near, far) != (joint.parent, joint.child):
                    pairs.append(HiddenPair(joint, near, far))
    return pairs


def sweep_clearances(assembly: Assembly, urdf_path: Path) -> list[PairClearance]:
    """Sweep each hinge with hidden pairs and measure how close those pairs come.

    Uses the separate-link URDF ``urdf_path`` in a scratch PyBullet client; distances
    are between the shapes PyBullet collides (its margin included). A coarse sweep
    finds the close approaches, a fine one around each decides them: between two
    samples a link moves at most its reach from the hinge axis times the step, so a
    sampled clearance above half that rules contact out in between.
    """
    from hormodular.sim.bullet import scratch_body

    pairs = hidden_pairs(assembly)
    if not pairs:
        return []
    with scratch_body(urdf_path) as (p, client, body):
        sweep = _Sweep(p, client, body, assembly)
        return [sweep.closest(pair) for members in _by_hinge(pairs) for pair in members]


class _Sweep:
    """Distances of hidden pairs in one scratch client, hinge by hinge."""

    def __init__(self, p, client: int, body: int, assembly: Assembly):
        self._p, self._client, self._body, self._assembly = p, client, body, assembly
        self._link = {p.getBodyInfo(body, physicsClientId=client)[0].decode(): -1}
        self._joint: dict[str, int] = {}
        for j in range(p.getNumJoints(body, physicsClientId=client)):
            info = p.getJointInfo(body, j, physicsClientId=client)
            self._link[info[12].decode()] = j
            self._joint[info[1].decode()] = j

    def closest(self, pair: HiddenPair) -> PairClearance:
        """Closest approach of one pair over its hinge's range, decided finely."""
        reach = _reach_m(self._assembly, pair)
        coarse = np.arange(-SWEEP_LIMIT_DEG, SWEEP_LIMIT_DEG + 1e-9, SWEEP_STEP_DEG)
        needed = reach * math.radians(SWEEP_STEP_DEG) / 2 + MIN_CLEARANCE_M
        distances = self._distances(pair, coarse, needed)
        close = coarse[distances <= needed]
        step, clearance, angle = SWEEP_STEP_DEG, float(distances.min()), 0.0
        angle = float(coarse[int(distances.argmin())])
        if close.size:
            step = FINE_STEP_DEG
            needed = reach * math.radians(step) / 2 + MIN_CLEARANCE_M
            fine = np.unique(
                np.concatenate(
                    [np.arange(a - SWEEP_STEP_DEG, a + SWEEP_STEP_DEG + 1e-9, step) for a in close]
                )
            )
            fine = fine[np.abs(fine) <= SWEEP_LIMIT_DEG + 1e-9]
            distances = self._distances(pair, fine, needed)
            clearance = float(distances.min())
            angle = float(fine[int(distances.argmin())])
        return PairClearance(pair, clearance, needed, angle)

    def _distances(self, pair: HiddenPair, angles_deg: np.ndarray, limit: float) -> np.ndarray:
        """Distance at each hinge angle (``inf`` where farther than ``limit``)."""
        from hormodular.sim.urdf import link_name

        p, cid, body = self._p, self._client, self._body
        joint = self._joint[pair.hinge.name]
        out = np.full(len(angles_deg), math.inf)
        for k, angle in enumerate(angles_deg):
            p.resetJointState(body, joint, math.radians(float(angle)), physicsClientId=cid)
            points = p.getClosestPoints(
                body,
                body,
                float(limit) * 1.01,
                linkIndexA=self._link[link_name(pair.near)],
                linkIndexB=self._link[link_name(pair.far)],
                physicsClientId=cid,
            )
            if points:
                out[k] = min(float(point[8]) for point in points)
        p.resetJointState(body, joint, 0.0, physicsClientId=cid)
        return out


def merging_is_exact(assembly: Assembly, urdf_path: Path) -> bool:
    """True when no hidden pair can touch (cached per URDF file version in this process)."""
    stat = Path(urdf_path).stat()
    key = (str(urdf_path), stat.st_mtime_ns, stat.st_size)
    verdict = _VERDICTS.get(key)
    if verdict is None:
        verdict = all(c.safe for c in sweep_clearances(assembly, urdf_path))
        _VERDICTS[key] = verdict
    return verdict


def _by_hinge(pairs: Iterable[HiddenPair]) -> list[list[HiddenPair]]:
    """The pairs grouped by their hinge, in joint order."""
    grouped: dict[str, list[HiddenPair]] = {}
    for pair in pairs:
        grouped.setdefault(pair.hinge.name, []).append(pair)
    return list(grouped.values())


def _reach_m(assembly: Assembly, pair: HiddenPair) -> float:
    """Farthest collision vertex of the pair's far link from the hinge axis (m)."""
    module = assembly.modules[pair.far[0]]
    pieces = assembly.geometry.half(pair.far[1]).collision
    vertices = np.concatenate([np.asarray(mesh.vertices, float) for mesh in pieces])
    axis = pair.hinge.axis_world / np.linalg.norm(pair.hinge.axis_world)
    hinge_point = assembly.body_origin(pair.hinge.child)
    world = vertices @ module.rotation.T + module.position_m - hinge_point
    radial = world - np.outer(world @ axis, axis)
    return float(np.linalg.norm(radial, axis=1).max())
