"""A Ray cluster that loses a node, then its head, mid-run: the service must give the local result.

Starts a loopback cluster laid out as separate machines would be — a Ray head and two worker
nodes, each its own ``ray start`` process with its own raylet, one CPU and its own loopback
address (127.0.0.2, .3, .4) — and ``evolve serve --executor ray --ray-address HEAD`` on it.
One run is queued; while its second generation evaluates, one worker node is SIGKILLed (its
raylet and its workers, the whole process group). The run must finish with the same best gait
and history as the same seed on the local process pool, the lost evaluations retried and
counted in ``timings.retried_evaluations``. Then, on the same cluster, a second run loses
the head (every process of the head node SIGKILLed): ``/api/health`` must report the executor
down, the run must stay ``running``, and once the cluster is started again at the same
address the run must finish with the same result. Prints one JSON line with ``--json``:

    python -m hormodular.bench.cluster --json
    {"nodes": 3, "node_killed": true, "retried_evaluations": 2, "identical": true,
     "head_killed": true, "executor_down_reported": true, ..., "head_identical": true, ...}
"""

from __future__ import annotations

import argparse
import json
import os
import secrets
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import httpx

from hormodular.bench.ports import free_port
from hormodular.bench.service import start_service, stop_process

#: The run of the benchmark (the test uses a smaller one).
SPEC = {"robot": "MultiDof-7-tripod", "population": 6, "generations": 3, "time_s": 2.0, "seed": 8}

#: Failure detection tuned for a loopback cluster: a dead raylet is declared dead in ~2 s.
FAST_FAILURE_DETECTION = {
    "RAY_health_check_initial_delay_ms": "1000",
    "RAY_health_check_period_ms": "500",
    "RAY_health_check_timeout_ms": "1000",
    "RAY_health_check_failure_threshold": "3",
}


class ClusterError(RuntimeError):
    """A Ray node did not start or the run did not end as expected."""


class RayNode:
    """One ``ray start --block`` process (head or worker) in its own process group.

    Killing the node's session is what losing the machine does: the raylet, its object store
    and every worker process of the node die at once.
    """

    def __init__(
        self,
        folder: Path,
        name: str,
        env: dict[str, str],
        *,
        head_port: int | None = None,
        join: str | None = None,
        ip: str = "127.0.0.2",
        cpus: int = 1,
    ) -> None:
        self.name = name
        self.ip = ip
        self.log_path = folder / f"{name}.log"
        command = [sys.executable, "-m", "ray.scripts.scripts", "start", "--block"]
        command += [
            f"--node-ip-address={ip}",
            f"--num-cpus={cpus}",
            "--object-store-memory=80000000",
            f"--dashboard-agent-listen-port={free_port()}",
            "--disable-usage-stats",
            f"--temp-dir={folder / name}",
        ]
        if join is None:
            command += [
                "--head",
                f"--port={head_port or free_port()}",
                f"--ray-client-server-port={free_port()}",
                f"--dashboard-port={free_port()}",
                "--include-dashboard=false",
            ]
        else:
            command += [f"--address={join}"]
        self._log = open(self.log_path, "wb")
        self.process = subprocess.Popen(
            command,
            stdout=self._log,
            stderr=subprocess.STDOUT,
            start_new_session=True,
            env={**os.environ, **env},
        )

    def wait_ready(self, timeout_s: float = 120.0) -> None:
        """Wait for ``ray start`` to report the node up."""
        deadline = time.monotonic() + timeout_s
        while b"Ray runtime started" not in self.log_path.read_bytes():
            if self.process.poll() is not None or time.monotonic() > deadline:
                tail = self.log_path.read_text(errors="replace")[-3000:]
                raise ClusterError(f"Ray node {self.name} did not start:\n{tail}")
            time.sleep(0.3)

    def _titles(self) -> dict[int, bytes]:
        """Process id → command line of every process of the node's session.

        Ray puts each worker in its own process group, but all stay in the session that
        ``ray start`` opened.
        """
        found = {}
        for entry in Path("/proc").iterdir():
            if not entry.name.isdigit():
                continue
            try:
                if os.getsid(int(entry.name)) == self.process.pid:
                    found[int(entry.name)] = (entry / "cmdline").read_bytes()
            except (OSError, ProcessLookupError):
                continue
        return found

    def busy(self) -> bool:
        """True while one of the node's workers runs a task (process title ``ray::_call``)."""
        return any(title.startswith(b"ray::_call") for title in self._titles().values())

    def kill(self) -> None:
        """SIGKILL every process of the node at once (raylet, object store, workers)."""
        for pid in self._titles():
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        self.process.wait()

    def stop(self) -> None:
        """SIGTERM the node (``ray start --block`` stops its processes), SIGKILL after 5 s."""
        stop_process(self.process, timeout_s=5.0)
        self.kill()
        self._log.close()


