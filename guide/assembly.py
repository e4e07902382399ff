"""Putting one module together, and the screws of each connection, from the CAD.

The module's steps are the CAD's assembly sequence (``parts.json`` ``assembly``,
:mod:`hormodular.cad.assembly`, docs/cad.md#assembly): each step's straight moves, the
screws and nuts named from the fastener list (``parts.json`` ``fasteners``). The guide
adds what a person needs to know on the way: centre the servo before its horn goes on,
check the joint at the end.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from typing import Any

from hormodular.cad.fasteners import Fastener
from hormodular.guide.errors import GuideError
from hormodular.guide.hardware import counted, screw_label
from hormodular.robots.model import CONNECTOR_NAMES

#: The back face: every link of the CAD's fastener plan joins a face to a back face.
BACK = 2

#: Where a part comes from when it moves along a module-frame axis (+X right, +Y front, +Z up).
_FROM = {
    (0, 1): "from the left (pivot side)",
    (0, -1): "from the right (horn side)",
    (1, 1): "from the back",
    (1, -1): "from the front",
    (2, 1): "from below",
    (2, -1): "from above",
}

#: What the guide adds to a step of the CAD's sequence, by the kind of part it moves.
CENTRE_SERVO = (
    "Centre the servo first, with the module straight: plug it into a flashed board and "
    "power it (the firmware holds every servo at 90°, joint angle 0°, at power-on), or "
    "turn the shaft by hand to the middle of its travel."
)
CHECK_JOINT = "Check that the joint turns freely from −90° to +90°."


@dataclass(frozen=True)
class AssemblyStep:
    """One step of building a module: what is done, how the parts move, their screws."""

    action: str
    moves: tuple[str, ...] = ()
    fasteners: tuple[tuple[int, str], ...] = ()
    note: str = ""


def _from(direction: list[float]) -> str:
    axis = max(range(3), key=lambda k: abs(direction[k]))
    return _FROM[(axis, 1 if direction[axis] > 0 else -1)]


def _part_words(part: str, servo_name: str) -> str:
    """``servo`` / ``upper-<horn>`` / ``horn-<horn>`` in words."""
    if part == "servo":
        return f"{servo_name} servo"
    kind, _, horn = part.partition("-")
    if kind == "upper":
        return f"upper half ({horn} horn)"
    if kind == "horn":
        return f"{horn} horn"
    return part


def module_steps(
    sequence: dict[str, Any], fasteners: list[Fastener], servo_name: str
) -> list[AssemblyStep]:
    """The module's assembly steps from one ``parts.json`` ``assembly`` entry.

    Raises:
        GuideError: a move names a fastener the fastener list does not have.
    """
    by_name = {f.name: f for f in fasteners}
    steps = []
    for step in sequence["steps"]:
        moves: Counter[str] = Counter()
        used = []
        kinds = set()
        for move in step["moves"]:
            kinds.add(move["part"].split("-", 1)[0])
            where = _from(move["direction"])
            if move["kind"] == "part":
                moves[f"{_part_words(move['part'], servo_name)}, {where}"] += 1
                continue
            fastener = by_name.get(move["fastener"])
            if fastener is None:
                raise GuideError(
                    f"the assembly names fastener {move['fastener']!r}, which the fastener "
                    "list lacks",
                    source="parts.json",
                    field="assembly",
                )
            if move["kind"] == "nut":
                assert fastener.nut is not None
                moves[f"{fastener.nut.spec.size} nut, {where}"] += 1
            else:
                used.append(fastener)
                moves[f"{screw_label(fastener)}, {where}"] += 1
        note = CENTRE_SERVO if "horn" in kinds else ""
        steps.append(
            AssemblyStep(
                step["title"],
                tuple(f"{n} × {text}" for text, n in moves.items()),
                tuple(counted(used)),
                note,
            )
        )
    steps.append(AssemblyStep(CHECK_JOINT))
    return steps


@dataclass(frozen=True)
class LinkScrews:
    """The four screws of one connection, the face whose CAD entries they are, how they go in."""

    fasteners: tuple[tuple[int, str], ...]
    face: int
    how: str


def link_screws(
    fasteners: list[Fastener],
    parent: int,
    parent_connector: int,
    child: int,
    child_connector: int,
) -> LinkScrews:
    """The screws joining ``parent``'s connector to ``child``'s (one of them a back face).

    A link's four screws are the CAD's entries of the face that receives them: the face
    joined to the other module's back (``connector`` 0, 1 or 3), or the back face's own
    entries for a back-to-back link (docs/cad.md, docs/bom.md).

    Raises:
        GuideError: neither face is a back face (the CAD plans no screws for that).
    """
    if BACK not in (parent_connector, child_connector):
        raise GuideError(
            f"module {parent} {CONNECTOR_NAMES[parent_connector]} joins module {child} "
            f"{CONNECTOR_NAMES[child_connector]}: the CAD's fastener plan covers links to "
            "a back face only",
            field="links",
        )
    if parent_connector == BACK and child_connector == BACK:
        face, head_in, receiving = BACK, child, parent
    elif child_connector == BACK:
        face, head_in, receiving = parent_connector, child, parent
    else:
        face, head_in, receiving = child_connector, parent, child
    entries = [f for f in fasteners if f.connector == face]
    if not entries:
        raise GuideError(f"the CAD lists no fasteners for connector {face}", field="fasteners")
    nuts = [f for f in entries if f.nut is not None]
    if len(nuts) == len(entries):
        ending = f"the nuts go behind module {receiving}'s face"
    elif not nuts:
        ending = f"they cut their own thread into module {receiving}'s wall"
    else:
        ending = (
            f"where a nut is listed it goes behind module {receiving}'s face, the others "
            "cut their own thread into its wall"
        )
    how = (
        f"From inside module {head_in}'s base (its back face), head inside, through both "
        f"walls into module {receiving}'s {CONNECTOR_NAMES[face]} face; {ending}."
    )
    return LinkScrews(tuple(counted(entries)), face, how)
