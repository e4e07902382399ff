"""The evolve HTTP service: FastAPI routes over a :class:`RunStore` and a :class:`Scheduler`.

Routes are thin: they validate, call the store, and shape the answer. Everything with a
lifetime (database engine, worker pool or Ray connection, scheduler threads) is created in
the app's lifespan from :class:`ServiceSettings`, never at import.
"""

from __future__ import annotations

import asyncio
import json
import logging
import secrets
from collections.abc import AsyncIterator, Callable
from contextlib import asynccontextmanager
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath
from typing import Annotated, Any, Literal, cast

import platformdirs
from fastapi import APIRouter, Depends, FastAPI, Header, HTTPException, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import FileResponse, JSONResponse, PlainTextResponse, Response
from fastapi.security import HTTPAuthorizationCredentials, HTTPBearer
from fastapi.sse import EventSourceResponse, ServerSentEvent
from fastapi.staticfiles import StaticFiles
from fastapi_offline import FastAPIOffline
from pydantic import ValidationError
from starlette.concurrency import run_in_threadpool

from hormodular.cad import builtin_pcbs, builtin_servos
from hormodular.errors import HormodularError
from hormodular.evolve.executor import Executor, ResilientProcessPool
from hormodular.evolve.raydriver import SupervisedRayExecutor
from hormodular.evolve.runner import GenerationRecord, RunSpec
from hormodular.evolve.service.memstore import MEMORY_URL, MemoryRunStore
from hormodular.evolve.service.readcache import GenerationViews, RunWatch, View
from hormodular.evolve.service.scheduler import Scheduler, materialise_robot
from hormodular.evolve.service.schemas import (
    BestOut,
    Health,
    ReplayOut,
    RunDetail,
    RunStatus,
    RunSummary,
    RunTimings,
)
from hormodular.evolve.service.sqlstore import SqlRunStore
from hormodular.evolve.service.store import (
    FINAL_STATUSES,
    RunRecord,
    RunStore,
    StoreUnavailable,
)
from hormodular.inputs import problems_of
from hormodular.robots import bundled_robot_names, robot_from_bytes, robot_to_yaml
from hormodular.sim.viewer import STATIC_DIR as VIEWER_STATIC_DIR
from hormodular.sim.viewer import viewer_meshes

log = logging.getLogger("hormodular.evolve")

STATIC_DIR = Path(__file__).parent / "static"


@dataclass(frozen=True)
class ServiceSettings:
    """Everything ``hormodular evolve serve`` can be told.

    Budget limits bound what one request may cost: ``population × generations × time_s``
    simulated seconds at most ``max_budget_s`` (the thesis' run is 40 × 16 × 30 = 19 200 s).
    """

    db_url: str
    executor: Literal["local", "ray"] = "local"
    ray_address: str | None = None
    workers: int | None = None
    token: str | None = None
    max_runs: int = 2
    max_upload_bytes: int = 256 * 1024
    max_population: int = 400
    max_generations: int = 500
    max_time_s: float = 120.0
    max_budget_s: float = 40 * 16 * 30 * 4
    robots_dir: Path = field(
        default_factory=lambda: Path(platformdirs.user_cache_dir("hormodular")) / "robots"
    )
    lease_s: float = 30.0
    events_poll_s: float = 0.5


class ServiceError(HormodularError):
    """The service was asked to start in an unsafe or impossible way."""


# -- application state ---------------------------------------------------------------------
@dataclass
class ServiceContext:
    """What the routes need, built in the lifespan."""

    settings: ServiceSettings
    store: RunStore
    scheduler: Scheduler
    executor: Executor
    backend: str
    watch: RunWatch
    views: GenerationViews


def open_store(url: str) -> RunStore:
    """The store named by ``--db``: :data:`MEMORY_URL` or an SQL database URL."""
    return MemoryRunStore() if url == MEMORY_URL else SqlRunStore(url)


def make_executor(settings: ServiceSettings) -> Executor:
    """The shared evaluation executor named by the settings."""
    if settings.executor == "ray":
        return SupervisedRayExecutor(settings.ray_address, workers=settings.workers)
    return ResilientProcessPool(settings.workers)


