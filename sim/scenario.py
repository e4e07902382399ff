"""Reconfiguration scenarios: which links of a robot open and close, and when.

A scenario file (YAML, ``sim/data/scenarios/<name>.yaml`` for the bundled ones)::

    name: tripod-quad-tripod
    description: free text
    robot: MultiDof-9-quad        # bundled name or robot file: every module that ever takes part
    time_s: 30                    # simulated seconds
    detached_at_start:            # links of the robot file that are open at t = 0
      - {module: 0, connector: front}
    events:                       # in time order
      - {time_s: 10, attach: {module: 0, connector: front}}
      - {time_s: 20, detach: {module: 0, connector: front}}

A link is named by one of its ends (``module`` and ``connector``: a name ``front``,
``right``, ``back``, ``left`` or 0..3); it must be a link of the robot file, whose
geometry says where the modules meet. Optional keys: ``protocol`` (``general``, the
default, or ``thesis``), ``lifetime_periods`` (default 1) and ``imu_noise_deg`` (when
given, the modules read their orientations from the simulated IMU).
"""

from __future__ import annotations

import functools
import math
import os
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING

import yaml

from hormodular.robots import Link, Robot, RobotFileError, load_robot
from hormodular.robots.model import connector_index
from hormodular.sim.errors import SimError

if TYPE_CHECKING:
    from hormodular.controller.network import ProtocolName

ACTIONS = ("attach", "detach")
_TOP_KEYS = {
    "name",
    "description",
    "robot",
    "time_s",
    "detached_at_start",
    "events",
    "protocol",
    "lifetime_periods",
    "imu_noise_deg",
}


class ScenarioError(SimError):
    """A reconfiguration scenario that cannot be run (names the file and the field)."""


@dataclass(frozen=True)
class LinkEvent:
    """At ``time_s`` the ``link`` of the scenario's robot is mated (attach) or opened (detach)."""

    time_s: float
    action: str
    link: Link

    def describe(self) -> str:
        """E.g. ``attach m0.front-m7.back``."""
        return f"{self.action} {link_text(self.link)}"


@dataclass(frozen=True)
class Scenario:
    """A parsed scenario (see the module docstring for the file format).

    Attributes:
        name, description: from the file.
        robot: the full robot: every module and every link that is ever mated.
        time_s: simulated seconds.
        detached_at_start: links of ``robot`` open at t = 0.
        events: link events sorted by time.
        protocol: ``"general"`` or ``"thesis"``.
        lifetime_periods: hormone lifetime of the modules (periods).
        imu_noise_deg: None = orientations from the robot file, else the IMU noise.
        source: file path or ``bundled:<name>``.
    """

    name: str
    description: str
    robot: Robot
    time_s: float
    detached_at_start: tuple[Link, ...]
    events: tuple[LinkEvent, ...]
    protocol: ProtocolName = "general"
    lifetime_periods: int = 1
    imu_noise_deg: float | None = None
    source: str | None = None


def link_text(link: Link) -> str:
    """``m0.front-m7.back`` for a link."""
    names = ("front", "right", "back", "left")
    return (
        f"m{link.module}.{names[link.connector]}-m{link.remote_module}."
        f"{names[link.remote_connector]}"
    )


@functools.cache
def _bundled() -> dict[str, str]:
    folder = resources.files("hormodular.sim").joinpath("data", "scenarios")
    return {
        entry.name.removesuffix(".yaml"): entry.read_text("utf-8")
        for entry in folder.iterdir()
        if entry.name.endswith(".yaml")
    }


def bundled_scenario_names() -> list[str]:
    """Names of the shipped scenarios."""
    return sorted(_bundled())


def load_scenario(name_or_path: str | os.PathLike[str]) -> Scenario:
    """A bundled scenario by name, or a scenario file.

    Raises:
        ScenarioError: unknown name, unreadable or invalid file.
    """
    text_name = str(name_or_path)
    if text_name in _bundled():
        return parse_scenario(_bundled()[text_name], source=f"bundled:{text_name}")
    path = Path(name_or_path)
    if not path.exists():
        raise ScenarioError(
            "no such scenario file or bundled scenario "
            f"(bundled: {', '.join(bundled_scenario_names())})",
            source=text_name,
        )
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise ScenarioError(f"cannot read: {error.strerror}", source=text_name) from None
    return parse_scenario(text, source=text_name)


