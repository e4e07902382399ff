"""Ray evaluations through a driver process that the caller supervises: survives losing the head.

A Ray driver that loses the cluster's head for about a minute ends its own process ("Failed to
connect to GCS within 60 seconds"), and a service whose process is the driver dies with it.
:class:`SupervisedRayExecutor` runs the driver — a :class:`~hormodular.evolve.rayexec.RayExecutor`
— in a spawned child process and talks to it over a pipe. When the head stops answering (its
GCS port refuses connections) or the child dies, the executor is *down*: the child is ended,
every batch in flight is kept, :meth:`SupervisedRayExecutor.available` says False, and a
supervisor thread joins the cluster again, with backoff, as soon as the head answers. The
kept batches are then submitted to the new driver (and counted through ``on_retry``); their
callers only waited. Evaluations are pure functions of their task, so a run gives the same
result with or without the outage.
"""

from __future__ import annotations

import itertools
import logging
import multiprocessing
import multiprocessing.connection
import pickle
import socket
import threading
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any, TypeVar

from hormodular.evolve.errors import EvolveError
from hormodular.evolve.executor import (
    Executor,
    RunInterrupted,
    WorkerCrashError,
    exit_with_parent,
)

log = logging.getLogger("hormodular.evolve")

T = TypeVar("T")
R = TypeVar("R")

#: Seconds to wait for a new driver process to join the cluster.
JOIN_TIMEOUT_S = 120.0


def _portable(error: BaseException) -> BaseException:
    """``error`` if it survives pickling, else a RuntimeError with its text.

    An evaluation's exception reaches the driver as Ray's ``RayTaskError(Cause)``, a class
    made at run time that pickle cannot name; its ``cause`` is the original exception.
    """
    for candidate in (getattr(error, "cause", None), error):
        if candidate is None:
            continue
        try:
            pickle.loads(pickle.dumps(candidate))
            return candidate
        except Exception:
            continue
    return RuntimeError(f"{type(error).__name__}: {error}")


def _driver_main(
    connection: multiprocessing.connection.Connection,
    address: str | None,
    workers: int | None,
    max_retries: int,
) -> None:
    """The driver process: join the cluster, then serve ``map`` requests from the pipe.

    Messages in: ``("map", id, (fn, items))``, ``("cancel", id, None)``, ``("stop", 0, None)``.
    Out: ``("ready", 0, cpus)`` or ``("failed", 0, text)`` once, then per request
    ``("retry", id, n)``… and one of ``("done", id, results)``, ``("crash", id, text)``,
    ``("interrupted", id, None)``, ``("error", id, exception)``.
    """
    exit_with_parent()
    from hormodular.evolve.rayexec import RayExecutor

    try:
        executor = RayExecutor(address, workers=workers, max_retries=max_retries)
    except Exception as error:
        connection.send(("failed", 0, f"{type(error).__name__}: {error}"))
        return
    lock = threading.Lock()
    cancels: dict[int, threading.Event] = {}

    def send(message: tuple[str, int, Any]) -> None:
        with lock:
            connection.send(message)

    def serve(request_id: int, fn: Callable[[Any], Any], items: list[Any]) -> None:
        try:
            results = executor.map(
                fn,
                items,
                cancel=cancels[request_id],
                on_retry=lambda n: send(("retry", request_id, n)),
            )
            send(("done", request_id, results))
        except RunInterrupted:
            send(("interrupted", request_id, None))
        except WorkerCrashError as error:
            send(("crash", request_id, str(error)))
        except BaseException as error:
            send(("error", request_id, _portable(error)))
        finally:
            cancels.pop(request_id, None)

    send(("ready", 0, executor.workers))
    while True:
        try:
            kind, request_id, payload = connection.recv()
        except (EOFError, OSError):
            break
        if kind == "map":
            cancels[request_id] = threading.Event()
            fn, items = payload
            threading.Thread(target=serve, args=(request_id, fn, items), daemon=True).start()
        elif kind == "cancel" and request_id in cancels:
            cancels[request_id].set()
        elif kind == "stop":
            break
    executor.close()


@dataclass
class _Request:
    """One ``map`` call waiting for its results."""

    fn: Callable[[Any], Any]
    items: list[Any]
    on_retry: Callable[[int], None] | None
    sent_to: int | None = None  # generation of the driver it was sent to
    outcome: tuple[str, Any] | None = None
    finished: threading.Event = field(default_factory=threading.Event)


