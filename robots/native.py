"""The native robot file format (YAML), documented in ``docs/robots.md``.

```yaml
name: Test-2
metadata: {description: two modules, front of 0 on back of 1}
modules:
- {index: 0, roll: 0, pitch: 0, yaw: 0}
- {index: 1, roll: 0, pitch: 0, yaw: 0}
links:
- {module: 0, connector: front, remote_module: 1, remote_connector: back}
```
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import yaml

from hormodular.robots.model import CONNECTOR_NAMES, Robot, RobotFileError, read_robot_text
from hormodular.robots.validate import RawLink, RawModule, build_robot

_TOP_KEYS = {"name", "metadata", "modules", "links"}
_MODULE_KEYS = {"index", "roll", "pitch", "yaw"}
_LINK_KEYS = {"module", "connector", "remote_module", "remote_connector"}


def _check_keys(
    record: object, allowed: set[str], required: set[str], *, source: str, field: str
) -> dict[str, Any]:
    if not isinstance(record, dict):
        raise RobotFileError(
            f"expected a mapping, got {type(record).__name__}", source=source, field=field
        )
    unknown = sorted(str(k) for k in record if k not in allowed)
    if unknown:
        raise RobotFileError(
            f"unknown key(s) {', '.join(unknown)}; allowed: {', '.join(sorted(allowed))}",
            source=source,
            field=field,
        )
    missing = sorted(required - set(record))
    if missing:
        raise RobotFileError(f"missing key(s) {', '.join(missing)}", source=source, field=field)
    return record


def parse_robot_yaml(text: str, *, source: str, default_name: str) -> Robot:
    """Parse native YAML text into a validated robot.

    Raises:
        RobotFileError: malformed YAML or any validation problem.
    """
    try:
        document = yaml.safe_load(text)
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        where = f"line {mark.line + 1}" if mark is not None else None
        raise RobotFileError(f"not valid YAML: {error}", source=source, field=where) from None
    top = _check_keys(document, _TOP_KEYS, {"modules"}, source=source, field="top level")
    name = top.get("name", default_name)
    if not isinstance(name, str) or not name.strip():
        raise RobotFileError("name must be a non-empty string", source=source, field="name")
    metadata = top.get("metadata") or {}
    if not isinstance(metadata, dict):
        raise RobotFileError("metadata must be a mapping", source=source, field="metadata")
    for key, value in metadata.items():
        if isinstance(value, dict | list) or value is None:
            raise RobotFileError(
                f"metadata values are text, got {type(value).__name__}",
                source=source,
                field=f"metadata.{key}",
            )
    modules_raw = top["modules"]
    if not isinstance(modules_raw, list):
        raise RobotFileError("modules must be a list", source=source, field="modules")
    links_raw = top.get("links") or []
    if not isinstance(links_raw, list):
        raise RobotFileError("links must be a list", source=source, field="links")
    modules = []
    for position, record in enumerate(modules_raw):
        where = f"modules[{position}]"
        entry = _check_keys(record, _MODULE_KEYS, {"index"}, source=source, field=where)
        modules.append(
            RawModule(
                index=entry["index"],
                roll=entry.get("roll", 0),
                pitch=entry.get("pitch", 0),
                yaw=entry.get("yaw", 0),
                where=where,
            )
        )
    links = []
    for position, record in enumerate(links_raw):
        entry = _check_keys(
            record, _LINK_KEYS, _LINK_KEYS, source=source, field=f"links[{position}]"
        )
        where = f"links[{position}] (module {entry['module']})"
        links.append(
            RawLink(
                module=entry["module"],
                connector=entry["connector"],
                remote_module=entry["remote_module"],
                remote_connector=entry["remote_connector"],
                where=where,
            )
        )
    return build_robot(
        name.strip(),
        modules,
        links,
        metadata={str(k): str(v) for k, v in metadata.items()},
        source=source,
    )


def read_robot_yaml(path: str | os.PathLike[str]) -> Robot:
    """Read a native ``.yaml``/``.yml`` robot file.

    Raises:
        RobotFileError: unreadable file, malformed YAML or invalid robot.
    """
    file = Path(path)
    return parse_robot_yaml(read_robot_text(file), source=str(file), default_name=file.stem)


def robot_to_yaml(robot: Robot) -> str:
    """The robot as native YAML text (one line per module and per link)."""

    def angle(value: float) -> int | float:
        return int(value) if float(value).is_integer() else value

    head: dict[str, Any] = {"name": robot.name}
    if robot.metadata:
        head["metadata"] = dict(robot.metadata)
    body: dict[str, Any] = {
        "modules": [
            {
                "index": m.index,
                "roll": angle(m.roll_deg),
                "pitch": angle(m.pitch_deg),
                "yaw": angle(m.yaw_deg),
            }
            for m in robot.modules
        ],
        "links": [
            {
                "module": link.module,
                "connector": CONNECTOR_NAMES[link.connector],
                "remote_module": link.remote_module,
                "remote_connector": CONNECTOR_NAMES[link.remote_connector],
            }
            for link in robot.links
        ],
    }
    header = "# hormodular robot description (format: docs/robots.md)\n"
    options: dict[str, Any] = {"sort_keys": False, "width": 120, "allow_unicode": True}
    text: str = (
        header
        + yaml.safe_dump(head, default_flow_style=False, **options)
        + yaml.safe_dump(body, default_flow_style=None, **options)
    )
    return text
