"""Gait tables of the general protocol: keyed by configuration signature and role ID.

A file holds one configuration: header lines ``# signature: ...``, ``# frequency_hz: ...``
(and optionally ``# robot: ...``, ``# configuration_id: ...``), then rows
``ROLE_ID amplitude offset phase`` (degrees). Adding a robot is adding its file; a folder
of such files is a *library* (signature -> table).
"""

from __future__ import annotations

import functools
import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, TypeAlias

from pydantic import Field

from hormodular.controller.errors import GaitTableError
from hormodular.controller.gait_table import GaitParameters, GaitTable, format_number
from hormodular.fileio import write_text_atomic
from hormodular.inputs import (
    FreeText,
    FromText,
    InputModel,
    Integer,
    Number,
    Text,
    parse_keyed_rows,
    read_text,
    validate,
)
from hormodular.robots import Robot

if TYPE_CHECKING:
    from hormodular.controller.network import ProtocolName

#: The ``# key: value`` header lines a role table may have.
_HEADER_KEYS = frozenset({"signature", "frequency_hz", "robot", "configuration_id"})


class RoleTableHeader(InputModel):
    """The header of a role table (values are the text after ``# key:``)."""

    signature: Text
    frequency_hz: Annotated[Number, Field(ge=0), FromText]
    robot: FreeText = ""
    configuration_id: Annotated[Integer, Field(ge=0), FromText] | None = None


@dataclass
class RoleGaitTable:
    """Role ID -> :class:`GaitParameters` for the configuration with ``signature``."""

    signature: str
    entries: dict[str, GaitParameters]
    frequency_hz: float
    robot: str = ""
    configuration_id: int | None = None
    source: str | None = field(default=None, compare=False)

    def lookup(self, role_id: str | None) -> GaitParameters:
        """Parameters of ``role_id`` (``None``, a module without a role, is unknown too).

        Raises:
            GaitTableError: unknown role (named in the message).
        """
        if role_id is not None and role_id in self.entries:
            return self.entries[role_id]
        raise GaitTableError(
            f"no gait parameters for role {role_id} of configuration {self.signature}",
            source=self.source,
            field=f"role {role_id}",
        )

    def __contains__(self, role_id: object) -> bool:
        return role_id in self.entries

    def to_text(self) -> str:
        """The file text: header, then ``ROLE_ID amplitude offset phase`` rows."""
        lines = [
            "# Role-keyed gait table (general protocol): role_id amplitude offset phase, degrees\n",
            f"# signature: {self.signature}\n",
            f"# frequency_hz: {format_number(self.frequency_hz)}\n",
        ]
        if self.robot:
            lines.append(f"# robot: {self.robot}\n")
        if self.configuration_id is not None:
            lines.append(f"# configuration_id: {self.configuration_id}\n")
        for role, p in self.entries.items():
            numbers = (p.amplitude_deg, p.offset_deg, p.phase_deg)
            lines.append(" ".join([role, *map(format_number, numbers)]) + "\n")
        return "".join(lines)

    def write(self, path: str | os.PathLike[str]) -> Path:
        """Write the table atomically."""
        return write_text_atomic(path, self.to_text())

    @classmethod
    def from_text(cls, text: str, *, source: str = "<text>") -> RoleGaitTable:
        """Parse a role table.

        Raises:
            GaitTableError: missing signature or frequency, bad rows, duplicate roles.
        """
        header: dict[str, str] = {}
        for line in text.splitlines():
            key, colon, value = line.strip().removeprefix("#").partition(":")
            if line.strip().startswith("#") and colon and key.strip() in _HEADER_KEYS:
                header[key.strip()] = value.strip()
        rows = parse_keyed_rows(
            text,
            columns=4,
            what="role_id amplitude offset phase",
            source=source,
            error=GaitTableError,
        )
        entries: dict[str, GaitParameters] = {}
        for number, role, values in rows:
            if role in entries:
                raise GaitTableError(
                    f"duplicate role {role}", source=source, field=f"line {number}"
                )
            entries[role] = GaitParameters(*values)
        if "signature" not in header and _looks_id_keyed(text):
            raise GaitTableError(
                "a gait table keyed by module ID (ID A O PHI), not a role table: give it as "
                "a gait table (sim run --gait FILE), which the general protocol re-keys by role",
                source=source,
                field="signature",
            )
        for required in ("signature", "frequency_hz"):
            if required not in header:
                raise GaitTableError(
                    f"missing '# {required}:' header", source=source, field=required
                )
        fields = validate(RoleTableHeader, header, source=source, error=GaitTableError)
        return cls(
            signature=fields.signature,
            entries=entries,
            frequency_hz=fields.frequency_hz,
            robot=fields.robot,
            configuration_id=fields.configuration_id,
            source=source,
        )


