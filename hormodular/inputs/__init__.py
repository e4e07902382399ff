"""One way in for every input file and request: bytes -> text -> data -> typed model.

The stages, each raising the caller's error class (a :class:`~hormodular.HormodularError`)
with the file, the field and the problem:

1. :func:`read_bytes` / :func:`check_size`: a size limit;
2. :func:`decode_text`: UTF-8 (a BOM accepted), a bad byte named by line and column;
3. :func:`parse_yaml`, :func:`parse_toml`, :func:`parse_document`, :func:`parse_xml`,
   :func:`parse_rows` (Octave text tables): parsing with depth, alias and entity limits;
4. :func:`validate`: a pydantic :class:`InputModel` per format, every bad field of a file
   reported at once, an unknown key with a did-you-mean;
5. the format's domain checks, in the format's own package.

:func:`load_document` runs stages 1-4 for a YAML/TOML file.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, TypeVar

from pydantic import BaseModel

from hormodular.errors import HormodularError
from hormodular.inputs.model import (
    Flag,
    FreeText,
    FromText,
    InputModel,
    Integer,
    NonNegative,
    Number,
    Positive,
    ScalarText,
    Text,
    problems_of,
    raise_problems,
    validate,
)
from hormodular.inputs.octave import parse_keyed_rows, parse_rows, whole_number
from hormodular.inputs.parse import (
    TOML_SUFFIXES,
    check_depth,
    parse_document,
    parse_toml,
    parse_xml,
    parse_yaml,
)
from hormodular.inputs.read import (
    DEFAULT_LIMITS,
    Limits,
    check_size,
    decode_text,
    read_bytes,
    read_text,
)

__all__ = [
    "DEFAULT_LIMITS",
    "TOML_SUFFIXES",
    "Flag",
    "FreeText",
    "FromText",
    "InputModel",
    "Integer",
    "Limits",
    "NonNegative",
    "Number",
    "Positive",
    "ScalarText",
    "Text",
    "check_depth",
    "check_size",
    "decode_text",
    "load_data",
    "load_document",
    "parse_document",
    "parse_keyed_rows",
    "parse_rows",
    "parse_toml",
    "parse_xml",
    "parse_yaml",
    "problems_of",
    "raise_problems",
    "read_bytes",
    "read_text",
    "validate",
    "whole_number",
]

M = TypeVar("M", bound=BaseModel)


def load_data(
    data: bytes,
    *,
    suffix: str,
    source: str,
    error: type[HormodularError],
    limits: Limits = DEFAULT_LIMITS,
) -> Any:
    """The plain data of YAML/TOML bytes (size limit, UTF-8 decoding, parsing)."""
    check_size(data, source=source, error=error, limits=limits)
    text = decode_text(data, source=source, error=error)
    return parse_document(text, suffix=suffix, source=source, error=error, limits=limits)


def load_document(
    model: type[M],
    path: str | os.PathLike[str],
    *,
    error: type[HormodularError],
    limits: Limits = DEFAULT_LIMITS,
    what: str = "file",
) -> M:
    """A YAML (or, by suffix, TOML) file validated as ``model``.

    Raises:
        error: unreadable, too large, not UTF-8, not YAML/TOML, or a bad field.
    """
    file = Path(path)
    data = read_bytes(file, error=error, limits=limits, what=what)
    parsed = load_data(data, suffix=file.suffix, source=str(file), error=error, limits=limits)
    return validate(model, parsed, source=str(file), error=error)
