"""The SQL :class:`~hormodular.evolve.service.store.RunStore`: SQLite (WAL) or PostgreSQL.

SQLite is the default (one file under the user's data directory, WAL journal); PostgreSQL
lets several service hosts share one database.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import platformdirs
from sqlalchemy import (
    BigInteger,
    Boolean,
    DefaultClause,
    Float,
    ForeignKey,
    Integer,
    String,
    Text,
    create_engine,
    event,
    func,
    inspect,
    or_,
    select,
    text,
    update,
)
from sqlalchemy.engine import Engine, make_url
from sqlalchemy.exc import ArgumentError, DBAPIError, InterfaceError, OperationalError
from sqlalchemy.orm import DeclarativeBase, Mapped, Session, mapped_column, sessionmaker

from hormodular.evolve.runner import GenerationRecord
from hormodular.evolve.service.store import (
    CANCELLED,
    FINAL_STATUSES,
    QUEUED,
    RUNNING,
    STATUSES,
    RunRecord,
    RunStore,
    StoreError,
    StoreUnavailable,
    new_run_id,
    owner_is_dead,
)


def default_database_url() -> str:
    """The embedded SQLite database under the user's data directory."""
    folder = Path(platformdirs.user_data_dir("hormodular"))
    return f"sqlite:///{folder / 'evolve-service.db'}"


def _finite_or_none(value: float | None) -> float | None:
    # SQLite stores NaN as NULL and JSON has no NaN: a failed score is reported as null.
    if value is None or not math.isfinite(value):
        return None
    return float(value)


class _Base(DeclarativeBase):
    pass


class _Run(_Base):
    __tablename__ = "evolve_runs"

    id: Mapped[str] = mapped_column(String(32), primary_key=True)
    spec: Mapped[str] = mapped_column(Text)
    robot_name: Mapped[str] = mapped_column(String(200))
    status: Mapped[str] = mapped_column(String(16), index=True)
    generation: Mapped[int] = mapped_column(Integer, default=0)
    evaluations: Mapped[int] = mapped_column(Integer, default=0)
    best_speed_cm_s: Mapped[float | None] = mapped_column(Float, nullable=True)
    mean_speed_cm_s: Mapped[float | None] = mapped_column(Float, nullable=True)
    created_at: Mapped[float] = mapped_column(Float, index=True)
    started_at: Mapped[float | None] = mapped_column(Float, nullable=True)
    finished_at: Mapped[float | None] = mapped_column(Float, nullable=True)
    wall_s: Mapped[float] = mapped_column(Float, default=0.0)
    error: Mapped[str | None] = mapped_column(Text, nullable=True)
    cancel_requested: Mapped[bool] = mapped_column(Boolean, default=False)
    owner: Mapped[str | None] = mapped_column(String(200), nullable=True)
    heartbeat_at: Mapped[float | None] = mapped_column(Float, nullable=True)
    retried_evaluations: Mapped[int] = mapped_column(Integer, default=0, server_default="0")


class _Payload(_Base):
    """The large per-run texts, kept apart so that listing runs stays cheap."""

    __tablename__ = "evolve_run_payloads"

    run_id: Mapped[str] = mapped_column(ForeignKey("evolve_runs.id"), primary_key=True)
    robot_file: Mapped[str | None] = mapped_column(Text, nullable=True)
    state: Mapped[str | None] = mapped_column(Text, nullable=True)
    best: Mapped[str | None] = mapped_column(Text, nullable=True)


class _Generation(_Base):
    __tablename__ = "evolve_generations"

    run_id: Mapped[str] = mapped_column(ForeignKey("evolve_runs.id"), primary_key=True)
    generation: Mapped[int] = mapped_column(Integer, primary_key=True)
    evaluations: Mapped[int] = mapped_column(Integer)
    best_cm_s: Mapped[float | None] = mapped_column(Float, nullable=True)
    mean_cm_s: Mapped[float | None] = mapped_column(Float, nullable=True)
    worst_cm_s: Mapped[float | None] = mapped_column(Float, nullable=True)
    wall_s: Mapped[float] = mapped_column(Float)
    created_at: Mapped[float] = mapped_column(Float)
    failed: Mapped[int] = mapped_column(Integer, default=0)
    # 32-bit unsigned: a BIGINT in PostgreSQL. NULL in nominal runs and older databases.
    worlds_seed: Mapped[int | None] = mapped_column(BigInteger, nullable=True)
    generation_best_cm_s: Mapped[float | None] = mapped_column(Float, nullable=True)


