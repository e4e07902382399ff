"""API latency of the evolve service while its workers keep every core busy, alone or under load.

Starts ``evolve serve`` (SQLite in a temporary folder, one worker per core), times
``GET /api/runs/{id}`` while nothing evaluates (baseline), then queues runs big enough to
saturate the workers and times the same request, one after another, while they evaluate.
Prints p50/p95/p99/max in milliseconds (``--json``: one object).

    python -m hormodular.bench.service --requests 400 --json

With ``--clients N --seconds S`` (load mode) N concurrent dashboards poll the run list, a run,
its history and its best gait and hold SSE streams (reconnecting with ``Last-Event-ID``)
while two runs execute; one JSON line with request and error counts, p50/p99 per endpoint,
the service's RSS growth after warm-up and SSE generations missing or received twice:

    python -m hormodular.bench.service --clients 50 --seconds 600 --json
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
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
    folder.mkdir(parents=True, exist_ok=True)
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


# -- many clients ---------------------------------------------------------------------------
#: The endpoints a dashboard polls, by the label the figures use.
ENDPOINTS = {
    "runs": "/api/runs",
    "run": "/api/runs/{id}",
    "history": "/api/runs/{id}/history",
    "best": "/api/runs/{id}/best",
}


def service_rss_bytes(pid: int) -> int:
    """Resident memory of one process (Linux ``/proc``), bytes."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) * 1024
    raise RuntimeError(f"no VmRSS for process {pid}")


@dataclass
class LoadFigures:
    """What the clients saw (shared by the client tasks of one event loop)."""

    latencies: dict[str, list[float]] = field(default_factory=dict)
    requests: int = 0
    errors: list[str] = field(default_factory=list)
    streams: list[list[int]] = field(default_factory=list)
    reconnects: int = 0

    def timed(self, endpoint: str, started: float) -> None:
        self.requests += 1
        self.latencies.setdefault(endpoint, []).append((time.perf_counter() - started) * 1000)


async def _poller(
    client: httpx.AsyncClient,
    run_ids: list[str],
    figures: LoadFigures,
    deadline: float,
    *,
    interval_s: float,
    offset: int,
    rng: random.Random,
) -> None:
    """One dashboard: about every ``interval_s`` the run list, one run, its history and best.

    Dashboards are opened at different moments and do not poll in step: each starts at a
    random phase of the interval and waits 0.9-1.1 × ``interval_s`` between polls (as a
    load generator such as Locust's ``between`` does). Clients that all fired at the same
    instant would measure the queue of their own synchronised burst.
    """
    await asyncio.sleep(rng.uniform(0.0, interval_s))
    turn = offset
    while time.monotonic() < deadline:
        run_id = run_ids[turn % len(run_ids)]
        turn += 1
        for endpoint, path in ENDPOINTS.items():
            started = time.perf_counter()
            try:
                answer = await client.get(path.format(id=run_id))
                figures.timed(endpoint, started)
                if answer.status_code != 200:
                    figures.errors.append(f"{endpoint}: HTTP {answer.status_code}")
            except httpx.HTTPError as error:
                figures.errors.append(f"{endpoint}: {type(error).__name__}")
        await asyncio.sleep(interval_s * rng.uniform(0.9, 1.1))


