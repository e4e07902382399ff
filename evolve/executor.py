"""Where fitness evaluations run: the :class:`Executor` interface and a local process pool."""

from __future__ import annotations

import multiprocessing
import multiprocessing.connection
import os
import threading
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor
from typing import Any, TypeVar

from hormodular.evolve.errors import EvolveError

T = TypeVar("T")
R = TypeVar("R")


class Executor(ABC):
    """Runs a function over a batch of items, possibly in parallel, keeping the order.

    Contract: ``map(fn, items)`` returns ``[fn(item) for item in items]`` — same values, same
    order — however many workers there are, so results never depend on the worker count.
    ``fn`` must be a picklable module-level function and the items picklable values (they may
    cross process or machine boundaries). An exception raised by ``fn`` propagates out of
    :meth:`map`. Executors hold resources (processes, clusters): use them as context managers
    or call :meth:`close`. Not thread-safe.
    """

    #: Number of evaluations that run at the same time.
    workers: int

    @abstractmethod
    def map(self, fn: Callable[[T], R], items: Iterable[T]) -> list[R]:
        """Return ``[fn(item) for item in items]``, computed by the workers."""

    def close(self) -> None:  # noqa: B027 - optional hook, nothing to release by default
        """Release the workers (idempotent)."""

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def exit_with_parent() -> None:
    """Worker initialiser: end this process as soon as the process that started it dies.

    A ``kill -9`` of ``evolve run`` or ``evolve serve`` runs no clean-up, and pool workers
    would evaluate on (and keep multiprocessing's resource tracker alive, since they
    hold its pipe) for a minute or more. A daemon thread waits on the parent's sentinel
    (a pipe the parent holds open until it dies) and exits the worker at once.
    """
    parent = multiprocessing.parent_process()
    if parent is None:  # not a multiprocessing child: nothing to watch
        return

    def watch() -> None:
        multiprocessing.connection.wait([parent.sentinel])
        os._exit(1)  # no clean-up: the parent that would collect results is gone

    threading.Thread(target=watch, name="exit-with-parent", daemon=True).start()


def default_workers() -> int:
    """The number of CPU cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


class LocalExecutor(Executor):
    """A pool of spawned worker processes on this machine.

    Spawned (not forked) so every worker starts clean and opens its own physics client; the pool
    is created on first use and reused across generations. Workers exit when this process
    dies, even by ``kill -9`` (:func:`exit_with_parent`). With ``workers=1`` the items run in
    the calling process (no pool, no pickling), which gives the same results.

    Args:
        workers: pool size; ``None`` = the number of usable cores.
    """

    def __init__(self, workers: int | None = None) -> None:
        if workers is None:
            workers = default_workers()
        if workers < 1:
            raise EvolveError(f"must be at least 1, got {workers}", field="workers")
        self.workers = int(workers)
        self._pool: ProcessPoolExecutor | None = None

    def map(self, fn: Callable[[T], R], items: Iterable[T]) -> list[R]:
        """Evaluate ``fn`` over ``items`` in the pool, results in item order."""
        batch = list(items)
        if self.workers == 1 or len(batch) <= 1:
            return [fn(item) for item in batch]
        if self._pool is None:
            context: Any = multiprocessing.get_context("spawn")
            self._pool = ProcessPoolExecutor(
                max_workers=self.workers, mp_context=context, initializer=exit_with_parent
            )
        return list(self._pool.map(fn, batch))

    def close(self) -> None:
        """Shut the pool down (waits for running evaluations)."""
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None
