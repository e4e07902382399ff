"""Concurrent modules: every controller is its own asyncio task with its own clock.

The lock-step network of the thesis hides the problems of a real distributed robot. Here
each module runs as an asyncio task that wakes once per *local* communication period
(its clock runs fast or slow by a fixed drift and each wake-up jitters), processes
whatever hormones have arrived, and sends its outputs over links that delay, drop or
duplicate each hormone. Time is virtual (an event heap drives the tasks), so a run is
deterministic for a given seed and takes milliseconds, not seconds.

Hormone lifetimes (thesis 6.2) make it converge anyway: information a module received
stays valid for ``lifetime_periods`` of its periods, so one lost hormone does not remove a
neighbour, and information that is no longer refreshed (a detached module) dies out.
"""

from __future__ import annotations

import asyncio
import functools
import heapq
import itertools
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hormodular.controller.errors import ControllerError
from hormodular.controller.hormones import Connector, Hormone
from hormodular.controller.network import DEFAULT_PROTOCOL, HormoneNetwork, ProtocolName
from hormodular.robots import Link, Robot

#: What selects a module's gait: (configuration ID, final ID) or (signature, role ID).
GaitKey = tuple[object, object]


@dataclass(frozen=True)
class LinkConditions:
    """How a link treats each hormone (probabilities in [0, 1], times in s)."""

    loss: float = 0.0
    duplication: float = 0.0
    delay_s: float = 0.005
    delay_jitter_s: float = 0.0


@dataclass(frozen=True)
class ClockConditions:
    """Each module's clock: rate error drawn from U(-drift, drift); wake-up jitter U(-j, j) s."""

    drift: float = 0.0
    jitter_s: float = 0.0


@dataclass(frozen=True)
class ReconfigurationEvent:
    """At ``time_s`` attach ``link`` (``attach=True``) or detach its local connector."""

    time_s: float
    link: Link
    attach: bool


@dataclass(frozen=True)
class ConcurrentSettings:
    """One concurrent run."""

    t_comm: float = 0.1
    duration_s: float = 3.0
    lifetime_periods: int = 8
    settle_periods: int = 2  #: thesis protocol only (see Module)
    link: LinkConditions = LinkConditions()
    clock: ClockConditions = ClockConditions()
    seed: int = 0


@dataclass
class ConcurrentResult:
    """What happened, measured against the lock-step reference discovery.

    Attributes:
        converged_s: first time every module held its reference gait key at once (None:
            never); ``converged_periods`` is the same in units of T_comm.
        stable: every module held its reference key from ``converged_s`` to the end.
        wrong_gait_s: module-seconds with a gait key other than the reference, whole run.
        wrong_gait_after_s: the part of ``wrong_gait_s`` after ``converged_s`` (glitches).
        final_keys: module index -> gait key at the end.
        sent, lost, duplicated: hormone counts on the links.
    """

    converged_s: float | None
    converged_periods: float | None
    stable: bool
    wrong_gait_s: float
    wrong_gait_after_s: float
    final_keys: dict[int, GaitKey]
    reference_keys: dict[int, GaitKey]
    sent: int = 0
    lost: int = 0
    duplicated: int = 0
    history: list[tuple[float, int, GaitKey]] = field(default_factory=list)


def gait_key(protocol: ProtocolName, state: Any) -> GaitKey:
    """What selects a module's gait: (configuration, final ID) or (signature, role ID)."""
    if protocol == "general":
        return (state.signature, state.role_id)
    return (state.configuration_id, state.id)


class _VirtualClock:
    """An event heap of futures (task wake-ups) and callbacks (hormone deliveries)."""

    def __init__(self) -> None:
        self.now = 0.0
        self._heap: list[tuple[float, int, Any]] = []
        self._order = itertools.count()

    def wake_at(self, time_s: float) -> asyncio.Future[None]:
        """A future the clock resolves when virtual time reaches ``time_s``."""
        future: asyncio.Future[None] = asyncio.get_running_loop().create_future()
        heapq.heappush(self._heap, (time_s, next(self._order), future))
        return future

    def call_at(self, time_s: float, callback: Callable[[], None]) -> None:
        """Call ``callback`` when virtual time reaches ``time_s``."""
        heapq.heappush(self._heap, (time_s, next(self._order), callback))

    async def run_until(self, end_s: float) -> None:
        """Process events in time order (ties in scheduling order) up to ``end_s``."""
        while self._heap and self._heap[0][0] <= end_s:
            self.now, _, item = heapq.heappop(self._heap)
            if isinstance(item, asyncio.Future):
                item.set_result(None)
                # Let the woken task run up to its next wait (FIFO ready queue).
                await asyncio.sleep(0)
                await asyncio.sleep(0)
            else:
                item()
        self.now = end_s


def run_concurrent(
    robot: Robot,
    *,
    protocol: ProtocolName = DEFAULT_PROTOCOL,
    settings: ConcurrentSettings = ConcurrentSettings(),
    events: Sequence[ReconfigurationEvent] = (),
    reference_robot: Robot | None = None,
) -> ConcurrentResult:
    """Run every module of ``robot`` as its own task; measure convergence.

    Args:
        robot: the robot at t = 0.
        protocol: ``"general"`` (default) or ``"thesis"``.
        settings: clocks, links, lifetimes, duration and seed.
        events: links attached or detached while running.
        reference_robot: the robot the final keys should match (default ``robot``; give
            the reconfigured robot when ``events`` change it).

    Raises:
        ControllerError: bad settings.
    """
    if not (0 <= settings.link.loss <= 1 and 0 <= settings.link.duplication <= 1):
        raise ControllerError("loss and duplication are probabilities in [0, 1]", field="link")
    if settings.t_comm <= 0 or settings.duration_s <= 0:
        raise ControllerError("t_comm and duration_s must be positive", field="settings")
    reference_keys = lock_step_keys(reference_robot or robot, protocol=protocol)
    return asyncio.run(_run(robot, protocol, settings, events, reference_keys))