def _record(run: _Run) -> RunRecord:
    return RunRecord(
        id=run.id,
        spec=json.loads(run.spec),
        robot_name=run.robot_name,
        status=run.status,
        generation=run.generation,
        evaluations=run.evaluations,
        best_speed_cm_s=run.best_speed_cm_s,
        mean_speed_cm_s=run.mean_speed_cm_s,
        created_at=run.created_at,
        started_at=run.started_at,
        finished_at=run.finished_at,
        wall_s=run.wall_s,
        error=run.error,
        cancel_requested=bool(run.cancel_requested),
        owner=run.owner,
        heartbeat_at=run.heartbeat_at,
        retried_evaluations=int(run.retried_evaluations or 0),
    )


def _add_missing_columns(engine: Engine) -> None:
    """Add the columns newer versions declare to tables an older version created."""
    present = inspect(engine)
    with engine.begin() as connection:
        for table in _Base.metadata.sorted_tables:
            have = {column["name"] for column in present.get_columns(table.name)}
            for column in table.columns:
                if column.name in have:
                    continue
                kind = column.type.compile(dialect=engine.dialect)
                server_default = column.server_default
                default = server_default.arg if isinstance(server_default, DefaultClause) else None
                clause = f" NOT NULL DEFAULT {default}" if default is not None else ""
                connection.execute(
                    text(f'ALTER TABLE {table.name} ADD COLUMN "{column.name}" {kind}{clause}')
                )


def normalise_database_url(url: str) -> str:
    """Accept ``sqlite:///PATH`` and ``postgresql://...``; pick the psycopg 3 driver.

    Raises:
        StoreError: for any other scheme or an unparsable URL.
    """
    try:
        parsed = make_url(url)
    except ArgumentError as error:
        raise StoreError(f"not a database URL: {error}", field="--db") from None
    backend = parsed.get_backend_name()
    if backend == "sqlite":
        return url
    if backend == "postgresql":
        return parsed.set(drivername="postgresql+psycopg").render_as_string(hide_password=False)
    raise StoreError(
        f"unsupported database {backend!r}; use sqlite:///PATH or postgresql://...",
        field="--db",
    )


def _sqlite_engine(url: str) -> Engine:
    path = make_url(url).database
    if path and path != ":memory:":
        Path(path).expanduser().parent.mkdir(parents=True, exist_ok=True)
    engine = create_engine(
        url, connect_args={"check_same_thread": False, "timeout": 30.0}, pool_size=8
    )

    @event.listens_for(engine, "connect")
    def _configure(dbapi_connection: Any, _record: Any) -> None:
        # pysqlite's own BEGIN handling defers locks until the first write, so two writers
        # can both read and then deadlock ("database is locked"). We issue BEGIN ourselves.
        dbapi_connection.isolation_level = None
        cursor = dbapi_connection.cursor()
        cursor.execute("PRAGMA journal_mode=WAL")
        cursor.execute("PRAGMA synchronous=FULL")
        cursor.execute("PRAGMA busy_timeout=30000")
        cursor.execute("PRAGMA foreign_keys=ON")
        cursor.close()

    @event.listens_for(engine, "begin")
    def _begin(connection: Any) -> None:
        # Writers take the write lock up front (waiting up to busy_timeout); readers do not
        # block anyone: WAL lets them read the last committed state.
        writes = connection.get_execution_options().get("hormodular_write", False)
        connection.exec_driver_sql("BEGIN IMMEDIATE" if writes else "BEGIN")

    return engine


@contextmanager
def _unavailable_as_error() -> Iterator[None]:
    """Turn a lost or refused database connection into :class:`StoreUnavailable`.

    ``OperationalError`` is what psycopg raises when the server is down or restarting (and
    SQLite when its file stays locked); ``InterfaceError`` a connection closed under us.
    """
    try:
        yield
    except (OperationalError, InterfaceError) as error:
        reason = str(error.orig or error).strip().splitlines()[0]
        raise StoreUnavailable(f"the database is unavailable: {reason}", field="--db") from error
    except DBAPIError as error:
        if not error.connection_invalidated:
            raise
        raise StoreUnavailable("the database connection was lost", field="--db") from error


