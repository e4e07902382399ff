"""A period-by-period record of a discovery: what each module received, sent and became."""

from __future__ import annotations

from dataclasses import dataclass

from hormodular.controller.hormones import Hormone, HormoneKind
from hormodular.controller.network import DEFAULT_PROTOCOL, HormoneNetwork, ProtocolName
from hormodular.robots import CONNECTOR_NAMES, Robot


@dataclass(frozen=True)
class ModuleEvent:
    """One module in one period (pings left out: every module sends them every period)."""

    index: int
    received: tuple[tuple[int, Hormone], ...]  #: (local connector, hormone), non-ping
    sent: tuple[tuple[int, Hormone], ...]  #: (local connector, hormone), non-ping
    pings_received: int
    state_changed: bool
    role: str
    id: int
    configuration_id: int | None
    role_id: str | None = None  #: general protocol only


@dataclass(frozen=True)
class PeriodTrace:
    """Everything that happened in one communication period."""

    period: int
    events: tuple[ModuleEvent, ...]


def _describe(hormone: Hormone) -> str:
    name = hormone.kind.name.lower()
    if hormone.kind is HormoneKind.HEAD:
        return f"head({hormone.to_text()})"
    if hormone.kind is HormoneKind.TREE and hormone.data:
        return f"tree({hormone.data[0].size()})"
    return name


def trace_discovery(
    robot: Robot, periods: int, *, protocol: ProtocolName = DEFAULT_PROTOCOL
) -> list[PeriodTrace]:
    """Run ``periods`` communication periods and record each module's hormones and state.

    ``protocol``: ``"general"`` (default) or ``"thesis"``.
    """
    network = HormoneNetwork(robot, protocol=protocol)
    result = []
    previous = network.states()
    for period in range(periods):
        received = [[(c.index, h) for c in m.connectors for h in c.inputs] for m in network.modules]
        states = network.process_all()
        sent = [[(c.index, h) for c in m.connectors for h in c.outputs] for m in network.modules]
        events = []
        for index, state in enumerate(states):
            old = previous[index]
            events.append(
                ModuleEvent(
                    index=index,
                    received=tuple(
                        (c, h) for c, h in received[index] if h.kind is not HormoneKind.PING
                    ),
                    sent=tuple(
                        (c, h)
                        for c, h in sent[index]
                        if h.kind is not HormoneKind.PING
                        and network.modules[index].connectors[c].remote is not None
                    ),
                    pings_received=sum(1 for _, h in received[index] if h.kind is HormoneKind.PING),
                    state_changed=(old.id, old.role, old.configuration_id, old.role_id)
                    != (state.id, state.role, state.configuration_id, state.role_id),
                    role=state.role,
                    id=state.id,
                    configuration_id=state.configuration_id,
                    role_id=state.role_id,
                )
            )
        previous = states
        network.send_all()
        result.append(PeriodTrace(period, tuple(events)))
    return result


def format_trace(trace: list[PeriodTrace], *, t_comm: float = 0.1) -> str:
    """Readable text of :func:`trace_discovery`: one block per period, one line per module.

    A module is listed only when what it received or sent differs from the previous
    period, or its state changed (steady repetition is left out).
    """
    lines = []
    seen: dict[int, tuple[object, ...]] = {}
    pings = any(e.pings_received for period in trace for e in period.events)  # thesis only
    for period in trace:
        lines.append(f"period {period.period} (t = {period.period * t_comm:.1f} s)")
        if period.period == 0 and pings:
            lines.append("  every module pings on its four connectors (every period; not listed)")
        for e in period.events:
            signature = (e.pings_received, e.received, e.sent)
            repeated = seen.get(e.index) == signature and not e.state_changed
            seen[e.index] = signature
            if repeated:
                continue
            parts = []
            if e.pings_received:
                parts.append(f"{e.pings_received} ping(s)")
            parts += [f"{_describe(h)} on {CONNECTOR_NAMES[c]}" for c, h in e.received]
            words = f"  module {e.index:>2}: got {', '.join(parts) if parts else 'nothing'}"
            if e.sent:
                words += "; sends " + ", ".join(
                    f"{_describe(h)} on {CONNECTOR_NAMES[c]}" for c, h in e.sent
                )
            if e.state_changed:
                configuration = "-" if e.configuration_id is None else e.configuration_id
                words += f"; now {e.role}, id {e.id}, configuration {configuration}"
                if e.role_id is not None:
                    words += f", role {e.role_id}"
            if parts or e.sent or e.state_changed:
                lines.append(words)
    return "\n".join(lines) + "\n"
