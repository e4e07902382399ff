"""Build stage ``schemas``: JSON Schemas of the user-facing input formats, from their models.

Writes ``out/schemas/<format>.schema.json`` (JSON Schema 2020-12) for the robot file, the
servo and board description files and the evolve run spec. ``docs/schemas/`` holds the
same files (refresh: copy them from ``build/schemas/``); the bundled YAML files name
theirs in a ``# yaml-language-server: $schema=...`` line so editors check them while
typing.
"""

from __future__ import annotations

import importlib
import json
from pathlib import Path
from typing import Any

from hormodular.build import Artifact
from hormodular.fileio import write_text_atomic

#: Format -> ``module:Model`` of its pydantic model, and what the file is.
SCHEMA_MODELS: dict[str, tuple[str, str]] = {
    "robot": ("hormodular.robots.native:RobotDocument", "a robot file (docs/robots.md)"),
    "servo": ("hormodular.cad.servo:ServoFile", "a servo description file (docs/cad.md)"),
    "board": ("hormodular.cad.pcb:BoardFile", "a board description file (docs/cad.md)"),
    "run-spec": ("hormodular.evolve.runner:RunSpec", "an evolve run spec (docs/evolve.md)"),
}
DRAFT = "https://json-schema.org/draft/2020-12/schema"


def _model(reference: str) -> Any:
    module, name = reference.split(":")
    return getattr(importlib.import_module(module), name)


def schema_of(name: str) -> dict[str, Any]:
    """The JSON Schema document of format ``name`` (a key of :data:`SCHEMA_MODELS`)."""
    reference, description = SCHEMA_MODELS[name]
    schema = _model(reference).model_json_schema()
    return {
        "$schema": DRAFT,
        "$id": f"{name}.schema.json",
        "$comment": f"{description}; generated from {reference} by 'hormodular build'",
        **schema,
    }


def schema_text(name: str) -> str:
    """:func:`schema_of` as the text of the ``.schema.json`` file."""
    return json.dumps(schema_of(name), indent=2, ensure_ascii=False) + "\n"


def build(out: Path, *, json_lines: bool = False) -> list[Artifact]:
    """Write every format's schema to ``out/schemas/``."""
    artifacts = []
    for name in SCHEMA_MODELS:
        path = write_text_atomic(out / "schemas" / f"{name}.schema.json", schema_text(name))
        artifacts.append(Artifact(path, f"JSON Schema of {SCHEMA_MODELS[name][1]}"))
        if json_lines:
            print(json.dumps({"stage": "schemas", "schema": name, "path": str(path)}), flush=True)
    return artifacts
