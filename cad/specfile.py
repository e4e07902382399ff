"""Reading servo and board description files (YAML or TOML) and checking their fields.

Both :mod:`hormodular.cad.servo` and :mod:`hormodular.cad.pcb` read nested mappings
and report every bad field of a file at once, each named by its dotted path
(``tabs.width_mm``, ``horns[1].arm_length_mm``), a misspelt key with the closest known
one. This module holds that shared machinery.
"""

from __future__ import annotations

import difflib
import math
import os
import re
import tomllib
from collections.abc import Callable, Mapping
from importlib import resources
from pathlib import Path
from typing import Any, TypeVar

import yaml

from hormodular.errors import HormodularError

#: Names of servos, boards and horns: lower-case letters, digits, '.', '_' or '-'.
SPEC_NAME = re.compile(r"^[a-z0-9][a-z0-9._-]*$")
#: Suffixes of description files (anything else is a built-in name).
SPEC_SUFFIXES = frozenset({".yaml", ".yml", ".toml"})
T = TypeVar("T")


def builtin_spec_names(kind: str) -> list[str]:
    """Names of the built-in description files in ``cad/data/<kind>/`` (``servos``, ``pcbs``)."""
    folder = resources.files("hormodular.cad") / "data" / kind
    return sorted(p.name[: -len(".yaml")] for p in folder.iterdir() if p.name.endswith(".yaml"))


def read_named_spec(
    name_or_path: str | os.PathLike[str], *, kind: str, noun: str, error: type[HormodularError]
) -> tuple[dict[str, Any], str]:
    """The mapping of a built-in description (by name) or of a description file.

    Args:
        name_or_path: a built-in name from ``cad/data/<kind>/`` or a ``.yaml``/``.toml`` path.
        kind: the data folder (``servos``, ``pcbs``).
        noun: what is described (``servo``, ``board``), for the unknown-name message.
        error: the exception class to raise.

    Returns:
        ``(mapping, source)``, source being ``builtin:<name>`` or the file path.

    Raises:
        error: unknown name, or a file that cannot be read as a mapping.
    """
    text = os.fspath(name_or_path)
    names = builtin_spec_names(kind)
    if text in names:
        resource = resources.files("hormodular.cad") / "data" / kind / f"{text}.yaml"
        with resources.as_file(resource) as path:
            return read_mapping(Path(path), error), f"builtin:{text}"
    path = Path(text)
    if path.suffix.lower() in SPEC_SUFFIXES or path.exists():
        return read_mapping(path, error), str(path)
    raise error(
        f"unknown {noun} (built-in: {', '.join(names)}; or give a .yaml/.toml file)", source=text
    )


def read_mapping(path: Path, error: type[HormodularError]) -> dict[str, Any]:
    """Parse a ``.yaml``/``.yml``/``.toml`` file into a mapping.

    Raises:
        error: the file is missing, unreadable, not YAML/TOML, or not a mapping.
    """
    source = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise error(f"cannot read file ({exc.strerror or exc})", source=source) from exc
    try:
        if path.suffix.lower() == ".toml":
            data = tomllib.loads(text)
        else:
            data = yaml.safe_load(text)
    except (yaml.YAMLError, tomllib.TOMLDecodeError) as exc:
        first_line = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise error(f"not valid YAML/TOML: {first_line}", source=source) from exc
    if not isinstance(data, Mapping):
        raise error("the file must hold a mapping of fields", source=source)
    return dict(data)


