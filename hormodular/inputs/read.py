"""Bytes in: read a file with a size limit and decode it as UTF-8 (a BOM accepted).

An undecodable byte is reported by file, line and column, never as a
``UnicodeDecodeError`` traceback.
"""

from __future__ import annotations

import codecs
import os
from dataclasses import dataclass
from pathlib import Path

from hormodular.errors import HormodularError

#: Byte-order marks of encodings other than UTF-8, named for the error message.
_FOREIGN_BOMS = (
    (codecs.BOM_UTF32_LE, "UTF-32"),
    (codecs.BOM_UTF32_BE, "UTF-32"),
    (codecs.BOM_UTF16_LE, "UTF-16"),
    (codecs.BOM_UTF16_BE, "UTF-16"),
)


@dataclass(frozen=True)
class Limits:
    """What an input file may cost to read.

    Attributes:
        max_bytes: largest file (bytes); the bundled files are below 32 KiB.
        max_depth: deepest nesting of mappings/lists (or XML elements).
        max_aliases: YAML aliases (``*name``) allowed in one file.
        max_nodes: values a YAML file may hold once its aliases are expanded.
    """

    max_bytes: int = 4 * 1024 * 1024
    max_depth: int = 32
    max_aliases: int = 64
    max_nodes: int = 200_000


#: The limits every loader applies unless it is given others.
DEFAULT_LIMITS = Limits()


def read_bytes(
    path: str | os.PathLike[str],
    *,
    error: type[HormodularError],
    limits: Limits = DEFAULT_LIMITS,
    what: str = "file",
) -> bytes:
    """The bytes of ``path``, refusing a file larger than ``limits.max_bytes``.

    Raises:
        error: the file cannot be read (with the OS reason) or is too large.
    """
    file = Path(path)
    source = str(file)
    try:
        with file.open("rb") as handle:
            data = handle.read(limits.max_bytes + 1)
    except IsADirectoryError:
        raise error(f"cannot read the {what}: it is a folder", source=source) from None
    except OSError as exc:
        raise error(f"cannot read the {what}: {exc.strerror or exc}", source=source) from None
    check_size(data, source=source, error=error, limits=limits)
    return data


def check_size(
    data: bytes, *, source: str, error: type[HormodularError], limits: Limits = DEFAULT_LIMITS
) -> None:
    """Refuse ``data`` longer than ``limits.max_bytes``.

    Raises:
        error: naming the limit.
    """
    if len(data) > limits.max_bytes:
        raise error(
            f"file larger than {limits.max_bytes} bytes (the limit for this kind of file)",
            source=source,
        )


def decode_text(data: bytes, *, source: str, error: type[HormodularError]) -> str:
    """``data`` as UTF-8 text; a leading UTF-8 BOM is dropped.

    Raises:
        error: a byte that is not UTF-8 (``field`` is ``line L column C``, 1-based,
            the column counted in characters), or a UTF-16/32 byte-order mark.
    """
    for bom, name in _FOREIGN_BOMS:
        if data.startswith(bom):
            raise error(f"the file is {name} text; save it as UTF-8", source=source)
    if data.startswith(codecs.BOM_UTF8):
        data = data[len(codecs.BOM_UTF8) :]
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        before = data[: exc.start]
        line = before.count(b"\n") + 1
        line_start = before.rfind(b"\n") + 1
        column = len(before[line_start:].decode("utf-8", errors="replace")) + 1
        raise error(
            f"not UTF-8 text: byte 0x{data[exc.start]:02x} cannot be decoded "
            "(save the file as UTF-8)",
            source=source,
            field=f"line {line} column {column}",
        ) from None


def read_text(
    path: str | os.PathLike[str],
    *,
    error: type[HormodularError],
    limits: Limits = DEFAULT_LIMITS,
    what: str = "file",
) -> str:
    """The UTF-8 text of ``path``: :func:`read_bytes` then :func:`decode_text`."""
    data = read_bytes(path, error=error, limits=limits, what=what)
    return decode_text(data, source=str(path), error=error)
