"""Robot descriptions: the native YAML format, the original XML reader and bundled robots.

``load_robot("MultiDof-7-tripod")`` (bundled name) or ``load_robot("my.yaml")`` /
``load_robot("original.xml")`` returns a validated, tree-shaped :class:`Robot`.
"""

from hormodular.robots.library import (
    bundled_robot_names,
    bundled_robot_text,
    load_robot,
    robot_from_bytes,
)
from hormodular.robots.model import (
    CONNECTOR_NAMES,
    Link,
    ModuleSpec,
    Robot,
    RobotFileError,
    connector_index,
)
from hormodular.robots.native import parse_robot_yaml, read_robot_yaml, robot_to_yaml
from hormodular.robots.xml_reader import parse_robot_xml, read_robot_xml

__all__ = [
    "CONNECTOR_NAMES",
    "Link",
    "ModuleSpec",
    "Robot",
    "RobotFileError",
    "bundled_robot_names",
    "bundled_robot_text",
    "connector_index",
    "load_robot",
    "parse_robot_xml",
    "parse_robot_yaml",
    "read_robot_xml",
    "read_robot_yaml",
    "robot_from_bytes",
    "robot_to_yaml",
]
