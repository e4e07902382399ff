"""The Executor contract, for every local configuration (in-process and a spawned pool)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from hormodular.evolve import EvolveError, LocalExecutor, default_workers


@pytest.mark.parametrize("workers", [1, 2])
def test_map_keeps_order_and_values(workers: int) -> None:
    with LocalExecutor(workers) as executor:
        assert executor.workers == workers
        items = [7, 0, 3, 12, 5, 1]
        assert executor.map(math.factorial, items) == [5040, 1, 6, 479001600, 120, 1]
        # the pool is reused across batches
        assert executor.map(math.factorial, [4, 2]) == [24, 2]


@pytest.mark.parametrize("workers", [1, 2])
def test_exceptions_propagate(workers: int) -> None:
    with LocalExecutor(workers) as executor, pytest.raises(ValueError):
        executor.map(math.factorial, [3, -1, 2])


def test_worker_count_validation_and_default() -> None:
    with pytest.raises(EvolveError) as error:
        LocalExecutor(0)
    assert error.value.field == "workers"
    assert LocalExecutor().workers == default_workers() >= 1


def _alive(pid: int) -> bool:
    """True while ``pid`` exists and is not a zombie."""
    try:
        with open(f"/proc/{pid}/stat", encoding="utf-8") as stat:
            return stat.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


@pytest.mark.slow  # a parent process and two spawned workers: about 10 s
def test_workers_and_the_resource_tracker_die_with_a_killed_parent() -> None:
    import os
    import signal
    import subprocess
    import sys
    import time

    script = (
        "import os, sys, time\n"
        "from multiprocessing import resource_tracker\n"
        "from hormodular.evolve.executor import LocalExecutor\n"
        "from tests.evolve.test_executor import worker_pid\n"
        "pool = LocalExecutor(2)\n"
        "pids = set(pool.map(worker_pid, [0.3] * 4))\n"
        "print(*pids, resource_tracker._resource_tracker._pid, flush=True)\n"
        "time.sleep(120)\n"
    )
    parent = subprocess.Popen(
        [sys.executable, "-c", script],
        stdout=subprocess.PIPE,
        text=True,
        cwd=Path(__file__).resolve().parents[2],
        start_new_session=True,
    )
    try:
        pids = [int(p) for p in parent.stdout.readline().split()]
        assert len(pids) >= 2 and all(_alive(p) for p in pids)
        parent.send_signal(signal.SIGKILL)  # no clean-up runs in the parent
        parent.wait(timeout=10)
        deadline = time.monotonic() + 10
        while any(_alive(p) for p in pids) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not [p for p in pids if _alive(p)], "workers outlived their parent"
    finally:
        try:
            os.killpg(parent.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass


def worker_pid(seconds: float) -> int:
    """Sleep a little (so both workers take items) and return this worker's pid."""
    import os
    import time

    time.sleep(seconds)
    return os.getpid()