def head_answers(address: str, timeout_s: float = 1.0) -> bool:
    """True when the Ray head's GCS port at ``HOST:PORT`` accepts a TCP connection."""
    host, _, port = address.rpartition(":")
    try:
        with socket.create_connection((host, int(port)), timeout=timeout_s):
            return True
    except (OSError, ValueError):
        return False


class SupervisedRayExecutor(Executor):
    """A :class:`~hormodular.evolve.rayexec.RayExecutor` in a child process, restarted as needed.

    Thread-safe, shared by every run of a service. :meth:`map` never fails because the
    cluster is unreachable: it waits (interruptible by ``cancel``) until a driver is connected
    again and the batch has been evaluated. An exception of the evaluation itself, or
    :class:`WorkerCrashError` while the head answers, is raised as usual.

    Args:
        address: the head's ``HOST:PORT`` (watched through its GCS port), or ``"auto"``/``None``
            (then only the driver's death marks the executor down).
        workers: evaluations in flight reported to the engine; default = the cluster's CPUs.
        max_retries: per evaluation, as :class:`~hormodular.evolve.rayexec.RayExecutor`.
        probe_s: how often the head is probed while connected.
        backoff_max_s: longest wait between attempts to join again (doubling from 0.5 s).

    Raises:
        EvolveError: the first attempt to join the cluster failed (wrong address, no cluster).
    """

    def __init__(
        self,
        address: str | None = None,
        *,
        workers: int | None = None,
        max_retries: int = 3,
        probe_s: float = 1.0,
        backoff_max_s: float = 10.0,
    ) -> None:
        self.address = address
        self.max_retries = max_retries
        self.probe_s = probe_s
        self.backoff_max_s = backoff_max_s
        #: Times the driver was lost and a new one joined the cluster.
        self.reconnections = 0
        self._requested_workers = workers
        self._context = multiprocessing.get_context("spawn")
        self._lock = threading.RLock()
        self._send_lock = threading.Lock()
        self._requests: dict[int, _Request] = {}
        self._ids = itertools.count(1)
        self._generation = 0
        self._child: multiprocessing.process.BaseProcess | None = None
        self._connection: multiprocessing.connection.Connection | None = None
        self._up = threading.Event()
        self._closing = threading.Event()
        error = self._connect()
        if error is not None:
            raise EvolveError(f"cannot join the Ray cluster: {error}", field="--ray-address")
        self._supervisor = threading.Thread(
            target=self._supervise, name="ray-supervisor", daemon=True
        )
        self._supervisor.start()

    # -- the driver process ------------------------------------------------------------------
    def _connect(self) -> str | None:
        """Start a driver and wait until it joined; None, or why it could not."""
        parent_end, child_end = self._context.Pipe()
        child = self._context.Process(
            target=_driver_main,
            args=(child_end, self.address, self._requested_workers, self.max_retries),
            name="ray-driver",
            daemon=True,
        )
        child.start()
        child_end.close()
        try:
            if not parent_end.poll(JOIN_TIMEOUT_S):
                raise EOFError(f"no answer within {JOIN_TIMEOUT_S:.0f} s")
            kind, _, payload = parent_end.recv()
        except (EOFError, OSError) as error:
            kind, payload = "failed", f"the driver process ended ({error or 'no reason'})"
        if kind != "ready":
            child.kill()
            child.join(timeout=10)
            parent_end.close()
            return str(payload)
        with self._lock:
            self._generation += 1
            self._child, self._connection = child, parent_end
            self.workers = int(payload)
            generation = self._generation
            waiting = [(rid, r) for rid, r in self._requests.items() if r.outcome is None]
            self._up.set()
        threading.Thread(
            target=self._read, args=(parent_end, generation), name="ray-reader", daemon=True
        ).start()
        for request_id, request in waiting:
            self._submit(request_id, request)
        return None

    def _lose(self, generation: int, reason: str) -> None:
        """Mark the executor down and end the driver of ``generation`` (once)."""
        with self._lock:
            if generation != self._generation or not self._up.is_set():
                return
            self._up.clear()
            child, connection = self._child, self._connection
            self._child = self._connection = None
        log.warning("Ray executor down: %s; batches in flight wait for the cluster", reason)
        if child is not None:
            child.kill()
            child.join(timeout=10)
        if connection is not None:
            connection.close()

    def _submit(self, request_id: int, request: _Request) -> None:
        """Send a request to the current driver; a resend counts its items as retried."""
        with self._lock:
            connection, generation = self._connection, self._generation
            if connection is None or not self._up.is_set() or request.sent_to == generation:
                return
            resend = request.sent_to is not None
            request.sent_to = generation
        try:
            with self._send_lock:
                connection.send(("map", request_id, (request.fn, request.items)))
        except (OSError, ValueError, pickle.PicklingError) as error:
            if isinstance(error, pickle.PicklingError):
                self._deliver(request, "error", error)
                return
            self._lose(generation, f"cannot reach the driver ({error})")
            return
        if resend and request.on_retry is not None:
            request.on_retry(len(request.items))

    def _deliver(self, request: _Request, kind: str, payload: Any) -> None:
        request.outcome = (kind, payload)
        request.finished.set()

    def _read(self, connection: multiprocessing.connection.Connection, generation: int) -> None:
        """Pass the driver's answers to the waiting requests until the pipe closes."""
        while True:
            try:
                kind, request_id, payload = connection.recv()
            except (EOFError, OSError):
                self._lose(generation, "the Ray driver process ended")
                return
            with self._lock:
                request = self._requests.get(request_id)
            if request is None:
                continue
            if kind == "retry":
                if request.on_retry is not None:
                    request.on_retry(int(payload))
                continue
            if kind in ("crash", "error") and not self._head_answers():
                # Lost with the head, not an evaluation's fault: keep it for the next driver.
                self._lose(generation, f"the Ray head at {self.address} does not answer")
                return
            self._deliver(request, kind, payload)

    def _head_answers(self) -> bool:
        return self.address is None or self.address == "auto" or head_answers(self.address)

    def _supervise(self) -> None:
        """Probe the head while up; join again with backoff while down."""
        backoff = 0.5
        while not self._closing.is_set():
            if self._up.is_set():
                backoff = 0.5
                with self._lock:
                    generation, child = self._generation, self._child
                if child is not None and not child.is_alive():
                    self._lose(generation, "the Ray driver process ended")
                elif not self._head_answers():
                    self._lose(generation, f"the Ray head at {self.address} does not answer")
                self._closing.wait(self.probe_s)
                continue
            if self._head_answers():
                error = self._connect()
                if error is None:
                    self.reconnections += 1
                    log.warning("Ray executor up again (reconnection %d)", self.reconnections)
                    continue
                log.warning("cannot join the Ray cluster yet: %s", error)
            self._closing.wait(backoff)
            backoff = min(self.backoff_max_s, backoff * 2)

    # -- Executor ----------------------------------------------------------------------------
    def available(self) -> bool:
        """True while a driver is connected to the cluster."""
        return self._up.is_set()

    def map(
        self,
        fn: Callable[[T], R],
        items: Iterable[T],
        *,
        cancel: threading.Event | None = None,
        on_retry: Callable[[int], None] | None = None,
    ) -> list[R]:
        """``[fn(item) for item in items]`` on the cluster, waiting out losses of the head.

        Raises:
            RunInterrupted: ``cancel`` was set or the executor was closed.
            WorkerCrashError: one evaluation lost its worker too often while the head answered.
        """
        batch = list(items)
        if not batch:
            return []
        request = _Request(fn, batch, on_retry)
        with self._lock:
            request_id = next(self._ids)
            self._requests[request_id] = request
        try:
            self._submit(request_id, request)
            while not request.finished.wait(0.2):
                if self._closing.is_set() or (cancel is not None and cancel.is_set()):
                    self._cancel(request_id)
                    raise RunInterrupted("evaluations abandoned")
            assert request.outcome is not None
            kind, payload = request.outcome
            if kind == "done":
                return list(payload)
            if kind == "crash":
                raise WorkerCrashError(payload)
            if kind == "interrupted":
                raise RunInterrupted("evaluations abandoned")
            raise payload
        finally:
            with self._lock:
                self._requests.pop(request_id, None)

    def _cancel(self, request_id: int) -> None:
        with self._lock:
            connection = self._connection if self._up.is_set() else None
        if connection is not None:
            try:
                with self._send_lock:
                    connection.send(("cancel", request_id, None))
            except (OSError, ValueError):
                pass

    def close(self) -> None:
        """Stop the supervisor and the driver (idempotent); waiting batches are interrupted."""
        self._closing.set()
        with self._lock:
            self._up.clear()
            child, connection = self._child, self._connection
            self._child = self._connection = None
        if connection is not None:
            try:
                with self._send_lock:
                    connection.send(("stop", 0, None))
            except (OSError, ValueError):
                pass
        if child is not None:
            child.join(timeout=10)
            if child.is_alive():
                child.kill()
                child.join(timeout=10)
        if connection is not None:
            connection.close()
