"""Octave-style numeric text tables: ``#`` comments, then whitespace-separated rows."""

from __future__ import annotations

import math
from collections.abc import Iterator

from hormodular.errors import HormodularError
from hormodular.inputs.read import DEFAULT_LIMITS, Limits


def _data_rows(
    text: str,
    *,
    columns: int,
    what: str,
    source: str,
    error: type[HormodularError],
    limits: Limits,
) -> Iterator[tuple[int, str, list[str]]]:
    """``(line number, row text, columns)`` of each data row, the column count checked."""
    count = 0
    for number, line in enumerate(text.splitlines(), start=1):
        data = line.split("#", 1)[0].strip()
        if not data:
            continue
        parts = data.split()
        if len(parts) != columns:
            raise error(
                f"expected {columns} columns ({what}), got {len(parts)}",
                source=source,
                field=f"line {number}",
            )
        count += 1
        if count > limits.max_nodes:
            raise error(f"more than {limits.max_nodes} rows", source=source)
        yield number, data, parts


def _numbers(
    parts: list[str], *, data: str, line: int, source: str, error: type[HormodularError]
) -> list[float]:
    try:
        values = [float(p) for p in parts]
    except ValueError:
        raise error(f"not a number in {data!r}", source=source, field=f"line {line}") from None
    if not all(math.isfinite(v) for v in values):
        raise error(f"non-finite value in {data!r}", source=source, field=f"line {line}")
    return values


def parse_rows(
    text: str,
    *,
    columns: int,
    what: str,
    source: str,
    error: type[HormodularError],
    limits: Limits = DEFAULT_LIMITS,
) -> list[tuple[int, list[float]]]:
    """``(line number, values)`` of each data row of an Octave text table.

    Text after a ``#`` is a comment; blank lines are skipped.

    Args:
        columns: the number of values every row must have.
        what: the columns' names, for the error message (``ID amplitude offset phase``).

    Raises:
        error: a row with another column count, a value that is not a finite number, or
            more rows than ``limits.max_nodes``; ``field`` is ``line N``.
    """
    rows = _data_rows(text, columns=columns, what=what, source=source, error=error, limits=limits)
    return [
        (line, _numbers(parts, data=data, line=line, source=source, error=error))
        for line, data, parts in rows
    ]


def parse_keyed_rows(
    text: str,
    *,
    columns: int,
    what: str,
    source: str,
    error: type[HormodularError],
    limits: Limits = DEFAULT_LIMITS,
) -> list[tuple[int, str, list[float]]]:
    """``(line number, key, values)``: as :func:`parse_rows`, the first column kept as text."""
    rows = _data_rows(text, columns=columns, what=what, source=source, error=error, limits=limits)
    return [
        (line, parts[0], _numbers(parts[1:], data=data, line=line, source=source, error=error))
        for line, data, parts in rows
    ]


def whole_number(
    value: float, *, what: str, line: int, source: str, error: type[HormodularError]
) -> int:
    """A table key that must be a non-negative integer (``3.0`` is 3).

    Raises:
        error: a fraction or a negative value, naming ``line``.
    """
    if not value.is_integer() or value < 0:
        raise error(
            f"{what} {value:g} is not a non-negative integer", source=source, field=f"line {line}"
        )
    return int(value)
