"""A three-node loopback Ray cluster loses a worker node, then its head, mid-run.

``hormodular.bench.cluster`` drives both: the service's run must finish as the same seed does
on the local pool, with the evaluations lost with the node retried and counted; while the head
is gone ``/api/health`` reports the executor down and the run stays ``running``, and when the
cluster is back the run resumes. One cluster serves the whole module (the head test restarts it).
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from hormodular.bench.cluster import (
    LoopbackCluster,
    local_reference,
    run_with_head_loss,
    run_with_node_loss,
)

pytestmark = pytest.mark.slow

# Two generations after the kill point, of 8 s episodes: each evaluation lasts a few tenths
# of a second even on an idle machine, so the node is caught mid-task (with 1.5 s episodes
# and one generation left, a quiet machine finished the run before the kill).
SPEC = {"robot": "MultiDof-7-tripod", "population": 4, "generations": 3, "time_s": 8.0, "seed": 3}


@pytest.fixture(scope="module")
def cluster_and_reference() -> Iterator[tuple[LoopbackCluster, dict[str, Any]]]:
    """The cluster, started once, and the same run on the local pool."""
    with LoopbackCluster(2) as cluster:
        reference = local_reference(SPEC)  # while the head boots
        cluster.start()
        yield cluster, reference


def test_worker_node_killed_mid_generation(cluster_and_reference, tmp_path: Path) -> None:
    cluster, reference = cluster_and_reference
    assert cluster.nodes == 3
    got = run_with_node_loss(cluster, SPEC, tmp_path, kill_delay_s=0.0)
    assert got["node_killed"]
    assert got["status"] == "done", got["error"]
    assert got["retried_evaluations"] >= 1
    assert got["gait_table"] == reference["gait_table"]
    assert got["history"] == reference["history"]
    assert [line["generation"] for line in got["history"]] == [1, 2, 3]


def test_head_killed_mid_run_waits_and_resumes(cluster_and_reference, tmp_path: Path) -> None:
    cluster, reference = cluster_and_reference
    got = run_with_head_loss(cluster, SPEC, tmp_path, kill_delay_s=0.2, outage_s=8.0)
    assert got["head_killed"]
    assert got["executor_down_reported"], "/api/health never said the executor was down"
    assert "degraded" in got["health_while_down"]
    assert got["statuses_while_down"] == ["running"]  # never failed for an infrastructure fault
    assert cluster.nodes == 3  # the cluster is back, with both worker nodes
    assert got["status"] == "done", got["error"]
    assert got["retried_evaluations"] >= 1  # the batch lost with the head was evaluated again
    assert got["gait_table"] == reference["gait_table"]
    assert got["history"] == reference["history"]
