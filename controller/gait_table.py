"""Gait tables (``ID amplitude offset phase``) and frequency tables (``configurationID Hz``).

Both are Octave-compatible text: ``#`` comment lines (Octave's ``# name:``, ``# type:``,
``# rows:``, ``# columns:`` header is written), then whitespace-separated rows. Text
after a ``#`` on a data row is a comment. An ID that is not in a table is an error
naming the ID, never a silent zero.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

from hormodular.controller.errors import GaitTableError
from hormodular.fileio import write_text_atomic
from hormodular.inputs import parse_rows, read_text, whole_number

_HEADER = "# Gait table written by hormodular (Octave text: {what})\n"


@dataclass(frozen=True)
class GaitParameters:
    """Oscillator parameters of one module: degrees."""

    amplitude_deg: float
    offset_deg: float
    phase_deg: float


def format_number(value: float) -> str:
    """A table number in its shortest exact form (``60``, ``47.18851234``).

    Every digit of the float is kept, so a table written from an evolved genome replays
    the very gait that was evaluated (six digits moved a 30 s speed by 0.3-0.5 %).
    """
    text = repr(float(value))
    return text[:-2] if text.endswith(".0") else text


@dataclass
class GaitTable:
    """Module ID -> :class:`GaitParameters` for one configuration.

    Attributes:
        entries: the rows, keyed by (final) module ID.
        source: where it was read from (for error messages), if anywhere.
    """

    entries: dict[int, GaitParameters] = field(default_factory=dict)
    source: str | None = None

    def lookup(self, module_id: int) -> GaitParameters:
        """Parameters of ``module_id``.

        Raises:
            GaitTableError: the ID is not in the table (the message names it).
        """
        try:
            return self.entries[module_id]
        except KeyError:
            raise GaitTableError(
                f"no gait parameters for module ID {module_id} (table has "
                f"{', '.join(str(i) for i in sorted(self.entries)) or 'no IDs'})",
                source=self.source,
                field=f"ID {module_id}",
            ) from None

    def __contains__(self, module_id: object) -> bool:
        return module_id in self.entries

    def __len__(self) -> int:
        return len(self.entries)

    def to_text(self) -> str:
        """Octave text: header comments, then ``ID amplitude offset phase`` rows."""
        lines = [
            _HEADER.format(what="ID amplitude offset phase, degrees"),
            "# name: gaitTable\n# type: matrix\n",
            f"# rows: {len(self.entries)}\n# columns: 4\n",
        ]
        for module_id, p in self.entries.items():
            lines.append(
                f"{module_id} {format_number(p.amplitude_deg)} {format_number(p.offset_deg)} "
                f"{format_number(p.phase_deg)}\n"
            )
        return "".join(lines)

    def write(self, path: str | os.PathLike[str]) -> Path:
        """Write :meth:`to_text` atomically; return the path."""
        return write_text_atomic(path, self.to_text())

    @classmethod
    def from_text(cls, text: str, *, source: str = "<text>") -> GaitTable:
        """Parse Octave text with rows ``ID amplitude offset phase``.

        Raises:
            GaitTableError: wrong column count, non-numbers, non-integer or duplicate IDs,
                a role-keyed table (``# signature:`` header).
        """
        if any(line.strip().startswith("# signature:") for line in text.splitlines()):
            raise GaitTableError(
                "a role-keyed gait table (general protocol), not one keyed by module ID: "
                "give it as a role table (sim run --role-table FILE)",
                source=source,
            )
        entries: dict[int, GaitParameters] = {}
        rows = parse_rows(
            text, columns=4, what="ID amplitude offset phase", source=source, error=GaitTableError
        )
        for line, values in rows:
            module_id = whole_number(
                values[0], what="ID", line=line, source=source, error=GaitTableError
            )
            if module_id in entries:
                raise GaitTableError(
                    f"duplicate ID {module_id}", source=source, field=f"line {line}"
                )
            entries[module_id] = GaitParameters(values[1], values[2], values[3])
        return cls(entries, source=source)


@dataclass
class FrequencyTable:
    """Configuration ID -> oscillator frequency in Hz."""

    entries: dict[int, float] = field(default_factory=dict)
    source: str | None = None

    def lookup(self, configuration_id: int) -> float:
        """Frequency of ``configuration_id``, Hz.

        Raises:
            GaitTableError: unknown configuration (the message names it).
        """
        try:
            return self.entries[configuration_id]
        except KeyError:
            raise GaitTableError(
                f"no frequency for configuration {configuration_id}",
                source=self.source,
                field=f"configuration {configuration_id}",
            ) from None

    def __contains__(self, configuration_id: object) -> bool:
        return configuration_id in self.entries

    def to_text(self) -> str:
        """Octave text: header comments, then ``configurationID Hz`` rows."""
        lines = [
            _HEADER.format(what="configurationID Hz"),
            "# name: frequencyTable\n# type: matrix\n",
            f"# rows: {len(self.entries)}\n# columns: 2\n",
        ]
        lines += [f"{key} {format_number(value)}\n" for key, value in self.entries.items()]
        return "".join(lines)

    def write(self, path: str | os.PathLike[str]) -> Path:
        """Write :meth:`to_text` atomically; return the path."""
        return write_text_atomic(path, self.to_text())

    @classmethod
    def from_text(cls, text: str, *, source: str = "<text>") -> FrequencyTable:
        """Parse rows ``configurationID Hz``.

        Raises:
            GaitTableError: wrong column count, bad numbers, negative frequency, duplicates.
        """
        entries: dict[int, float] = {}
        rows = parse_rows(
            text, columns=2, what="configurationID Hz", source=source, error=GaitTableError
        )
        for line, (key_value, hz) in rows:
            key = whole_number(
                key_value, what="configuration ID", line=line, source=source, error=GaitTableError
            )
            if key in entries:
                raise GaitTableError(
                    f"duplicate configuration {key}", source=source, field=f"line {line}"
                )
            if hz < 0:
                raise GaitTableError(
                    f"negative frequency {hz:g} Hz", source=source, field=f"line {line}"
                )
            entries[key] = hz
        return cls(entries, source=source)


def _read(path: str | os.PathLike[str]) -> tuple[str, str]:
    file = Path(path)
    return read_text(file, error=GaitTableError, what="table"), str(file)


def load_gait_table(path: str | os.PathLike[str]) -> GaitTable:
    """Read a gait table file.

    Raises:
        GaitTableError: unreadable or malformed file.
    """
    text, source = _read(path)
    return GaitTable.from_text(text, source=source)


def load_frequency_table(path: str | os.PathLike[str]) -> FrequencyTable:
    """Read a frequency table file.

    Raises:
        GaitTableError: unreadable or malformed file.
    """
    text, source = _read(path)
    return FrequencyTable.from_text(text, source=source)
