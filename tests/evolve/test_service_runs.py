"""Real runs through the real service process: concurrency, events, SIGKILL + resume, worker crash.

Tiny runs (population 6, 1 s simulated evaluations) on the real simulator; the service is a
separate process started with ``hormodular evolve serve`` (as ``python -m hormodular.cli``)
so that it can be killed like a crashed server.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest

from hormodular.bench.postgres import PostgresServer
from hormodular.evolve.runner import GenerationRecord
from hormodular.evolve.service.sqlstore import SqlRunStore
from hormodular.evolve.service.store import RUNNING

from .test_store import postgres_cluster  # noqa: F401 - fixture

pytestmark = pytest.mark.slow

TINY = {"robot": "MultiDof-7-tripod", "population": 6, "time_s": 1.0, "optimizer": "de"}


def children_of(pid: int) -> list[int]:
    """Process ids of the direct children of ``pid`` (Linux ``/proc``)."""
    children = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
        except OSError:
            continue
        # Fields after the parenthesised command: state, ppid, ...
        if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
            children.append(int(entry.name))
    return children


class ServiceProcess:
    """``evolve serve`` in its own process group on a free loopback port."""

    def __init__(self, db_url: str, log_path: Path, *options: str, env: dict | None = None):
        command = [sys.executable, "-m", "hormodular.cli", "evolve", "serve", "--port", "0"]
        command += ["--db", db_url, "--workers", "2", "--max-runs", "2", *options]
        self.log = open(log_path, "ab")
        self.process = subprocess.Popen(
            command,
            stdout=subprocess.PIPE,
            stderr=self.log,
            start_new_session=True,
            env={**os.environ, **(env or {})},
        )
        assert self.process.stdout is not None
        banner = self.process.stdout.readline().decode()
        if "http://" not in banner:
            self.stop()
            pytest.fail(f"the service did not start: {log_path.read_text()[-2000:]}")
        self.url = banner.split()[-1].rstrip("/")
        self.client = httpx.Client(base_url=self.url, timeout=30)
        deadline = time.monotonic() + 30
        while True:
            try:
                if self.client.get("/api/health").status_code in (200, 401):
                    break
            except httpx.TransportError:
                pass
            if time.monotonic() > deadline:
                pytest.fail("the service never became healthy")
            time.sleep(0.1)

    def worker_pids(self) -> list[int]:
        """The service's spawned evaluation worker processes (children running spawn_main)."""
        pids = []
        for pid in children_of(self.process.pid):
            try:
                command = Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ")
            except OSError:
                continue
            if b"spawn_main" in command:
                pids.append(pid)
        return pids

    def kill(self) -> None:
        """SIGKILL the service and its workers at once, like a machine crash."""
        os.killpg(self.process.pid, signal.SIGKILL)
        self.process.wait(timeout=30)
        self.client.close()
        self.log.close()

    def stop(self) -> None:
        """Graceful stop (SIGTERM), then SIGKILL whatever is left of the group."""
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                pass
        try:
            os.killpg(self.process.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        self.process.wait(timeout=30)
        if not self.log.closed:
            self.client.close()
            self.log.close()


@pytest.fixture
def start_service(tmp_path: Path) -> Iterator[Any]:
    """Factory of service processes, all stopped at teardown."""
    started: list[ServiceProcess] = []

    def start(db_url: str, *options: str, env: dict | None = None) -> ServiceProcess:
        service = ServiceProcess(db_url, tmp_path / "service.log", *options, env=env)
        started.append(service)
        return service

    yield start
    for service in started:
        service.stop()


def wait_for(predicate: Any, *, timeout_s: float = 120.0, every_s: float = 0.1) -> Any:
    """Poll ``predicate`` until it returns something truthy."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(every_s)
    raise AssertionError("timed out")


def finished(client: httpx.Client, run_id: str) -> dict[str, Any] | None:
    """The run once it is done/failed/cancelled."""
    run = client.get(f"/api/runs/{run_id}").json()
    return run if run["status"] in {"done", "failed", "cancelled"} else None


def outcome(client: httpx.Client, run_id: str) -> dict[str, Any]:
    """Everything that must be identical between two runs of the same seed."""
    history = client.get(f"/api/runs/{run_id}/history").json()
    return {
        "history": [{k: v for k, v in g.items() if k != "wall_s"} for g in history],
        "gait_table": client.get(f"/api/runs/{run_id}/gait-table").text,
        "frequency": client.get(f"/api/runs/{run_id}/frequency").text,
        "best": client.get(f"/api/runs/{run_id}").json()["best_speed_cm_s"],
    }


@pytest.fixture(params=["sqlite", "postgresql"])
def service_db(request: pytest.FixtureRequest, tmp_path: Path) -> str:
    """A fresh database of each backend for a service."""
    if request.param == "sqlite":
        return f"sqlite:///{tmp_path / 'runs.db'}"
    cluster: PostgresServer = request.getfixturevalue("postgres_cluster")
    return cluster.create_database(f"service_{os.getpid()}_{time.monotonic_ns()}")


def test_sigkill_and_restart_resume_with_the_same_result(
    start_service: Any, service_db: str
) -> None:
    db_url = service_db
    spec = {**TINY, "generations": 2, "seed": 21}
    first = start_service(db_url)
    run_id = first.client.post("/api/runs", json=spec).json()["id"]
    # Watch the database itself (no HTTP round trip): kill right after generation 1 commits,
    # while generation 2 is being evaluated.
    store = SqlRunStore(db_url)
    wait_for(lambda: store.get_run(run_id).generation >= 1, every_s=0.01)
    first.kill()
    interrupted = store.get_run(run_id)
    store.close()
    assert interrupted.status == RUNNING and interrupted.generation == 1

    second = start_service(db_url)
    reference_id = second.client.post("/api/runs", json=spec).json()["id"]
    for rid in (run_id, reference_id):
        assert wait_for(lambda rid=rid: finished(second.client, rid))["status"] == "done"
    resumed, reference = outcome(second.client, run_id), outcome(second.client, reference_id)
    assert [g["generation"] for g in resumed["history"]] == [1, 2]
    assert resumed["history"][-1]["evaluations"] == 12
    # The API's history items are the runner's records (history.jsonl lines), all fields.
    assert set(resumed["history"][0]) == set(GenerationRecord.model_fields) - {"wall_s"}
    assert resumed == reference
    assert resumed["gait_table"].strip() and resumed["best"] is not None


def test_concurrent_runs_events_and_worker_crash(start_service: Any, tmp_path: Path) -> None:
    service = start_service(f"sqlite:///{tmp_path / 'runs.db'}")
    spec = {**TINY, "generations": 2, "seed": 11}
    crashed_id = service.client.post("/api/runs", json=spec).json()["id"]
    calm_id = service.client.post("/api/runs", json=spec).json()["id"]

    events: list[str] = []

    def listen() -> None:
        with httpx.Client(base_url=service.url, timeout=120) as client:
            with client.stream("GET", f"/api/runs/{crashed_id}/events") as stream:
                events.extend(line for line in stream.iter_lines() if line.startswith("event:"))

    listener = threading.Thread(target=listen)
    listener.start()
    # Both runs are running at once (max-runs 2), on one shared pool of 2 workers.
    wait_for(
        lambda: all(
            service.client.get(f"/api/runs/{rid}").json()["status"] == "running"
            for rid in (crashed_id, calm_id)
        )
    )
    victim = wait_for(service.worker_pids)[0]
    os.kill(victim, signal.SIGKILL)
    for rid in (crashed_id, calm_id):
        assert wait_for(lambda rid=rid: finished(service.client, rid))["status"] == "done"
    listener.join(timeout=30)

    assert outcome(service.client, crashed_id) == outcome(service.client, calm_id)
    assert events == ["event: generation", "event: generation", "event: end"]
    assert victim not in service.worker_pids()
    assert "a worker process died" in (tmp_path / "service.log").read_text()


def test_workers_and_resource_tracker_die_with_a_killed_service(
    start_service: Any, tmp_path: Path
) -> None:
    service = start_service(f"sqlite:///{tmp_path / 'runs.db'}")
    workers = wait_for(lambda: len(service.worker_pids()) == 2 and service.worker_pids())
    helpers = workers + [
        pid
        for pid in children_of(service.process.pid)
        if b"resource_tracker" in Path(f"/proc/{pid}/cmdline").read_bytes()
    ]
    assert len(helpers) == 3, helpers  # two workers and the resource tracker
    os.kill(service.process.pid, signal.SIGKILL)  # only the service, as a user's kill -9
    service.process.wait(timeout=30)

    def gone() -> bool:
        return not any(Path(f"/proc/{pid}").exists() and _running(pid) for pid in helpers)

    assert wait_for(gone, timeout_s=15), f"left running: {helpers}"


def _running(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def test_the_service_logs_run_lifecycle_events(start_service: Any, tmp_path: Path) -> None:
    service = start_service(f"sqlite:///{tmp_path / 'runs.db'}")
    run_id = service.client.post("/api/runs", json={**TINY, "generations": 1}).json()["id"]
    assert wait_for(lambda: finished(service.client, run_id))["status"] == "done"

    def logged() -> list[str]:
        return (tmp_path / "service.log").read_text().splitlines()

    wait_for(lambda: any(f"run {run_id} done" in line for line in logged()))
    lines = logged()
    expected = [
        f"run {run_id} started: MultiDof-7-tripod, de, population 6, 1 generations",
        f"run {run_id}: generation 1 of 1, best ",
        f"run {run_id} done",
    ]
    for text in expected:
        assert any(text in line for line in lines), (text, lines[-20:])


# -- the PostgreSQL server itself stops and starts again mid-run ---------------------------
# The run thread retries its store calls with backoff while the database is down
# (StoreUnavailable), the API answers 503 meanwhile, and the run finishes with exactly the
# result of an uninterrupted run of the same seed: no generation lost, none committed twice.
RESTART_SPEC = {"robot": "MultiDof-7-tripod", "population": 6, "time_s": 1.0, "generations": 4}


@pytest.fixture
def server() -> Iterator[PostgresServer]:
    """A PostgreSQL server of this test alone (it is stopped and restarted)."""
    with PostgresServer() as started:
        started.start()
        yield started


def test_database_restart_mid_run_loses_and_repeats_no_generation(
    start_service: Any, server: PostgresServer, tmp_path: Path
) -> None:
    db_url = server.create_database("restart")
    service = start_service(db_url)
    client = service.client
    run_id = client.post("/api/runs", json={**RESTART_SPEC, "seed": 31}).json()["id"]
    wait_for(lambda: client.get(f"/api/runs/{run_id}").json()["generation"] >= 1, every_s=0.05)

    server.stop()  # every connection is cut; the run keeps evaluating
    log = tmp_path / "service.log"
    wait_for(lambda: "waits for the database" in log.read_text(), timeout_s=120.0)
    during = client.get(f"/api/runs/{run_id}")
    assert during.status_code == 503 and during.headers["retry-after"] == "5"
    assert "database is unavailable" in during.json()["detail"]
    time.sleep(2.0)  # a few retries with backoff
    server.start()

    assert wait_for(lambda: finished(client, run_id), timeout_s=300.0)["status"] == "done"
    text = log.read_text()
    assert "the database is reachable again" in text
    reference_id = client.post("/api/runs", json={**RESTART_SPEC, "seed": 31}).json()["id"]
    assert wait_for(lambda: finished(client, reference_id), timeout_s=300.0)["status"] == "done"
    resumed, reference = outcome(client, run_id), outcome(client, reference_id)
    assert [g["generation"] for g in resumed["history"]] == [1, 2, 3, 4]
    assert resumed == reference
    assert client.get(f"/api/runs/{run_id}/best").json() == (
        client.get(f"/api/runs/{reference_id}/best").json()
    )
