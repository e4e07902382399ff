"""Module IDs (thesis eq. 5.1) and the thesis' IDcalculator notation.

``ID = Σ_{i=0..3} d_i · 17^i`` with ``d_i = remote_connector + 4 · relative_orientation``
when connector ``i`` is linked and ``d_i = 16`` when it is free. The notation lists the
four connectors in index order F, R, B, L: ``((L,90), X, (R, 270), X)`` -> 82644.
"""

from __future__ import annotations

import re
from collections.abc import Mapping

from hormodular.controller.errors import ControllerError
from hormodular.controller.orientation import Orientation, relative_orientation
from hormodular.robots import Robot

#: ``d_i`` of a free connector.
FREE_CONNECTOR_DIGIT = 16
#: ID of a module with no neighbour (every ``d_i`` = 16).
UNCONNECTED_ID = 16 * (1 + 17 + 17**2 + 17**3)
#: Leg modules get ``LEG_ID_BASE + limb index`` from the head hormone (thesis 6.3.3).
LEG_ID_BASE = 83521
#: The largest leg ID: limb = the head's connector (0..3) + a shoulder's child ordinal (0..1).
LEG_ID_MAX = LEG_ID_BASE + 4

_CONNECTOR_LETTERS = "FRBL"


def connector_digit(remote_connector: int, relative: int) -> int:
    """``d_i = remote_connector + 4 · relative`` for a linked connector.

    Raises:
        ControllerError: values outside 0..3.
    """
    if remote_connector not in (0, 1, 2, 3) or relative not in (0, 1, 2, 3):
        raise ControllerError(
            f"remote connector and relative orientation must be 0..3, got "
            f"{remote_connector!r}, {relative!r}"
        )
    return remote_connector + 4 * relative


def module_id(connections: Mapping[int, tuple[int, int]]) -> int:
    """Eq. 5.1 from ``{local connector: (remote connector, relative orientation)}``.

    Connectors missing from ``connections`` are free (digit 16).
    """
    total = 0
    for connector in range(4):
        if connector in connections:
            digit = connector_digit(*connections[connector])
        else:
            digit = FREE_CONNECTOR_DIGIT
        total += digit * 17**connector
    return total


def decode_module_id(value: int) -> dict[int, tuple[int, int] | None]:
    """Inverse of :func:`module_id`: connector -> (remote connector, relative) or None.

    Raises:
        ControllerError: ``value`` is not an ID of eq. 5.1 (0..83520).
    """
    if not isinstance(value, int) or not 0 <= value <= UNCONNECTED_ID:
        raise ControllerError(
            f"{value!r} is not a module ID (0..{UNCONNECTED_ID}) nor a leg's final ID "
            f"({LEG_ID_BASE}..{LEG_ID_MAX})",
            field="id",
        )
    result: dict[int, tuple[int, int] | None] = {}
    for connector in range(4):
        digit = (value // 17**connector) % 17
        result[connector] = None if digit == FREE_CONNECTOR_DIGIT else (digit % 4, digit // 4)
    return result


def topology_ids(
    robot: Robot, orientations: Mapping[int, Orientation] | None = None
) -> dict[int, int]:
    """Every module's topology ID, computed from the robot's links and orientations.

    ``orientations`` overrides the robot file's (e.g. a simulated IMU).

    Raises:
        OrientationError: a link whose orientations no quarter turn relates.
    """
    if orientations is None:
        orientations = {m.index: Orientation(*m.orientation_deg) for m in robot.modules}
    result = {}
    for module in robot.modules:
        connections = {
            connector: (
                remote_connector,
                relative_orientation(connector, orientations[module.index], orientations[remote]),
            )
            for connector, (remote, remote_connector) in robot.neighbours(module.index).items()
        }
        result[module.index] = module_id(connections)
    return result


_ENTRY = re.compile(r"\(\s*([A-Za-z0-9]+)\s*,\s*([-+0-9.]+)\s*\)|([Xx])")


def parse_id_notation(text: str) -> dict[int, tuple[int, int]]:
    """Parse ``((L,90), X, (R, 270), X)`` into ``{connector: (remote, relative)}``.

    Entries are in connector order F, R, B, L; each is ``X`` (free) or
    ``(remote connector letter F/R/B/L or 0..3, angle in degrees, multiple of 90)``.

    Raises:
        ControllerError: malformed text, naming the entry.
    """
    body = text.strip()
    if not (body.startswith("(") and body.endswith(")")):
        raise ControllerError(
            "expected four entries in parentheses, e.g. ((L,90), X, (R, 270), X)", source=text
        )
    body = body[1:-1]
    entries: list[re.Match[str]] = []
    position = 0
    while position < len(body):
        if body[position] in " ,\t":
            position += 1
            continue
        match = _ENTRY.match(body, position)
        if match is None:
            raise ControllerError(
                f"cannot read entry {len(entries) + 1} at {body[position:]!r}", source=text
            )
        entries.append(match)
        position = match.end()
    if len(entries) != 4:
        raise ControllerError(
            f"expected 4 entries (connectors F, R, B, L), got {len(entries)}", source=text
        )
    connections = {}
    for connector, match in enumerate(entries):
        if match.group(3):
            continue
        field = f"entry {connector + 1} ({_CONNECTOR_LETTERS[connector]})"
        name, angle_text = match.group(1).upper(), match.group(2)
        if name in _CONNECTOR_LETTERS:
            remote = _CONNECTOR_LETTERS.index(name)
        elif name in {"0", "1", "2", "3"}:
            remote = int(name)
        else:
            raise ControllerError(
                f"unknown connector {name!r}; use F, R, B or L", source=text, field=field
            )
        try:
            angle = float(angle_text)
        except ValueError:
            raise ControllerError(f"bad angle {angle_text!r}", source=text, field=field) from None
        if angle % 90 != 0:
            raise ControllerError(
                f"angle {angle:.15g} is not a multiple of 90", source=text, field=field
            )
        connections[connector] = (remote, int(angle // 90) % 4)
    return connections


def id_from_notation(text: str) -> int:
    """The module ID written in IDcalculator notation: ``((L,90), X, (R, 270), X)`` -> 82644."""
    return module_id(parse_id_notation(text))


def id_to_notation(value: int) -> str:
    """The IDcalculator notation of a module ID (inverse of :func:`id_from_notation`)."""
    parts = []
    for entry in decode_module_id(value).values():
        if entry is None:
            parts.append("X")
        else:
            parts.append(f"({_CONNECTOR_LETTERS[entry[0]]},{entry[1] * 90})")
    return "(" + ", ".join(parts) + ")"
