"""Where fitness evaluations run: the :class:`Executor` interface and two process pools.

:class:`LocalExecutor` serves one run (``evolve run``); :class:`ResilientProcessPool` is shared
by every run of the service, thread-safe, and survives its worker processes dying.
"""

from __future__ import annotations

import logging
import multiprocessing
import multiprocessing.connection
import os
import threading
import time
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterable
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures import TimeoutError as FutureTimeout
from concurrent.futures.process import BrokenProcessPool
from multiprocessing.context import BaseContext
from typing import Any, TypeVar, cast

from hormodular.evolve.errors import EvolveError

log = logging.getLogger("hormodular.evolve")

T = TypeVar("T")
R = TypeVar("R")


class RunInterrupted(Exception):
    """An evaluation batch was abandoned because its ``cancel`` event was set."""


class WorkerCrashError(RuntimeError):
    """Workers kept dying on the same batch; the run is failed, not retried forever."""


class Executor(ABC):
    """Runs a function over a batch of items, possibly in parallel, keeping the order.

    Contract: ``map(fn, items)`` returns ``[fn(item) for item in items]`` — same values, same
    order — however many workers there are, so results never depend on the worker count.
    ``fn`` must be a picklable module-level function and the items picklable values (they may
    cross process or machine boundaries). An exception raised by ``fn`` propagates out of
    :meth:`map`. When ``cancel`` is set, :meth:`map` abandons the batch and raises
    :class:`RunInterrupted`; an executor that re-runs evaluations whose worker or node was lost
    tells ``on_retry`` how many. Executors hold resources (processes, clusters): use them as
    context managers or call :meth:`close`. Thread-safety is stated by each implementation.
    """

    #: Number of evaluations that run at the same time.
    workers: int

    @abstractmethod
    def map(
        self,
        fn: Callable[[T], R],
        items: Iterable[T],
        *,
        cancel: threading.Event | None = None,
        on_retry: Callable[[int], None] | None = None,
    ) -> list[R]:
        """Return ``[fn(item) for item in items]``, computed by the workers.

        Raises:
            RunInterrupted: ``cancel`` was set before the batch finished.
            WorkerCrashError: evaluations kept losing their workers (retrying executors).
        """

    def available(self) -> bool:
        """False while the executor cannot evaluate (e.g. its cluster is unreachable)."""
        return True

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


def _check(cancel: threading.Event | None) -> None:
    if cancel is not None and cancel.is_set():
        raise RunInterrupted("evaluations abandoned")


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

    def map(
        self,
        fn: Callable[[T], R],
        items: Iterable[T],
        *,
        cancel: threading.Event | None = None,
        on_retry: Callable[[int], None] | None = None,
    ) -> list[R]:
        """Evaluate ``fn`` over ``items`` in the pool, results in item order.

        ``cancel`` is looked at between evaluations; a dead worker is not retried here
        (``on_retry`` is never called): use :class:`ResilientProcessPool` for that.
        """
        batch = list(items)
        if self.workers == 1 or len(batch) <= 1:
            results = []
            for item in batch:
                _check(cancel)
                results.append(fn(item))
            return results
        if self._pool is None:
            context: Any = multiprocessing.get_context("spawn")
            self._pool = ProcessPoolExecutor(
                max_workers=self.workers, mp_context=context, initializer=exit_with_parent
            )
        futures = [self._pool.submit(fn, item) for item in batch]
        try:
            results = []
            for future in futures:
                while True:
                    _check(cancel)
                    try:
                        results.append(future.result(timeout=0.2 if cancel else None))
                        break
                    except FutureTimeout:
                        continue
            return results
        finally:
            for future in futures:
                future.cancel()

    def close(self) -> None:
        """Shut the pool down (waits for running evaluations)."""
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None


#: Niceness added to evaluation workers: the service process keeps priority, so the API
#: answers quickly while the workers saturate every core.
WORKER_NICENESS = 10


def _prepare_worker() -> None:
    """Worker initialiser: die with the service, give it the CPU first, import."""
    exit_with_parent()
    try:
        os.nice(WORKER_NICENESS)
    except OSError:  # pragma: no cover - not permitted on this system
        pass
    try:  # seconds of imports, paid at start-up rather than by the first evaluation
        import hormodular.evolve.fitness
        import hormodular.sim  # noqa: F401
    except ImportError:  # pragma: no cover - the first evaluation reports it
        pass


def _started() -> bool:
    """A task that only makes a worker process exist."""
    return True


class _RecordingContext:
    """The spawn context, keeping every process a pool makes with it.

    ``ProcessPoolExecutor`` has no public accessor for its processes before Python 3.14,
    but it makes each of them with ``mp_context.Process``: this context hands those out
    and keeps them, so the pool's owner knows a worker from the moment it is started
    (one still booting when the pool closes included). Everything else is the spawn
    context's.
    """

    def __init__(self) -> None:
        self._spawn = multiprocessing.get_context("spawn")
        self._lock = threading.Lock()
        self._processes: list[multiprocessing.process.BaseProcess] = []

    def Process(self, *args: Any, **kwargs: Any) -> multiprocessing.process.BaseProcess:
        """A spawn process, kept for :meth:`started`."""
        process = self._spawn.Process(*args, **kwargs)
        with self._lock:
            self._processes = [p for p in self._processes if p.pid is None or p.is_alive()]
            self._processes.append(process)
        return process

    def started(self) -> list[multiprocessing.process.BaseProcess]:
        """The processes made here that have started and not yet ended."""
        with self._lock:
            return [p for p in self._processes if p.pid is not None and p.is_alive()]

    def __getattr__(self, name: str) -> Any:
        return getattr(self._spawn, name)


