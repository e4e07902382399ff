"""Where the CLI, ``hormodular build`` and the benchmarks find what each package offers.

Every package declares its entries in a small table, ``entries.toml`` in its folder
(``[[command]]``, ``[[stage]]`` and ``[[bench]]`` tables naming modules by their dotted
names); the packages are listed in :data:`PACKAGES` in data-flow order. Reading the
tables imports nothing of the packages (not even their ``__init__``, which may need an
optional extra): a module is imported only when its entry runs (:func:`load`). A table
or module that does not exist, or a table with an unknown key, is a
:class:`RegistryError` (a bug in the package, not in the user's input), never a silently
missing entry. A module that needs an optional dependency that is not installed raises
:class:`MissingExtraError`, which names the extra to install.
"""

from __future__ import annotations

import dataclasses
import importlib
import importlib.util
import tomllib
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from types import ModuleType
from typing import Any

from hormodular.errors import HormodularError

#: Packages with an ``entries`` table, in data-flow order (the order of ``--help``).
PACKAGES: tuple[str, ...] = (
    "hormodular.robots",
    "hormodular.controller",
    "hormodular.cad",
    "hormodular.sim",
    "hormodular.evolve",
    "hormodular.firmware",
    "hormodular.pcb",
    "hormodular.bom",
    "hormodular.guide",
    "hormodular.bench",
)

#: Optional extras (``pip install 'hormodular[EXTRA]'``) and a module each one installs;
#: the core install (numpy, PyYAML, pydantic, rich, platformdirs, cobs, lxml) needs none.
EXTRAS: dict[str, tuple[str, ...]] = {
    "plot": ("matplotlib", "PIL"),
    "cad": ("manifold3d", "trimesh", "scipy", "matplotlib"),
    "sim": ("pybullet", "mujoco", "pymunk", "yourdfpy", "cma", "manifold3d"),
    "pcb": ("gerbonara", "shapely", "kikit", "manifold3d"),
    "service": ("fastapi", "fastapi_offline", "uvicorn", "sqlalchemy", "httpx", "pybullet"),
    "postgres": ("psycopg", "fastapi"),
    "ray": ("ray", "pybullet"),
    "hardware": ("serial",),
}


class RegistryError(HormodularError):
    """An entry names a module (or table) that does not exist: a packaging bug."""


class MissingExtraError(HormodularError):
    """An entry needs an optional extra that is not installed."""

    def __init__(self, what: str, extra: str, missing: str):
        super().__init__(
            f"{what} needs the [{extra}] extra ({missing} is not installed): "
            f"pip install 'hormodular[{extra}]'"
        )
        self.extra = extra


@dataclass(frozen=True)
class Command:
    """A top-level command; ``module.register(subparsers)`` adds it (and its subcommands)."""

    name: str
    module: str
    help: str
    extra: str | None = None


@dataclass(frozen=True)
class Stage:
    """A ``hormodular build`` stage; ``module.build(out, json_lines=...)`` runs it."""

    name: str
    module: str
    extra: str | None = None


@dataclass(frozen=True)
class Bench:
    """A benchmark; ``module.main(argv)`` runs it (also ``python -m MODULE``)."""

    name: str
    module: str
    help: str
    extra: str | None = None


#: The core package's own entries.
CORE_COMMANDS = (Command("build", "hormodular.buildcli", "regenerate every artifact from source"),)
#: The JSON Schemas of the input files come first: later stages may check against them.
CORE_STAGES = (Stage("schemas", "hormodular.schemabuild", extra="sim"),)  # run spec: evolve
CORE_BENCHES = (
    Bench(
        "startup",
        "hormodular.bench.startup",
        "start-up time of hormodular --help, id and discover",
    ),
)


#: The entry types of a table, by the name of their TOML array.
_KINDS: dict[str, type[Command] | type[Stage] | type[Bench]] = {
    "command": Command,
    "stage": Stage,
    "bench": Bench,
}


@cache
def _table(package: str) -> dict[str, tuple[Any, ...]]:
    """The entries of ``package``'s ``entries.toml``, by kind.

    Raises:
        RegistryError: the package or its table does not exist, or the table has a key
            or kind the registry does not know.
    """
    try:
        spec = importlib.util.find_spec(package)
    except ModuleNotFoundError:
        spec = None
    if spec is None or not spec.submodule_search_locations:
        raise RegistryError(f"package {package} does not exist", source="hormodular.registry")
    path = Path(next(iter(spec.submodule_search_locations))) / "entries.toml"
    try:
        raw = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, tomllib.TOMLDecodeError) as error:
        raise RegistryError(f"cannot read the table: {error}", source=str(path)) from None
    table: dict[str, tuple[Any, ...]] = {}
    for kind, rows in raw.items():
        entry_type = _KINDS.get(kind)
        if entry_type is None or not isinstance(rows, list):
            raise RegistryError(f"unknown kind {kind!r}", source=str(path))
        fields = [f.name for f in dataclasses.fields(entry_type)]
        required = [
            f.name for f in dataclasses.fields(entry_type) if f.default is dataclasses.MISSING
        ]
        entries = []
        for row in rows:
            if not isinstance(row, dict) or set(row) - set(fields) or set(required) - set(row):
                raise RegistryError(
                    f"a [[{kind}]] has the keys {', '.join(fields)} ({', '.join(required)} "
                    f"required), got {row!r}",
                    source=str(path),
                )
            entries.append(entry_type(**row))
        table[kind] = tuple(entries)
    return table


def commands() -> tuple[Command, ...]:
    """Every command, in the order ``hormodular --help`` lists them."""
    return (*(c for p in PACKAGES for c in _table(p).get("command", ())), *CORE_COMMANDS)


def stages() -> tuple[Stage, ...]:
    """Every build stage, in data-flow order (a later stage may read an earlier one's)."""
    return (*CORE_STAGES, *(s for p in PACKAGES for s in _table(p).get("stage", ())))


def benches() -> tuple[Bench, ...]:
    """Every benchmark, package by package."""
    return (*(b for p in PACKAGES for b in _table(p).get("bench", ())), *CORE_BENCHES)


def missing_extra(extra: str | None) -> str | None:
    """The first module of ``extra`` that is not installed, or None when all are."""
    for module in EXTRAS[extra] if extra else ():
        if importlib.util.find_spec(module) is None:
            return module
    return None


def extra_of(module: str) -> str | None:
    """The smallest extra that installs the top-level module ``module``, or None."""
    for extra, modules in EXTRAS.items():
        if module in modules:
            return extra
    return None


def load(entry: Command | Stage | Bench) -> ModuleType:
    """Import the module of ``entry``.

    Raises:
        MissingExtraError: the entry's extra (or a module its import needs) is missing.
        RegistryError: the entry's module does not exist.
    """
    what = f"{type(entry).__name__.lower()} {entry.name}"
    absent = missing_extra(entry.extra)
    if absent is not None and entry.extra is not None:
        raise MissingExtraError(what, entry.extra, absent)
    try:
        return importlib.import_module(entry.module)
    except ModuleNotFoundError as error:
        top = (error.name or "").split(".")[0]
        if top == "hormodular":
            raise RegistryError(
                f"{what}: module {error.name} does not exist", source="hormodular.registry"
            ) from None
        extra = extra_of(top)
        if extra is None:
            raise
        raise MissingExtraError(what, extra, top) from None
