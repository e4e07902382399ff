"""Pure tree algorithms of the general protocol: views, centres, canonical codes, roles.

A module's *view* is the tree as it has learnt it from hormones, rooted at itself. The
functions here turn a view into the robot's signature, the head and every module's role;
they never use module indices, only connectors, relative orientations and (to break the
symmetry of two identical centres) the IMU orientations.
"""

from __future__ import annotations

import hashlib
from collections import deque
from dataclasses import dataclass, field

from hormodular.controller.orientation import (
    DEFAULT_TOLERANCE_DEG,
    Orientation,
    relative_orientation,
)

_LETTERS = "FRBL"


@dataclass(frozen=True, eq=False)
class Branch:
    """What a module tells a neighbour: itself and everything behind it.

    Attributes:
        orientation: the sender's IMU reading ``(roll, pitch, yaw)`` in degrees.
        children: ``(sender's connector, child's connector, child's branch)`` for every
            other active connector of the sender.
        digest: 128-bit content hash (from the orientation and the children's digests);
            equality compares digests, so a module notices a changed view in O(1)
            instead of walking the whole tree every period.
    """

    orientation: tuple[float, float, float]
    children: tuple[tuple[int, int, Branch], ...] = ()
    digest: bytes = field(default=b"", repr=False)

    def __post_init__(self) -> None:
        content = repr(self.orientation) + "".join(
            f"|{c},{rc},{child.digest.hex()}" for c, rc, child in self.children
        )
        object.__setattr__(
            self, "digest", hashlib.blake2b(content.encode(), digest_size=16).digest()
        )

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Branch) and other.digest == self.digest

    def __hash__(self) -> int:
        return hash(self.digest)

    def size(self) -> int:
        """Number of modules described."""
        return 1 + sum(child.size() for _, _, child in self.children)


@dataclass
class Tree:
    """An explicit tree: node orientations and, per node, connector -> (node, connector)."""

    orientations: list[Orientation]
    links: list[dict[int, tuple[int, int]]]

    def add(self, orientation: Orientation) -> int:
        """Add a node; return its number."""
        self.orientations.append(orientation)
        self.links.append({})
        return len(self.orientations) - 1

    def connect(self, a: int, connector_a: int, b: int, connector_b: int) -> None:
        """Mate connector ``connector_a`` of ``a`` with ``connector_b`` of ``b``."""
        self.links[a][connector_a] = (b, connector_b)
        self.links[b][connector_b] = (a, connector_a)


def tree_from_view(orientation: Orientation, neighbours: dict[int, tuple[int, Branch]]) -> Tree:
    """Rebuild the tree seen by a module (node 0) from its neighbours' branches.

    Args:
        orientation: the module's own orientation.
        neighbours: local connector -> (remote connector, remote branch).
    """
    tree = Tree([], [])
    root = tree.add(orientation)
    stack = [(root, c, rc, b) for c, (rc, b) in sorted(neighbours.items())]
    while stack:
        parent, parent_connector, connector, branch = stack.pop()
        node = tree.add(Orientation(*branch.orientation))
        tree.connect(parent, parent_connector, node, connector)
        stack.extend((node, c, rc, child) for c, rc, child in branch.children)
    return tree


def centres(tree: Tree) -> list[int]:
    """The one or two nodes of minimum eccentricity (peeling leaves layer by layer)."""
    degree = [len(links) for links in tree.links]
    remaining = len(degree)
    layer = [i for i, d in enumerate(degree) if d <= 1]
    while remaining > 2:
        remaining -= len(layer)
        following = []
        for leaf in layer:
            for other, _ in tree.links[leaf].values():
                degree[other] -= 1
                if degree[other] == 1:
                    following.append(other)
        layer = following
    return sorted(layer)


def rooted_code(
    tree: Tree,
    node: int,
    parent_connector: int | None = None,
    *,
    tolerance_deg: float = DEFAULT_TOLERANCE_DEG,
) -> str:
    """Canonical text of the tree rooted at ``node`` (children in connector order).

    Each child is written with the parent's connector, the child's connector and the
    relative orientation seen from each side (within ``tolerance_deg``), so two rooted
    trees have the same code exactly when they are the same assembly.
    """
    parts = ["<", "-" if parent_connector is None else str(parent_connector), "|"]
    for c, (other, rc) in sorted(tree.links[node].items()):
        if c == parent_connector:
            continue
        forward = relative_orientation(
            c, tree.orientations[node], tree.orientations[other], tolerance_deg=tolerance_deg
        )
        backward = relative_orientation(
            rc, tree.orientations[other], tree.orientations[node], tolerance_deg=tolerance_deg
        )
        parts.append(f"{c}{rc}{forward}{backward}")
        parts.append(rooted_code(tree, other, rc, tolerance_deg=tolerance_deg))
    parts.append(">")
    return "".join(parts)


def _orientation_key(o: Orientation) -> tuple[int, int, int]:
    return (
        round(o.roll_deg / 90.0) % 4,
        round(o.pitch_deg / 90.0) % 4,
        round(o.yaw_deg / 90.0) % 4,
    )


def choose_head(tree: Tree, *, tolerance_deg: float = DEFAULT_TOLERANCE_DEG) -> tuple[int, str]:
    """The head (a centre) and the canonical code of the tree rooted at it.

    One centre: it is the head. Two centres: the one with the smaller rooted code; if the
    codes are equal (the two halves are the same assembly), the one whose IMU orientation
    (in quarter turns) is smaller. Every module computes the same head from its own view.
    """
    candidates = sorted(
        (
            rooted_code(tree, c, tolerance_deg=tolerance_deg),
            _orientation_key(tree.orientations[c]),
            c,
        )
        for c in centres(tree)
    )
    code, _, head = candidates[0]
    return head, code


def signature_of(code: str) -> str:
    """Short, stable signature text of a canonical code."""
    return "g1-" + hashlib.sha256(code.encode()).hexdigest()[:16]


def role_paths(tree: Tree, head: int) -> dict[int, str]:
    """Node -> role ID: ``H`` then the head-side connector letter of every step."""
    paths = {head: "H"}
    queue = deque([head])
    while queue:
        node = queue.popleft()
        for c, (other, _) in sorted(tree.links[node].items()):
            if other not in paths:
                paths[other] = f"{paths[node]}/{_LETTERS[c]}"
                queue.append(other)
    return paths


def canonical_order(tree: Tree, head: int) -> dict[int, int]:
    """Node -> its rank in a depth-first walk from the head, children in connector order."""
    order: dict[int, int] = {}
    stack = [head]
    while stack:
        node = stack.pop()
        if node in order:
            continue
        order[node] = len(order)
        for c in sorted(tree.links[node], reverse=True):
            other = tree.links[node][c][0]
            if other not in order:
                stack.append(other)
    return order
