"""Reader for the original project's XML robot files (``<ModularRobot>``, thesis 3.3.2).

Values may be padded with whitespace (``test/Test_robot2.xml``). Each connection is
usually written from both modules; the consistent pair is kept once. The
``orientation`` attribute of a connection was "only used for debugging" in the
original and is ignored: relative orientations are computed from the modules'
``<Orientation>``. A module without ``<Orientation>`` lies at (0, 0, 0).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Annotated, Any

from lxml import etree
from pydantic import AfterValidator, Field

from hormodular.inputs import FromText, InputModel, Integer, Number, parse_xml, validate
from hormodular.robots.model import CONNECTOR_NAMES, Robot, RobotFileError, read_robot_text
from hormodular.robots.validate import Connector, RawLink, RawModule, build_robot, quarter_turn

# Global settings of the original file that are kept as metadata.
_METADATA_TAGS = ("simulationFile", "gaitTableFolder", "frequencyTable", "serialPort")


#: A number written as element text or an attribute.
_XmlIndex = Annotated[Integer, Field(ge=0), FromText]
_XmlAngle = Annotated[Number, AfterValidator(quarter_turn), FromText]


class XmlOrientation(InputModel):
    """``<Orientation>``: roll, pitch, yaw in degrees (missing ones are 0)."""

    Roll: _XmlAngle = 0.0
    Pitch: _XmlAngle = 0.0
    Yaw: _XmlAngle = 0.0


class XmlConnection(InputModel):
    """``<front connectedTo="1" connector="back" orientation="0"/>`` (orientation ignored)."""

    connectedTo: _XmlIndex
    connector: Connector
    orientation: str | None = None


class XmlConnections(InputModel):
    """``<Connections>``: at most one connection per connector."""

    front: XmlConnection | None = None
    right: XmlConnection | None = None
    back: XmlConnection | None = None
    left: XmlConnection | None = None


class XmlModule(InputModel):
    """``<Module>``: its joint index, orientation and connections."""

    Joint: _XmlIndex
    Orientation: XmlOrientation = XmlOrientation()
    Connections: XmlConnections = XmlConnections()


class XmlRobot(InputModel):
    """``<ModularRobot name="...">`` with its modules."""

    name: str | None = None
    Module: list[XmlModule] = Field(min_length=1)


def _text(element: etree._Element | None) -> str | None:
    if element is None or element.text is None:
        return None
    return element.text.strip()


def _fields(element: etree._Element, tags: tuple[str, ...]) -> dict[str, str]:
    return {tag: value for tag in tags if (value := _text(element.find(tag))) is not None}


def _connections(element: etree._Element, *, source: str, where: str) -> dict[str, dict[str, str]]:
    connections: dict[str, dict[str, str]] = {}
    for child in element.iterchildren(tag=etree.Element):
        name = str(child.tag).lower()
        if name in connections:
            raise RobotFileError(
                f"connector {name} written twice", source=source, field=f"{where}.Connections"
            )
        connections[name] = {str(key): str(value).strip() for key, value in child.attrib.items()}
    return connections


def _document(root: etree._Element, *, source: str) -> dict[str, Any]:
    """The plain data of ``<ModularRobot>``, shaped as :class:`XmlRobot` (text values)."""
    modules = []
    for position, element in enumerate(root.iterchildren(tag="Module")):
        joint = _text(element.find("Joint"))
        where = f"Module {joint if joint is not None else f'#{position + 1}'}"
        module: dict[str, Any] = {} if joint is None else {"Joint": joint}
        orientation = element.find("Orientation")
        if orientation is not None:
            module["Orientation"] = _fields(orientation, ("Roll", "Pitch", "Yaw"))
        connections = element.find("Connections")
        if connections is not None:
            module["Connections"] = _connections(connections, source=source, where=where)
        modules.append(module)
    return {"name": root.get("name"), "Module": modules}


def parse_robot_xml(text: str, *, source: str, default_name: str) -> Robot:
    """Parse the text of an original XML robot file.

    Raises:
        RobotFileError: malformed XML (with line and column) or an invalid robot.
    """
    root = parse_xml(
        text,
        source=source,
        error=RobotFileError,
        hint="(is every <Module> closed with </Module>?)",
    )
    if root.tag != "ModularRobot":
        raise RobotFileError(
            f"root element is <{root.tag}>, expected <ModularRobot>", source=source, field="root"
        )
    if root.find("Module") is None:
        raise RobotFileError("no <Module> elements", source=source, field="ModularRobot")
    document = validate(
        XmlRobot, _document(root, source=source), source=source, error=RobotFileError
    )
    metadata = {"format": "hormodular XML (original project)"}
    metadata |= {tag: value for tag, value in _fields(root, _METADATA_TAGS).items() if value}
    modules: list[RawModule] = []
    links: list[RawLink] = []
    for module in document.Module:
        where = f"Module {module.Joint}"
        angles = module.Orientation
        modules.append(RawModule(module.Joint, angles.Roll, angles.Pitch, angles.Yaw, where))
        for index, name in enumerate(CONNECTOR_NAMES):
            connection = getattr(module.Connections, name)
            if connection is not None:
                field = f"{where}.Connections.{name}"
                links.append(
                    RawLink(
                        module.Joint, index, connection.connectedTo, connection.connector, field
                    )
                )
    name = (document.name or "").strip() or default_name
    return build_robot(name, modules, links, metadata=metadata, source=source)


def read_robot_xml(path: str | os.PathLike[str]) -> Robot:
    """Read an original XML robot file.

    Raises:
        RobotFileError: unreadable, malformed or invalid file.
    """
    file = Path(path)
    return parse_robot_xml(read_robot_text(file), source=str(file), default_name=file.stem)