def lock_step_keys(robot: Robot, *, protocol: ProtocolName) -> dict[int, GaitKey]:
    """Module index -> gait key after the lock-step network has settled (the reference).

    ``robot`` may be disconnected (a detached limb runs as its own little robot).
    """
    network = HormoneNetwork(robot, protocol=protocol)
    for _ in range(4 * robot.module_count + 8):
        network.exchange()
    return {i: gait_key(protocol, state) for i, state in enumerate(network.states())}


async def _run(
    robot: Robot,
    protocol: ProtocolName,
    settings: ConcurrentSettings,
    events: Sequence[ReconfigurationEvent],
    reference_keys: dict[int, GaitKey],
) -> ConcurrentResult:
    options = {"settle_periods": settings.settle_periods} if protocol == "thesis" else {}
    network = HormoneNetwork(
        robot,
        protocol=protocol,
        lifetime_periods=settings.lifetime_periods,
        module_options=options,
    )
    clock = _VirtualClock()
    seeds = np.random.SeedSequence(settings.seed).spawn(robot.module_count + 1)
    link_rng = np.random.default_rng(seeds[-1])
    counts = {"sent": 0, "lost": 0, "duplicated": 0}
    history: list[tuple[float, int, GaitKey]] = []
    keys = {i: gait_key(protocol, m.state) for i, m in enumerate(network.modules)}
    for index, key in keys.items():
        history.append((0.0, index, key))

    def deliver(target: Connector, hormone: Hormone) -> Callable[[], None]:
        """The delivery of one hormone copy to ``target``'s input buffer."""

        def put() -> None:
            # A hormone in flight when its link is cut is lost.
            if target.remote is not None:
                target.inputs.append(hormone)

        return put

    def transmit(connector: Connector) -> None:
        """Send a connector's output buffer over its link (loss, duplication, delay)."""
        outgoing, connector.outputs = connector.outputs, []
        remote = connector.remote
        if remote is None:
            return
        for hormone in outgoing:
            counts["sent"] += 1
            if link_rng.random() < settings.link.loss:
                counts["lost"] += 1
                continue
            copies = 1
            if link_rng.random() < settings.link.duplication:
                copies = 2
                counts["duplicated"] += 1
            for _ in range(copies):
                delay = settings.link.delay_s + link_rng.uniform(0, settings.link.delay_jitter_s)
                clock.call_at(clock.now + delay, deliver(remote, hormone))

    async def module_task(index: int) -> None:
        """One module's controller: wake once per local period, process, send."""
        rng = np.random.default_rng(seeds[index])
        rate = 1.0 + rng.uniform(-settings.clock.drift, settings.clock.drift)
        wake = rng.uniform(0, settings.t_comm)
        module = network.modules[index]
        while True:
            await clock.wake_at(wake)
            if clock.now > settings.duration_s:
                return
            state = module.process_hormones()
            key = gait_key(protocol, state)
            if key != keys[index]:
                keys[index] = key
                history.append((clock.now, index, key))
            for connector in module.connectors:
                transmit(connector)
            period = settings.t_comm * rate
            jitter = rng.uniform(-settings.clock.jitter_s, settings.clock.jitter_s)
            wake = clock.now + max(period + jitter, 0.05 * settings.t_comm)

    for event in events:
        if event.attach:
            clock.call_at(event.time_s, functools.partial(network.attach, event.link))
        else:
            clock.call_at(
                event.time_s,
                functools.partial(network.detach, event.link.module, event.link.connector),
            )
    tasks = [asyncio.create_task(module_task(i)) for i in range(robot.module_count)]
    await asyncio.sleep(0)  # every task reaches its first wait
    await clock.run_until(settings.duration_s + settings.t_comm * 2)
    for task in tasks:
        task.cancel()
    await asyncio.gather(*tasks, return_exceptions=True)
    return _measure(history, keys, reference_keys, settings, counts)


def _measure(
    history: list[tuple[float, int, GaitKey]],
    final: dict[int, GaitKey],
    reference: dict[int, GaitKey],
    settings: ConcurrentSettings,
    counts: dict[str, int],
) -> ConcurrentResult:
    end = settings.duration_s
    history = sorted(history, key=lambda h: h[0])
    current: dict[int, GaitKey] = {}
    wrong_since: dict[int, float] = {}
    wrong_intervals: list[tuple[float, float]] = []
    converged: float | None = None
    for time_s, index, key in history:
        current[index] = key
        if key != reference[index]:
            wrong_since.setdefault(index, time_s)
        elif index in wrong_since:
            wrong_intervals.append((wrong_since.pop(index), time_s))
        if converged is None and len(current) == len(reference) and not wrong_since:
            converged = time_s
    wrong_intervals += [(start, end) for start in wrong_since.values()]
    wrong = sum(max(0.0, min(b, end) - a) for a, b in wrong_intervals)
    after = 0.0
    if converged is not None:
        after = sum(max(0.0, min(b, end) - max(a, converged)) for a, b in wrong_intervals)
    stable = converged is not None and after == 0.0 and final == reference
    return ConcurrentResult(
        converged_s=converged,
        converged_periods=None if converged is None else converged / settings.t_comm,
        stable=stable,
        wrong_gait_s=wrong,
        wrong_gait_after_s=after,
        final_keys=dict(final),
        reference_keys=dict(reference),
        sent=counts["sent"],
        lost=counts["lost"],
        duplicated=counts["duplicated"],
        history=history,
    )
