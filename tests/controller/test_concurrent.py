"""Concurrent modules: own clocks, lossy links, lifetimes, live attach/detach."""

from __future__ import annotations

import pytest

from hormodular.controller import ControllerError, HormoneNetwork, ProtocolName
from hormodular.controller.concurrent import (
    ClockConditions,
    ConcurrentSettings,
    LinkConditions,
    ReconfigurationEvent,
    lock_step_keys,
    run_concurrent,
)
from hormodular.robots import Link, Robot, load_robot

CLOCKS = ClockConditions(drift=0.05, jitter_s=0.01)


def _tripod_plus_limb() -> tuple[Robot, Robot, Link]:
    """The quad, and the quad with its front limb (modules 7, 8) not yet attached."""
    quad = load_robot("MultiDof-9-quad")
    (front,) = [link for link in quad.links if link.module == 0 and link.connector == 0]
    apart = Robot("tripod+limb", quad.modules, tuple(lk for lk in quad.links if lk != front))
    return quad, apart, front


@pytest.mark.parametrize("protocol", ["thesis", "general"])
@pytest.mark.parametrize("name", ["MultiDof-7-tripod", "MultiDof-11-2"])
def test_converges_with_drift_and_jitter(protocol: ProtocolName, name: str) -> None:
    settings = ConcurrentSettings(duration_s=4.0, clock=CLOCKS, seed=4)
    result = run_concurrent(load_robot(name), protocol=protocol, settings=settings)
    assert result.stable
    assert result.final_keys == result.reference_keys
    assert result.wrong_gait_after_s == 0.0
    assert result.lost == 0 and result.sent > 0


def test_general_protocol_meets_its_bound_without_loss() -> None:
    # MultiDof-11-2 has diameter 6; modules start within one period of each other and
    # each hop waits at most one (drifting) period, so 6 + 2 periods plus one of phase.
    settings = ConcurrentSettings(duration_s=3.0, clock=CLOCKS, seed=9)
    result = run_concurrent(load_robot("MultiDof-11-2"), protocol="general", settings=settings)
    assert result.converged_periods is not None and result.converged_periods <= 6 + 2 + 1


def test_deterministic_for_a_seed() -> None:
    settings = ConcurrentSettings(
        duration_s=2.0, clock=CLOCKS, link=LinkConditions(loss=0.2, duplication=0.1), seed=7
    )
    robot = load_robot("MultiDof-9-quad")
    first = run_concurrent(robot, protocol="general", settings=settings)
    again = run_concurrent(robot, protocol="general", settings=settings)
    other = run_concurrent(
        robot, protocol="general", settings=ConcurrentSettings(**{**settings.__dict__, "seed": 8})
    )
    assert first.history == again.history and first.lost == again.lost
    assert first.history != other.history


def test_duplicated_hormones_do_no_harm() -> None:
    settings = ConcurrentSettings(
        duration_s=3.0, clock=CLOCKS, link=LinkConditions(duplication=0.5), seed=1
    )
    for protocol in ("thesis", "general"):
        result = run_concurrent(load_robot("MultiDof-9-quad"), protocol=protocol, settings=settings)
        assert result.duplicated > 0
        assert result.stable


def test_lifetimes_ride_out_loss() -> None:
    robot = load_robot("MultiDof-7-tripod")
    lossy = LinkConditions(loss=0.1)
    short = run_concurrent(
        robot,
        protocol="general",
        settings=ConcurrentSettings(duration_s=6.0, lifetime_periods=1, link=lossy, seed=2),
    )
    long = run_concurrent(
        robot,
        protocol="general",
        settings=ConcurrentSettings(duration_s=6.0, lifetime_periods=6, link=lossy, seed=2),
    )
    assert long.stable
    assert long.wrong_gait_s < short.wrong_gait_s


@pytest.mark.parametrize("protocol", ["thesis", "general"])
def test_detached_limb_is_forgotten(protocol: ProtocolName) -> None:
    quad, apart, front = _tripod_plus_limb()
    result = run_concurrent(
        quad,
        protocol=protocol,
        settings=ConcurrentSettings(duration_s=4.0, lifetime_periods=4, clock=CLOCKS, seed=3),
        events=[ReconfigurationEvent(2.0, front, attach=False)],
        reference_robot=apart,
    )
    assert result.final_keys == lock_step_keys(apart, protocol=protocol)
    last_change = max(t for t, _, _ in result.history)
    # Lifetime 4 periods for the stale branch to die, then the new tree's discovery.
    assert 2.0 < last_change < 2.0 + 0.1 * (4 + 4 + 2 + 2)


def test_general_protocol_adopts_an_attached_limb() -> None:
    quad, apart, front = _tripod_plus_limb()
    result = run_concurrent(
        apart,
        protocol="general",
        settings=ConcurrentSettings(duration_s=4.0, clock=CLOCKS, seed=3),
        events=[ReconfigurationEvent(2.0, front, attach=True)],
        reference_robot=quad,
    )
    assert result.stable and result.converged_s is not None
    assert result.converged_s - 2.0 <= 0.1 * (4 + 2 + 1)  # quad diameter 4


def test_thesis_protocol_cannot_adopt_an_attached_limb() -> None:
    # Known limit, measured: the new limb's shoulder and the old head each relay a leg
    # hormone to the other, both become heads, and the false head sustains itself.
    quad, apart, front = _tripod_plus_limb()
    network = HormoneNetwork(apart, protocol="thesis")
    for _ in range(10):
        network.exchange()
    network.attach(front)
    reference = lock_step_keys(quad, protocol="thesis")
    matches = []
    for _ in range(30):
        states = network.exchange()
        matches.append({i: (s.configuration_id, s.id) for i, s in enumerate(states)} == reference)
    assert not any(matches[10:])


def test_bad_settings() -> None:
    with pytest.raises(ControllerError):
        run_concurrent(
            load_robot("Test-2"), settings=ConcurrentSettings(link=LinkConditions(loss=1.5))
        )


def test_bench_case_summarises_seeded_runs() -> None:
    from hormodular.bench.hormones import bench_case

    row = bench_case("MultiDof-7-tripod", "general", 0.0, seeds=2, duration_s=2.0)
    assert row["seeds"] == 2 and row["converged"] == 2 and row["stable"] == 2
    assert row["periods_median"] is not None and row["periods_median"] <= 4 + 2 + 1
    assert row["wrong_gait_after_s_mean"] == 0.0
