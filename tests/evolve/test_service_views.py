"""The service's shared reads: a run's history and best gait are read once per generation.

Fifty dashboards must not cost fifty store reads of the same rows, and no dashboard may see
an older generation than the run record it was answered from. The generations are committed
straight into the store of an API-only service (``max_runs=0``), so no simulator runs.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient

from hormodular.evolve.runner import GenerationRecord
from hormodular.evolve.service.app import ServiceSettings, create_app

OWNER = "views-test-owner"
TINY = {"robot": "MultiDof-7-tripod", "population": 6, "generations": 5, "time_s": 1.0, "seed": 3}


@pytest.fixture(params=["memory", "sqlite"])
def client(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[TestClient]:
    """An API-only service on the in-memory and the SQLite store."""
    db_url = "memory://" if request.param == "memory" else f"sqlite:///{tmp_path / 's.db'}"
    settings = ServiceSettings(db_url=db_url, workers=1, max_runs=0, robots_dir=tmp_path / "r")
    with TestClient(create_app(settings)) as opened:
        yield opened


def best_payload(generation: int, *, replay: bool = False) -> dict[str, Any]:
    """A stored best gait that says which generation wrote it."""
    return {
        "speed_cm_s": 1.5 * generation,
        "genome": [0.1 * generation],
        "generation": generation,
        "frequency_hz": 1.0,
        "configuration_id": 1,
        "rows": [[31466, 10.0 * generation, 0.0, 90.0]],
        "gait_table": f"31466 {10.0 * generation} 0 90\n",
        "frequency_table": "1 1.0\n",
        "trajectory": [[0.0, 0.0, 0.0, 0.05]],
        "replay": {"tree": {"servo": "futaba3003s"}, "recording": {"frames": []}}
        if replay
        else None,
    }


def started_run(client: TestClient) -> tuple[str, Callable[[int], None]]:
    """A queued run claimed by the test; returns its id and a commit-generation-N function."""
    store = client.app.state.service.store  # type: ignore[attr-defined]  # set by the lifespan
    run_id = client.post("/api/runs", json=TINY).json()["id"]
    assert store.claim_next(OWNER, lease_s=60.0).id == run_id

    def commit(generation: int) -> None:
        record = GenerationRecord(
            generation=generation,
            evaluations=6 * generation,
            best_cm_s=1.5 * generation,
            mean_cm_s=1.0,
            worst_cm_s=0.5,
            wall_s=float(generation),
        )
        stored = store.commit_generation(
            run_id,
            OWNER,
            record=record,
            state={"generation": generation},
            best=best_payload(generation, replay=generation >= 2),
        )
        assert stored

    return run_id, commit


def test_history_and_best_follow_every_committed_generation(client: TestClient) -> None:
    run_id, commit = started_run(client)
    assert client.get(f"/api/runs/{run_id}/best").status_code == 404
    for generation in (1, 2, 3):
        commit(generation)
        history = client.get(f"/api/runs/{run_id}/history").json()
        assert [row["generation"] for row in history] == list(range(1, generation + 1))
        assert history[-1]["evaluations"] == 6 * generation
        best = client.get(f"/api/runs/{run_id}/best").json()
        assert best["generation"] == generation and best["speed_cm_s"] == 1.5 * generation
        assert "replay" not in best and best["has_replay"] is (generation >= 2)
        table = client.get(f"/api/runs/{run_id}/gait-table").text
        assert table == f"31466 {10.0 * generation} 0 90\n"


def test_many_readers_cost_one_store_read_per_generation(
    client: TestClient, monkeypatch: pytest.MonkeyPatch
) -> None:
    run_id, commit = started_run(client)
    store = client.app.state.service.store  # type: ignore[attr-defined]  # set by the lifespan
    reads: Counter[str] = Counter()
    for name in ("history", "best"):
        original = getattr(store, name)

        def counted(*args: Any, _name: str = name, _original: Any = original, **kw: Any) -> Any:
            reads[_name] += 1
            return _original(*args, **kw)

        monkeypatch.setattr(store, name, counted)
    commit(1)
    for _ in range(20):
        for path in ("history", "best", "gait-table", "frequency"):
            assert client.get(f"/api/runs/{run_id}/{path}").status_code == 200
    assert reads == {"history": 1, "best": 1}
    commit(2)
    assert len(client.get(f"/api/runs/{run_id}/history").json()) == 2
    assert client.get(f"/api/runs/{run_id}/best").json()["generation"] == 2
    assert reads == {"history": 2, "best": 2}


def test_event_stream_sends_each_generation_once_from_the_shared_history(
    client: TestClient,
) -> None:
    run_id, commit = started_run(client)
    for generation in (1, 2, 3):
        commit(generation)
    client.post(f"/api/runs/{run_id}/cancel")
    store = client.app.state.service.store  # type: ignore[attr-defined]  # set by the lifespan
    assert store.finish(run_id, OWNER, "cancelled")
    with client.stream(
        "GET", f"/api/runs/{run_id}/events", headers={"Last-Event-ID": "1"}
    ) as answer:
        ids = [
            line.split(":", 1)[1].strip() for line in answer.iter_lines() if line.startswith("id:")
        ]
    assert ids == ["2", "3"]