class LoopbackCluster:
    """A Ray head (127.0.0.2) and ``workers`` worker nodes (127.0.0.3, ...), one CPU each.

    ``env`` holds what a driver needs to join (the auth token); a context manager that stops
    every node and deletes the temporary folder on exit.
    """

    def __init__(self, workers: int = 2, *, folder: Path | None = None) -> None:
        # Short path: Ray's Unix socket names must fit in 107 bytes.
        self.folder = Path(folder or tempfile.mkdtemp(prefix="hmclu", dir="/tmp"))
        self._owns_folder = folder is None
        self.env = {
            "RAY_AUTH_TOKEN": secrets.token_hex(16),
            # Multi-node mode; in it Ray turns "127.0.0.1" (not 127.0.0.2...) into the host's
            # public address, so the nodes use the other loopback addresses.
            "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "1",
            **FAST_FAILURE_DETECTION,
        }
        self.port = free_port()
        self.head = RayNode(self.folder, "head", self.env, head_port=self.port)
        self.workers: list[RayNode] = []
        self._count = workers
        self._restarts = 0

    @property
    def address(self) -> str:
        """``HOST:PORT`` of the head (the service's ``--ray-address``)."""
        return f"{self.head.ip}:{self.port}"

    @property
    def nodes(self) -> int:
        """Head plus worker nodes."""
        return 1 + len(self.workers)

    def start(self) -> LoopbackCluster:
        """Wait for the head, then start and wait for the worker nodes."""
        self.head.wait_ready()
        for k in range(self._count):
            # Each node its own loopback address, as on separate machines (127.0.0.0/8 is lo).
            ip = f"127.0.0.{k + 3}"
            name = f"worker{k + 1}" + (f"-{self._restarts}" if self._restarts else "")
            node = RayNode(self.folder, name, self.env, join=self.address, ip=ip)
            self.workers.append(node)
            node.wait_ready()  # one at a time: a loaded GCS times out concurrent joins
        return self

    def kill_head(self) -> None:
        """SIGKILL every process of the head node at once: the head machine is gone."""
        self.head.kill()

    def restart(self) -> None:
        """Bring the cluster back at the same head address: a new head, then new worker nodes.

        A Ray cluster without an external Redis does not survive its head: the worker nodes
        of the old head cannot join the new one, so they are replaced too (as a supervisor
        such as systemd restarting ``ray start`` on each machine would do).
        """
        for node in [*self.workers, self.head]:
            node.stop()
        self._restarts += 1
        name = f"head{self._restarts}"
        self.head = RayNode(self.folder, name, self.env, head_port=self.port)
        self.workers = []
        self.start()

    def stop(self) -> None:
        """Stop every node and delete the temporary folder."""
        for node in [*self.workers, self.head]:
            node.stop()
        if self._owns_folder:
            shutil.rmtree(self.folder, ignore_errors=True)

    def __enter__(self) -> LoopbackCluster:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()


def local_reference(spec: dict[str, Any]) -> dict[str, Any]:
    """The same run on the local process pool: best gait table and history figures."""
    from hormodular.evolve.executor import LocalExecutor
    from hormodular.evolve.runner import Evolution, RunSpec

    with LocalExecutor(1) as local:
        evolution = Evolution(RunSpec(**spec), evaluator=local)
        evolution.run()
    assert evolution.best is not None
    return {
        "gait_table": evolution.best.gait_table,
        "history": [_figures(line.to_dict()) for line in evolution.history],
    }


def _figures(line: dict[str, Any]) -> dict[str, Any]:
    return {key: line[key] for key in ("generation", "evaluations", "best_cm_s", "mean_cm_s")}


def _ended(run: dict[str, Any]) -> dict[str, Any] | None:
    return None if run["status"] in ("queued", "running") else run


