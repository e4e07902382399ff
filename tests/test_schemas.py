"""The JSON Schemas of docs/schemas/: current, valid, and accepted by an independent validator.

Every bundled robot, servo and board file is checked with the ``jsonschema`` library
(not pydantic) against the schema it names in its ``yaml-language-server`` line.
"""

from __future__ import annotations

import json
import re
import tomllib
from pathlib import Path

import jsonschema
import pytest
import yaml

from hormodular.schemabuild import SCHEMA_MODELS, build

ROOT = Path(__file__).resolve().parents[1]
SCHEMAS = ROOT / "docs" / "schemas"
BUNDLED = {
    "robot": sorted((ROOT / "robots" / "data").glob("*.yaml")),
    "servo": sorted((ROOT / "cad" / "data" / "servos").glob("*.yaml")),
    "board": sorted((ROOT / "cad" / "data" / "pcbs").glob("*.yaml")),
}
TOML = {
    "servo": ROOT / "bench" / "data" / "fuzz" / "towerpro-sg90.toml",
    "board": ROOT / "bench" / "data" / "fuzz" / "skymega.toml",
}
MODELINE = re.compile(r"^# yaml-language-server: \$schema=(\S+)$", re.M)


def _validator(name: str) -> jsonschema.Draft202012Validator:
    schema = json.loads((SCHEMAS / f"{name}.schema.json").read_text(encoding="utf-8"))
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def test_committed_schemas_are_what_the_build_writes(tmp_path: Path) -> None:
    artifacts = build(tmp_path)
    assert sorted(a.path.name for a in artifacts) == sorted(
        f"{name}.schema.json" for name in SCHEMA_MODELS
    )
    for artifact in artifacts:
        committed = SCHEMAS / artifact.path.name
        # Refresh: hormodular build --only schemas --out build && cp build/schemas/* docs/schemas/
        assert committed.read_bytes() == artifact.path.read_bytes(), f"{committed} is stale"


@pytest.mark.parametrize(
    ("name", "path"),
    [(name, path) for name, paths in BUNDLED.items() for path in paths],
    ids=lambda value: value.name if isinstance(value, Path) else value,
)
def test_every_bundled_file_names_and_passes_its_schema(name: str, path: Path) -> None:
    text = path.read_text(encoding="utf-8")
    modeline = MODELINE.search(text)
    assert modeline is not None, f"{path} names no schema"
    assert (path.parent / modeline.group(1)).resolve() == SCHEMAS / f"{name}.schema.json"
    errors = [e.message for e in _validator(name).iter_errors(yaml.safe_load(text))]
    assert errors == []


@pytest.mark.parametrize("name", sorted(TOML))
def test_toml_files_pass_the_same_schema(name: str) -> None:
    data = tomllib.loads(TOML[name].read_text(encoding="utf-8"))
    assert list(_validator(name).iter_errors(data)) == []


def test_the_schemas_refuse_what_the_loaders_refuse() -> None:
    robot = yaml.safe_load((ROOT / "robots" / "data" / "Test-2.yaml").read_text(encoding="utf-8"))
    robot["modules"][0]["rol"] = 90  # misspelt key
    robot["links"][0]["connector"] = "top"  # no such connector
    assert len(list(_validator("robot").iter_errors(robot))) == 2
    servo_path = ROOT / "cad" / "data" / "servos" / "futaba3003s.yaml"
    servo = yaml.safe_load(servo_path.read_text(encoding="utf-8"))
    servo["mass_g"] = -1
    servo["holes"]["count"] = 3
    servo["name"] = "Bad Name"
    assert len(list(_validator("servo").iter_errors(servo))) == 3
    board = {"name": "b", "side_mm": 40, "thickness_mm": 1.6, "holes": []}
    assert [e.validator for e in _validator("board").iter_errors(board)] == ["minItems"]


def test_run_specs_pass_the_run_spec_schema() -> None:
    from hormodular.evolve.runner import RunSpec

    validator = _validator("run-spec")
    spec = RunSpec(robot="MultiDof-7-tripod", population=8, generations=2, time_s=1.0)
    assert list(validator.iter_errors(spec.to_dict())) == []
    assert (
        list(validator.iter_errors({"robot": "Test-2", "bounds": {"amplitude_max_deg": 30}})) == []
    )
    refused = list(validator.iter_errors({"robot": "Test-2", "population": 3, "engine": "ode"}))
    assert sorted(e.json_path for e in refused) == ["$.engine", "$.population"]
