"""Servo and board description files (YAML or TOML): built-in names, file loading, names.

A description is read through :mod:`hormodular.inputs` (size limit, UTF-8, parsing with
limits, the format's pydantic model reporting every bad field at once by its dotted path,
a misspelt key with the closest known one); the checks between fields stay with each
format (:mod:`hormodular.cad.servo`, :mod:`hormodular.cad.pcb`).
"""

from __future__ import annotations

import os
import re
from collections.abc import Sequence
from importlib import resources
from pathlib import Path
from typing import Annotated, TypeVar

from pydantic import AfterValidator, BaseModel, Field

from hormodular.errors import HormodularError
from hormodular.inputs import Text, load_data, load_document, raise_problems, validate

_SPEC_NAME = re.compile(r"^[a-z0-9][a-z0-9._-]*$")


def _spec_name(name: str) -> str:
    if not _SPEC_NAME.match(name):
        raise ValueError("use lower-case letters, digits, '.', '_' or '-'")
    return name


#: Names of servos, boards and horns: lower-case letters, digits, '.', '_' or '-'.
SpecName = Annotated[
    Text, AfterValidator(_spec_name), Field(json_schema_extra={"pattern": _SPEC_NAME.pattern})
]
#: Suffixes of description files (anything else is a built-in name).
SPEC_SUFFIXES = frozenset({".yaml", ".yml", ".toml"})
M = TypeVar("M", bound=BaseModel)


def builtin_spec_names(kind: str) -> list[str]:
    """Names of the built-in description files in ``cad/data/<kind>/`` (``servos``, ``pcbs``)."""
    folder = resources.files("hormodular.cad") / "data" / kind
    return sorted(p.name[: -len(".yaml")] for p in folder.iterdir() if p.name.endswith(".yaml"))


def load_named_spec(
    name_or_path: str | os.PathLike[str],
    model: type[M],
    *,
    kind: str,
    noun: str,
    error: type[HormodularError],
) -> tuple[M, str]:
    """A built-in description (by name) or a description file, validated as ``model``.

    Args:
        name_or_path: a built-in name from ``cad/data/<kind>/`` or a ``.yaml``/``.toml`` path.
        kind: the data folder (``servos``, ``pcbs``).
        noun: what is described (``servo``, ``board``), for the unknown-name message.
        error: the exception class to raise.

    Returns:
        ``(model, source)``, source being ``builtin:<name>`` or the file path.

    Raises:
        error: unknown name, or a file that cannot be read, decoded, parsed or validated.
    """
    text = os.fspath(name_or_path)
    names = builtin_spec_names(kind)
    if text in names:
        source = f"builtin:{text}"
        data = (resources.files("hormodular.cad") / "data" / kind / f"{text}.yaml").read_bytes()
        parsed = load_data(data, suffix=".yaml", source=source, error=error)
        return validate(model, parsed, source=source, error=error), source
    path = Path(text)
    if path.suffix.lower() in SPEC_SUFFIXES or path.exists():
        return load_document(model, path, error=error, what=f"{noun} file"), str(path)
    raise error(
        f"unknown {noun} (built-in: {', '.join(names)}; or give a .yaml/.toml file)", source=text
    )


def raise_first_conflict(
    conflicts: Sequence[tuple[str, str]], *, source: str, error: type[HormodularError]
) -> None:
    """Raise the first problem between fields (one often causes the next); nothing if none."""
    raise_problems(conflicts[:1], source=source, error=error)
