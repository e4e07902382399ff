"""The service's run queue: claims queued runs, steps them concurrently, commits every generation.

Threads, not the event loop, drive the runs: each active run has one thread that asks the
optimiser, hands the batch to a shared executor (worker processes or a Ray cluster) and commits
the generation through the :class:`~hormodular.evolve.service.store.RunStore`. The threads only wait
on the executor, so the HTTP event loop stays free.
"""

from __future__ import annotations

import hashlib
import logging
import math
import tempfile
import threading
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, TypeVar

import numpy as np

from hormodular.errors import HormodularError
from hormodular.evolve.executor import Executor, RunInterrupted, WorkerCrashError
from hormodular.evolve.fitness import EvaluationTask, evaluate_task
from hormodular.evolve.runner import Evolution, GenerationRecord, RunSpec
from hormodular.evolve.service.store import (
    CANCELLED,
    DONE,
    FAILED,
    RunRecord,
    RunStore,
    StoreUnavailable,
    new_owner_id,
)
from hormodular.fileio import write_text_atomic
from hormodular.sim.viewer import viewer_tree

log = logging.getLogger("hormodular.evolve")

T = TypeVar("T")
R = TypeVar("R")

#: Points kept of the best gait's trajectory (enough for a chart, small in the database).
TRAJECTORY_POINTS = 200
#: Backoff of store calls while the database is unreachable: first wait and longest wait (s).
RETRY_FIRST_S, RETRY_MAX_S = 0.5, 10.0
#: Frames per second of the best gait's 3-D replay (the viewer interpolates between them).
REPLAY_FPS = 12.5


class _RunView(Executor):
    """What one run's :class:`Evolution` sees: the shared executor plus the run's stop flag.

    ``retried`` counts the run's evaluations that the shared executor re-ran after losing
    their worker or node.
    """

    def __init__(self, shared: Executor, interrupt: threading.Event) -> None:
        self.workers = shared.workers
        self.retried = 0
        self._shared = shared
        self._interrupt = interrupt

    def _count(self, evaluations: int) -> None:
        self.retried += evaluations

    def map(
        self,
        fn: Callable[[T], R],
        items: Iterable[T],
        *,
        cancel: threading.Event | None = None,
        on_retry: Callable[[int], None] | None = None,
    ) -> list[R]:
        """Map on the shared executor; raises :class:`RunInterrupted` once interrupted.

        The run's own stop flag is the cancel event and its retry counter the callback
        (``cancel`` and ``on_retry`` given here are ignored: the engine never passes them).
        """
        if self._interrupt.is_set():
            raise RunInterrupted("run interrupted")
        return self._shared.map(fn, items, cancel=self._interrupt, on_retry=self._count)


def robot_file_digest(robot_yaml: str) -> str:
    """Content name of an uploaded robot (hex); file names never come from the user."""
    return hashlib.sha256(robot_yaml.encode("utf-8")).hexdigest()[:32]


def materialise_robot(robot_yaml: str, folder: Path) -> Path:
    """Write a validated robot's YAML to ``folder/upload-<digest>.yaml`` once; return the path."""
    path = Path(folder) / f"upload-{robot_file_digest(robot_yaml)}.yaml"
    if not path.exists() or path.read_text(encoding="utf-8") != robot_yaml:
        write_text_atomic(path, robot_yaml)
    return path


@dataclass(frozen=True)
class WithRobotFile:
    """A picklable task function for uploaded robots: the worker writes its own copy first.

    The robot's YAML travels with the function, so a worker on another host (Ray) needs no
    shared file system: it materialises the file in its own temporary folder and points the
    task there.
    """

    function: Callable[[EvaluationTask], Any]
    robot_yaml: str

    def __call__(self, task: EvaluationTask) -> Any:
        folder = Path(tempfile.gettempdir()) / "hormodular-robots"
        path = materialise_robot(self.robot_yaml, folder)
        return self.function(replace(task, robot=str(path)))


