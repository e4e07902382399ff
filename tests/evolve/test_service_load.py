"""Sixty seconds of concurrent dashboards against a service running two runs (``bench.service``).

Ten clients poll the run list, a run, its history and its best gait every 2 s and hold an SSE
stream each, reconnecting with ``Last-Event-ID`` every 10 s: no request may fail and no stream
may miss or repeat a generation. (The 50-client, 10-minute figures are in docs/service.md.)
"""

from __future__ import annotations

import pytest

from hormodular.bench.service import ENDPOINTS, measure_load

pytestmark = pytest.mark.slow


def test_sixty_seconds_of_ten_clients_lose_and_repeat_nothing() -> None:
    figures = measure_load(clients=10, seconds=60.0, workers=2)
    assert figures["errors"] == 0, figures["first_errors"]
    assert figures["sse_missing"] == 0
    assert figures["sse_duplicates"] == 0
    # Generations arrived, and streams were resumed with Last-Event-ID, many times.
    assert figures["sse_events"] >= 10 * 2
    assert figures["sse_reconnects"] >= 10 * 4
    assert set(figures["p99_ms"]) == {*ENDPOINTS, "events"}
    # Each client polls 4 endpoints every 2 s: at least half of that got through.
    assert figures["requests"] >= 10 * 4 * 30 // 2
    assert figures["run_statuses"] == ["running", "running"]