def create_app(
    settings: ServiceSettings,
    *,
    executor_factory: Callable[[ServiceSettings], Executor] = make_executor,
    scheduler_options: dict[str, Any] | None = None,
) -> FastAPI:
    """Build the FastAPI application; nothing is opened until the app starts."""

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        store = open_store(settings.db_url)
        executor = executor_factory(settings)
        scheduler = Scheduler(
            store,
            executor,
            max_runs=settings.max_runs,
            robots_dir=settings.robots_dir,
            lease_s=settings.lease_s,
            **(scheduler_options or {}),
        )
        warm_up = getattr(executor, "warm_up", None)
        if warm_up is not None and settings.max_runs > 0:
            warm_up()  # workers boot while the server starts, not during the first run
        scheduler.start()
        app.state.service = ServiceContext(
            settings,
            store,
            scheduler,
            executor,
            backend=store.backend,
            watch=RunWatch(store, settings.events_poll_s),
            views=GenerationViews(store),
        )
        try:
            yield
        finally:
            await run_in_threadpool(scheduler.stop)
            await run_in_threadpool(executor.close)
            store.close()

    # FastAPI's own /docs and /redoc load Swagger UI and ReDoc from a CDN (blank offline);
    # fastapi-offline serves the same pages with the assets it ships, under /docs-assets.
    app = FastAPIOffline(
        title="hormodular evolve service",
        summary="Persistent, resumable gait-evolution runs",
        version="1",
        lifespan=lifespan,
        max_body_size=settings.max_upload_bytes + 64 * 1024,
        static_url="/docs-assets",
    )
    app.include_router(_api_router())
    app.add_exception_handler(StoreUnavailable, _store_unavailable)
    # Before /static, which would otherwise take /static/viewer/... too.
    # The 3-D viewer's scripts (three.js bundle, viewer) are those of ``sim view`` pages.
    app.mount("/static/viewer", StaticFiles(directory=VIEWER_STATIC_DIR), name="viewer")
    app.mount("/static", StaticFiles(directory=STATIC_DIR), name="static")
    generate_openapi = app.openapi

    def openapi() -> dict[str, Any]:
        # POST /api/runs reads its body by hand (JSON or multipart), so FastAPI does not see
        # RunSpec: add its schema to the components the request body refers to.
        schema = generate_openapi()
        components = schema.setdefault("components", {}).setdefault("schemas", {})
        if "RunSpec" not in components:
            request = RunSpec.model_json_schema(ref_template="#/components/schemas/{model}")
            components.update(request.pop("$defs", {}))
            components["RunSpec"] = request
        return schema

    app.openapi = openapi  # type: ignore[method-assign]  # FastAPI's documented override

    @app.get("/", include_in_schema=False)
    def dashboard() -> FileResponse:
        return FileResponse(STATIC_DIR / "index.html")

    return app


async def _store_unavailable(request: Request, error: Exception) -> JSONResponse:
    """503 with ``Retry-After`` while the database cannot be reached (a restart, an outage)."""
    message = error.message if isinstance(error, StoreUnavailable) else str(error)
    return JSONResponse({"detail": message}, status_code=503, headers={"Retry-After": "5"})


# Dependencies that only read memory are ``async`` so that FastAPI does not send each of
# them through its thread pool (a thread hand-off per dependency costs latency under load).
async def context(request: Request) -> ServiceContext:
    """The running service (dependency)."""
    return request.app.state.service


Context = Annotated[ServiceContext, Depends(context)]
_bearer = HTTPBearer(auto_error=False, description="the --token given to the service")


async def require_token(
    service: Context,
    credentials: Annotated[HTTPAuthorizationCredentials | None, Depends(_bearer)],
) -> None:
    """401 unless the service has no token or the request carries ``Bearer <token>``."""
    expected = service.settings.token
    if expected is None:
        return
    given = credentials.credentials if credentials is not None else ""
    if not secrets.compare_digest(given.encode("utf-8"), expected.encode("utf-8")):
        raise HTTPException(
            401, "missing or wrong bearer token", headers={"WWW-Authenticate": "Bearer"}
        )


async def existing_run(run_id: str, service: Context) -> RunRecord:
    """The run named in the path, or 404 (the database read runs in a worker thread)."""
    run = await run_in_threadpool(service.store.get_run, run_id)
    if run is None:
        raise HTTPException(404, f"no run with id {run_id!r}")
    return run


Run = Annotated[RunRecord, Depends(existing_run)]


