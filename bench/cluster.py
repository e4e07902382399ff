"""A Ray cluster that loses a node mid-run: the evolve service must still give the local result.

Starts a loopback cluster laid out as separate machines would be — a Ray head and two worker
nodes, each its own ``ray start`` process with its own raylet, one CPU and its own loopback
address (127.0.0.2, .3, .4) — and ``evolve serve --executor ray --ray-address HEAD`` on it.
One run is queued; while its second generation evaluates, one worker node is SIGKILLed (its
raylet and its workers, the whole process group). The run must finish with the same best gait
and history as the same seed on the local process pool, the lost evaluations retried and
counted in ``timings.retried_evaluations``. Prints one JSON line with ``--json``:

    python -m hormodular.bench.cluster --json
    {"nodes": 3, "node_killed": true, "retried_evaluations": 2, "identical": true, "wall_s": 61.2}
"""

from __future__ import annotations

import argparse
import json
import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import httpx

from hormodular.bench.service import start_service, stop_process
from hormodular.evolve.executor import LocalExecutor
from hormodular.evolve.runner import Evolution, RunSpec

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


def free_port() -> int:
    """A TCP port free on the loopback interface right now."""
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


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
            node = RayNode(self.folder, f"worker{k + 1}", self.env, join=self.address, ip=ip)
            self.workers.append(node)
            node.wait_ready()  # one at a time: a loaded GCS times out concurrent joins
        return self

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
        ``{"status", "gait_table", "history", "retried_evaluations", "node_killed"}``.
    """
    process, url = start_service(
        folder,
        workers=cluster.nodes,
        runs=1,
        extra=["--executor", "ray", "--ray-address", cluster.address],
        env=cluster.env,
    )
    try:
        client = httpx.Client(base_url=url, timeout=30)
        run_id = client.post("/api/runs", json=spec).json()["id"]

        def run() -> dict[str, Any]:
            return client.get(f"/api/runs/{run_id}").json()

        _wait(
            lambda: run()["generation"] >= kill_after_generation or run()["status"] != "running",
            timeout_s,
            f"generation {kill_after_generation}",
        )
        node_killed = run()["status"] == "running"
        if node_killed:
            time.sleep(kill_delay_s)
            victim = cluster.workers[-1]
            _wait(lambda: victim.busy() or _ended(run()), timeout_s, "a task on the node")
            node_killed = victim.busy()
            victim.kill()
        final = _wait(lambda: _ended(run()), timeout_s, "the end of the run")
        best = client.get(f"/api/runs/{run_id}/best").json()
        history = client.get(f"/api/runs/{run_id}/history").json()
    finally:
        stop_process(process, timeout_s=30.0)
    return {
        "status": final["status"],
        "error": final.get("error"),
        "gait_table": best.get("gait_table"),
        "history": [_figures(line) for line in history],
        "retried_evaluations": final["timings"]["retried_evaluations"],
        "node_killed": node_killed,
    }


def measure(spec: dict[str, Any], *, workers: int = 2) -> dict[str, Any]:
    """Run the benchmark; the figures of its JSON line plus the run's status and error."""
    started = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="hm-bench-cluster-") as tmp:
        cluster = LoopbackCluster(workers)
        try:
            reference = local_reference(spec)  # while the head boots
            cluster.start()
            nodes = cluster.nodes
            got = run_with_node_loss(cluster, spec, Path(tmp))
        finally:
            cluster.stop()
    return {
        "nodes": nodes,
        "node_killed": got["node_killed"],
        "retried_evaluations": got["retried_evaluations"],
        "identical": got["status"] == "done"
        and got["gait_table"] == reference["gait_table"]
        and got["history"] == reference["history"],
        "wall_s": round(time.monotonic() - started, 1),
        "status": got["status"],
        "error": got["error"],
    }


def main(argv: list[str] | None = None) -> int:
    """Command line of the benchmark; exit 1 when the run was not identical."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--population", type=int, default=SPEC["population"])
    parser.add_argument("--generations", type=int, default=SPEC["generations"])
    parser.add_argument("--time", type=float, default=SPEC["time_s"], help="s per evaluation")
    parser.add_argument("--seed", type=int, default=SPEC["seed"])
    parser.add_argument("--json", action="store_true", help="one JSON object on stdout")
    args = parser.parse_args(argv)
    spec = {
        **SPEC,
        "population": args.population,
        "generations": args.generations,
        "time_s": args.time,
        "seed": args.seed,
    }
    figures = measure(spec)
    if args.json:
        print(json.dumps(figures))
    else:
        for key, value in figures.items():
            print(f"{key:>20}: {value}")
    return 0 if figures["identical"] and figures["node_killed"] else 1


if __name__ == "__main__":
    sys.exit(main())
