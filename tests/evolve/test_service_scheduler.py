"""Scheduler: the run limit, cancelling a running run, uploaded robots, resuming a stored state.

The fitness here is an analytic function of the genes (the engine's tests use the same kind),
so these tests check the queue and the bookkeeping in seconds; the simulator path is covered
by test_service_runs.py.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from hormodular.evolve.executor import ResilientProcessPool
from hormodular.evolve.fitness import EvaluationTask
from hormodular.evolve.runner import Evolution, RunSpec
from hormodular.evolve.service.memstore import MemoryRunStore
from hormodular.evolve.service.scheduler import (
    Scheduler,
    WithRobotFile,
    materialise_robot,
)
from hormodular.evolve.service.sqlstore import SqlRunStore
from hormodular.evolve.service.store import (
    CANCELLED,
    DONE,
    QUEUED,
    RUNNING,
    RunStore,
    StoreUnavailable,
)

from .test_service_runs import wait_for


def negative_sphere(task: EvaluationTask) -> float:
    """Higher is better: 10 − |genes − 0.3|², a little slow so that runs overlap."""
    time.sleep(0.05)
    return 10.0 - float(np.sum((np.asarray(task.genes) - 0.3) ** 2))


def module_count(task: EvaluationTask) -> int:
    """Load the task's robot file and count its modules."""
    from hormodular.robots import load_robot

    return len(load_robot(task.robot).modules)


def spec(generations: int = 3, **changes: Any) -> dict[str, Any]:
    """A stored run request."""
    base: dict[str, Any] = {
        "robot": "MultiDof-7-tripod",
        "population": 6,
        "generations": generations,
    }
    return RunSpec(**{**base, "time_s": 1.0, "seed": 4, **changes}).to_dict()


@pytest.fixture
def store(tmp_path: Path) -> Iterator[SqlRunStore]:
    """A SQLite store."""
    opened = SqlRunStore(f"sqlite:///{tmp_path / 'runs.db'}")
    yield opened
    opened.close()


@pytest.fixture
def pool() -> Iterator[ResilientProcessPool]:
    """Two workers."""
    opened = ResilientProcessPool(2)
    yield opened
    opened.close()


def make_scheduler(store: RunStore, pool: ResilientProcessPool, tmp_path: Path, **kw) -> Scheduler:
    """A scheduler with the analytic fitness and no trajectory replay."""
    options = {"max_runs": 1, "fitness": negative_sphere, "trajectory": None, "poll_s": 0.05}
    return Scheduler(store, pool, robots_dir=tmp_path / "robots", **{**options, **kw})


def run_to_end(store: RunStore, pool: ResilientProcessPool, tmp_path: Path, run_id: str) -> None:
    """Run the scheduler until the run is done or failed."""
    scheduler = make_scheduler(store, pool, tmp_path)
    scheduler.start()
    try:
        wait_status(store, run_id, {DONE, "failed"})
    finally:
        scheduler.stop()


def wait_status(store: RunStore, run_id: str, statuses: set[str], timeout_s: float = 60) -> None:
    """Poll until the run has one of ``statuses``."""
    deadline = time.monotonic() + timeout_s
    while store.get_run(run_id).status not in statuses:
        assert time.monotonic() < deadline, store.get_run(run_id)
        time.sleep(0.02)


def test_run_limit_queue_and_same_seed_same_result(
    store: SqlRunStore, pool: ResilientProcessPool, tmp_path: Path
) -> None:
    first = store.create_run(spec(), robot_name="tripod")
    second = store.create_run(spec(), robot_name="tripod")
    scheduler = make_scheduler(store, pool, tmp_path)
    scheduler.start()
    try:
        wait_status(store, first.id, {RUNNING})
        assert store.get_run(second.id).status == QUEUED  # max_runs = 1
        wait_status(store, second.id, {DONE})
    finally:
        scheduler.stop()
    assert store.get_run(first.id).finished_at <= store.get_run(second.id).started_at
    assert [r.to_dict() | {"wall_s": 0} for r in store.history(first.id)] == [
        r.to_dict() | {"wall_s": 0} for r in store.history(second.id)
    ]
    best = store.best(first.id)
    # The scheduler stores the engine's own result: compare with the engine run directly.
    with ResilientProcessPool(1) as direct:
        evolution = Evolution(RunSpec.from_dict(spec()), evaluator=direct, fitness=negative_sphere)
        evolution.run()
    assert best["gait_table"] == evolution.best.gait_table
    assert best["speed_cm_s"] == pytest.approx(evolution.best.speed_cm_s, abs=0)
    assert "frequency_table" in best and best["trajectory"] is None


def test_cancel_a_running_run(
    store: SqlRunStore, pool: ResilientProcessPool, tmp_path: Path
) -> None:
    run = store.create_run(spec(generations=200), robot_name="tripod")
    scheduler = make_scheduler(store, pool, tmp_path)
    scheduler.start()
    try:
        wait_status(store, run.id, {RUNNING})
        while store.get_run(run.id).generation < 1:
            time.sleep(0.02)
        store.request_cancel(run.id)
        started = time.monotonic()
        wait_status(store, run.id, {CANCELLED}, timeout_s=10)
        assert time.monotonic() - started < 5
        # The run's thread records the end, then leaves the scheduler's active set: give it
        # a moment (a fresh-clone CI run once saw the store ahead of the set).
        wait_for(lambda: run.id not in scheduler.active_run_ids(), timeout_s=2.0, every_s=0.01)
    finally:
        scheduler.stop()
    assert 1 <= store.get_run(run.id).generation < 200


