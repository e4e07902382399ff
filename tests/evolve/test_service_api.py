"""HTTP contract of the evolve service: endpoints, validation (422 naming the field), 404, 401, 413.

These services run with ``max_runs=0`` (an API-only node: runs are queued, never executed
here), so the tests need no simulator time.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient

from hormodular.bench.postgres import PostgresServer
from hormodular.evolve.executor import LocalExecutor
from hormodular.evolve.service.app import ServiceSettings, create_app

from .test_store import postgres_cluster  # noqa: F401 - session fixture

TOKEN = "s3cret-token"
TINY = {"robot": "MultiDof-7-tripod", "population": 6, "generations": 2, "time_s": 1.0, "seed": 3}


def make_client(tmp_path: Path, db_url: str | None = None, **overrides: Any) -> TestClient:
    """A service on a fresh SQLite file (or ``db_url``) that queues runs but never starts one."""
    settings = ServiceSettings(
        db_url=db_url or f"sqlite:///{tmp_path / 'service.db'}",
        workers=1,
        max_runs=0,
        robots_dir=tmp_path / "robots",
        **overrides,
    )
    app = create_app(settings)
    return TestClient(app)


@pytest.fixture
def client(tmp_path: Path) -> Iterator[TestClient]:
    """An open service without a token."""
    with make_client(tmp_path) as opened:
        yield opened


@pytest.fixture(params=["memory", "sqlite", "postgresql"])
def any_client(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[TestClient]:
    """An open service on each store."""
    db_url = "memory://" if request.param == "memory" else None
    if request.param == "postgresql":
        cluster: PostgresServer = request.getfixturevalue("postgres_cluster")
        db_url = cluster.create_database(f"api_{tmp_path.name[-20:].replace('-', '_')}")
    with make_client(tmp_path, db_url) as opened:
        yield opened


def error_fields(response) -> list[str]:
    """The dotted ``loc`` of every validation error, without the leading ``body``."""
    return [".".join(str(p) for p in e["loc"][1:]) for e in response.json()["detail"]]


def test_health_and_openapi(client: TestClient) -> None:
    health = client.get("/api/health")
    assert health.status_code == 200
    body = health.json()
    assert body["status"] == "ok" and body["database"] == "sqlite" and body["executor"] == "local"
    assert body["executor_up"] is True
    assert body["runs"]["queued"] == 0
    schema = client.get("/openapi.json").json()
    for path in (
        "/api/runs",
        "/api/runs/{run_id}",
        "/api/runs/{run_id}/history",
        "/api/runs/{run_id}/gait-table",
        "/api/runs/{run_id}/frequency",
        "/api/runs/{run_id}/events",
        "/api/runs/{run_id}/cancel",
        "/api/health",
    ):
        assert path in schema["paths"], path
    content = schema["paths"]["/api/runs"]["post"]["requestBody"]["content"]
    assert {"application/json", "multipart/form-data"} <= set(content)
    # Every $ref of the document resolves inside it.
    text = json.dumps(schema)
    for ref in set(re.findall(r'"\$ref": "#/components/schemas/([^"]+)"', text)):
        assert ref in schema["components"]["schemas"], ref
    assert "#/$defs/" not in text
    request = schema["components"]["schemas"]["RunSpec"]
    assert {"robot", "optimizer", "population", "generations", "time_s", "seed"} <= set(
        request["properties"]
    )


def test_dashboard_is_served(client: TestClient) -> None:
    page = client.get("/")
    assert page.status_code == 200 and "text/html" in page.headers["content-type"]
    assert "<svg" in page.text or "app.js" in page.text
    assert client.get("/static/app.js").status_code == 200


def test_unknown_run_is_404(client: TestClient) -> None:
    for suffix in ("", "/history", "/gait-table", "/frequency", "/events", "/best"):
        response = client.get(f"/api/runs/nope{suffix}")
        assert response.status_code == 404, suffix
        assert "nope" in response.json()["detail"]
    assert client.post("/api/runs/nope/cancel").status_code == 404


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"population": 3}, "population"),
        ({"population": "many"}, "population"),
        ({"generations": 0}, "generations"),
        ({"time_s": -1}, "time_s"),
        ({"seed": -5}, "seed"),
        ({"optimizer": "sgd"}, "optimizer"),
        ({"engine": "ode"}, "engine"),
        ({"colour": "red"}, "colour"),
        ({"bounds": {"amplitude_max_deg": 120}}, "bounds.amplitude_max_deg"),
        ({"population": 401}, "population"),
        ({"population": 400, "generations": 500, "time_s": 100}, "budget"),
    ],
)
def test_bad_values_are_422_naming_the_field(
    client: TestClient, change: dict[str, object], field: str
) -> None:
    response = client.post("/api/runs", json={**TINY, **change})
    assert response.status_code == 422, response.text
    assert field in error_fields(response)


def test_paths_are_not_robot_names(client: TestClient) -> None:
    for robot in ("/etc/passwd", "../robots/MultiDof-7-tripod.yaml", "no-such-robot"):
        response = client.post("/api/runs", json={**TINY, "robot": robot})
        assert response.status_code == 422
        assert error_fields(response) == ["robot"]
    missing = client.post("/api/runs", json={k: v for k, v in TINY.items() if k != "robot"})
    assert missing.status_code == 422 and error_fields(missing) == ["robot"]


def test_token_is_required_when_set(tmp_path: Path) -> None:
    with make_client(tmp_path, token=TOKEN) as guarded:
        assert guarded.get("/api/runs").status_code == 401
        assert guarded.get("/api/health").status_code == 401
        wrong = guarded.get("/api/runs", headers={"Authorization": "Bearer wrong"})
        assert wrong.status_code == 401 and wrong.headers["www-authenticate"] == "Bearer"
        assert guarded.post("/api/runs", json=TINY).status_code == 401
        ok = guarded.get("/api/runs", headers={"Authorization": f"Bearer {TOKEN}"})
        assert ok.status_code == 200 and ok.json() == []
        assert guarded.get("/").status_code == 200  # the page itself holds no data


def test_oversized_upload_is_413(tmp_path: Path) -> None:
    with make_client(tmp_path, max_upload_bytes=1000) as small:
        form = {k: str(v) for k, v in TINY.items() if k != "robot"}
        files = {"robot_file": ("robot.yaml", b"#" * 5000, "application/x-yaml")}
        assert small.post("/api/runs", data=form, files=files).status_code == 413
        huge = {"robot_file": ("robot.yaml", b"#" * 200_000, "application/x-yaml")}
        assert small.post("/api/runs", data=form, files=huge).status_code == 413


def test_the_run_spec_takes_every_engine(client: TestClient) -> None:
    for engine in ("bullet", "planar", "mujoco"):
        created = client.post("/api/runs", json={**TINY, "engine": engine})
        assert created.status_code == 201, created.text
        run_id = created.json()["id"]
        assert client.get(f"/api/runs/{run_id}").json()["spec"]["engine"] == engine
        client.post(f"/api/runs/{run_id}/cancel")


def test_create_list_get_and_cancel(any_client: TestClient) -> None:
    client = any_client
    created = client.post("/api/runs", json={**TINY, "optimizer": "cmaes"})
    assert created.status_code == 201, created.text
    run = created.json()
    assert run["status"] == "queued" and run["robot"] == "MultiDof-7-tripod"
    assert (run["population"], run["generations"], run["optimizer"]) == (6, 2, "cmaes")
    assert [r["id"] for r in client.get("/api/runs").json()] == [run["id"]]
    one = client.get(f"/api/runs/{run['id']}").json()
    assert {"id", "status", "generation", "evaluations", "best_speed_cm_s"} <= set(one)
    assert (one["generation"], one["evaluations"], one["best_speed_cm_s"]) == (0, 0, None)
    assert one["spec"]["time_s"] == 1.0 and one["spec"]["seed"] == 3
    # Thesis Table 7.1 bounds for the tripod are filled in.
    assert one["spec"]["bounds"]["amplitude_max_deg"] == 80.0
    assert client.get(f"/api/runs/{run['id']}/history").json() == []
    missing = client.get(f"/api/runs/{run['id']}/gait-table")
    assert missing.status_code == 404 and "no completed generation" in missing.json()["detail"]

    cancelled = client.post(f"/api/runs/{run['id']}/cancel")
    assert cancelled.status_code == 200 and cancelled.json()["status"] == "cancelled"
    assert client.post(f"/api/runs/{run['id']}/cancel").status_code == 409
    with client.stream("GET", f"/api/runs/{run['id']}/events") as events:
        assert events.headers["content-type"].startswith("text/event-stream")
        text = "".join(events.iter_text())
    assert "event: end" in text and '"status":"cancelled"' in text.replace(" ", "")
    health = client.get("/api/health").json()
    assert health["runs"]["cancelled"] == 1
    assert health["database"] in {"memory", "sqlite", "postgresql"}


class DownExecutor(LocalExecutor):
    """An executor whose cluster is unreachable."""

    def available(self) -> bool:
        return False


def test_health_reports_a_down_executor(tmp_path: Path) -> None:
    settings = ServiceSettings(db_url="memory://", max_runs=0, robots_dir=tmp_path / "robots")
    app = create_app(settings, executor_factory=lambda _settings: DownExecutor(1))
    with TestClient(app) as client:
        health = client.get("/api/health")
    assert health.status_code == 200
    assert health.json()["status"] == "degraded" and health.json()["executor_up"] is False


def test_bounds_override(client: TestClient) -> None:
    body = {**TINY, "bounds": {"amplitude_max_deg": 30, "frequency_max_hz": 1.0}}
    run = client.post("/api/runs", json=body).json()
    bounds = client.get(f"/api/runs/{run['id']}").json()["spec"]["bounds"]
    assert bounds["amplitude_max_deg"] == 30.0 and bounds["frequency_max_hz"] == 1.0
    assert bounds["offset_max_deg"] == 45.0  # the tripod's default stays


def test_robot_file_upload(client: TestClient, tmp_path: Path) -> None:
    from hormodular.robots import bundled_robot_text

    quad = bundled_robot_text("MultiDof-9-quad").encode()
    form = {k: str(v) for k, v in TINY.items() if k != "robot"}
    files = {"robot_file": ("../../etc/evil name.yaml", quad, "application/x-yaml")}
    created = client.post("/api/runs", data=form, files=files)
    assert created.status_code == 201, created.text
    assert created.json()["population"] == 6 and created.json()["robot"] == "MultiDof-9-quad"
    # Stored under a server-chosen content name, never the uploaded file name.
    stored = sorted(p.name for p in (tmp_path / "robots").iterdir())
    assert len(stored) == 1 and stored[0].startswith("upload-") and stored[0].endswith(".yaml")
    assert not any("evil" in p.name for p in tmp_path.rglob("*"))

    # Modules closed with the wrong tag, like the original Kusanagi-2.xml.
    broken = b"<Robot><Modules><Module><Name>a</Name><Module></Modules></Robot>"
    files = {"robot_file": ("Kusanagi-2.xml", broken, "application/xml")}
    rejected = client.post("/api/runs", data=form, files=files)
    assert rejected.status_code == 422 and error_fields(rejected) == ["robot_file"]
    bad_bounds = client.post("/api/runs", data={**form, "bounds": "{oops"}, files=files)
    assert bad_bounds.status_code == 422 and error_fields(bad_bounds) == ["bounds"]
    binary = {"robot_file": ("x.yaml", b"\xff\xfe\x00", "application/octet-stream")}
    assert error_fields(client.post("/api/runs", data=form, files=binary)) == ["robot_file"]


def test_docs_page_loads_every_asset_from_the_service(client: TestClient) -> None:
    page = client.get("/docs")
    assert page.status_code == 200 and "text/html" in page.headers["content-type"]
    assets = re.findall(r"""(?:src|href)=["']([^"']+)["']""", page.text)
    assert "/docs-assets/swagger-ui-bundle.js" in assets
    assert "/docs-assets/swagger-ui.css" in assets
    for url in assets:
        assert url.startswith("/"), f"{url} is not served by the service"
        fetched = client.get(url)
        assert fetched.status_code == 200 and len(fetched.content) > 500, url
    assert "cdn" not in page.text.lower() and "https://" not in page.text
    redoc = client.get("/redoc")
    assert redoc.status_code == 200 and "https://" not in redoc.text
    assert "/docs-assets/redoc.standalone.js" in redoc.text


def test_best_gait_rows_give_module_ids_as_integers(client: TestClient) -> None:
    from hormodular.evolve.service.app import BestOut

    best = BestOut.model_validate(
        {
            "speed_cm_s": 9.1,
            "generation": 3,
            "frequency_hz": 1.0,
            "configuration_id": 1,
            "rows": [[31466, 40.5, -10.0, 0.0], [83523.0, 30.0, 0.0, 90.0]],
            "gait_table": "",
            "frequency_table": "",
            "trajectory": None,
        }
    )
    rows = json.loads(best.model_dump_json())["rows"]
    assert rows == [[31466, 40.5, -10.0, 0.0], [83523, 30.0, 0.0, 90.0]]
    assert all(type(row[0]) is int for row in rows)
    schema = client.get("/openapi.json").json()["components"]["schemas"]["BestOut"]
    assert schema["properties"]["rows"]["items"]["prefixItems"][0]["type"] == "integer"
