"""Load a robot by bundled name or by path (native YAML or original XML)."""

from __future__ import annotations

import os
from importlib import resources
from pathlib import Path

from hormodular.inputs import check_size, decode_text
from hormodular.robots.model import Robot, RobotFileError
from hormodular.robots.native import parse_robot_yaml, read_robot_yaml
from hormodular.robots.xml_reader import parse_robot_xml, read_robot_xml

#: Bundled robots in the order ``hormodular robots`` lists them.
BUNDLED_ROBOTS: tuple[str, ...] = (
    "MultiDof-7-tripod",
    "MultiDof-9-quad",
    "MultiDof-11-2",
    "Test-2",
    "Kusanagi-2",
    "Kusanagi-3",
    "Kusanagi-8",
)


def bundled_robot_names() -> list[str]:
    """Names of the robots shipped in ``robots/data/``."""
    return list(BUNDLED_ROBOTS)


def bundled_robot_text(name: str) -> str:
    """The native YAML text of a bundled robot.

    Raises:
        RobotFileError: unknown name.
    """
    if name not in BUNDLED_ROBOTS:
        raise RobotFileError(
            f"unknown robot; bundled robots are {', '.join(BUNDLED_ROBOTS)} "
            "(or give a path to a .yaml or .xml file)",
            source=name,
        )
    return resources.files("hormodular.robots").joinpath("data", f"{name}.yaml").read_text("utf-8")


def load_robot(name_or_path: str | os.PathLike[str]) -> Robot:
    """A bundled robot by name, or a robot file: native ``.yaml``/``.yml`` or original ``.xml``.

    Raises:
        RobotFileError: unknown name, unreadable file, unknown extension or invalid robot.
    """
    text = os.fspath(name_or_path)
    if text in BUNDLED_ROBOTS:
        return parse_robot_yaml(
            bundled_robot_text(text), source=f"bundled:{text}", default_name=text
        )
    path = Path(text)
    suffix = path.suffix.lower()
    if suffix in {".yaml", ".yml", ".xml"} and not path.is_file():
        raise RobotFileError("no such file", source=text)
    if suffix in {".yaml", ".yml"}:
        return read_robot_yaml(path)
    if suffix == ".xml":
        return read_robot_xml(path)
    if path.is_file():
        raise RobotFileError(
            f"unknown robot file type {suffix or '(none)'}; use .yaml, .yml or .xml", source=text
        )
    raise RobotFileError(
        f"unknown robot; bundled robots are {', '.join(BUNDLED_ROBOTS)} "
        "(or give a path to a .yaml or .xml file)",
        source=text,
    )


def robot_from_bytes(
    data: bytes, *, source: str, default_name: str, suffix: str | None = None
) -> Robot:
    """A robot from the bytes of a file (an upload), read as :func:`load_robot` reads a file.

    Args:
        suffix: the file name's suffix: ``.xml`` is XML, ``.yaml``/``.yml`` native YAML;
            without one of those, text starting with ``<`` is XML.

    Raises:
        RobotFileError: too large, not UTF-8, malformed or an invalid robot.
    """
    check_size(data, source=source, error=RobotFileError)
    text = decode_text(data, source=source, error=RobotFileError)
    kind = (suffix or "").lower()
    xml = kind == ".xml" or (kind not in {".yaml", ".yml"} and text.lstrip().startswith("<"))
    parse = parse_robot_xml if xml else parse_robot_yaml
    return parse(text, source=source, default_name=default_name)