def invalid(field_name: str, message: str, value: Any = None) -> RequestValidationError:
    """A 422 in FastAPI's own format, naming ``body.<field_name>``."""
    return RequestValidationError(
        [
            {
                "type": "value_error",
                "loc": ("body", *field_name.split(".")),
                "msg": message,
                "input": value,
            }
        ]
    )


def summary(run: RunRecord) -> RunSummary:
    """The list view of a run."""
    return RunSummary(
        id=run.id,
        status=cast("RunStatus", run.status),  # pydantic checks the value
        robot=run.robot_name,
        optimizer=str(run.spec.get("optimizer")),
        population=int(run.spec.get("population", 0)),
        generation=run.generation,
        generations=int(run.spec.get("generations", 0)),
        evaluations=run.evaluations,
        best_speed_cm_s=run.best_speed_cm_s,
        mean_speed_cm_s=run.mean_speed_cm_s,
        created_at=run.created_at,
        error=run.error,
    )


def detail(run: RunRecord) -> RunDetail:
    """The full view of a run."""
    timings = RunTimings(
        created_at=run.created_at,
        started_at=run.started_at,
        finished_at=run.finished_at,
        wall_s=run.wall_s,
        wall_s_per_generation=run.wall_s / run.generation if run.generation else None,
        retried_evaluations=run.retried_evaluations,
    )
    spec = {k: v for k, v in run.spec.items() if k != "robot"} | {"robot": run.robot_name}
    return RunDetail(
        **summary(run).model_dump(),
        spec=spec,
        timings=timings,
        cancel_requested=run.cancel_requested,
    )


# -- creating runs -------------------------------------------------------------------------
async def _read_request(
    request: Request, settings: ServiceSettings
) -> tuple[dict[str, Any], bytes, str | None]:
    """The run request from a JSON body or a multipart form (fields + ``robot_file``).

    Returns:
        ``(fields, uploaded bytes, uploaded file name)``; the fields are validated as a
        :class:`RunSpec` by :func:`_create`.
    """
    content_type = request.headers.get("content-type", "")
    upload = b""
    filename: str | None = None
    if content_type.startswith("multipart/form-data"):
        form = await request.form(
            max_files=1, max_fields=20, max_part_size=settings.max_upload_bytes + 1
        )
        raw: dict[str, Any] = {}
        for key, value in form.multi_items():
            if key == "robot_file":
                if isinstance(value, str):
                    raise invalid("robot_file", "must be a file upload")
                upload = await value.read(settings.max_upload_bytes + 1)
                filename = value.filename
            elif key == "bounds" and isinstance(value, str) and value:
                try:
                    raw[key] = json.loads(value)
                except ValueError:
                    raise invalid("bounds", "not valid JSON", value) from None
            elif isinstance(value, str) and value != "":
                raw[key] = value
        await form.close()
        payload: Any = raw
    else:
        body = await request.body()
        try:
            payload = json.loads(body or b"{}")
        except ValueError:
            raise invalid("body", "not valid JSON") from None
    if len(upload) > settings.max_upload_bytes:
        raise HTTPException(413, f"robot file larger than {settings.max_upload_bytes} bytes")
    if not isinstance(payload, dict):
        raise invalid("body", "must be a JSON object of RunSpec fields")
    return payload, upload, filename


def _check_budget(body: RunSpec, settings: ServiceSettings) -> None:
    limits = (
        ("population", body.population, settings.max_population),
        ("generations", body.generations, settings.max_generations),
        ("time_s", body.time_s, settings.max_time_s),
    )
    for name, value, limit in limits:
        if value > limit:
            raise invalid(name, f"at most {limit} on this service", value)
    # A robust individual costs one episode per world; DE re-measures its members too.
    worlds = max(1, body.robust) * (2 if body.robust and body.optimizer == "de" else 1)
    budget = body.population * body.generations * body.time_s * worlds
    if budget > settings.max_budget_s:
        raise invalid(
            "budget",
            f"population × generations × time_s × episodes per individual = {budget:g} "
            "simulated s exceeds this "
            f"service's limit of {settings.max_budget_s:g} s",
            budget,
        )


def _upload_source(filename: str | None) -> str:
    """The name an upload's errors are reported under: its file name without folders."""
    name = PurePosixPath((filename or "").replace("\\", "/")).name
    printable = name.isprintable() and 0 < len(name) <= 100
    return name if printable else "robot_file"