async def _stream(
    client: httpx.AsyncClient,
    run_id: str,
    figures: LoadFigures,
    deadline: float,
    *,
    reconnect_s: float,
    start_s: float,
    rng: random.Random,
) -> None:
    """Hold ``/events`` of one run; about every ``reconnect_s`` (0.5-1.5 ×) reconnect with
    ``Last-Event-ID``, the first connection after ``start_s``.

    Every generation id received is kept: a reconnection must continue exactly after the last
    one (nothing missing, nothing twice).
    """
    seen: list[int] = []
    figures.streams.append(seen)
    await asyncio.sleep(start_s)
    while time.monotonic() < deadline:
        headers = {"Last-Event-ID": str(seen[-1])} if seen else {}
        if seen:
            figures.reconnects += 1
        until = min(deadline, time.monotonic() + reconnect_s * rng.uniform(0.5, 1.5))
        started = time.perf_counter()
        try:
            async with client.stream(
                "GET", f"/api/runs/{run_id}/events", headers=headers
            ) as answer:
                figures.timed("events", started)
                if answer.status_code != 200:
                    figures.errors.append(f"events: HTTP {answer.status_code}")
                    await asyncio.sleep(1.0)
                    continue
                event, ident = None, None
                lines = answer.aiter_lines()
                while True:
                    left = until - time.monotonic()
                    if left <= 0:
                        break
                    try:
                        line = await asyncio.wait_for(anext(lines), timeout=left)
                    except (TimeoutError, StopAsyncIteration):
                        break
                    if line.startswith("event:"):
                        event = line.partition(":")[2].strip()
                    elif line.startswith("id:"):
                        ident = line.partition(":")[2].strip()
                    elif line == "":
                        if event == "generation" and ident is not None:
                            seen.append(int(ident))
                        event, ident = None, None
        except httpx.HTTPError as error:
            figures.errors.append(f"events: {type(error).__name__}")


def _sse_faults(streams: list[list[int]]) -> tuple[int, int]:
    """(generations missing, generations received twice) over every stream.

    A stream starts at generation 1 and must see each generation once, in order.
    """
    missing = duplicates = 0
    for seen in streams:
        duplicates += len(seen) - len(set(seen))
        if seen:
            missing += len(set(range(1, max(seen) + 1)) - set(seen))
    return missing, duplicates


async def _load(
    url: str,
    run_ids: list[str],
    *,
    clients: int,
    seconds: float,
    interval_s: float,
    reconnect_s: float,
    seed: int,
) -> LoadFigures:
    figures = LoadFigures()
    deadline = time.monotonic() + seconds
    limits = httpx.Limits(max_connections=4)
    sessions = [httpx.AsyncClient(base_url=url, timeout=30, limits=limits) for _ in range(clients)]
    try:
        tasks = []
        for k, session in enumerate(sessions):
            rng = random.Random(seed * 1_000_003 + k)  # each client its own, reproducible
            start_s = rng.uniform(0.0, interval_s)
            tasks.append(
                _poller(
                    session,
                    run_ids,
                    figures,
                    deadline,
                    interval_s=interval_s,
                    offset=k,
                    rng=random.Random(rng.getrandbits(32)),
                )
            )
            run_id = run_ids[k % len(run_ids)]
            tasks.append(
                _stream(
                    session,
                    run_id,
                    figures,
                    deadline,
                    reconnect_s=reconnect_s,
                    start_s=start_s,
                    rng=rng,
                )
            )
        await asyncio.gather(*tasks)
    finally:
        for session in sessions:
            await session.aclose()
    return figures


def _percentiles(latencies: dict[str, list[float]], q: float) -> dict[str, float]:
    return {name: round(float(np.percentile(values, q)), 2) for name, values in latencies.items()}