class FieldReader:
    """Takes typed values out of a nested mapping, collecting every bad field of the file.

    A getter that meets a missing, mistyped or out-of-range field records the problem
    and returns a placeholder (NaN, 0, "", an empty section), so one pass finds every
    field problem; :meth:`invalid` records one more a caller found in a single field.
    :meth:`conflict` records a problem between fields. :meth:`raise_problems` raises
    every field problem at once, or else the first conflict (a placeholder may cause
    conflicts, and one conflict often causes the next).

    Args:
        data: the mapping read from the file.
        source: file path or built-in name, for error messages.
        error: the exception class to raise (``ServoSpecError``, ``PcbSpecError``).
        prefix: dotted path of ``data`` inside the file ("" for the top level).
    """

    def __init__(
        self,
        data: Mapping[str, Any],
        *,
        source: str,
        error: type[HormodularError],
        prefix: str = "",
        _problems: list[tuple[str, str]] | None = None,
        _conflicts: list[tuple[str, str]] | None = None,
        _absent: bool = False,
    ):
        self.data = data
        self.source = source
        self.error = error
        self.prefix = prefix
        self._used: set[str] = set()
        #: ``(dotted field, problem)`` of the whole file, shared by nested readers.
        self.problems: list[tuple[str, str]] = [] if _problems is None else _problems
        #: ``(dotted field, problem)`` between fields, in the order found.
        self.conflicts: list[tuple[str, str]] = [] if _conflicts is None else _conflicts
        self._absent = _absent  # a missing/bad section: its fields are not reported again

    def path(self, key: str) -> str:
        """Dotted path of ``key`` inside the file."""
        return f"{self.prefix}.{key}" if self.prefix else key

    def fail(self, key: str, problem: str) -> HormodularError:
        """Build (not raise) the error for ``key``."""
        return self.error(problem, source=self.source, field=self.path(key))

    def _bad(self, key: str, problem: str, placeholder: Any) -> Any:
        """Record a problem of ``key`` and return the placeholder standing for its value."""
        if not self._absent:
            self.problems.append((self.path(key), problem))
        return placeholder

    def invalid(self, key: str, problem: str) -> None:
        """Record a problem a caller found in the single field ``key`` (once per field)."""
        if all(field != self.path(key) for field, _ in self.problems):
            self._bad(key, problem, None)

    def conflict(self, key: str, problem: str) -> None:
        """Record a problem between fields, reported by ``key``."""
        if not self._absent:
            self.conflicts.append((self.path(key), problem))

    def raise_problems(self) -> None:
        """Raise every field problem at once, else the first conflict; nothing when fine."""
        if not self.problems and self.conflicts:
            field, problem = self.conflicts[0]
            raise self.error(problem, source=self.source, field=field)
        if not self.problems:
            return
        if len(self.problems) == 1:
            field, problem = self.problems[0]
            raise self.error(problem, source=self.source, field=field)
        listed = "; ".join(f"{field}: {problem}" for field, problem in self.problems)
        raise self.error(f"{len(self.problems)} problems: {listed}", source=self.source)

    def _missing(self, key: str) -> bool:
        return key not in self.data or self.data[key] is None

    def raw(self, key: str, *, required: bool = True, default: Any = None) -> Any:
        """The value stored under ``key`` (``default`` when optional and absent).

        A missing required field is recorded and ``None`` returned.
        """
        self._used.add(key)
        if self._missing(key):
            if required:
                return self._bad(key, "missing field", None)
            return default
        return self.data[key]

    def number(
        self,
        key: str,
        *,
        positive: bool = True,
        allow_zero: bool = False,
        required: bool = True,
        default: float | None = None,
    ) -> float:
        """A finite number; positive (or non-negative with ``allow_zero``) when asked."""
        if not required and self.data.get(key) is None:
            self._used.add(key)
            return float(default if default is not None else 0.0)
        value = self.raw(key)
        if value is None:
            return math.nan
        if isinstance(value, bool) or not isinstance(value, int | float):
            return self._bad(key, f"must be a number, got {value!r}", math.nan)
        number = float(value)
        if not math.isfinite(number):
            return self._bad(key, f"must be finite, got {value!r}", math.nan)
        if positive and (number < 0 or (number == 0 and not allow_zero)):
            bound = "zero or positive" if allow_zero else "positive"
            return self._bad(key, f"must be {bound}, got {value!r}", math.nan)
        return number

    def integer(self, key: str, *, required: bool = True, default: int | None = None) -> int:
        """A whole number (0 stands for a bad one)."""
        value = self.raw(key, required=required, default=default)
        if value is None:
            return 0
        if isinstance(value, bool) or not isinstance(value, int):
            return self._bad(key, f"must be a whole number, got {value!r}", 0)
        return int(value)

    def text(self, key: str, *, required: bool = True, default: str | None = None) -> str:
        """A non-empty string ("" stands for a bad one)."""
        if not required and self.data.get(key) is None:
            self._used.add(key)
            return default or ""
        value = self.raw(key)
        if value is None:
            return ""
        if not isinstance(value, str) or not value.strip():
            return self._bad(key, f"must be a non-empty string, got {value!r}", "")
        return value.strip()

    def section(self, key: str) -> FieldReader:
        """A reader for the nested mapping under ``key`` (an empty one when it is bad)."""
        value = self.raw(key)
        absent = value is None
        if not absent and not isinstance(value, Mapping):
            self._bad(key, "must be a mapping of fields", None)
            absent = True
        return FieldReader(
            {} if absent else value,
            source=self.source,
            error=self.error,
            prefix=self.path(key),
            _problems=self.problems,
            _conflicts=self.conflicts,
            _absent=absent or self._absent,
        )

    def items(self, key: str) -> list[FieldReader]:
        """Readers for a non-empty list of mappings under ``key`` (bad entries left out)."""
        value = self.raw(key)
        if value is None:
            return []
        if not isinstance(value, list) or not value:
            return self._bad(key, "must be a non-empty list", [])
        readers = []
        for index, item in enumerate(value):
            item_path = f"{self.path(key)}[{index}]"
            if not isinstance(item, Mapping):
                self._bad(f"{key}[{index}]", "must be a mapping of fields", None)
                continue
            readers.append(
                FieldReader(
                    item,
                    source=self.source,
                    error=self.error,
                    prefix=item_path,
                    _problems=self.problems,
                    _conflicts=self.conflicts,
                    _absent=self._absent,
                )
            )
        return readers

    def reject_unknown(self) -> None:
        """Record every key no getter asked for, with the closest known key as a suggestion.

        A misspelt key (``widht_mm``) and the field it was meant to be (``width_mm``,
        then recorded as missing) become one problem naming both.
        """
        for key in self.data:
            if key in self._used:
                continue
            known = sorted(self._used)
            guess = difflib.get_close_matches(str(key), known, n=1, cutoff=0.6)
            if not guess:
                hint = f" (known: {', '.join(known)})" if known else ""
                self._bad(str(key), f"unknown field{hint}", None)
                continue
            missing = (self.path(guess[0]), "missing field")
            if missing in self.problems:
                self.problems.remove(missing)
                self._bad(
                    str(key), f"unknown field; did you mean {guess[0]}? (it is missing)", None
                )
            else:
                self._bad(str(key), f"unknown field; did you mean {guess[0]}?", None)


def read_spec(reader: FieldReader, build: Callable[[], T]) -> T:
    """Run ``build`` (which reads fields through ``reader``) and report what it recorded.

    Raises:
        HormodularError: the reader's error class, listing every field problem; or the
            first conflict between fields when the fields themselves are fine.
    """
    result = build()
    reader.raise_problems()
    return result