def _parse_upload(data: bytes, filename: str | None) -> tuple[str, str]:
    """Validate an uploaded robot file; return ``(robot name, normalised YAML)``.

    The checks and messages are the CLI's for a file of the same name and bytes.
    """
    try:
        source = _upload_source(filename)
        robot = robot_from_bytes(
            data, source=source, default_name="uploaded-robot", suffix=PurePosixPath(source).suffix
        )
    except HormodularError as error:
        raise invalid("robot_file", error.message) from None
    return robot.name, robot_to_yaml(robot)


def _run_spec(fields: dict[str, Any], robot: str) -> RunSpec:
    """The request's :class:`RunSpec` (its robot chosen), or a 422 naming every bad field."""
    for key, known in (("servo", builtin_servos()), ("pcb", builtin_pcbs())):
        if key in fields and fields[key] not in known:
            raise invalid(key, f"this service builds only {', '.join(known)}", fields[key])
    try:
        return RunSpec.model_validate({**fields, "robot": robot})
    except ValidationError as error:
        raise RequestValidationError(
            [
                {"type": "value_error", "loc": ("body", *field.split(".")), "msg": problem}
                for field, problem in problems_of(error, RunSpec)
            ]
        ) from None
    except HormodularError as error:  # a bad field, or a robot/servo/board that makes no run
        value = fields.get(error.field) if error.field else None
        raise invalid(error.field or "body", error.problem, value) from None


def _create(
    fields: dict[str, Any], upload: bytes, filename: str | None, service: ServiceContext
) -> RunRecord:
    """Validate the request against the engine and store the run (runs in a thread)."""
    robot_yaml: str | None = None
    given = fields.get("robot")
    if upload:
        robot_name, robot_yaml = _parse_upload(upload, filename)
        robot = str(materialise_robot(robot_yaml, service.settings.robots_dir))
    elif given is None:
        raise invalid("robot", "give a bundled robot name or upload a robot_file")
    elif given not in bundled_robot_names():
        names = ", ".join(bundled_robot_names())
        raise invalid("robot", f"unknown robot {given!r}; bundled robots: {names}", given)
    else:
        robot_name = robot = str(given)
    spec = _run_spec(fields, robot)
    _check_budget(spec, service.settings)
    spec_data = spec.to_dict()
    if robot_yaml is not None:
        spec_data["robot"] = robot_name  # the server-side path is chosen again at run time
    return service.store.create_run(spec_data, robot_name=robot_name, robot_file=robot_yaml)


