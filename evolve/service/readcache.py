"""Reads the service's routes share between clients: run records and per-generation views.

Fifty dashboards polling two runs asked the store for the same rows a hundred times a second,
and every ``GET .../best`` decoded the stored best gait with its 3-D replay (tens of
kilobytes of JSON) to answer seven. Both caches here turn those reads into one per change.
Used from the event loop only; the store is read in FastAPI's thread pool.
"""

from __future__ import annotations

import asyncio
import time
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

from pydantic import TypeAdapter
from starlette.concurrency import run_in_threadpool

from hormodular.evolve.runner import GenerationRecord
from hormodular.evolve.service.schemas import BestOut
from hormodular.evolve.service.store import RunRecord, RunStore

T = TypeVar("T")

_HISTORY = TypeAdapter(list[GenerationRecord])


class RunWatch:
    """The runs' current records, read from the store at most once per ``max_age_s`` per run.

    Every event stream of a run asks for the run's record each poll; with many clients that
    was two database reads per stream and poll. The streams of one run share one read
    (single flight per run), and ask for the history only when a new generation is there.
    """

    def __init__(self, store: RunStore, max_age_s: float) -> None:
        self._store = store
        self._max_age_s = max_age_s
        self._seen: dict[str, tuple[float, RunRecord | None]] = {}
        self._locks: dict[str, asyncio.Lock] = {}

    async def run(self, run_id: str) -> RunRecord | None:
        """The run's record, at most ``max_age_s`` old; ``None`` when it does not exist."""
        lock = self._locks.setdefault(run_id, asyncio.Lock())
        async with lock:
            seen = self._seen.get(run_id)
            now = time.monotonic()
            if seen is None or now - seen[0] >= self._max_age_s:
                record = await run_in_threadpool(self._store.get_run, run_id)
                seen = self._seen[run_id] = (time.monotonic(), record)
                if len(self._seen) > 1000:  # forget runs nobody watches any more
                    for old in [k for k, (t, _) in self._seen.items() if now - t > 60]:
                        self._seen.pop(old, None)
                        self._locks.pop(old, None)
            return seen[1]


@dataclass(frozen=True)
class View(Generic[T]):
    """A decoded view of a run and its JSON response body (``None`` when there is none)."""

    value: T
    body: bytes | None


class GenerationViews:
    """A run's history and best gait, read once per committed generation for every client.

    Both change only in the transaction that commits a generation, which also advances the
    run's ``generation``. A view is therefore kept under the generation the asking request's
    run record showed, and serves every later request whose record shows that generation or
    an earlier one (the read may already contain a later generation, never an earlier one).
    The newest view of at most ``max_runs`` runs is kept.
    """

    def __init__(self, store: RunStore, *, max_runs: int = 256) -> None:
        self._store = store
        self._max_entries = 2 * max_runs
        self._entries: OrderedDict[tuple[str, str], tuple[int, View[Any]]] = OrderedDict()
        self._locks: dict[tuple[str, str], asyncio.Lock] = {}

    async def history(self, run: RunRecord) -> View[list[GenerationRecord]]:
        """Every committed generation of ``run`` (at least up to ``run.generation``)."""
        return await self._view(run, "history", self._read_history)

    async def best(self, run: RunRecord) -> View[BestOut | None]:
        """The best gait as ``GET .../best`` answers it; ``value`` is ``None`` before one."""
        return await self._view(run, "best", self._read_best)

    def _read_history(self, run_id: str) -> View[list[GenerationRecord]]:
        rows = self._store.history(run_id)
        return View(rows, _HISTORY.dump_json(rows))

    def _read_best(self, run_id: str) -> View[BestOut | None]:
        payload = self._store.best(run_id)
        if payload is None:
            return View(None, None)
        # BestOut ignores the keys it does not declare (the genome, the 3-D replay).
        best = BestOut.model_validate({**payload, "has_replay": payload.get("replay") is not None})
        return View(best, best.model_dump_json().encode())

    async def _view(self, run: RunRecord, kind: str, read: Callable[[str], View[T]]) -> View[T]:
        key = (run.id, kind)
        lock = self._locks.setdefault(key, asyncio.Lock())
        async with lock:
            kept = self._entries.get(key)
            if kept is not None and kept[0] >= run.generation:
                self._entries.move_to_end(key)
                view: View[T] = kept[1]
                return view
            view = await run_in_threadpool(read, run.id)
            self._entries[key] = (run.generation, view)
            self._entries.move_to_end(key)
            while len(self._entries) > self._max_entries:
                old, _ = self._entries.popitem(last=False)
                self._locks.pop(old, None)
            return view
