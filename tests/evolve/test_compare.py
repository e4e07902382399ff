"""``compare``: our DE, our CMA-ES and scipy's DE on the same fitness and budget."""

from __future__ import annotations

import numpy as np

from hormodular.evolve import EvaluationTask, LocalExecutor
from hormodular.evolve.compare import compare, format_table, thesis_speed

CALLS: list[int] = []


def analytic_speed(task: EvaluationTask) -> float:
    """10 − Σ(g − 0.3)² cm/s (the thesis tripod speed 9.06 is reachable)."""
    CALLS.append(1)
    return 10.0 - float(np.sum((np.asarray(task.genes) - 0.3) ** 2))


def test_thesis_speeds() -> None:
    assert thesis_speed("MultiDof-7-tripod") == 9.06
    assert thesis_speed("MultiDof-9-quad") == 9.57
    assert thesis_speed("path/to/MultiDof-11-2.yaml") == 8.53
    assert thesis_speed("Test-2") is None


def test_compare_runs_every_optimiser_with_the_same_budget() -> None:
    CALLS.clear()
    result = compare(
        "MultiDof-7-tripod",
        seeds=[1, 2],
        population=10,
        generations=6,
        time_s=1.0,
        executor=LocalExecutor(1),
        fitness=analytic_speed,
    )
    assert len(CALLS) == 3 * 2 * 10 * 6  # every run spends exactly the budget
    assert [(r["optimizer"], r["seed"]) for r in result["runs"]] == [
        ("de", 1),
        ("de", 2),
        ("cmaes", 1),
        ("cmaes", 2),
        ("scipy", 1),
        ("scipy", 2),
    ]
    for run in result["runs"]:
        assert run["evaluations"] == 60 and len(run["curve"]) == 6
        assert run["curve"] == sorted(run["curve"])  # best so far
        assert run["best_cm_s"] == run["curve"][-1] <= 10.0
        reached = run["evaluations_to_thesis"]
        if run["best_cm_s"] >= 9.06:
            first = next(g for g, b in enumerate(run["curve"], start=1) if b >= 9.06)
            assert reached == 10 * first
        else:
            assert reached is None
    assert [s["optimizer"] for s in result["summary"]] == ["de", "cmaes", "scipy"]
    table = format_table(result)
    assert table.count("\n| ") == 4  # header + three optimisers


def test_a_robot_without_a_thesis_speed_reaches_nothing() -> None:
    result = compare(
        "Kusanagi-2",
        optimizers=["de"],
        seeds=[1],
        population=4,
        generations=1,
        time_s=1.0,
        executor=LocalExecutor(1),
        fitness=analytic_speed,
    )
    assert result["thesis_speed_cm_s"] is None
    assert result["summary"][0]["reached_thesis"] is None  # not 0 of 1
    row = format_table(result).splitlines()[-1]
    assert row.split(" | ")[2] == "n/a" and "0/1" not in row
