"""Evaluations on a Ray cluster: the :class:`RayExecutor`.

Each evaluation is one Ray task (one CPU). When the worker process or the whole node running a
task is lost, the executor submits that evaluation again (Ray schedules it on a live node) and
reports it through ``on_retry``; evaluations are pure functions of their task and results come
back in item order, so a run gives the same result on Ray, with or without lost nodes, as on
the local process pool for the same seed.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable, Iterable
from typing import Any, TypeVar

from hormodular.evolve.executor import Executor, RunInterrupted, WorkerCrashError

log = logging.getLogger("hormodular.evolve")

T = TypeVar("T")
R = TypeVar("R")


def _call(function: Callable[[Any], Any], item: Any) -> Any:
    """The Ray task body: one evaluation."""
    return function(item)


class RayExecutor(Executor):
    """Runs each item as a Ray task; thread-safe, shared by every run of a service.

    Ray workers import ``hormodular`` from their own Python environment: every node must have
    the package installed (the same version as the service).

    Args:
        address: cluster to join (``HOST:PORT``, ``"auto"``); ``None`` starts a private
            single-node cluster in this process.
        workers: evaluations in flight reported to the engine; default = the cluster's CPUs.
        max_retries: times one evaluation is submitted again after losing its worker or node
            (then :class:`~hormodular.evolve.executor.WorkerCrashError`).
        init_options: extra keyword arguments of ``ray.init`` (e.g. ``_temp_dir``).
    """

    def __init__(
        self,
        address: str | None = None,
        *,
        workers: int | None = None,
        max_retries: int = 3,
        init_options: dict[str, Any] | None = None,
    ) -> None:
        import ray

        self._ray = ray
        self._owns_connection = not ray.is_initialized()
        if self._owns_connection:
            options: dict[str, Any] = {
                "logging_level": logging.WARNING,
                "log_to_driver": False,
                "configure_logging": False,
            }
            if address is not None and address.startswith("127."):
                # A loopback cluster's driver runs on the node of that address (Ray would
                # otherwise look for a node on 127.0.0.1).
                options["_node_ip_address"] = address.rsplit(":", 1)[0]
            if address is None:
                options["include_dashboard"] = False
                if workers:
                    options["num_cpus"] = workers
            options.update(init_options or {})
            ray.init(address=address, **options)
        cpus = int(ray.cluster_resources().get("CPU", 1))
        self.workers = int(workers or cpus)
        self.max_retries = max_retries
        # Retries are ours (counted, bounded per evaluation), not Ray's silent ones.
        self._task = ray.remote(num_cpus=1, max_retries=0)(_call)
        exceptions = ray.exceptions
        self._lost: tuple[type[BaseException], ...] = (
            exceptions.WorkerCrashedError,
            exceptions.NodeDiedError,
            exceptions.ObjectLostError,
            exceptions.RaySystemError,
        )
        self._lock = threading.Lock()
        log.info("Ray executor: %d CPUs in the cluster", cpus)

    def map(
        self,
        fn: Callable[[T], R],
        items: Iterable[T],
        *,
        cancel: threading.Event | None = None,
        on_retry: Callable[[int], None] | None = None,
    ) -> list[R]:
        """``[fn(item) for item in items]`` as Ray tasks, in item order.

        An evaluation whose worker or node is lost is submitted again, at most
        ``max_retries`` times; ``on_retry(n)`` is told how many were resubmitted each time.

        Raises:
            RunInterrupted: ``cancel`` was set; the unfinished tasks are cancelled.
            WorkerCrashError: one evaluation lost its worker more than ``max_retries`` times.
        """
        ray = self._ray
        batch = list(items)
        function_ref = ray.put(fn)  # shipped once per batch, not once per task
        index_of = {self._task.remote(function_ref, item): k for k, item in enumerate(batch)}
        attempts = [0] * len(batch)
        results: dict[int, Any] = {}
        while index_of:
            ready, _pending = ray.wait(list(index_of), num_returns=len(index_of), timeout=0.2)
            lost = []
            for ref in ready:
                index = index_of.pop(ref)
                try:
                    results[index] = ray.get(ref)
                except self._lost as error:
                    if isinstance(error, ray.exceptions.RayTaskError):
                        raise  # the evaluation itself raised: not an infrastructure fault
                    lost.append(index)
                    log.warning("evaluation %d lost its worker (%s)", index, type(error).__name__)
            for index in lost:
                attempts[index] += 1
                if attempts[index] > self.max_retries:
                    raise WorkerCrashError(
                        f"an evaluation lost its Ray worker {attempts[index]} times"
                    )
                index_of[self._task.remote(function_ref, batch[index])] = index
            if lost and on_retry is not None:
                on_retry(len(lost))
            if cancel is not None and cancel.is_set():
                for ref in index_of:
                    ray.cancel(ref)
                raise RunInterrupted("evaluations abandoned")
        return [results[index] for index in range(len(batch))]

    def close(self) -> None:
        """Disconnect from the cluster (when this executor connected)."""
        with self._lock:
            if self._owns_connection and self._ray.is_initialized():
                self._ray.shutdown()
            self._owns_connection = False
