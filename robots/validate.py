"""The robot checks a schema cannot state, and the field types robot files share.

:func:`build_robot` takes module and link records already typed by a format's model
(``robots/native.py``, ``robots/xml_reader.py``) and checks the graph: indices, links,
connectors used twice and the tree shape. Every problem raises :class:`RobotFileError`
naming the file, the module and the field.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import Annotated

from pydantic import AfterValidator, BeforeValidator, Field, WithJsonSchema

from hormodular.inputs import Integer, Number
from hormodular.robots.model import (
    CONNECTOR_NAMES,
    Link,
    ModuleSpec,
    Robot,
    RobotFileError,
    connector_index,
)


def quarter_turn(degrees: float) -> float:
    """A multiple of 90 degrees, normalised to [0, 360)."""
    quarter_turns = degrees / 90.0
    if abs(quarter_turns - round(quarter_turns)) > 1e-9:
        raise ValueError(f"orientation {degrees:.15g} deg is not a multiple of 90 deg")
    return float((round(quarter_turns) % 4) * 90)


def _connector(value: object) -> int:
    try:
        return connector_index(value, source=None, field_name="connector")
    except RobotFileError as error:
        raise ValueError(error.problem) from None


_CONNECTOR_SCHEMA = {
    "anyOf": [
        {"enum": list(CONNECTOR_NAMES)},
        {"type": "integer", "minimum": 0, "maximum": 3},
    ],
    "description": "front, right, back, left (or 0..3)",
}

#: A module index, 0..n-1.
ModuleIndex = Annotated[Integer, Field(ge=0)]
#: An angle in degrees, a multiple of 90, stored normalised to [0, 360).
QuarterTurn = Annotated[
    Number, AfterValidator(quarter_turn), Field(description="degrees, a multiple of 90")
]
#: A connector name (case-insensitive) or number, stored as its index 0..3.
Connector = Annotated[int, BeforeValidator(_connector), WithJsonSchema(_CONNECTOR_SCHEMA)]


@dataclass(frozen=True)
class RawModule:
    """A module as typed by a format's model, before the graph checks.

    ``where`` names it in error messages (``modules[3]`` or ``Module 3``).
    """

    index: int
    roll_deg: float
    pitch_deg: float
    yaw_deg: float
    where: str


@dataclass(frozen=True)
class RawLink:
    """A link as typed by a format's model: connectors are indices 0..3."""

    module: int
    connector: int
    remote_module: int
    remote_connector: int
    where: str


def build_robot(
    name: str,
    modules: Sequence[RawModule],
    links: Sequence[RawLink],
    *,
    metadata: Mapping[str, str] | None = None,
    source: str | None = None,
) -> Robot:
    """Validate raw records and return the robot.

    Checks: duplicate or non-contiguous module indices, links to missing modules or to
    the module itself, a connector used twice, contradictory reverse links, a
    disconnected robot and cycles (the hormone model needs a tree). A link written twice
    (once from each side) with the same partners is accepted and kept once.

    Raises:
        RobotFileError: the first problem found.
    """
    if not modules:
        raise RobotFileError("a robot needs at least one module", source=source, field="modules")
    specs: dict[int, ModuleSpec] = {}
    for raw in modules:
        if raw.index in specs:
            raise RobotFileError(
                f"duplicate module index {raw.index}", source=source, field=raw.where
            )
        specs[raw.index] = ModuleSpec(raw.index, raw.roll_deg, raw.pitch_deg, raw.yaw_deg)
    expected = set(range(len(specs)))
    if set(specs) != expected:
        missing = sorted(expected - set(specs))
        extra = sorted(set(specs) - expected)
        raise RobotFileError(
            f"module indices must be 0..{len(specs) - 1}; missing {missing}, unexpected {extra}",
            source=source,
            field="modules",
        )

    partner: dict[tuple[int, int], tuple[int, int]] = {}
    written_at: dict[tuple[int, int], str] = {}
    kept: list[Link] = []
    for link_raw in links:
        module, remote, where = link_raw.module, link_raw.remote_module, link_raw.where
        connector, remote_connector = link_raw.connector, link_raw.remote_connector
        for index, role in ((module, "module"), (remote, "remote_module")):
            if index not in specs:
                raise RobotFileError(
                    f"link to missing module {index} (modules are 0..{len(specs) - 1})",
                    source=source,
                    field=f"{where}.{role}",
                )
        if module == remote:
            raise RobotFileError(
                "a module cannot be linked to itself", source=source, field=f"{where}.remote_module"
            )
        local_end, remote_end = (module, connector), (remote, remote_connector)
        known_local, known_remote = partner.get(local_end), partner.get(remote_end)
        if known_local == remote_end and known_remote == local_end:
            continue  # the same link written from the other side: consistent, keep once
        for end, other, known in (
            (local_end, remote_end, known_local),
            (remote_end, local_end, known_remote),
        ):
            if known is None:
                continue
            end_name = f"module {end[0]} connector {CONNECTOR_NAMES[end[1]]}"
            known_name = f"module {known[0]} connector {CONNECTOR_NAMES[known[1]]}"
            if known[0] == other[0]:
                raise RobotFileError(
                    f"contradictory reverse link: {end_name} is linked to {known_name} "
                    f"({written_at[end]}) but here to connector {CONNECTOR_NAMES[other[1]]}",
                    source=source,
                    field=where,
                )
            raise RobotFileError(
                f"connector used twice: {end_name} is already linked to {known_name} "
                f"({written_at[end]})",
                source=source,
                field=where,
            )
        partner[local_end], partner[remote_end] = remote_end, local_end
        written_at[local_end] = written_at[remote_end] = where
        kept.append(Link(module, connector, remote, remote_connector))

    _check_tree(len(specs), kept, source=source)
    return Robot(
        name=name,
        modules=tuple(specs[i] for i in range(len(specs))),
        links=tuple(kept),
        metadata=MappingProxyType(dict(metadata or {})),
        source=source,
    )


def _check_tree(count: int, links: Sequence[Link], *, source: str | None) -> None:
    """Raise unless the links connect all ``count`` modules without a cycle."""
    parent = list(range(count))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for link in links:
        a, b = root(link.module), root(link.remote_module)
        if a == b:
            raise RobotFileError(
                f"cycle: the link module {link.module} {CONNECTOR_NAMES[link.connector]} -> "
                f"module {link.remote_module} {CONNECTOR_NAMES[link.remote_connector]} "
                "closes a loop; "
                "the hormone model needs a tree",
                source=source,
                field=f"module {link.module}.{CONNECTOR_NAMES[link.connector]}",
            )
        parent[a] = b
    groups: dict[int, list[int]] = {}
    for i in range(count):
        groups.setdefault(root(i), []).append(i)
    if len(groups) > 1:
        first = groups[root(0)]
        others = sorted(i for i in range(count) if i not in first)
        raise RobotFileError(
            f"disconnected robot: modules {others} are not linked to module 0",
            source=source,
            field="links",
        )
