"""Turn raw module and link records (from YAML or XML) into a validated :class:`Robot`.

Every problem raises :class:`RobotFileError` naming the file, the module and the field.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType

from hormodular.robots.model import (
    CONNECTOR_NAMES,
    Link,
    ModuleSpec,
    Robot,
    RobotFileError,
    connector_index,
)


@dataclass(frozen=True)
class RawModule:
    """A module as read from a file, before validation.

    ``where`` names it in error messages (``modules[3]`` or ``Module 3``).
    """

    index: object
    roll: object
    pitch: object
    yaw: object
    where: str


@dataclass(frozen=True)
class RawLink:
    """A link as read from a file: connector values are still names or numbers."""

    module: object
    connector: object
    remote_module: object
    remote_connector: object
    where: str


def _integer(value: object, *, source: str | None, field: str) -> int:
    if isinstance(value, bool):
        raise RobotFileError(f"expected an integer, got {value!r}", source=source, field=field)
    if isinstance(value, int):
        return value
    if isinstance(value, float) and value.is_integer():
        return int(value)
    if isinstance(value, str):
        try:
            return int(value.strip())
        except ValueError:
            pass
    raise RobotFileError(f"expected an integer, got {value!r}", source=source, field=field)


def normalised_quarter_turn(value: object, *, source: str | None, field: str) -> float:
    """An angle in degrees that must be a multiple of 90, normalised to [0, 360).

    Raises:
        RobotFileError: not a number, not finite, or not a multiple of 90.
    """
    if isinstance(value, bool):
        raise RobotFileError(
            f"expected an angle in degrees, got {value!r}", source=source, field=field
        )
    number: float
    if isinstance(value, int | float):
        number = float(value)
    elif isinstance(value, str):
        try:
            number = float(value.strip())
        except ValueError:
            raise RobotFileError(
                f"expected an angle in degrees, got {value!r}", source=source, field=field
            ) from None
    else:
        raise RobotFileError(
            f"expected an angle in degrees, got {value!r}", source=source, field=field
        )
    if not math.isfinite(number):
        raise RobotFileError(f"angle {number} is not finite", source=source, field=field)
    quarter_turns = number / 90.0
    if abs(quarter_turns - round(quarter_turns)) > 1e-9:
        raise RobotFileError(
            f"orientation {number:.15g} deg is not a multiple of 90 deg", source=source, field=field
        )
    return float((round(quarter_turns) % 4) * 90)


def _connector(value: object, *, source: str | None, field: str) -> int:
    return connector_index(value, source=source, field_name=field)


def build_robot(
    name: str,
    modules: Sequence[RawModule],
    links: Sequence[RawLink],
    *,
    metadata: Mapping[str, str] | None = None,
    source: str | None = None,
) -> Robot:
    """Validate raw records and return the robot.

    Checks: duplicate or non-contiguous module indices, angles that are not multiples of
    90, unknown connector names, links to missing modules or to the module itself, a
    connector used twice, contradictory reverse links, a disconnected robot and cycles
    (the hormone model needs a tree). A link written twice (once from each side) with the
    same partners is accepted and kept once.

    Raises:
        RobotFileError: the first problem found.
    """
    if not modules:
        raise RobotFileError("a robot needs at least one module", source=source, field="modules")
    specs: dict[int, ModuleSpec] = {}
    for raw in modules:
        index = _integer(raw.index, source=source, field=f"{raw.where}.index")
        if index in specs:
            raise RobotFileError(f"duplicate module index {index}", source=source, field=raw.where)
        where = f"module {index}"
        specs[index] = ModuleSpec(
            index=index,
            roll_deg=normalised_quarter_turn(raw.roll, source=source, field=f"{where}.roll"),
            pitch_deg=normalised_quarter_turn(raw.pitch, source=source, field=f"{where}.pitch"),
            yaw_deg=normalised_quarter_turn(raw.yaw, source=source, field=f"{where}.yaw"),
        )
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
        module = _integer(link_raw.module, source=source, field=f"{link_raw.where}.module")
        remote = _integer(
            link_raw.remote_module, source=source, field=f"{link_raw.where}.remote_module"
        )
        where = link_raw.where
        connector = _connector(link_raw.connector, source=source, field=f"{where}.connector")
        remote_connector = _connector(
            link_raw.remote_connector, source=source, field=f"{where}.remote_connector"
        )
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