#: Every gait table a controller takes: a thesis table, configuration ID -> table, a role
#: table, or signature -> role table (a role library).
GaitTables: TypeAlias = (
    GaitTable | Mapping[int, GaitTable] | RoleGaitTable | Mapping[str, RoleGaitTable]
)


def load_role_gait_table(path: str | os.PathLike[str]) -> RoleGaitTable:
    """Read a role table file.

    Raises:
        GaitTableError: unreadable or malformed file.
    """
    file = Path(path)
    text = read_text(file, error=GaitTableError, what="role table")
    return RoleGaitTable.from_text(text, source=str(file))


def _looks_id_keyed(text: str) -> bool:
    """Octave gait-table text (``# name: gaitTable`` header or integer first columns)."""
    if "# name: gaitTable" in text:
        return True
    rows = [line.split() for line in text.splitlines() if line.strip()]
    rows = [row for row in rows if not row[0].startswith("#")]
    return bool(rows) and all(len(row) == 4 and row[0].isdigit() for row in rows)


def load_role_tables(paths: Iterable[str | os.PathLike[str]]) -> dict[str, RoleGaitTable]:
    """Signature -> role table from role-table files and folders of them (later ones win).

    Raises:
        GaitTableError: an unreadable or malformed file (an ID-keyed table is named so).
    """
    tables: dict[str, RoleGaitTable] = {}
    for path in map(Path, paths):
        if path.is_dir():
            tables.update(load_role_library(path))
        else:
            table = load_role_gait_table(path)
            tables[table.signature] = table
    return tables


def table_protocol(gait_table: GaitTables) -> ProtocolName:
    """The protocol a gait table is keyed for: ``"thesis"`` or ``"general"``.

    A :class:`GaitTable`, or a mapping with ``GaitTable`` values (configuration ID ->
    table), is keyed by the thesis' final module IDs: ``"thesis"``. Anything else (a
    :class:`RoleGaitTable`, a signature -> ``RoleGaitTable`` library, an empty mapping)
    is the general protocol's.
    """
    if isinstance(gait_table, GaitTable):
        return "thesis"
    if isinstance(gait_table, Mapping) and any(
        isinstance(value, GaitTable) for value in gait_table.values()
    ):
        return "thesis"
    return "general"


def load_role_library(folder: str | os.PathLike[str]) -> dict[str, RoleGaitTable]:
    """Every ``*.txt`` role table of ``folder``, by signature.

    Raises:
        GaitTableError: a malformed file or two files with the same signature.
    """
    library: dict[str, RoleGaitTable] = {}
    for path in sorted(Path(folder).glob("*.txt")):
        table = load_role_gait_table(path)
        if table.signature in library:
            raise GaitTableError(
                f"signature {table.signature} already in {library[table.signature].source}",
                source=str(path),
            )
        library[table.signature] = table
    return library


@functools.cache
def _bundled_texts() -> tuple[tuple[str, str], ...]:
    folder = resources.files("hormodular.controller").joinpath("data", "roles")
    return tuple(
        (entry.name, entry.read_text("utf-8"))
        for entry in sorted(folder.iterdir(), key=lambda e: e.name)
        if entry.name.endswith(".txt")
    )


def bundled_role_library() -> dict[str, RoleGaitTable]:
    """The shipped role tables (the thesis' three gaits), by signature."""
    tables = [
        RoleGaitTable.from_text(text, source=f"bundled:roles/{name}")
        for name, text in _bundled_texts()
    ]
    return {t.signature: t for t in tables}


def known_configurations() -> dict[str, int]:
    """Signature -> thesis configuration ID, from the shipped role tables."""
    return dict(_known_configurations())


@functools.cache
def _known_configurations() -> tuple[tuple[str, int], ...]:
    return tuple(
        (t.signature, t.configuration_id)
        for t in bundled_role_library().values()
        if t.configuration_id is not None
    )


def role_table_from_gait_table(
    robot: Robot,
    gait_table: GaitTable,
    frequency_hz: float,
    *,
    configuration_id: int | None = None,
) -> RoleGaitTable:
    """Re-key a final-ID gait table by role: the same parameters for the same module.

    Runs both protocols on ``robot``: each module's row (by its thesis final ID) becomes
    the row of its general-protocol role ID.

    Raises:
        GaitTableError: a module whose final ID is not in ``gait_table``.
    """
    from hormodular.controller.network import discover

    thesis = discover(robot, protocol="thesis")
    general = discover(robot, protocol="general")
    entries = {}
    for by_id, by_role in zip(thesis.modules, general.modules, strict=True):
        assert by_role.role_id is not None
        entries[by_role.role_id] = gait_table.lookup(by_id.id)
    assert general.signature is not None
    return RoleGaitTable(
        signature=general.signature,
        entries=entries,
        frequency_hz=frequency_hz,
        robot=robot.name,
        configuration_id=configuration_id,
    )
