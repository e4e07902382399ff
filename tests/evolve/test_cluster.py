"""A three-node loopback Ray cluster loses a worker node mid-run (``hormodular.bench.cluster``).

The service's run must finish as the same seed does on the local pool, with the evaluations
of the killed node retried and counted.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from hormodular.bench.cluster import LoopbackCluster, local_reference, run_with_node_loss

pytestmark = pytest.mark.slow

# Two generations after the kill point, of 8 s episodes: each evaluation lasts a few tenths
# of a second even on an idle machine, so the node is caught mid-task (with 1.5 s episodes
# and one generation left, a quiet machine finished the run before the kill).
SPEC = {"robot": "MultiDof-7-tripod", "population": 4, "generations": 3, "time_s": 8.0, "seed": 3}


def test_worker_node_killed_mid_generation(tmp_path: Path) -> None:
    with LoopbackCluster(2) as cluster:
        reference = local_reference(SPEC)  # while the head boots
        cluster.start()
        assert cluster.nodes == 3
        got = run_with_node_loss(cluster, SPEC, tmp_path, kill_delay_s=0.0)
    assert got["node_killed"]
    assert got["status"] == "done", got["error"]
    assert got["retried_evaluations"] >= 1
    assert got["gait_table"] == reference["gait_table"]
    assert got["history"] == reference["history"]
    assert [line["generation"] for line in got["history"]] == [1, 2, 3]