# -- routes --------------------------------------------------------------------------------
def _api_router() -> APIRouter:
    router = APIRouter(prefix="/api", dependencies=[Depends(require_token)])
    responses: dict[int | str, dict[str, Any]] = {
        401: {"description": "missing or wrong bearer token"},
        404: {"description": "no run with this id"},
    }

    @router.get("/health", response_model=Health)
    def health(service: Context) -> Health:
        """Liveness plus the run counts by status."""
        executor_up = service.executor.available()
        return Health(
            status="ok" if executor_up else "degraded",
            database=service.backend,
            executor=service.settings.executor,
            executor_up=executor_up,
            workers=service.executor.workers,
            max_runs=service.settings.max_runs,
            active_runs=len(service.scheduler.active_run_ids()),
            runs=service.store.count_by_status(),
        )

    @router.get("/robots", response_model=list[str])
    def robots() -> list[str]:
        """Bundled robot names a run may use."""
        return bundled_robot_names()

    @router.post(
        "/runs",
        status_code=201,
        response_model=RunSummary,
        responses={413: {"description": "robot file too large"}, 422: {}},
        openapi_extra={
            "requestBody": {
                "required": True,
                "content": {
                    "application/json": {"schema": {"$ref": "#/components/schemas/RunSpec"}},
                    "multipart/form-data": {
                        "schema": {
                            "type": "object",
                            "description": "the RunSpec fields as form fields "
                            "(bounds as JSON) plus an uploaded robot file (YAML or XML)",
                            "properties": {"robot_file": {"type": "string", "format": "binary"}},
                        }
                    },
                },
            }
        },
    )
    async def create_run(request: Request, service: Context) -> RunSummary:
        """Queue a run: a JSON :class:`RunSpec`, or its fields as a form with a ``robot_file``."""
        body, upload, filename = await _read_request(request, service.settings)
        run = await run_in_threadpool(_create, body, upload, filename, service)
        service.scheduler.wake()
        return summary(run)

    @router.get("/runs", response_model=list[RunSummary])
    def list_runs(service: Context) -> list[RunSummary]:
        """Every run, newest first."""
        return [summary(run) for run in service.store.list_runs()]

    @router.get("/runs/{run_id}", response_model=RunDetail, responses=responses)
    async def get_run(run: Run) -> RunDetail:
        """Status, progress, best and mean speed, timings."""
        return detail(run)

    @router.get(
        "/runs/{run_id}/history", response_model=list[GenerationRecord], responses=responses
    )
    async def history(run: Run, service: Context) -> Response:
        """One record per completed generation (the lines of ``history.jsonl``)."""
        view = await service.views.history(run)
        return Response(view.body, media_type="application/json")

    async def _best(run: RunRecord, service: ServiceContext) -> View[BestOut]:
        view = await service.views.best(run)
        if view.value is None:
            raise HTTPException(404, f"run {run.id!r} has no completed generation yet")
        return cast("View[BestOut]", view)

    @router.get("/runs/{run_id}/best", response_model=BestOut, responses=responses)
    async def best(run: Run, service: Context) -> Response:
        """The best gait so far, its parameters and its trajectory."""
        view = await _best(run, service)
        return Response(view.body, media_type="application/json")

    @router.get("/runs/{run_id}/replay", response_model=ReplayOut, responses=responses)
    def replay(run: Run, service: Context) -> ReplayOut:
        """The best gait replayed in 3-D: recorded when the best gait changed."""
        stored = service.store.best(run.id)
        if stored is None:
            raise HTTPException(404, f"run {run.id!r} has no completed generation yet")
        if stored.get("replay") is None:
            raise HTTPException(404, f"run {run.id!r} has no 3-D replay of its best gait yet")
        replayed = stored["replay"]
        model = {**replayed["tree"], **viewer_meshes(replayed["tree"]["servo"])}
        return ReplayOut(model=model, recording=replayed["recording"])

    @router.get("/runs/{run_id}/gait-table", response_class=PlainTextResponse, responses=responses)
    async def gait_table(run: Run, service: Context) -> PlainTextResponse:
        """The best gait table (text the controller reads: ``ID A O PHI``)."""
        return PlainTextResponse((await _best(run, service)).value.gait_table)

    @router.get("/runs/{run_id}/frequency", response_class=PlainTextResponse, responses=responses)
    async def frequency(run: Run, service: Context) -> PlainTextResponse:
        """The best frequency table (text the controller reads: ``configurationID Hz``)."""
        return PlainTextResponse((await _best(run, service)).value.frequency_table)

    @router.post("/runs/{run_id}/cancel", response_model=RunSummary, responses=responses)
    def cancel(run: Run, service: Context) -> RunSummary:
        """Cancel a queued run now, a running one after its current evaluations."""
        if run.finished:
            raise HTTPException(409, f"run {run.id!r} is already {run.status}")
        cancelled = service.store.request_cancel(run.id)
        assert cancelled is not None
        return summary(cancelled)

    @router.get("/runs/{run_id}/events", response_class=EventSourceResponse, responses=responses)
    async def events(
        run: Run,
        service: Context,
        last_event_id: Annotated[str | None, Header()] = None,
    ) -> AsyncIterator[ServerSentEvent]:
        """Server-sent events: ``generation`` (one per generation), then ``end``.

        Reconnecting with ``Last-Event-ID: N`` continues after generation N.
        """
        after = int(last_event_id) if last_event_id and last_event_id.isdigit() else 0
        while True:
            current = await service.watch.run(run.id)
            if current is None:
                yield ServerSentEvent(event="end", data=None)
                return
            final = current.status in FINAL_STATUSES
            if current.generation > after or final:
                # A final record means every generation is committed: this read gets the rest.
                history = await service.views.history(current)
                for row in (row for row in history.value if row.generation > after):
                    yield ServerSentEvent(
                        event="generation", id=str(row.generation), data=row.to_dict()
                    )
                    after = row.generation
            if final:
                yield ServerSentEvent(event="end", data=summary(current).model_dump())
                return
            await asyncio.sleep(service.settings.events_poll_s)

    return router