def _wait(condition: Callable[[], Any], timeout_s: float, what: str) -> Any:
    deadline = time.monotonic() + timeout_s
    while True:
        value = condition()
        if value:
            return value
        if time.monotonic() > deadline:
            raise ClusterError(f"timed out waiting for {what}")
        time.sleep(0.1)


@contextmanager
def _service_on(cluster: LoopbackCluster, folder: Path) -> Iterator[httpx.Client]:
    """``evolve serve --executor ray`` on ``cluster`` (one run at a time) and a client of it."""
    process, url = start_service(
        folder,
        workers=cluster.nodes,
        runs=1,
        extra=["--executor", "ray", "--ray-address", cluster.address],
        env=cluster.env,
    )
    try:
        with httpx.Client(base_url=url, timeout=30) as client:
            yield client
    finally:
        stop_process(process, timeout_s=30.0)


def _outcome(client: httpx.Client, run_id: str, timeout_s: float) -> dict[str, Any]:
    """Wait for the run's end; its status, error, gait table, history and retries."""
    final = _wait(lambda: _ended(client.get(f"/api/runs/{run_id}").json()), timeout_s, "the end")
    best = client.get(f"/api/runs/{run_id}/best").json()
    history = client.get(f"/api/runs/{run_id}/history").json()
    return {
        "status": final["status"],
        "error": final.get("error"),
        "gait_table": best.get("gait_table"),
        "history": [_figures(line) for line in history],
        "retried_evaluations": final["timings"]["retried_evaluations"],
    }


def _started(
    client: httpx.Client, spec: dict[str, Any], generation: int, timeout_s: float
) -> tuple[str, Callable[[], dict[str, Any]], bool]:
    """Queue ``spec``, wait for ``generation``; (run id, run getter, still running)."""
    run_id = client.post("/api/runs", json=spec).json()["id"]

    def run() -> dict[str, Any]:
        return client.get(f"/api/runs/{run_id}").json()

    _wait(
        lambda: run()["generation"] >= generation or run()["status"] != "running",
        timeout_s,
        f"generation {generation}",
    )
    return run_id, run, run()["status"] == "running"


def run_with_node_loss(
    cluster: LoopbackCluster,
    spec: dict[str, Any],
    folder: Path,
    *,
    kill_after_generation: int = 1,
    kill_delay_s: float = 0.5,
    timeout_s: float = 600.0,
) -> dict[str, Any]:
    """Queue ``spec`` on a service using ``cluster``; kill a worker node mid-run.

    The node is killed once generation ``kill_after_generation`` is committed and, after
    ``kill_delay_s``, one of the node's workers is evaluating (its process title says so), so
    at least one evaluation is lost with it.

    Returns:
        ``{"status", "error", "gait_table", "history", "retried_evaluations", "node_killed"}``.
    """
    with _service_on(cluster, folder) as client:
        run_id, run, node_killed = _started(client, spec, kill_after_generation, timeout_s)
        if node_killed:
            time.sleep(kill_delay_s)
            victim = cluster.workers[-1]
            _wait(lambda: victim.busy() or _ended(run()), timeout_s, "a task on the node")
            node_killed = victim.busy()
            victim.kill()
        return {**_outcome(client, run_id, timeout_s), "node_killed": node_killed}