def best_trajectory(task: EvaluationTask) -> dict[str, Any]:
    """Replay one individual in the simulator: its path and its recording for the 3-D viewer.

    Runs in a worker process, through the engine's own episode function (a fresh simulator,
    so the path is the one that earned the stored speed).

    Returns:
        ``{"trajectory": [[t, x, y, z], ...], "replay": {"tree", "recording"}}``: the path
        (s, m) thinned to at most :data:`TRAJECTORY_POINTS` rows; the robot's bodies and
        kinematic tree (``hormodular.sim.viewer.viewer_tree``) and the episode recorded at
        :data:`REPLAY_FPS` (the ``sim run --record`` document).
    """
    from hormodular.evolve.fitness import _load_robot, load_run_servo, simulate_task

    episode = simulate_task(task, record_fps=REPLAY_FPS)
    path = np.asarray(episode.trajectory, dtype=float).reshape(-1, 4)
    if len(path) > TRAJECTORY_POINTS:
        keep = np.unique(np.linspace(0, len(path) - 1, TRAJECTORY_POINTS).round().astype(int))
        path = path[keep]
    trajectory = [[round(float(v), 5) for v in row] for row in path if np.all(np.isfinite(row))]
    replay = None
    if episode.recording is not None and not episode.failed:
        tree = viewer_tree(_load_robot(task.robot), load_run_servo(task.servo, task.pcb))
        replay = {"tree": tree, "recording": episode.recording.to_json()}
    return {"trajectory": trajectory, "replay": replay}


@dataclass
class _ActiveRun:
    record: RunRecord
    interrupt: threading.Event
    thread: threading.Thread
    cancel: bool = False


