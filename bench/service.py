"""API latency of the evolve service while its workers keep every core busy.

Starts ``evolve serve`` (SQLite in a temporary folder, one worker per core), times
``GET /api/runs/{id}`` while nothing evaluates (baseline), then queues runs big enough to
saturate the workers and times the same request, one after another, while they evaluate.
Prints p50/p95/p99/max in milliseconds (``--json``: one object).

    python -m hormodular.bench.service --requests 400 --json
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import httpx
import numpy as np


def start_service(
    folder: Path,
    workers: int,
    runs: int,
    *,
    extra: Sequence[str] = (),
    env: Mapping[str, str] | None = None,
) -> tuple[subprocess.Popen[bytes], str]:
    """``evolve serve`` on SQLite in ``folder``, in its own process group; (process, URL).

    Returns once the service answers ``/api/health``.
    """
    command = [sys.executable, "-m", "hormodular.cli", "evolve", "serve", "--port", "0"]
    command += ["--db", f"sqlite:///{folder / 'bench.db'}", "--workers", str(workers)]
    command += ["--max-runs", str(runs), *extra]
    log = open(folder / "service.log", "wb")
    process = subprocess.Popen(
        command,
        stdout=subprocess.PIPE,
        stderr=log,
        start_new_session=True,
        env={**os.environ, **(env or {})},
    )
    assert process.stdout is not None
    banner = process.stdout.readline().decode()
    if "http://" not in banner:
        raise SystemExit(f"the service did not start; see {folder / 'service.log'}")
    url = banner.split()[-1].rstrip("/")
    with httpx.Client(base_url=url, timeout=30) as client:
        deadline = time.monotonic() + 60
        while True:
            try:
                client.get("/api/health").raise_for_status()
                return process, url
            except httpx.HTTPError:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.2)


def stop_process(process: subprocess.Popen[bytes], *, timeout_s: float) -> None:
    """SIGTERM a process started in its own group; SIGKILL the group after ``timeout_s``."""
    if process.poll() is None:
        process.send_signal(signal.SIGTERM)
    try:
        process.wait(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        process.wait()


def _timed_gets(client: httpx.Client, ids: list[str], count: int) -> tuple[list[float], int]:
    """Milliseconds of ``count`` sequential ``GET /api/runs/{id}``; how many saw a running run."""
    latencies, running = [], 0
    for k in range(count):
        started = time.perf_counter()
        answer = client.get(f"/api/runs/{ids[k % len(ids)]}")
        latencies.append((time.perf_counter() - started) * 1000.0)
        answer.raise_for_status()
        running += answer.json()["status"] == "running"
        time.sleep(0.01)
    return latencies, running


def measure(
    *, runs: int, population: int, generations: int, time_s: float, requests: int, workers: int
) -> dict[str, Any]:
    """Run the benchmark and return its figures."""
    with tempfile.TemporaryDirectory(prefix="hm-bench-service-") as tmp:
        process, url = start_service(Path(tmp), workers, runs)
        try:
            client = httpx.Client(base_url=url, timeout=30)
            spec = {
                "robot": "MultiDof-7-tripod",
                "population": population,
                "generations": generations,
                "time_s": time_s,
            }
            # Baseline: the same request while nothing evaluates (the machine's own noise).
            idle_id = client.post("/api/runs", json={**spec, "seed": 99}).json()["id"]
            client.post(f"/api/runs/{idle_id}/cancel")
            while client.get(f"/api/runs/{idle_id}").json()["status"] != "cancelled":
                time.sleep(0.1)
            idle = _timed_gets(client, [idle_id], requests // 2)[0]
            ids = [
                client.post("/api/runs", json={**spec, "seed": s}).json()["id"] for s in range(runs)
            ]
            # Wait until every run is evaluating (the pool is up and busy).
            while not all(client.get(f"/api/runs/{i}").json()["status"] == "running" for i in ids):
                time.sleep(0.1)
            time.sleep(3.0)  # past the worker start-up, into steady evaluation
            load_before = os.getloadavg()[0]
            latencies, under_load = _timed_gets(client, ids, requests)
            load_after = os.getloadavg()[0]
            statuses = [client.get(f"/api/runs/{i}").json()["status"] for i in ids]
        finally:
            stop_process(process, timeout_s=30.0)
    values = np.asarray(latencies)
    return {
        "idle_p50_ms": round(float(np.percentile(idle, 50)), 2),
        "idle_p99_ms": round(float(np.percentile(idle, 99)), 2),
        "requests": requests,
        "requests_while_running": under_load,
        "runs": runs,
        "workers": workers,
        "cores": os.cpu_count(),
        "load_average_1min": [round(load_before, 2), round(load_after, 2)],
        "p50_ms": round(float(np.percentile(values, 50)), 2),
        "p95_ms": round(float(np.percentile(values, 95)), 2),
        "p99_ms": round(float(np.percentile(values, 99)), 2),
        "max_ms": round(float(values.max()), 2),
        "run_statuses_after": statuses,
    }


def main(argv: list[str] | None = None) -> int:
    """Command line of the benchmark."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=2, help="concurrent runs (2)")
    parser.add_argument("--population", type=int, default=8)
    parser.add_argument("--generations", type=int, default=6)
    parser.add_argument("--time", type=float, default=2.0, help="simulated s per evaluation")
    parser.add_argument("--requests", type=int, default=400)
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--json", action="store_true", help="one JSON object on stdout")
    args = parser.parse_args(argv)
    figures = measure(
        runs=args.runs,
        population=args.population,
        generations=args.generations,
        time_s=args.time,
        requests=args.requests,
        workers=args.workers,
    )
    if args.json:
        print(json.dumps(figures))
    else:
        for key, value in figures.items():
            print(f"{key:>24}: {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