def test_stop_releases_and_a_new_scheduler_resumes(
    store: SqlRunStore, pool: ResilientProcessPool, tmp_path: Path
) -> None:
    run = store.create_run(spec(generations=6), robot_name="tripod")
    reference = store.create_run(spec(generations=6), robot_name="tripod")
    first = make_scheduler(store, pool, tmp_path)
    first.start()
    while store.get_run(run.id).generation < 2:
        time.sleep(0.02)
    first.stop()
    stopped = store.get_run(run.id)
    assert stopped.status == QUEUED and 2 <= stopped.generation < 6 and stopped.owner is None
    second = make_scheduler(store, pool, tmp_path, max_runs=2)
    second.start()
    try:
        wait_status(store, run.id, {DONE})
        wait_status(store, reference.id, {DONE})
    finally:
        second.stop()
    assert store.best(run.id)["gait_table"] == store.best(reference.id)["gait_table"]
    assert [r.mean_cm_s for r in store.history(run.id)] == [
        r.mean_cm_s for r in store.history(reference.id)
    ]


def test_uploaded_robot_travels_with_the_task(tmp_path: Path) -> None:
    from hormodular.robots import bundled_robot_text, parse_robot_yaml, robot_to_yaml

    robot = parse_robot_yaml(
        bundled_robot_text("MultiDof-9-quad"), source="test", default_name="quad"
    )
    robot_yaml = robot_to_yaml(robot)
    path = materialise_robot(robot_yaml, tmp_path / "a")
    assert path.name.startswith("upload-") and path.read_text() == robot_yaml
    assert materialise_robot(robot_yaml, tmp_path / "a") == path  # written once, same name
    task = EvaluationTask(
        robot="/nonexistent/server/path.yaml",
        genes=(0.0,),
        rows=(),
        frequency_hz=1.0,
        time_s=1.0,
        engine="bullet",
    )
    # On a worker without the server's file, the wrapper writes its own copy first.
    assert WithRobotFile(module_count, robot_yaml)(task) == 9


def test_uploaded_robot_run(store: SqlRunStore, pool: ResilientProcessPool, tmp_path: Path) -> None:
    from hormodular.robots import bundled_robot_text, parse_robot_yaml, robot_to_yaml

    robot = parse_robot_yaml(
        bundled_robot_text("MultiDof-9-quad"), source="test", default_name="quad"
    )
    data = spec(generations=2)
    data["robot"] = robot.name
    run = store.create_run(data, robot_name=robot.name, robot_file=robot_to_yaml(robot))
    run_to_end(store, pool, tmp_path, run.id)
    assert store.get_run(run.id).status == DONE, store.get_run(run.id).error
    quad_ids = {83521, 83522, 83523, 83524}  # the quad's legs (reference digest)
    assert quad_ids <= {int(row[0]) for row in store.best(run.id)["rows"]}


class FlakyStore(MemoryRunStore):
    """A store whose database 'goes away' around generation 2's commit.

    The first attempt commits and then loses the connection (the caller cannot know it
    committed), the next two calls of the scheduler's threads fail before reaching the data
    (the test's own polling from the main thread always gets through).
    """

    def __init__(self) -> None:
        super().__init__()
        self.outage = 0
        self.lost_commit = False

    def _down(self) -> None:
        if self.outage > 0 and threading.current_thread() is not threading.main_thread():
            self.outage -= 1
            raise StoreUnavailable("the database is unavailable: connection refused")

    def commit_generation(self, run_id, owner, *, record, retried=0, state, best) -> bool:
        self._down()
        committed = super().commit_generation(
            run_id, owner, record=record, retried=retried, state=state, best=best
        )
        if record.generation == 2 and not self.lost_commit:
            self.lost_commit, self.outage = True, 2
            raise StoreUnavailable("the database is unavailable: server closed the connection")
        return committed

    def get_run(self, run_id):
        self._down()
        return super().get_run(run_id)

    def cancel_requested(self, run_ids):
        self._down()
        return super().cancel_requested(run_ids)


def test_a_commit_lost_with_its_connection_is_neither_repeated_nor_dropped(
    pool: ResilientProcessPool, tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level("INFO", logger="hormodular.evolve")
    flaky, steady = FlakyStore(), MemoryRunStore()
    runs = [store.create_run(spec(), robot_name="tripod") for store in (flaky, steady)]
    for store, run in zip((flaky, steady), runs, strict=True):
        run_to_end(store, pool, tmp_path, run.id)
    assert flaky.lost_commit and flaky.outage == 0
    assert flaky.get_run(runs[0].id).status == DONE
    history = [r.to_dict() | {"wall_s": 0} for r in flaky.history(runs[0].id)]
    assert [line["generation"] for line in history] == [1, 2, 3]
    assert history == [r.to_dict() | {"wall_s": 0} for r in steady.history(runs[1].id)]
    assert flaky.best(runs[0].id) == steady.best(runs[1].id)
    # The refused retry was recognised as the lost commit: the run went straight on.
    assert "generation 2 waits for the database" in caplog.text
    assert "taken over" not in caplog.text and "resumes after" not in caplog.text