class Scheduler:
    """Claims runs from the store and executes up to ``max_runs`` of them at once.

    Args:
        store: where runs, generations and states live.
        executor: shared evaluation executor, thread-safe, whose ``map`` takes a ``cancel=``
            event and an ``on_retry=`` callback (``ResilientProcessPool`` or
            ``RayExecutor``); not closed here.
        max_runs: runs executed concurrently by this process.
        robots_dir: server-owned folder for uploaded robots' validated YAML.
        fitness: task scoring function (the simulator by default).
        trajectory: task replay function for the best gait: ``{"trajectory": path,
            "replay": 3-D replay or None}`` (``None`` = skip), see :func:`best_trajectory`.
        lease_s: a running run whose owner has not refreshed it for this long is taken over.
        poll_s: how often the queue is looked at when idle.
    """

    def __init__(
        self,
        store: RunStore,
        executor: Executor,
        *,
        max_runs: int,
        robots_dir: Path,
        fitness: Callable[[EvaluationTask], float] = evaluate_task,
        trajectory: Callable[[EvaluationTask], dict[str, Any]] | None = best_trajectory,
        lease_s: float = 30.0,
        poll_s: float = 0.5,
    ) -> None:
        self.store = store
        self.executor = executor
        self.max_runs = max_runs
        self.robots_dir = Path(robots_dir)
        self.fitness = fitness
        self.trajectory = trajectory
        self.lease_s = lease_s
        self.poll_s = poll_s
        self.owner = new_owner_id()
        self._active: dict[str, _ActiveRun] = {}
        self._lock = threading.Lock()
        self._wake = threading.Event()
        self._stopping = threading.Event()
        self._threads: list[threading.Thread] = []
        self._down_since: float | None = None

    # -- lifecycle -------------------------------------------------------------------------
    def start(self) -> None:
        """Start the dispatcher and heartbeat threads."""
        for target, name in ((self._dispatch, "dispatch"), (self._beat, "heartbeat")):
            thread = threading.Thread(target=target, name=f"evolve-{name}", daemon=True)
            thread.start()
            self._threads.append(thread)
        log.info("scheduler %s: up to %d concurrent runs", self.owner, self.max_runs)

    def stop(self, *, timeout_s: float = 30.0) -> None:
        """Interrupt the active runs (they resume from their last generation later) and stop."""
        self._stopping.set()
        self._wake.set()
        with self._lock:
            active = list(self._active.values())
        for run in active:
            run.interrupt.set()
        deadline = time.monotonic() + timeout_s
        for thread in [*self._threads, *(run.thread for run in active)]:
            thread.join(timeout=max(0.0, deadline - time.monotonic()))

    def wake(self) -> None:
        """Look at the queue now (a run was just created)."""
        self._wake.set()

    def active_run_ids(self) -> list[str]:
        """Ids of the runs this process is executing."""
        with self._lock:
            return list(self._active)

    # -- threads ---------------------------------------------------------------------------
    def _dispatch(self) -> None:
        while not self._stopping.is_set():
            claimed = None
            with self._lock:
                free = len(self._active) < self.max_runs
            if free:
                try:
                    claimed = self.store.claim_next(self.owner, lease_s=self.lease_s)
                    self._database_back()
                except StoreUnavailable as error:
                    self._database_down(error)
                except Exception:
                    log.exception("cannot read the run queue")
            if claimed is None:
                self._wake.wait(self.poll_s)
                self._wake.clear()
                continue
            interrupt = threading.Event()
            thread = threading.Thread(
                target=self._execute, args=(claimed, interrupt), name=f"run-{claimed.id}"
            )
            thread.daemon = True
            with self._lock:
                self._active[claimed.id] = _ActiveRun(claimed, interrupt, thread)
            thread.start()

    def _beat(self) -> None:
        while not self._stopping.wait(min(self.poll_s, self.lease_s / 3)):
            try:
                self.store.heartbeat(self.owner)
                with self._lock:
                    ids = list(self._active)
                for run_id in self.store.cancel_requested(ids):
                    with self._lock:
                        run = self._active.get(run_id)
                        if run is not None:
                            run.cancel = True
                            run.interrupt.set()
                self._database_back()
            except StoreUnavailable as error:
                self._database_down(error)
            except Exception:
                log.exception("heartbeat failed")

    def _execute(self, record: RunRecord, interrupt: threading.Event) -> None:
        spec = record.spec
        log.info(
            "run %s started: %s, %s, population %s, %s generations, %s s per evaluation",
            record.id,
            spec.get("robot"),
            spec.get("optimizer"),
            spec.get("population"),
            spec.get("generations"),
            spec.get("time_s"),
        )
        try:
            status, error = self._drive(record, interrupt)
            if status is None:
                self._patiently(self.store.release, record.id, self.owner, stop=self._stopping)
                log.info("run %s interrupted; it resumes from its last generation", record.id)
            else:
                self._patiently(
                    self.store.finish,
                    record.id,
                    self.owner,
                    status,
                    error=error,
                    stop=self._stopping,
                )
                log.info("run %s %s%s", record.id, status, f": {error}" if error else "")
        except RunInterrupted:
            log.warning("run %s: the database is unreachable; its end is not recorded", record.id)
        except Exception:
            log.exception("run %s: cannot record its end", record.id)
        finally:
            with self._lock:
                self._active.pop(record.id, None)
            self._wake.set()

    def _cancelled(self, run_id: str) -> bool:
        with self._lock:
            run = self._active.get(run_id)
            return bool(run and run.cancel)

    def _drive(
        self, record: RunRecord, interrupt: threading.Event
    ) -> tuple[str | None, str | None]:
        """Step the run to its end; ``(final status, error)`` or ``(None, None)`` if stopped."""
        try:
            evolution, fitness_wrap, view = self._patiently(
                self._open, record, interrupt, stop=interrupt
            )
            previous_best = self._patiently(self.store.best, record.id, stop=interrupt)
        except RunInterrupted:
            return (CANCELLED, None) if self._cancelled(record.id) else (None, None)
        except HormodularError as error:
            return FAILED, error.message
        try:
            while not evolution.finished:
                asked = self._patiently(self.store.cancel_requested, [record.id], stop=interrupt)
                if self._cancelled(record.id) or record.id in asked:
                    return CANCELLED, None
                retried_before = view.retried
                generation = evolution.step_generation()
                best = self._best_payload(evolution, fitness_wrap, previous_best)
                previous_best = best
                committed = self._commit(
                    record.id,
                    record=generation,
                    retried=view.retried - retried_before,
                    state=evolution.state_dict(),
                    best=best,
                    stop=interrupt,
                )
                if not committed:
                    log.warning("run %s was taken over by another service process", record.id)
                    return None, None
                log.info(
                    "run %s: generation %d of %d, best %s cm/s",
                    record.id,
                    generation.generation,
                    evolution.spec.generations,
                    "-" if generation.best_cm_s is None else f"{generation.best_cm_s:.2f}",
                )
            return DONE, None
        except RunInterrupted:
            if self._cancelled(record.id):
                return CANCELLED, None
            return None, None
        except WorkerCrashError as error:
            return FAILED, str(error)
        except HormodularError as error:
            return FAILED, error.message
        except Exception as error:
            log.exception("run %s failed", record.id)
            return FAILED, f"internal error: {type(error).__name__}: {error}"

    # -- an unreachable database ------------------------------------------------------------
    def _database_down(self, error: StoreUnavailable) -> None:
        with self._lock:
            first = self._down_since is None
            if first:
                self._down_since = time.monotonic()
        if first:
            log.warning("%s; retrying with backoff (runs wait, nothing is lost)", error.message)

    def _database_back(self) -> None:
        with self._lock:
            since, self._down_since = self._down_since, None
        if since is not None:
            log.warning("the database is reachable again after %.1f s", time.monotonic() - since)

    def _patiently(self, call: Callable[..., T], *args: Any, stop: threading.Event, **kw: Any) -> T:
        """``call(*args, **kw)``, retried with backoff while the store is unavailable.

        Raises:
            RunInterrupted: ``stop`` was set while waiting for the database.
        """
        backoff = RETRY_FIRST_S
        while True:
            try:
                value = call(*args, **kw)
            except StoreUnavailable as error:
                self._database_down(error)
                if stop.wait(backoff) or self._stopping.is_set():
                    raise RunInterrupted("stopped while the database was unreachable") from None
                backoff = min(RETRY_MAX_S, backoff * 2)
                continue
            self._database_back()
            return value

    def _commit(
        self,
        run_id: str,
        *,
        record: GenerationRecord,
        retried: int,
        state: dict[str, Any],
        best: dict[str, Any] | None,
        stop: threading.Event,
    ) -> bool:
        """Commit one generation, retried while the store is unavailable; True once stored.

        A commit whose connection was lost may have reached the database; its retry is then
        refused as a repeat, so a refusal after a retry is checked against the stored run: the
        generation counts as committed when the run is still ours at that generation.
        """
        attempts = 0

        def attempt() -> bool:
            nonlocal attempts
            attempts += 1
            if attempts == 2:
                log.warning(
                    "run %s: generation %d waits for the database", run_id, record.generation
                )
            return self.store.commit_generation(
                run_id, self.owner, record=record, retried=retried, state=state, best=best
            )

        if self._patiently(attempt, stop=stop):
            return True
        if attempts == 1:
            return False
        stored = self._patiently(self.store.get_run, run_id, stop=stop)
        return (
            stored is not None
            and stored.owner == self.owner
            and stored.generation == record.generation
        )

    def _open(
        self, record: RunRecord, interrupt: threading.Event
    ) -> tuple[Evolution, Callable[[Callable[..., Any]], Callable[..., Any]], _RunView]:
        """The run's :class:`Evolution` (resumed if it has a state), task wrapper and view."""
        robot_yaml = self.store.robot_file(record.id)

        def wrap(function: Callable[..., Any]) -> Callable[..., Any]:
            return function if robot_yaml is None else WithRobotFile(function, robot_yaml)

        view = _RunView(self.executor, interrupt)
        fitness = wrap(self.fitness)
        spec_data = dict(record.spec)
        if robot_yaml is not None:
            spec_data["robot"] = str(materialise_robot(robot_yaml, self.robots_dir))
        state = self.store.state(record.id)
        if state is None:
            evolution = Evolution(RunSpec.from_dict(spec_data), evaluator=view, fitness=fitness)
            return evolution, wrap, view
        state = {**state, "spec": {**state["spec"], "robot": spec_data["robot"]}}
        log.info("run %s resumes after generation %d", record.id, record.generation)
        evolution = Evolution.from_state(state, evaluator=view, fitness=fitness, source=record.id)
        return evolution, wrap, view

    def _best_payload(
        self,
        evolution: Evolution,
        wrap: Callable[[Callable[..., Any]], Callable[..., Any]],
        previous: dict[str, Any] | None,
    ) -> dict[str, Any] | None:
        """The best individual as stored: gait/frequency texts, rows and its trajectory.

        The trajectory and the 3-D replay are one extra simulation, run only when the best
        individual changed.
        """
        from hormodular.evolve.rundir import frequency_table_text

        best = evolution.best
        if best is None:
            return None
        payload = best.to_dict()
        payload["frequency_table"] = frequency_table_text(best.configuration_id, best.frequency_hz)
        payload["trajectory"] = payload["replay"] = None
        if previous is not None and previous.get("genome") == payload["genome"]:
            payload["trajectory"] = previous.get("trajectory")
            payload["replay"] = previous.get("replay")
        elif self.trajectory is not None and math.isfinite(best.speed_cm_s):
            task = evolution.tasks(np.asarray([best.genome], dtype=float))[0]
            try:
                replayed = evolution.evaluator.map(wrap(self.trajectory), [task])[0]
                payload["trajectory"] = replayed["trajectory"]
                payload["replay"] = replayed.get("replay")
            except RunInterrupted:
                raise
            except Exception:
                log.exception("trajectory of the best gait failed")
        return payload