def parse_scenario(text: str, *, source: str = "<text>") -> Scenario:
    """Parse and check a scenario document.

    Raises:
        ScenarioError: bad YAML, unknown keys, a link the robot does not have, events out
            of time order, attaching a mated link or detaching an open one.
    """
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as error:
        raise ScenarioError(f"not valid YAML: {error}", source=source) from None
    if not isinstance(data, dict):
        raise ScenarioError("expected a mapping at the top level", source=source)
    unknown = sorted(set(data) - _TOP_KEYS)
    if unknown:
        raise ScenarioError(f"unknown keys {unknown}", source=source, field=unknown[0])
    for required in ("robot", "time_s"):
        if required not in data:
            raise ScenarioError(f"missing '{required}'", source=source, field=required)
    try:
        robot = load_robot(str(data["robot"]))
    except RobotFileError as error:
        raise ScenarioError(f"robot: {error.problem}", source=source, field="robot") from None
    time_s = _positive(data["time_s"], source, "time_s")
    protocol = data.get("protocol", "general")
    if protocol != "general" and protocol != "thesis":
        raise ScenarioError(
            f"protocol must be general or thesis, got {protocol!r}", source=source, field="protocol"
        )
    lifetime = data.get("lifetime_periods", 1)
    if not isinstance(lifetime, int) or isinstance(lifetime, bool) or lifetime < 1:
        raise ScenarioError(
            f"lifetime_periods must be an integer >= 1, got {lifetime!r}",
            source=source,
            field="lifetime_periods",
        )
    noise = data.get("imu_noise_deg")
    if noise is not None:
        noise = _positive(noise, source, "imu_noise_deg", allow_zero=True)
    detached = tuple(
        _link(robot, entry, source, f"detached_at_start[{k}]")
        for k, entry in enumerate(_list(data.get("detached_at_start", []), source, "detached"))
    )
    events = tuple(
        _event(robot, entry, source, f"events[{k}]", time_s)
        for k, entry in enumerate(_list(data.get("events", []), source, "events"))
    )
    _check_sequence(detached, events, source)
    return Scenario(
        name=str(data.get("name", Path(source).stem)),
        description=" ".join(str(data.get("description", "")).split()),
        robot=robot,
        time_s=time_s,
        detached_at_start=detached,
        events=events,
        protocol=protocol,
        lifetime_periods=lifetime,
        imu_noise_deg=noise,
        source=source,
    )


def _positive(value: object, source: str, field: str, *, allow_zero: bool = False) -> float:
    if (
        not isinstance(value, int | float)
        or isinstance(value, bool)
        or not math.isfinite(value)
        or value < 0
        or (value == 0 and not allow_zero)
    ):
        bound = ">= 0" if allow_zero else "> 0"
        raise ScenarioError(f"must be a number {bound}, got {value!r}", source=source, field=field)
    return float(value)


def _list(value: object, source: str, field: str) -> list[object]:
    if value is None:
        return []
    if not isinstance(value, list):
        raise ScenarioError("expected a list", source=source, field=field)
    return value


def _link(robot: Robot, entry: object, source: str, field: str) -> Link:
    """The robot-file link that has the end ``{module, connector}``."""
    if not isinstance(entry, dict) or set(entry) != {"module", "connector"}:
        raise ScenarioError("expected {module: INDEX, connector: NAME}", source=source, field=field)
    module = entry["module"]
    if not isinstance(module, int) or isinstance(module, bool):
        raise ScenarioError(f"module must be an index, got {module!r}", source=source, field=field)
    try:
        connector = connector_index(entry["connector"], source=source, field_name=field)
    except RobotFileError as error:
        raise ScenarioError(error.problem, source=source, field=field) from None
    for link in robot.links:
        if (link.module, link.connector) == (module, connector):
            return link
        if (link.remote_module, link.remote_connector) == (module, connector):
            return link
    raise ScenarioError(
        f"robot {robot.name} has no link on module {module} connector {connector}",
        source=source,
        field=field,
    )


def _event(robot: Robot, entry: object, source: str, field: str, end_s: float) -> LinkEvent:
    if not isinstance(entry, dict) or "time_s" not in entry or len(entry) != 2:
        raise ScenarioError(
            "expected {time_s: T, attach|detach: {module, connector}}", source=source, field=field
        )
    time_s = _positive(entry["time_s"], source, f"{field}.time_s")
    if time_s >= end_s:
        raise ScenarioError(
            f"event at {time_s} s is not before the end ({end_s} s)", source=source, field=field
        )
    action = next(key for key in entry if key != "time_s")
    if action not in ACTIONS:
        raise ScenarioError(
            f"unknown action {action!r}; use attach or detach", source=source, field=field
        )
    return LinkEvent(time_s, str(action), _link(robot, entry[action], source, f"{field}.{action}"))


def _check_sequence(detached: tuple[Link, ...], events: tuple[LinkEvent, ...], source: str):
    open_links = set(detached)
    last = 0.0
    for k, event in enumerate(events):
        field = f"events[{k}]"
        if event.time_s < last:
            raise ScenarioError("events must be in time order", source=source, field=field)
        last = event.time_s
        if event.action == "attach" and event.link not in open_links:
            raise ScenarioError(
                f"{link_text(event.link)} is already mated", source=source, field=field
            )
        if event.action == "detach" and event.link in open_links:
            raise ScenarioError(
                f"{link_text(event.link)} is already open", source=source, field=field
            )
        (open_links.discard if event.action == "attach" else open_links.add)(event.link)
