"""Ray executor on a real local Ray cluster (``ray start --head`` on loopback).

The same seed must give the same run on Ray (the service started with ``--executor ray``) as
the engine on the local process pool.
"""

from __future__ import annotations

import os
import secrets
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from hormodular.bench.ports import free_port
from hormodular.evolve.executor import LocalExecutor
from hormodular.evolve.rayexec import RayExecutor
from hormodular.evolve.runner import Evolution, RunSpec

from .test_service_runs import ServiceProcess, finished, outcome, wait_for

pytestmark = pytest.mark.slow

SPEC: dict[str, Any] = {
    "robot": "MultiDof-7-tripod",
    "population": 6,
    "generations": 2,
    "time_s": 1.0,
    "seed": 8,
}


class RayHead:
    """A one-node Ray cluster in its own process group, temp files in a private folder."""

    def __init__(self) -> None:
        # Short path: Ray's Unix socket names must fit in 107 bytes.
        self.folder = Path(tempfile.mkdtemp(prefix="hmray", dir="/tmp"))
        self.port = free_port()
        # Ray ≥ 2.61 requires a token; loopback-only binding needs the "no cluster" switch.
        self.env = {
            "RAY_AUTH_TOKEN": secrets.token_hex(16),
            "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0",
        }
        command = [sys.executable, "-m", "ray.scripts.scripts", "start", "--head", "--block"]
        command += [
            "--node-ip-address=127.0.0.1",
            f"--port={self.port}",
            f"--ray-client-server-port={free_port()}",
            f"--dashboard-port={free_port()}",
            f"--dashboard-agent-listen-port={free_port()}",
            "--include-dashboard=false",
            "--disable-usage-stats",
            "--num-cpus=2",
            "--object-store-memory=80000000",
            f"--temp-dir={self.folder}",
        ]
        self.log = open(self.folder / "head.log", "wb")
        self.process = subprocess.Popen(
            command,
            stdout=self.log,
            stderr=subprocess.STDOUT,
            start_new_session=True,
            env={**os.environ, **self.env},
        )

    @property
    def address(self) -> str:
        """``HOST:PORT`` of the cluster."""
        return f"127.0.0.1:{self.port}"

    def wait_ready(self, timeout_s: float = 90.0) -> None:
        """Wait for ``ray start`` to report the cluster up."""
        deadline = time.monotonic() + timeout_s
        while b"Ray runtime started" not in (self.folder / "head.log").read_bytes():
            if self.process.poll() is not None or time.monotonic() > deadline:
                pytest.fail((self.folder / "head.log").read_text()[-3000:])
            time.sleep(0.3)

    def stop(self) -> None:
        """SIGTERM the whole group, SIGKILL after 3 s, delete the temp folder."""
        for sig, wait_s in ((signal.SIGTERM, 3), (signal.SIGKILL, 15)):
            try:
                os.killpg(self.process.pid, sig)
            except ProcessLookupError:
                break
            try:
                self.process.wait(timeout=wait_s)
            except subprocess.TimeoutExpired:
                continue
        try:
            os.killpg(self.process.pid, signal.SIGKILL)  # the raylet's children
        except ProcessLookupError:
            pass
        self.log.close()
        shutil.rmtree(self.folder, ignore_errors=True)


@pytest.fixture(scope="module")
def local_reference() -> Evolution:
    """The run on the local process pool."""
    with LocalExecutor(2) as local:
        evolution = Evolution(RunSpec(**SPEC), evaluator=local)
        evolution.run()
    return evolution


@pytest.fixture(scope="module")
def ray_head(request: pytest.FixtureRequest) -> Iterator[RayHead]:
    """A Ray cluster for this module; the driver side sees the same token.

    The local reference run is computed while the cluster boots.
    """
    head = RayHead()
    saved = {key: os.environ.get(key) for key in head.env}
    os.environ.update(head.env)
    try:
        request.getfixturevalue("local_reference")
        head.wait_ready()
        yield head
    finally:
        head.stop()
        for key, value in saved.items():
            if value is None:
                os.environ.pop(key, None)
            else:
                os.environ[key] = value


def test_service_with_ray_executor(
    ray_head: RayHead, local_reference: Evolution, tmp_path: Path
) -> None:
    reference = local_reference
    service = ServiceProcess(
        f"sqlite:///{tmp_path / 'runs.db'}",
        tmp_path / "service.log",
        "--executor",
        "ray",
        "--ray-address",
        ray_head.address,
        env=ray_head.env,
    )
    try:
        assert service.client.get("/api/health").json()["executor"] == "ray"
        run_id = service.client.post("/api/runs", json=SPEC).json()["id"]
        assert wait_for(lambda: finished(service.client, run_id))["status"] == "done"
        result = outcome(service.client, run_id)
    finally:
        service.stop()
    assert result["gait_table"] == reference.best.gait_table
    expected = [
        {k: v for k, v in r.to_dict().items() if k in {"generation", "best_cm_s", "mean_cm_s"}}
        for r in reference.history
    ]
    got = [{k: g[k] for k in ("generation", "best_cm_s", "mean_cm_s")} for g in result["history"]]
    assert got == expected


def test_ray_map_keeps_order_and_cancels(ray_head: RayHead) -> None:
    import math
    import threading

    from hormodular.evolve.executor import RunInterrupted

    executor = RayExecutor(ray_head.address)
    try:
        assert executor.map(math.sqrt, [16.0, 1.0, 9.0, 4.0]) == [4.0, 1.0, 3.0, 2.0]
        cancel = threading.Event()
        threading.Timer(0.5, cancel.set).start()
        started = time.monotonic()
        with pytest.raises(RunInterrupted):
            executor.map(time.sleep, [3.0] * 4, cancel=cancel)
        assert time.monotonic() - started < 3.0
    finally:
        executor.close()