class ResilientProcessPool(Executor):
    """A pool of spawned worker processes shared by every run of the service.

    A worker that dies (segfault, OOM kill, ``kill -9``) breaks a
    :class:`~concurrent.futures.ProcessPoolExecutor`; this pool then starts a fresh one and
    resubmits the evaluations that had not returned, up to ``max_attempts`` times per batch.
    Evaluations are pure functions of their task, so a retried batch gives the same results.

    Thread-safe (unlike the engine's ``LocalExecutor``): several run threads map at once and
    share the ``workers`` processes.

    Args:
        workers: number of processes; ``None`` = usable cores.
        max_attempts: pools one batch may break before :class:`WorkerCrashError`.
    """

    def __init__(self, workers: int | None = None, *, max_attempts: int = 4) -> None:
        self.workers = int(workers or default_workers())
        self.max_attempts = max_attempts
        self.replacements = 0
        self._context = _RecordingContext()
        self._lock = threading.Lock()
        self._epoch = 0
        self._pool: ProcessPoolExecutor | None = None
        self._closed = False

    def _current(self) -> tuple[ProcessPoolExecutor, int]:
        with self._lock:
            if self._closed:
                raise RunInterrupted("the worker pool is closed")
            if self._pool is None:
                self._pool = ProcessPoolExecutor(
                    self.workers,
                    # duck-typed: every attribute but Process is the spawn context's
                    mp_context=cast("BaseContext", self._context),
                    initializer=_prepare_worker,
                )
            return self._pool, self._epoch

    def _replace(self, epoch: int) -> None:
        with self._lock:
            if epoch != self._epoch or self._pool is None:
                return  # another thread already replaced the broken pool
            broken, self._pool = self._pool, None
            self._epoch += 1
            self.replacements += 1
        broken.shutdown(wait=False, cancel_futures=True)
        log.warning("a worker process died; started a new pool (replacement %d)", self.replacements)

    def map(
        self,
        fn: Callable[[T], R],
        items: Iterable[T],
        *,
        cancel: threading.Event | None = None,
        on_retry: Callable[[int], None] | None = None,
    ) -> list[R]:
        """``[fn(item) for item in items]`` in the workers; retried when a worker dies.

        ``on_retry(n)`` is told how many evaluations are resubmitted after each loss.

        Raises:
            RunInterrupted: ``cancel`` was set (pending evaluations are dropped).
            WorkerCrashError: the pool broke ``max_attempts`` times on this batch.
        """
        batch = list(items)
        results: dict[int, R] = {}
        attempts = 0
        while len(results) < len(batch):
            pool, epoch = self._current()
            futures: dict[Future[R], int] = {}
            try:
                for index, item in enumerate(batch):
                    if index not in results:
                        futures[pool.submit(fn, item)] = index
                pending = set(futures)
                while pending:
                    done, pending = wait(pending, timeout=0.2, return_when=FIRST_COMPLETED)
                    for future in done:
                        results[futures[future]] = future.result()
                    if cancel is not None and cancel.is_set():
                        for future in pending:
                            future.cancel()
                        raise RunInterrupted("evaluations abandoned")
            except BrokenProcessPool:
                attempts += 1
                if attempts >= self.max_attempts:
                    raise WorkerCrashError(
                        f"worker processes died {attempts} times on one batch"
                    ) from None
                self._replace(epoch)
                if on_retry is not None:
                    on_retry(len(batch) - len(results))
        return [results[index] for index in range(len(batch))]

    def warm_up(self) -> None:
        """Start every worker process now (they import the simulator) instead of on first use."""
        pool, _ = self._current()
        for _ in range(self.workers):
            pool.submit(_started)

    def _workers(self) -> list[multiprocessing.process.BaseProcess]:
        """This pool's live worker processes, booting ones included."""
        return self._context.started()

    def worker_pids(self) -> list[int]:
        """Process ids of the live workers (for monitoring and crash tests)."""
        return [process.pid for process in self._workers() if process.pid is not None]

    def close(self) -> None:
        """Stop the workers now, abandoning running evaluations (idempotent)."""
        with self._lock:
            self._closed = True
            pool, self._pool = self._pool, None
        if pool is None:
            return
        processes = self._workers()
        pool.shutdown(wait=False, cancel_futures=True)
        for process in processes:
            process.terminate()
        # The pool's own thread reaps its workers too; when it wins the race, a join here
        # returns at once with the process still marked alive until that thread records
        # the exit code, so wait for the mark, not for one join.
        deadline = time.monotonic() + 10.0
        for process in processes:
            while process.is_alive() and time.monotonic() < deadline:
                process.join(timeout=0.05)
