"""The robot description: modules, their "IMU" orientations and the links between them.

Conventions (reference digest, thesis 3.3.12 and 5.1.4):

* connectors are numbered front 0, right 1, back 2, left 3;
* a module's orientation is three angles named roll, pitch and yaw, but roll turns about
  the world Z axis, pitch about world Y and yaw about world X, all about fixed axes:
  ``R = Rx(yaw) @ Ry(pitch) @ Rz(roll)``; angles are stored normalised to [0, 360);
* a link is written once; the reverse link is implied.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

import numpy as np

from hormodular.errors import HormodularError
from hormodular.inputs import read_text

#: Connector names in index order.
CONNECTOR_NAMES: tuple[str, str, str, str] = ("front", "right", "back", "left")

# Exact cosine/sine of the four multiples of 90 degrees: a robot file only holds those,
# and exact integers keep rotation matrices free of 1e-16 noise.
_COS_SIN_OF_QUARTER_TURNS = {0: (1, 0), 90: (0, 1), 180: (-1, 0), 270: (0, -1)}


class RobotFileError(HormodularError):
    """A robot description (file or bundled name) that cannot be used."""


def read_robot_text(file: Path) -> str:
    """The UTF-8 text of a robot file (size-limited; a BOM accepted).

    Raises:
        RobotFileError: the file cannot be read (named, with the OS reason), is too
            large, or holds a byte that is not UTF-8 (named by line and column).
    """
    return read_text(file, error=RobotFileError, what="robot file")


def connector_index(value: object, *, source: str | None, field_name: str) -> int:
    """Connector name (``front``... case-insensitive) or integer 0..3 -> index.

    Raises:
        RobotFileError: for anything else, naming ``source`` and ``field_name``.
    """
    if isinstance(value, bool):
        raise RobotFileError(
            f"unknown connector {value!r}; use one of {', '.join(CONNECTOR_NAMES)} or 0..3",
            source=source,
            field=field_name,
        )
    if isinstance(value, int) and 0 <= value <= 3:
        return value
    if isinstance(value, str):
        name = value.strip().lower()
        if name in CONNECTOR_NAMES:
            return CONNECTOR_NAMES.index(name)
        if name in {"0", "1", "2", "3"}:
            return int(name)
    raise RobotFileError(
        f"unknown connector {value!r}; use one of {', '.join(CONNECTOR_NAMES)} or 0..3",
        source=source,
        field=field_name,
    )


def _quarter_turn_matrix(axis: str, degrees: float) -> np.ndarray:
    cos, sin = _COS_SIN_OF_QUARTER_TURNS[int(degrees) % 360]
    if axis == "x":
        rows = [[1, 0, 0], [0, cos, -sin], [0, sin, cos]]
    elif axis == "y":
        rows = [[cos, 0, sin], [0, 1, 0], [-sin, 0, cos]]
    else:
        rows = [[cos, -sin, 0], [sin, cos, 0], [0, 0, 1]]
    return np.array(rows, dtype=float)


@dataclass(frozen=True)
class ModuleSpec:
    """One module of a robot: its index (= joint index) and its orientation.

    Attributes:
        index: module and joint index, 0..n-1.
        roll_deg: rotation about world Z, degrees, in [0, 360), a multiple of 90.
        pitch_deg: rotation about world Y, same rules.
        yaw_deg: rotation about world X, same rules.
    """

    index: int
    roll_deg: float = 0.0
    pitch_deg: float = 0.0
    yaw_deg: float = 0.0

    @property
    def rotation(self) -> np.ndarray:
        """(3, 3) float rotation ``Rx(yaw) @ Ry(pitch) @ Rz(roll)`` (module frame -> world)."""
        rotation: np.ndarray = (
            _quarter_turn_matrix("x", self.yaw_deg)
            @ _quarter_turn_matrix("y", self.pitch_deg)
            @ _quarter_turn_matrix("z", self.roll_deg)
        )
        return rotation

    @property
    def orientation_deg(self) -> tuple[float, float, float]:
        """``(roll, pitch, yaw)`` in degrees, the thesis' IMU reading."""
        return (self.roll_deg, self.pitch_deg, self.yaw_deg)


@dataclass(frozen=True)
class Link:
    """A mated connector pair, written once (the reverse link is implied).

    Attributes:
        module: local module index.
        connector: local connector, 0 front, 1 right, 2 back, 3 left.
        remote_module: the other module's index.
        remote_connector: the other module's connector.
    """

    module: int
    connector: int
    remote_module: int
    remote_connector: int

    def reversed(self) -> Link:
        """The same link seen from the remote module."""
        return Link(self.remote_module, self.remote_connector, self.module, self.connector)


@dataclass(frozen=True)
class Robot:
    """A validated tree of modules (build it with :func:`hormodular.robots.load_robot`).

    Attributes:
        name: robot name.
        modules: modules sorted by index, indices 0..n-1.
        links: each mated connector pair once.
        metadata: free-form string pairs (description, origin...).
        source: the file it came from, or ``"bundled:<name>"``.
    """

    name: str
    modules: tuple[ModuleSpec, ...]
    links: tuple[Link, ...]
    metadata: Mapping[str, str] = field(default_factory=lambda: MappingProxyType({}))
    source: str | None = None

    def neighbours(self, index: int) -> dict[int, tuple[int, int]]:
        """Local connector -> ``(remote module, remote connector)`` of module ``index``.

        Both directions of every link are considered.
        """
        result: dict[int, tuple[int, int]] = {}
        for link in self.links:
            if link.module == index:
                result[link.connector] = (link.remote_module, link.remote_connector)
            if link.remote_module == index:
                result[link.remote_connector] = (link.module, link.connector)
        return dict(sorted(result.items()))

    @property
    def joint_count(self) -> int:
        """Number of joints: one per module, joint i is module i."""
        return len(self.modules)

    @property
    def module_count(self) -> int:
        """Number of modules."""
        return len(self.modules)
