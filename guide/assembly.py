"""Putting one module together, and the screws of each connection, from the CAD's fasteners.

The steps follow the CAD's assembly order (docs/cad.md, "Fasteners"): the servo into the
lower half, its tab screws and nuts, the upper half over the servo, the horn from
outside through the horn ear onto the shaft, the pivot screw through the upper pivot
ear into the lower ear's bearing. Every screw named comes from the module's fastener
list (:meth:`hormodular.cad.REPYModule.fasteners`, ``parts.json`` ``fasteners``).
"""

from __future__ import annotations

from dataclasses import dataclass

from hormodular.cad.fasteners import Fastener
from hormodular.guide.errors import GuideError
from hormodular.guide.hardware import counted
from hormodular.robots.model import CONNECTOR_NAMES

#: The back face: every link of the CAD's fastener plan joins a face to a back face.
BACK = 2


@dataclass(frozen=True)
class AssemblyStep:
    """One action of building a module: what to do and the fasteners it uses."""

    action: str
    fasteners: tuple[tuple[int, str], ...] = ()


def module_steps(fasteners: list[Fastener], servo_name: str, horn: str) -> list[AssemblyStep]:
    """The assembly sequence of one module with the fasteners of each action."""
    tabs = [f for f in fasteners if f.role == "servo tab"]
    pivot = [f for f in fasteners if f.role == "pivot"]
    return [
        AssemblyStep(
            f"Put the {servo_name} servo into the lower half, output shaft on the horn-ear "
            "side (+X, the right connector), its cable out of the cavity."
        ),
        AssemblyStep(
            "Screw the servo's tabs down: each screw's head on a tab, through the tab hole "
            "and the mount ear's slot, the nut under the mount ear.",
            tuple(counted(tabs)),
        ),
        AssemblyStep(
            "Slide the upper half over the servo: spring its two ears about 4 mm apart so "
            "the shaft passes (docs/cad.md, Limitations), until the shaft sits in the horn "
            "ear's hole and the pivot ears line up."
        ),
        AssemblyStep(
            f"Centre the servo, then press the {horn} horn from outside through the horn "
            "ear onto the shaft with the module straight. Centre it by plugging it into a "
            "flashed board and powering it (the firmware holds every servo at 90°, "
            "joint angle 0°, at power-on), or by turning the shaft by hand to the middle "
            "of its travel. Fix the horn with the servo's own horn screw."
        ),
        AssemblyStep(
            "Put the pivot screw through the upper pivot ear into the lower pivot ear's "
            "bearing: its shank is the pin the lower half turns on. Tighten it until the "
            "head sits in its counterbore, no further.",
            tuple(counted(pivot)),
        ),
        AssemblyStep("Check that the joint turns freely from −90° to +90°."),
    ]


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
