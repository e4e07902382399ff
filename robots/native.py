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
from typing import Annotated, Any

import yaml
from pydantic import BeforeValidator, Field

from hormodular.inputs import InputModel, Text, parse_yaml, validate
from hormodular.robots.model import CONNECTOR_NAMES, Robot, RobotFileError, read_robot_text
from hormodular.robots.validate import (
    Connector,
    ModuleIndex,
    QuarterTurn,
    RawLink,
    RawModule,
    build_robot,
)


def _metadata_text(value: object) -> object:
    if isinstance(value, dict | list) or value is None:
        raise ValueError(f"metadata values are text, got {type(value).__name__}")
    return str(value)


class ModuleEntry(InputModel):
    """One module: its index and orientation (degrees, multiples of 90)."""

    index: ModuleIndex
    roll: QuarterTurn = 0.0
    pitch: QuarterTurn = 0.0
    yaw: QuarterTurn = 0.0


class LinkEntry(InputModel):
    """One link: a connector of a module mated with a connector of another."""

    module: ModuleIndex
    connector: Connector
    remote_module: ModuleIndex
    remote_connector: Connector


class RobotDocument(InputModel):
    """A native robot file (docs/robots.md): modules, links, a name and metadata."""

    name: Text | None = Field(None, description="robot name (default: the file name)")
    metadata: dict[str, Annotated[str, BeforeValidator(_metadata_text)]] | None = None
    modules: list[ModuleEntry] = Field(min_length=1)
    links: list[LinkEntry] | None = None


def robot_from_document(document: RobotDocument, *, source: str, default_name: str) -> Robot:
    """The robot of a validated file, after the graph checks of :func:`build_robot`."""
    modules = [
        RawModule(m.index, m.roll, m.pitch, m.yaw, where=f"modules[{position}]")
        for position, m in enumerate(document.modules)
    ]
    links = [
        RawLink(
            entry.module,
            entry.connector,
            entry.remote_module,
            entry.remote_connector,
            where=f"links[{position}] (module {entry.module})",
        )
        for position, entry in enumerate(document.links or ())
    ]
    return build_robot(
        document.name or default_name,
        modules,
        links,
        metadata=document.metadata,
        source=source,
    )


def parse_robot_yaml(text: str, *, source: str, default_name: str) -> Robot:
    """Parse native YAML text into a validated robot.

    Raises:
        RobotFileError: malformed YAML or any validation problem.
    """
    data = parse_yaml(text, source=source, error=RobotFileError)
    document = validate(RobotDocument, data, source=source, error=RobotFileError)
    return robot_from_document(document, source=source, default_name=default_name)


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
