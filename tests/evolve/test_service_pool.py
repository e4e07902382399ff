"""The service's shared worker pool: order, crash recovery with retries, cancellation."""

from __future__ import annotations

import os
import threading
import time
from pathlib import Path

import pytest

from hormodular.evolve.executor import ResilientProcessPool, RunInterrupted, WorkerCrashError


def square(value: int) -> int:
    """A pure task."""
    return value * value


def crash_once(job: tuple[str, int]) -> int:
    """Kill the worker process the first time job 3 runs (a marker file remembers)."""
    marker, value = job
    if value == 3 and not Path(marker).exists():
        Path(marker).write_text("crashed")
        os._exit(9)
    return value * 10


def always_crash(_value: int) -> int:
    """Kill the worker every time."""
    os._exit(9)


def slow(value: float) -> float:
    """Sleep ``value`` seconds."""
    time.sleep(value)
    return value


def test_results_keep_item_order() -> None:
    pool = ResilientProcessPool(2)
    try:
        assert pool.map(square, range(7)) == [0, 1, 4, 9, 16, 25, 36]
        assert len(pool.worker_pids()) >= 1
    finally:
        pool.close()
    assert pool.worker_pids() == []


def test_dead_worker_is_replaced_and_its_evaluation_retried(tmp_path: Path) -> None:
    marker = str(tmp_path / "crashed")
    pool = ResilientProcessPool(2)
    try:
        retried: list[int] = []
        jobs = [(marker, value) for value in range(6)]
        results = pool.map(crash_once, jobs, on_retry=retried.append)
        assert results == [0, 10, 20, 30, 40, 50]
        assert pool.replacements == 1
        # One loss reported: job 3 and whatever else had not returned when the pool broke.
        assert len(retried) == 1 and 1 <= retried[0] <= len(jobs)
        assert Path(marker).read_text() == "crashed"
        assert pool.map(square, [5]) == [25]  # the new pool serves later batches
    finally:
        pool.close()


def test_a_batch_that_always_kills_workers_fails() -> None:
    pool = ResilientProcessPool(1, max_attempts=2)
    try:
        with pytest.raises(WorkerCrashError, match="died 2 times"):
            pool.map(always_crash, [1])
    finally:
        pool.close()


def test_cancel_abandons_the_batch() -> None:
    pool = ResilientProcessPool(1)
    cancel = threading.Event()
    threading.Timer(0.5, cancel.set).start()
    started = time.monotonic()
    try:
        with pytest.raises(RunInterrupted):
            pool.map(slow, [1.5, 1.5, 1.5], cancel=cancel)
        assert time.monotonic() - started < 2.5  # not the 4.5 s of the whole batch
    finally:
        pool.close()


def test_threads_share_one_pool() -> None:
    pool = ResilientProcessPool(2)
    results: dict[int, list[int]] = {}

    def work(offset: int) -> None:
        results[offset] = pool.map(square, range(offset, offset + 5))

    try:
        threads = [threading.Thread(target=work, args=(offset,)) for offset in (0, 10, 20)]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
    finally:
        pool.close()
    assert results == {o: [v * v for v in range(o, o + 5)] for o in (0, 10, 20)}


def test_warm_up_starts_every_worker() -> None:
    pool = ResilientProcessPool(2)
    try:
        assert pool.worker_pids() == []
        pool.warm_up()
        deadline = time.monotonic() + 60
        while len(pool.worker_pids()) < 2:
            assert time.monotonic() < deadline
            time.sleep(0.05)
        assert pool.map(square, [3]) == [9]
    finally:
        pool.close()
