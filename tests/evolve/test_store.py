"""RunStore contract: one suite run against memory, SQLite and a throw-away PostgreSQL cluster."""

from __future__ import annotations

import math
import socket
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from hormodular.bench.postgres import PostgresServer
from hormodular.evolve.runner import GenerationRecord
from hormodular.evolve.service.memstore import MemoryRunStore
from hormodular.evolve.service.sqlstore import SqlRunStore, normalise_database_url
from hormodular.evolve.service.store import (
    CANCELLED,
    DONE,
    QUEUED,
    RUNNING,
    RunStore,
    StoreError,
    new_owner_id,
)

SPEC = {"robot": "MultiDof-7-tripod", "optimizer": "de", "population": 6, "generations": 2}


@pytest.fixture(scope="session")
def postgres_cluster() -> Iterator[PostgresServer]:
    """One PostgreSQL server for the test session (``hormodular.bench.postgres``)."""
    with PostgresServer() as server:
        server.start()
        yield server


_database_counter = iter(range(1_000_000))


@pytest.fixture(params=["memory", "sqlite", "postgresql"])
def store(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[RunStore]:
    """An empty store of each implementation (the contract runs on all of them)."""
    opened: RunStore
    if request.param == "memory":
        opened = MemoryRunStore()
    elif request.param == "sqlite":
        opened = SqlRunStore(f"sqlite:///{tmp_path / 'runs.db'}")
    else:
        cluster: PostgresServer = request.getfixturevalue("postgres_cluster")
        opened = SqlRunStore(cluster.create_database(f"test_{next(_database_counter)}"))
    yield opened
    opened.close()


def generation(number: int, best: float, mean: float) -> GenerationRecord:
    """A generation summary of 6 evaluations each."""
    return GenerationRecord(
        generation=number,
        evaluations=6 * number,
        best_cm_s=best,
        mean_cm_s=mean,
        worst_cm_s=mean - 1.0,
        wall_s=0.5 * number,
        generation_best_cm_s=best,
    )


def test_create_get_and_list(store: RunStore) -> None:
    first = store.create_run(SPEC, robot_name="MultiDof-7-tripod")
    second = store.create_run({**SPEC, "seed": 2}, robot_name="upload", robot_file="name: x\n")
    assert first.status == QUEUED and first.generation == 0 and first.best_speed_cm_s is None
    assert store.get_run(first.id) == first
    assert store.get_run("no-such-run") is None
    assert [run.id for run in store.list_runs()] == [second.id, first.id]
    assert store.robot_file(second.id) == "name: x\n"
    assert store.robot_file(first.id) is None
    assert store.get_run(second.id).spec["seed"] == 2


def test_claim_commit_finish(store: RunStore) -> None:
    run = store.create_run(SPEC, robot_name="MultiDof-7-tripod")
    owner = new_owner_id()
    claimed = store.claim_next(owner, lease_s=30)
    assert claimed is not None and claimed.id == run.id and claimed.status == RUNNING
    assert store.claim_next(new_owner_id(), lease_s=30) is None  # a live lease is respected

    best = {"speed_cm_s": 3.5, "gait_table": "1 10 0 0\n"}
    assert store.commit_generation(
        run.id, owner, record=generation(1, 3.5, 2.0), state={"g": 1}, best=best
    )
    # Generation 1 again (a replay) and a skipped generation are refused.
    assert not store.commit_generation(
        run.id, owner, record=generation(1, 9.0, 2.0), state={"g": 9}, best=None
    )
    assert not store.commit_generation(
        run.id, owner, record=generation(3, 9.0, 2.0), state={"g": 9}, best=None
    )
    # A process that does not own the run cannot write it.
    assert not store.commit_generation(
        run.id, "someone-else", record=generation(2, 9.0, 2.0), state={"g": 9}, best=None
    )
    assert store.commit_generation(
        run.id, owner, record=generation(2, 4.0, 3.0), state={"g": 2}, best={"speed_cm_s": 4.0}
    )
    stored = store.get_run(run.id)
    assert (stored.generation, stored.evaluations) == (2, 12)
    assert stored.best_speed_cm_s == 4.0 and stored.mean_speed_cm_s == 3.0
    assert stored.wall_s == pytest.approx(1.0)
    assert store.state(run.id) == {"g": 2}
    assert store.best(run.id) == {"speed_cm_s": 4.0}
    assert [row.best_cm_s for row in store.history(run.id)] == [3.5, 4.0]
    assert [row.generation for row in store.history(run.id, after=1)] == [2]
    # The store gives back the runner's record, generation_best_cm_s included.
    assert store.history(run.id)[1] == generation(2, 4.0, 3.0)

    assert not store.finish(run.id, "someone-else", DONE)
    assert store.finish(run.id, owner, DONE)
    assert store.get_run(run.id).status == DONE and store.get_run(run.id).finished_at


def test_retried_evaluations_add_up(store: RunStore) -> None:
    run = store.create_run(SPEC, robot_name="MultiDof-7-tripod")
    owner = new_owner_id()
    store.claim_next(owner, lease_s=30)
    for number, retried in ((1, 2), (2, 0), (3, 3)):
        record = generation(number, 1.0, 1.0)
        assert store.commit_generation(
            run.id, owner, record=record, retried=retried, state={}, best=None
        )
    assert store.get_run(run.id).retried_evaluations == 5
    assert "retried" not in store.history(run.id)[0].to_dict()


def test_database_of_an_older_version_gains_the_new_column(tmp_path: Path) -> None:
    import sqlite3

    path = tmp_path / "old.db"
    SqlRunStore(f"sqlite:///{path}").close()
    with sqlite3.connect(path) as connection:  # the table as the previous version made it
        connection.execute("ALTER TABLE evolve_runs DROP COLUMN retried_evaluations")
        connection.execute("ALTER TABLE evolve_generations DROP COLUMN generation_best_cm_s")
        connection.execute(
            "INSERT INTO evolve_runs (id, spec, robot_name, status, generation, evaluations,"
            " created_at, wall_s, cancel_requested) "
            " VALUES ('old', '{}', 'r', 'done', 0, 0, 1, 0, 0)"
        )
    store = SqlRunStore(f"sqlite:///{path}")
    try:
        assert store.get_run("old").retried_evaluations == 0
    finally:
        store.close()
    with sqlite3.connect(path) as connection:
        columns = {row[1] for row in connection.execute("PRAGMA table_info(evolve_runs)")}
    assert "retried_evaluations" in columns
    with sqlite3.connect(path) as connection:
        columns = {row[1] for row in connection.execute("PRAGMA table_info(evolve_generations)")}
    assert "generation_best_cm_s" in columns


def test_failed_scores_are_stored_as_null(store: RunStore) -> None:
    run = store.create_run(SPEC, robot_name="r")
    owner = new_owner_id()
    store.claim_next(owner, lease_s=30)
    nan = float("nan")
    assert store.commit_generation(
        run.id, owner, record=generation(1, nan, nan), state={"fitness": [nan]}, best=None
    )
    row = store.history(run.id)[0]
    assert row.best_cm_s is None and row.mean_cm_s is None
    assert math.isnan(store.state(run.id)["fitness"][0])  # the state keeps NaN exactly


def test_stale_or_dead_owner_is_reclaimed(store: RunStore) -> None:
    run = store.create_run(SPEC, robot_name="r")
    # A process id that cannot exist on this host: the owner is a dead service.
    dead = f"{socket.gethostname()}:999999999:deadbeef"
    assert store.claim_next(dead, lease_s=3600).id == run.id
    heir = new_owner_id()
    reclaimed = store.claim_next(heir, lease_s=3600)
    assert reclaimed is not None and reclaimed.owner == heir
    # A live owner on another host is reclaimed only once its lease expires.
    other = store.create_run(SPEC, robot_name="r")
    assert store.claim_next("elsewhere:1:x", lease_s=3600).id == other.id
    assert store.claim_next(heir, lease_s=3600) is None
    time.sleep(0.05)
    assert store.claim_next(heir, lease_s=0.01).id == other.id


def test_cancel_and_release(store: RunStore) -> None:
    queued = store.create_run(SPEC, robot_name="r")
    running = store.create_run(SPEC, robot_name="r")
    assert store.request_cancel(queued.id).status == CANCELLED
    owner = new_owner_id()
    assert store.claim_next(owner, lease_s=30).id == running.id
    after = store.request_cancel(running.id)
    assert after.status == RUNNING and after.cancel_requested
    assert store.cancel_requested([queued.id, running.id]) == {running.id}
    assert store.request_cancel("missing") is None
    store.release(running.id, owner)
    # A released run whose cancellation was asked for is cancelled, not restarted.
    assert store.claim_next(owner, lease_s=30) is None
    assert store.get_run(running.id).status == CANCELLED
    assert store.count_by_status()[CANCELLED] == 2


def test_concurrent_writers_never_lock(store: RunStore) -> None:
    """Eight threads commit generations of their own runs at once (SQLite WAL + IMMEDIATE)."""
    owner = new_owner_id()
    runs = [store.create_run(SPEC, robot_name="r") for _ in range(8)]
    for _ in runs:
        store.claim_next(owner, lease_s=30)
    errors: list[BaseException] = []

    def advance(run_id: str) -> None:
        try:
            for number in range(1, 11):
                ok = store.commit_generation(
                    run_id,
                    owner,
                    record=generation(number, 1.0, 1.0),
                    state={"n": number},
                    best=None,
                )
                assert ok
                store.get_run(run_id)
        except BaseException as error:
            errors.append(error)

    threads = [threading.Thread(target=advance, args=(run.id,)) for run in runs]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert errors == []
    assert all(store.get_run(run.id).generation == 10 for run in runs)


def test_sqlite_uses_wal(tmp_path: Path) -> None:
    store = SqlRunStore(f"sqlite:///{tmp_path / 'sub' / 'runs.db'}")
    store.create_run(SPEC, robot_name="r")
    store.close()
    assert (tmp_path / "sub" / "runs.db-wal").exists() or (tmp_path / "sub" / "runs.db").exists()
    import sqlite3

    with sqlite3.connect(tmp_path / "sub" / "runs.db") as connection:
        assert connection.execute("PRAGMA journal_mode").fetchone()[0] == "wal"


def test_database_urls() -> None:
    assert normalise_database_url("postgresql://u@h:5/d") == "postgresql+psycopg://u@h:5/d"
    assert normalise_database_url("sqlite:///x.db") == "sqlite:///x.db"
    with pytest.raises(StoreError, match="unsupported database 'mysql'"):
        normalise_database_url("mysql://u@h/d")
    with pytest.raises(StoreError, match="not a database URL"):
        normalise_database_url("::::")


def test_concurrent_claims_take_distinct_runs(store: RunStore) -> None:
    """Four service processes claiming at once never get the same run."""
    runs = {store.create_run(SPEC, robot_name="r").id for _ in range(4)}
    claimed: list[str | None] = []
    barrier = threading.Barrier(4)

    def claim() -> None:
        owner = new_owner_id()
        barrier.wait()
        for _ in range(20):  # a claimer that lost every race looks again, as the scheduler does
            record = store.claim_next(owner, lease_s=30)
            if record is not None:
                claimed.append(record.id)
                return
            time.sleep(0.01)
        claimed.append(None)

    threads = [threading.Thread(target=claim) for _ in range(4)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert sorted(claimed) == sorted(runs)
