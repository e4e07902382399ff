"""The in-memory :class:`~hormodular.evolve.service.store.RunStore`: one process, no database.

For tests, demonstrations and a throw-away service (``--db memory://``): everything lives in
this process and is gone when it ends, so a run cannot resume after a restart. Behaves as the
SQL store in every other respect (the same contract tests run on both).
"""

from __future__ import annotations

import copy
import dataclasses
import math
import threading
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from hormodular.evolve.runner import GenerationRecord
from hormodular.evolve.service.store import (
    CANCELLED,
    FINAL_STATUSES,
    QUEUED,
    RUNNING,
    STATUSES,
    RunRecord,
    RunStore,
    new_run_id,
    owner_is_dead,
)

#: The ``--db`` value that selects this store.
MEMORY_URL = "memory://"


def _finite(value: float | None) -> float | None:
    # As the SQL store: a failed score (NaN) reads back as None.
    return float(value) if value is not None and math.isfinite(value) else None


@dataclass
class _Entry:
    record: RunRecord
    robot_file: str | None
    state: dict[str, Any] | None = None
    best: dict[str, Any] | None = None
    generations: list[GenerationRecord] = field(default_factory=list)


class MemoryRunStore(RunStore):
    """:class:`RunStore` in a dictionary guarded by one lock (thread-safe, one process).

    Stored and returned mappings are deep copies, so a caller never shares state with the store.
    """

    backend = "memory"

    def __init__(self) -> None:
        self._runs: dict[str, _Entry] = {}
        self._lock = threading.Lock()

    def _set(self, entry: _Entry, **changes: Any) -> RunRecord:
        entry.record = dataclasses.replace(entry.record, **changes)
        return entry.record

    def create_run(
        self, spec: Mapping[str, Any], *, robot_name: str, robot_file: str | None = None
    ) -> RunRecord:
        """See :meth:`RunStore.create_run`."""
        record = RunRecord(
            id=new_run_id(),
            spec=copy.deepcopy(dict(spec)),
            robot_name=robot_name,
            status=QUEUED,
            generation=0,
            evaluations=0,
            best_speed_cm_s=None,
            mean_speed_cm_s=None,
            created_at=time.time(),
            started_at=None,
            finished_at=None,
            wall_s=0.0,
            error=None,
            cancel_requested=False,
            owner=None,
            heartbeat_at=None,
        )
        with self._lock:
            self._runs[record.id] = _Entry(record, robot_file)
        return copy.deepcopy(record)

    def get_run(self, run_id: str) -> RunRecord | None:
        """See :meth:`RunStore.get_run`."""
        with self._lock:
            entry = self._runs.get(run_id)
            return copy.deepcopy(entry.record) if entry is not None else None

    def list_runs(self, *, limit: int = 200) -> list[RunRecord]:
        """See :meth:`RunStore.list_runs`."""
        with self._lock:
            records = [entry.record for entry in self._runs.values()]
        records.sort(key=lambda run: run.id)
        records.sort(key=lambda run: run.created_at, reverse=True)  # stable: ties by id
        return copy.deepcopy(records[:limit])

    def history(self, run_id: str, *, after: int = 0) -> list[GenerationRecord]:
        """See :meth:`RunStore.history`."""
        with self._lock:
            entry = self._runs.get(run_id)
            rows = list(entry.generations) if entry is not None else []
        return [row for row in rows if row.generation > after]

    def best(self, run_id: str) -> dict[str, Any] | None:
        """See :meth:`RunStore.best`."""
        with self._lock:
            entry = self._runs.get(run_id)
            return copy.deepcopy(entry.best) if entry is not None else None

    def state(self, run_id: str) -> dict[str, Any] | None:
        """See :meth:`RunStore.state`."""
        with self._lock:
            entry = self._runs.get(run_id)
            return copy.deepcopy(entry.state) if entry is not None else None

    def robot_file(self, run_id: str) -> str | None:
        """See :meth:`RunStore.robot_file`."""
        with self._lock:
            entry = self._runs.get(run_id)
            return entry.robot_file if entry is not None else None

    def claim_next(self, owner: str, *, lease_s: float) -> RunRecord | None:
        """See :meth:`RunStore.claim_next`."""
        now = time.time()
        with self._lock:
            entries = sorted(self._runs.values(), key=lambda e: (e.record.created_at, e.record.id))
            for entry in entries:
                run = entry.record
                if run.status == RUNNING:
                    if run.owner == owner:
                        continue  # our own run, being executed right now
                    stale = run.heartbeat_at is None or run.heartbeat_at < now - lease_s
                    if not (stale or (run.owner and owner_is_dead(run.owner))):
                        continue
                elif run.status != QUEUED:
                    continue
                if run.cancel_requested:
                    self._set(entry, status=CANCELLED, finished_at=now, owner=None)
                    continue
                claimed = self._set(
                    entry,
                    status=RUNNING,
                    owner=owner,
                    heartbeat_at=now,
                    started_at=run.started_at or now,
                )
                return copy.deepcopy(claimed)
        return None

    def heartbeat(self, owner: str) -> None:
        """See :meth:`RunStore.heartbeat`."""
        now = time.time()
        with self._lock:
            for entry in self._runs.values():
                if entry.record.owner == owner and entry.record.status == RUNNING:
                    self._set(entry, heartbeat_at=now)

    def _owned(self, run_id: str, owner: str) -> _Entry | None:
        entry = self._runs.get(run_id)
        if entry is None or entry.record.owner != owner or entry.record.status != RUNNING:
            return None
        return entry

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
        with self._lock:
            entry = self._owned(run_id, owner)
            if entry is None or record.generation != entry.record.generation + 1:
                return False
            stored = record.model_copy(
                update={
                    "best_cm_s": _finite(record.best_cm_s),
                    "mean_cm_s": _finite(record.mean_cm_s),
                    "worst_cm_s": _finite(record.worst_cm_s),
                    "generation_best_cm_s": _finite(record.generation_best_cm_s),
                }
            )
            entry.generations.append(stored)
            entry.state = copy.deepcopy(dict(state))
            if best is not None:
                entry.best = copy.deepcopy(dict(best))
            best_speed = best.get("speed_cm_s") if best is not None else None
            self._set(
                entry,
                generation=record.generation,
                evaluations=record.evaluations,
                best_speed_cm_s=_finite(best_speed),
                mean_speed_cm_s=_finite(record.mean_cm_s),
                wall_s=record.wall_s,
                retried_evaluations=entry.record.retried_evaluations + retried,
                heartbeat_at=time.time(),
            )
        return True

    def finish(self, run_id: str, owner: str, status: str, *, error: str | None = None) -> bool:
        """See :meth:`RunStore.finish`."""
        if status not in FINAL_STATUSES:
            raise ValueError(f"not a final status: {status!r}")
        with self._lock:
            entry = self._owned(run_id, owner)
            if entry is None:
                return False
            self._set(entry, status=status, error=error, finished_at=time.time(), owner=None)
        return True

    def release(self, run_id: str, owner: str) -> None:
        """See :meth:`RunStore.release`."""
        with self._lock:
            entry = self._owned(run_id, owner)
            if entry is not None:
                self._set(entry, status=QUEUED, owner=None, heartbeat_at=None)

    def request_cancel(self, run_id: str) -> RunRecord | None:
        """See :meth:`RunStore.request_cancel`."""
        with self._lock:
            entry = self._runs.get(run_id)
            if entry is None:
                return None
            if entry.record.status == QUEUED:
                self._set(entry, status=CANCELLED, finished_at=time.time())
            elif entry.record.status == RUNNING:
                self._set(entry, cancel_requested=True)
            return copy.deepcopy(entry.record)

    def cancel_requested(self, run_ids: Sequence[str]) -> set[str]:
        """See :meth:`RunStore.cancel_requested`."""
        with self._lock:
            return {
                run_id
                for run_id in run_ids
                if run_id in self._runs and self._runs[run_id].record.cancel_requested
            }

    def count_by_status(self) -> dict[str, int]:
        """See :meth:`RunStore.count_by_status`."""
        counts = dict.fromkeys(STATUSES, 0)
        with self._lock:
            for entry in self._runs.values():
                counts[entry.record.status] += 1
        return counts

    def close(self) -> None:
        """See :meth:`RunStore.close` (nothing to release)."""