def measure_load(
    *,
    clients: int,
    seconds: float,
    workers: int,
    interval_s: float = 2.0,
    reconnect_s: float = 10.0,
    warm_up_s: float | None = None,
    seed: int = 0,
) -> dict[str, Any]:
    """``clients`` dashboards poll and stream two running runs for ``seconds``.

    Each client polls the run list, a run, its history and its best gait about every
    ``interval_s`` and holds the ``/events`` stream of one run, reconnecting with
    ``Last-Event-ID`` about every ``reconnect_s``; the clients' phases and jitter come from
    ``seed``. ``rss_growth`` compares the service process' resident memory at the end
    with its value after ``warm_up_s`` (default: a tenth of the time, at least 5 s).
    """
    warm_up = max(5.0, seconds / 10) if warm_up_s is None else warm_up_s
    # The runs must outlast the clients: with 1 s episodes an idle 2-core machine ran the
    # service's 500 generations in 8 of 10 minutes (2026-12-22); 20 s episodes take about
    # twice the time a generation and stay inside the service's budget.
    spec = {"robot": "MultiDof-7-tripod", "population": 4, "generations": 500, "time_s": 20.0}
    with tempfile.TemporaryDirectory(prefix="hm-bench-load-") as tmp:
        process, url = start_service(Path(tmp), workers, 2)
        try:
            with httpx.Client(base_url=url, timeout=30) as client:
                ids = [
                    client.post("/api/runs", json={**spec, "seed": s}).json()["id"] for s in (1, 2)
                ]
                # Both runs evaluating and each with a best gait, so every endpoint answers 200.
                deadline = time.monotonic() + 300
                while not all(client.get(f"/api/runs/{i}").json()["generation"] >= 1 for i in ids):
                    if time.monotonic() > deadline:
                        raise SystemExit("the runs did not start")
                    time.sleep(0.5)
                rss: list[int] = []

                def sample_after_warm_up() -> None:
                    time.sleep(warm_up)
                    rss.append(service_rss_bytes(process.pid))

                sampler = threading.Thread(target=sample_after_warm_up, daemon=True)
                sampler.start()
                load_before = os.getloadavg()[0]
                figures = asyncio.run(
                    _load(
                        url,
                        ids,
                        clients=clients,
                        seconds=seconds,
                        interval_s=interval_s,
                        reconnect_s=reconnect_s,
                        seed=seed,
                    )
                )
                rss_end = service_rss_bytes(process.pid)
                load_after = os.getloadavg()[0]
                sampler.join()
                runs = [client.get(f"/api/runs/{i}").json() for i in ids]
                for run_id in ids:
                    client.post(f"/api/runs/{run_id}/cancel")
        finally:
            stop_process(process, timeout_s=30.0)
    missing, duplicates = _sse_faults(figures.streams)
    return {
        "clients": clients,
        "seconds": seconds,
        "seed": seed,
        "requests": figures.requests,
        "errors": len(figures.errors),
        "p50_ms": _percentiles(figures.latencies, 50),
        "p99_ms": _percentiles(figures.latencies, 99),
        "rss_growth": round(rss_end / rss[0] - 1.0, 4),
        "rss_mb": [round(rss[0] / 2**20, 1), round(rss_end / 2**20, 1)],
        "sse_missing": missing,
        "sse_duplicates": duplicates,
        "sse_events": sum(len(seen) for seen in figures.streams),
        "sse_reconnects": figures.reconnects,
        "generations": [run["generation"] for run in runs],
        "run_statuses": [run["status"] for run in runs],
        "first_errors": figures.errors[:5],
        "workers": workers,
        "cores": os.cpu_count(),
        "load_average_1min": [round(load_before, 2), round(load_after, 2)],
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
    parser.add_argument(
        "--clients", type=int, metavar="N", help="N concurrent dashboards instead (load mode)"
    )
    parser.add_argument("--seconds", type=float, default=60.0, help="load mode duration (60)")
    parser.add_argument(
        "--interval", type=float, default=2.0, help="load mode: s between a client's polls (2)"
    )
    parser.add_argument(
        "--seed", type=int, default=0, help="load mode: seed of the clients' phases (0)"
    )
    parser.add_argument("--json", action="store_true", help="one JSON object on stdout")
    args = parser.parse_args(argv)
    if args.clients is not None:
        if args.clients < 1 or args.seconds <= 0:
            parser.error("--clients and --seconds must be positive")
        figures = measure_load(
            clients=args.clients,
            seconds=args.seconds,
            workers=args.workers,
            interval_s=args.interval,
            seed=args.seed,
        )
        _print(figures, as_json=args.json)
        return 0 if figures["errors"] == 0 and not figures["sse_missing"] else 1
    figures = measure(
        runs=args.runs,
        population=args.population,
        generations=args.generations,
        time_s=args.time,
        requests=args.requests,
        workers=args.workers,
    )
    _print(figures, as_json=args.json)
    return 0


def _print(figures: dict[str, object], *, as_json: bool) -> None:
    if as_json:
        print(json.dumps(figures), flush=True)
    else:
        for key, value in figures.items():
            print(f"{key:>24}: {value}")


if __name__ == "__main__":
    sys.exit(main())
