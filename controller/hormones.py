"""Hormones and the connectors that carry them (thesis 3.3.9, 3.3.10, 6.3.1).

A hormone crosses one link per communication period: a module puts it in a
connector's output buffer, the transport moves it to the remote connector's input
buffer, and the receiving module reads it at its next period.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from typing import Any

from hormodular.controller.orientation import Orientation


class HormoneKind(enum.IntEnum):
    """Hormone types, numbered as in the thesis."""

    PING = 0  #: local topology: the sender's orientation, one hop
    LEG = 1  #: from the leg modules towards the head
    HEAD = 2  #: from the head to every module: configuration ID and limb index
    TREE = 3  #: general protocol: the sender's branch of the tree (see general_module)


@dataclass(frozen=True)
class Hormone:
    """One hormone.

    Attributes:
        kind: ping, leg or head.
        source_connector: the sender's connector (0 front, 1 right, 2 back, 3 left).
        orientation: ping only: the sender's IMU orientation.
        configuration_id: head only: the configuration the head found (None: unknown).
        limb: head only: the limb index used to tell the legs apart.
        data: extra payload of other protocols (the general protocol's messages).
    """

    kind: HormoneKind
    source_connector: int
    orientation: Orientation | None = None
    configuration_id: int | None = None
    limb: int | None = None
    data: tuple[Any, ...] = ()

    def to_text(self) -> str:
        """The thesis' data-field string (``"90 180 270"`` for a ping, ``"1 2"`` for a head)."""
        if self.kind is HormoneKind.PING and self.orientation is not None:
            return self.orientation.to_text()
        if self.kind is HormoneKind.HEAD:
            parts = [self.configuration_id, self.limb]
            return " ".join("-" if p is None else str(p) for p in parts)
        return ""


@dataclass(eq=False)
class Connector:
    """One of a module's four connectors: input and output buffers and the remote end.

    The buffers are plain lists owned by the connector; the module reads ``inputs`` and
    fills ``outputs``; a transport calls :meth:`send`.
    """

    index: int
    inputs: list[Hormone] = field(default_factory=list)
    outputs: list[Hormone] = field(default_factory=list)
    remote: Connector | None = None

    def connect(self, other: Connector) -> None:
        """Mate this connector with ``other`` (both directions)."""
        self.remote = other
        other.remote = self

    def disconnect(self) -> None:
        """Unmate this connector and its partner."""
        if self.remote is not None:
            self.remote.remote = None
        self.remote = None

    def send(self) -> list[Hormone]:
        """Move the output buffer to the remote input buffer; return what was delivered.

        With no module attached the hormones are lost (an inactive connector).
        """
        sent, self.outputs = self.outputs, []
        if self.remote is None:
            return []
        self.remote.inputs.extend(sent)
        return sent