class SqlRunStore(RunStore):
    """:class:`RunStore` on SQLAlchemy 2: SQLite (WAL) or PostgreSQL (psycopg 3).

    Args:
        url: ``sqlite:///PATH`` or ``postgresql://user@host:port/db``; tables are created
            when missing.
    """

    def __init__(self, url: str):
        self.url = normalise_database_url(url)
        self.backend = make_url(self.url).get_backend_name()
        try:
            if self.backend == "sqlite":
                self._engine = _sqlite_engine(self.url)
            else:
                self._engine = create_engine(self.url, pool_pre_ping=True, pool_size=8)
            _Base.metadata.create_all(self._engine)
            _add_missing_columns(self._engine)
        except Exception as error:
            raise StoreError(f"cannot open the database: {error}", field="--db") from None
        self._read = sessionmaker(self._engine, expire_on_commit=False)
        self._write = sessionmaker(
            self._engine.execution_options(hormodular_write=True), expire_on_commit=False
        )

    @contextmanager
    def _writing(self) -> Iterator[Session]:
        with _unavailable_as_error(), self._write() as session, session.begin():
            yield session

    @contextmanager
    def _reading(self) -> Iterator[Session]:
        with _unavailable_as_error(), self._read() as session, session.begin():
            yield session

    def create_run(
        self, spec: Mapping[str, Any], *, robot_name: str, robot_file: str | None = None
    ) -> RunRecord:
        """See :meth:`RunStore.create_run`."""
        run = _Run(
            id=new_run_id(),
            spec=json.dumps(dict(spec)),
            robot_name=robot_name,
            status=QUEUED,
            generation=0,
            evaluations=0,
            created_at=time.time(),
            wall_s=0.0,
            cancel_requested=False,
            retried_evaluations=0,
        )
        with self._writing() as session:
            session.add(run)
            session.flush()
            session.add(_Payload(run_id=run.id, robot_file=robot_file))
        return _record(run)

    def get_run(self, run_id: str) -> RunRecord | None:
        """See :meth:`RunStore.get_run`."""
        with self._reading() as session:
            run = session.get(_Run, run_id)
            return _record(run) if run is not None else None

    def list_runs(self, *, limit: int = 200) -> list[RunRecord]:
        """See :meth:`RunStore.list_runs`."""
        with self._reading() as session:
            query = select(_Run).order_by(_Run.created_at.desc(), _Run.id).limit(limit)
            return [_record(run) for run in session.scalars(query)]

    def history(self, run_id: str, *, after: int = 0) -> list[GenerationRecord]:
        """See :meth:`RunStore.history`."""
        query = (
            select(_Generation)
            .where(_Generation.run_id == run_id, _Generation.generation > after)
            .order_by(_Generation.generation)
        )
        with self._reading() as session:
            return [
                GenerationRecord(
                    generation=row.generation,
                    evaluations=row.evaluations,
                    best_cm_s=row.best_cm_s,
                    mean_cm_s=row.mean_cm_s,
                    worst_cm_s=row.worst_cm_s,
                    wall_s=row.wall_s,
                    generation_best_cm_s=row.generation_best_cm_s,
                    failed=row.failed,
                    worlds_seed=row.worlds_seed,
                )
                for row in session.scalars(query)
            ]

    def _payload_field(self, run_id: str, name: str) -> str | None:
        with self._reading() as session:
            payload = session.get(_Payload, run_id)
            return getattr(payload, name) if payload is not None else None

    def best(self, run_id: str) -> dict[str, Any] | None:
        """See :meth:`RunStore.best`."""
        text = self._payload_field(run_id, "best")
        return json.loads(text) if text else None

    def state(self, run_id: str) -> dict[str, Any] | None:
        """See :meth:`RunStore.state`."""
        text = self._payload_field(run_id, "state")
        return json.loads(text) if text else None

    def robot_file(self, run_id: str) -> str | None:
        """See :meth:`RunStore.robot_file`."""
        return self._payload_field(run_id, "robot_file")

    def claim_next(self, owner: str, *, lease_s: float) -> RunRecord | None:
        """See :meth:`RunStore.claim_next`."""
        now = time.time()

        def claimable(status: str, run_owner: str | None, heartbeat_at: float | None) -> bool:
            if status == QUEUED:
                return True
            if run_owner == owner:
                return False  # our own run, being executed right now
            stale = heartbeat_at is None or heartbeat_at < now - lease_s
            return stale or bool(run_owner and owner_is_dead(run_owner))

        candidates_query = (
            select(_Run.id, _Run.status, _Run.owner, _Run.heartbeat_at)
            .where(or_(_Run.status == QUEUED, _Run.status == RUNNING))
            .order_by(_Run.created_at, _Run.id)
        )
        with self._reading() as session:
            candidates = session.execute(candidates_query).all()
        for run_id, status, run_owner, heartbeat_at in candidates:
            if not claimable(status, run_owner, heartbeat_at):
                continue
            # Lock one row at a time; SKIP LOCKED lets several PostgreSQL hosts claim at
            # once without waiting on each other (SQLite's BEGIN IMMEDIATE serialises).
            with self._writing() as session:
                run = session.scalars(
                    select(_Run).where(_Run.id == run_id).with_for_update(skip_locked=True)
                ).first()
                if run is None or not claimable(run.status, run.owner, run.heartbeat_at):
                    continue  # taken meanwhile, or held by another host
                if run.cancel_requested:
                    run.status, run.finished_at, run.owner = CANCELLED, now, None
                    continue
                run.status = RUNNING
                run.owner = owner
                run.heartbeat_at = now
                run.started_at = run.started_at or now
                session.flush()
                return _record(run)
        return None

    def heartbeat(self, owner: str) -> None:
        """See :meth:`RunStore.heartbeat`."""
        with self._writing() as session:
            session.execute(
                update(_Run)
                .where(_Run.owner == owner, _Run.status == RUNNING)
                .values(heartbeat_at=time.time())
            )

    def commit_generation(
        self,
        run_id: str,
        owner: str,
        *,
        record: GenerationRecord,
        retried: int = 0,
        state: Mapping[str, Any],
        best: Mapping[str, Any] | None,
    ) -> bool:
        """See :meth:`RunStore.commit_generation`."""
        with self._writing() as session:
            run = session.get(_Run, run_id, with_for_update=True)
            if run is None or run.owner != owner or run.status != RUNNING:
                return False
            if record.generation != run.generation + 1:
                return False
            session.add(
                _Generation(
                    run_id=run_id,
                    generation=record.generation,
                    evaluations=record.evaluations,
                    best_cm_s=_finite_or_none(record.best_cm_s),
                    mean_cm_s=_finite_or_none(record.mean_cm_s),
                    worst_cm_s=_finite_or_none(record.worst_cm_s),
                    wall_s=record.wall_s,
                    created_at=time.time(),
                    failed=record.failed,
                    generation_best_cm_s=_finite_or_none(record.generation_best_cm_s),
                    worlds_seed=record.worlds_seed,
                )
            )
            payload = session.get(_Payload, run_id)
            if payload is None:
                payload = _Payload(run_id=run_id)
                session.add(payload)
            payload.state = json.dumps(dict(state))
            if best is not None:
                payload.best = json.dumps(dict(best))
            run.generation = record.generation
            run.evaluations = record.evaluations
            best_speed = best.get("speed_cm_s") if best is not None else None
            run.best_speed_cm_s = _finite_or_none(best_speed)
            run.mean_speed_cm_s = _finite_or_none(record.mean_cm_s)
            run.wall_s = record.wall_s
            run.retried_evaluations = (run.retried_evaluations or 0) + retried
            run.heartbeat_at = time.time()
        return True

    def finish(self, run_id: str, owner: str, status: str, *, error: str | None = None) -> bool:
        """See :meth:`RunStore.finish`."""
        if status not in FINAL_STATUSES:
            raise ValueError(f"not a final status: {status!r}")
        with self._writing() as session:
            run = session.get(_Run, run_id, with_for_update=True)
            if run is None or run.owner != owner or run.status != RUNNING:
                return False
            run.status, run.error, run.finished_at = status, error, time.time()
            run.owner = None
        return True

    def release(self, run_id: str, owner: str) -> None:
        """See :meth:`RunStore.release`."""
        with self._writing() as session:
            session.execute(
                update(_Run)
                .where(_Run.id == run_id, _Run.owner == owner, _Run.status == RUNNING)
                .values(status=QUEUED, owner=None, heartbeat_at=None)
            )

    def request_cancel(self, run_id: str) -> RunRecord | None:
        """See :meth:`RunStore.request_cancel`."""
        with self._writing() as session:
            run = session.get(_Run, run_id, with_for_update=True)
            if run is None:
                return None
            if run.status == QUEUED:
                run.status, run.finished_at = CANCELLED, time.time()
            elif run.status == RUNNING:
                run.cancel_requested = True
            session.flush()
            return _record(run)

    def cancel_requested(self, run_ids: Sequence[str]) -> set[str]:
        """See :meth:`RunStore.cancel_requested`."""
        if not run_ids:
            return set()
        query = select(_Run.id).where(_Run.id.in_(list(run_ids)), _Run.cancel_requested)
        with self._reading() as session:
            return set(session.scalars(query))

    def count_by_status(self) -> dict[str, int]:
        """See :meth:`RunStore.count_by_status`."""
        counts = dict.fromkeys(STATUSES, 0)
        query = select(_Run.status, func.count()).group_by(_Run.status)
        with self._reading() as session:
            for status, count in session.execute(query):
                counts[status] = int(count)
        return counts

    def close(self) -> None:
        """See :meth:`RunStore.close`."""
        self._engine.dispose()
