"""Durable storage of evolution runs: the :class:`RunStore` interface and its records.

One store holds every run of a service: its request, its status, one row per completed
generation, the evolution state to resume from and the best gait found so far.
Implementations: :class:`~hormodular.evolve.service.sqlstore.SqlRunStore` (SQLite or
PostgreSQL, durable) and :class:`~hormodular.evolve.service.memstore.MemoryRunStore` (one
process, nothing survives it).
"""

from __future__ import annotations

import os
import socket
import uuid
from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from hormodular.errors import HormodularError
from hormodular.evolve.runner import GenerationRecord

#: Run statuses. ``queued`` and ``running`` are unfinished; the other three are final.
QUEUED, RUNNING, DONE, FAILED, CANCELLED = "queued", "running", "done", "failed", "cancelled"
FINAL_STATUSES = frozenset({DONE, FAILED, CANCELLED})
STATUSES = (QUEUED, RUNNING, DONE, FAILED, CANCELLED)


class StoreError(HormodularError):
    """The database URL is unusable or the database cannot be opened."""


class StoreUnavailable(StoreError):
    """The database cannot be reached right now (server down, restarting, connection lost).

    Transient: the same call may succeed later. Nothing was written, except that a write whose
    connection was lost while committing may have been committed.
    """


def new_owner_id() -> str:
    """An id naming this process as the owner of the runs it executes: ``host:pid:random``."""
    return f"{socket.gethostname()}:{os.getpid()}:{uuid.uuid4().hex[:8]}"


def new_run_id() -> str:
    """A fresh run id: 12 hexadecimal digits."""
    return uuid.uuid4().hex[:12]


def owner_is_dead(owner: str) -> bool:
    """True when ``owner`` names a process on this host that no longer exists."""
    host, _, rest = owner.partition(":")
    pid_text = rest.partition(":")[0]
    if host != socket.gethostname() or not pid_text.isdigit():
        return False
    try:
        os.kill(int(pid_text), 0)
    except ProcessLookupError:
        return True
    except PermissionError:
        return False
    return False


@dataclass(frozen=True)
class RunRecord:
    """One run as stored. Times are Unix seconds; speeds cm/s (``None`` until known).

    ``spec`` is the validated request (robot, optimizer, population, generations, time_s,
    seed, engine, bounds) as a JSON-able dict; ``generation`` counts completed generations.
    """

    id: str
    spec: dict[str, Any]
    robot_name: str
    status: str
    generation: int
    evaluations: int
    best_speed_cm_s: float | None
    mean_speed_cm_s: float | None
    created_at: float
    started_at: float | None
    finished_at: float | None
    wall_s: float
    error: str | None
    cancel_requested: bool
    owner: str | None
    heartbeat_at: float | None
    #: Evaluations re-run because the worker or node computing them was lost.
    retried_evaluations: int = 0

    @property
    def finished(self) -> bool:
        """True when the run is done, failed or cancelled."""
        return self.status in FINAL_STATUSES


class RunStore(ABC):
    """Where runs live. Implementations are thread-safe; returned records are immutable copies.

    Ownership: a service process claims a run (:meth:`claim_next`) and is then its only
    writer until it finishes or releases it, or its lease (refreshed by :meth:`heartbeat`)
    expires. Every write of a run checks the owner, so a run is never advanced by two
    processes. :meth:`commit_generation` is atomic: after a crash a run holds either all of a
    generation (history row, state, best gait) or none of it. Any method may raise
    :class:`StoreUnavailable` while the database cannot be reached.
    """

    #: What holds the runs: ``"sqlite"``, ``"postgresql"`` or ``"memory"`` (``/api/health``).
    backend: str

    @abstractmethod
    def create_run(
        self, spec: Mapping[str, Any], *, robot_name: str, robot_file: str | None = None
    ) -> RunRecord:
        """Store a new queued run; ``robot_file`` is the uploaded robot file's text, if any."""

    @abstractmethod
    def get_run(self, run_id: str) -> RunRecord | None:
        """The run, or ``None`` when no run has this id."""

    @abstractmethod
    def list_runs(self, *, limit: int = 200) -> list[RunRecord]:
        """The newest ``limit`` runs, newest first."""

    @abstractmethod
    def history(self, run_id: str, *, after: int = 0) -> list[GenerationRecord]:
        """Completed generations with number > ``after``, in order."""

    @abstractmethod
    def best(self, run_id: str) -> dict[str, Any] | None:
        """The best gait committed with the last generation, or ``None`` before the first."""

    @abstractmethod
    def state(self, run_id: str) -> dict[str, Any] | None:
        """The evolution state committed with the last generation, or ``None``."""

    @abstractmethod
    def robot_file(self, run_id: str) -> str | None:
        """The uploaded robot file's text, or ``None`` for a bundled robot."""

    @abstractmethod
    def claim_next(self, owner: str, *, lease_s: float) -> RunRecord | None:
        """Atomically take the oldest claimable run and mark it running for ``owner``.

        Claimable: queued, or running under an owner whose lease is older than ``lease_s``
        or who is a dead process on this host (an interrupted service).
        """

    @abstractmethod
    def heartbeat(self, owner: str) -> None:
        """Refresh the lease of every run ``owner`` is running."""

    @abstractmethod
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
        """Store one completed generation in one transaction.

        ``retried`` counts this generation's evaluations re-run after losing their worker
        or node (added to the run's ``retried_evaluations``; not part of the record).

        Returns False (and stores nothing) when ``owner`` no longer owns the run or the
        generation is not the next one.
        """

    @abstractmethod
    def finish(self, run_id: str, owner: str, status: str, *, error: str | None = None) -> bool:
        """Mark an owned run done/failed/cancelled; False when ``owner`` lost it."""

    @abstractmethod
    def release(self, run_id: str, owner: str) -> None:
        """Give an owned, unfinished run back to the queue (graceful shutdown)."""

    @abstractmethod
    def request_cancel(self, run_id: str) -> RunRecord | None:
        """Cancel a run: a queued one at once, a running one at its owner's next check."""

    @abstractmethod
    def cancel_requested(self, run_ids: Sequence[str]) -> set[str]:
        """The ids among ``run_ids`` whose cancellation was requested."""

    @abstractmethod
    def count_by_status(self) -> dict[str, int]:
        """How many runs have each status."""

    @abstractmethod
    def close(self) -> None:
        """Release the database connections."""