def run_with_head_loss(
    cluster: LoopbackCluster,
    spec: dict[str, Any],
    folder: Path,
    *,
    kill_after_generation: int = 1,
    kill_delay_s: float = 0.5,
    outage_s: float = 20.0,
    timeout_s: float = 600.0,
) -> dict[str, Any]:
    """Queue ``spec`` on a service using ``cluster``; kill the head mid-run, bring it back.

    Once generation ``kill_after_generation`` is committed (plus ``kill_delay_s``), every
    process of the head node is SIGKILLed. For ``outage_s`` the run's status and
    ``/api/health`` are watched; then the cluster is started again at the same address.

    Returns:
        ``{"status", "error", "gait_table", "history", "retried_evaluations", "head_killed",
        "executor_down_reported", "down_reported_after_s", "statuses_while_down",
        "health_while_down", "resumed_after_s"}``.
    """
    statuses: set[str] = set()
    health_statuses: set[str] = set()
    reported_after = resumed_after = None
    with _service_on(cluster, folder) as client:

        def health() -> dict[str, Any]:
            return client.get("/api/health").json()

        run_id, run, head_killed = _started(client, spec, kill_after_generation, timeout_s)
        if head_killed:
            time.sleep(kill_delay_s)
            cluster.kill_head()
            killed_at = time.monotonic()
            while time.monotonic() < killed_at + outage_s:
                answer = health()
                health_statuses.add(answer["status"])
                if not answer["executor_up"] and reported_after is None:
                    reported_after = time.monotonic() - killed_at
                statuses.add(run()["status"])
                time.sleep(0.5)
            restarted_at = time.monotonic()
            cluster.restart()
            _wait(lambda: health()["executor_up"], timeout_s, "the executor up again")
            resumed_after = time.monotonic() - restarted_at
        got = _outcome(client, run_id, timeout_s)
    return {
        **got,
        "head_killed": head_killed,
        "executor_down_reported": reported_after is not None,
        "down_reported_after_s": None if reported_after is None else round(reported_after, 1),
        "statuses_while_down": sorted(statuses),
        "health_while_down": sorted(health_statuses),
        "resumed_after_s": None if resumed_after is None else round(resumed_after, 1),
    }


def _identical(got: dict[str, Any], reference: dict[str, Any]) -> bool:
    return (
        got["status"] == "done"
        and got["gait_table"] == reference["gait_table"]
        and got["history"] == reference["history"]
    )


def measure(spec: dict[str, Any], *, workers: int = 2, outage_s: float = 20.0) -> dict[str, Any]:
    """Run both scenarios on one cluster; the figures of the JSON line.

    First a worker node is lost mid-run, then (on the same cluster) the head, for
    ``outage_s``; each run must end as the local reference does.
    """
    started = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="hm-bench-cluster-") as tmp:
        cluster = LoopbackCluster(workers)
        try:
            reference = local_reference(spec)  # while the head boots
            cluster.start()
            nodes = cluster.nodes
            node = run_with_node_loss(cluster, spec, Path(tmp) / "node")
            head = run_with_head_loss(cluster, spec, Path(tmp) / "head", outage_s=outage_s)
        finally:
            cluster.stop()
    return {
        "nodes": nodes,
        "node_killed": node["node_killed"],
        "retried_evaluations": node["retried_evaluations"],
        "identical": _identical(node, reference),
        "head_killed": head["head_killed"],
        "outage_s": outage_s,
        "executor_down_reported": head["executor_down_reported"],
        "down_reported_after_s": head["down_reported_after_s"],
        "statuses_while_down": head["statuses_while_down"],
        "head_back_after_restart_s": head["resumed_after_s"],
        "head_retried_evaluations": head["retried_evaluations"],
        "head_identical": _identical(head, reference),
        "wall_s": round(time.monotonic() - started, 1),
        "status": node["status"],
        "error": node["error"] or head["error"],
    }


def main(argv: list[str] | None = None) -> int:
    """Command line of the benchmark; exit 1 when the run was not identical."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--population", type=int, default=SPEC["population"])
    parser.add_argument("--generations", type=int, default=SPEC["generations"])
    parser.add_argument("--time", type=float, default=SPEC["time_s"], help="s per evaluation")
    parser.add_argument("--seed", type=int, default=SPEC["seed"])
    parser.add_argument(
        "--outage",
        type=float,
        default=20.0,
        help="s the head stays down (20; Ray's driver "
        "gives up after 60, so > 60 shows the service outliving it)",
    )
    parser.add_argument("--json", action="store_true", help="one JSON object on stdout")
    args = parser.parse_args(argv)
    spec = {
        **SPEC,
        "population": args.population,
        "generations": args.generations,
        "time_s": args.time,
        "seed": args.seed,
    }
    figures = measure(spec, outage_s=args.outage)
    if args.json:
        print(json.dumps(figures))
    else:
        for key, value in figures.items():
            print(f"{key:>20}: {value}")
    proven = ("node_killed", "identical", "head_killed", "executor_down_reported", "head_identical")
    survived = figures["statuses_while_down"] in (["running"], ["queued"], ["queued", "running"])
    return 0 if survived and all(figures[key] for key in proven) else 1


if __name__ == "__main__":
    sys.exit(main())
