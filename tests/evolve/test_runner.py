"""The Evolution stepper and the run folder, with an analytic fitness (no physics).

The fitness here is a smooth function of the genes (maximum 10 cm/s at every gene = 0.3), run
in-process (``LocalExecutor(1)``), so these tests check the engine's bookkeeping quickly; the
simulator is exercised in ``test_sim_runs.py``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from hormodular.evolve import (
    TRIPOD_BOUNDS,
    EvaluationTask,
    Evolution,
    EvolveError,
    LocalExecutor,
    RunSpec,
    resume_evolution,
    run_evolution,
)

SEEN: list[EvaluationTask] = []


def analytic_speed(task: EvaluationTask) -> float:
    """10 − Σ(g − 0.3)², recording every task it sees."""
    SEEN.append(task)
    return 10.0 - float(np.sum((np.asarray(task.genes) - 0.3) ** 2))


def failing_speed(task: EvaluationTask) -> float:
    """Like :func:`analytic_speed`, but every individual with a first gene > 0 fails."""
    return math.nan if task.genes[0] > 0.0 else analytic_speed(task)


class Crash(RuntimeError):
    """Stands in for a killed process."""


CRASH_AFTER: list[int] = []


def crashing_speed(task: EvaluationTask) -> float:
    """Raises once the budget in CRASH_AFTER[0] evaluations is used up."""
    if CRASH_AFTER and len(SEEN) >= CRASH_AFTER[0]:
        raise Crash
    return analytic_speed(task)


def _spec(**overrides) -> RunSpec:
    values: dict[str, Any] = {
        "robot": "MultiDof-7-tripod",
        "population": 8,
        "generations": 6,
        "time_s": 1.0,
    }
    values.update(overrides)
    return RunSpec(**values)


def _comparable(state: dict) -> dict:
    """State without wall-clock times (and cma's pickle, whose bytes include timings)."""
    state = json.loads(json.dumps(state))
    state.pop("wall_s")
    state["optimizer"].pop("cma_pickle_base64", None)
    for record in state["history"]:
        record.pop("wall_s")
    return state


@pytest.mark.parametrize("optimizer", ["de", "cmaes"])
def test_evolution_improves_and_keeps_records(optimizer: str) -> None:
    evolution = Evolution(
        _spec(optimizer=optimizer, generations=10),
        evaluator=LocalExecutor(1),
        fitness=analytic_speed,
    )
    records = [evolution.step_generation() for _ in range(10)]
    assert [r.generation for r in records] == list(range(1, 11))
    assert [r.evaluations for r in records] == [8 * g for g in range(1, 11)]
    bests = [r.best_cm_s for r in records]
    assert bests == sorted(bests)  # best so far never decreases
    assert bests[-1] > records[0].generation_best_cm_s
    for r in records:
        assert r.worst_cm_s <= r.mean_cm_s <= r.generation_best_cm_s <= r.best_cm_s <= 10.0
    assert evolution.finished
    with pytest.raises(EvolveError):
        evolution.step_generation()
    best = evolution.best
    assert best.speed_cm_s == bests[-1]
    assert best.seed == 1 and len(best.genome) == evolution.genome.dim


def test_decoded_tasks_respect_the_tripod_bounds() -> None:
    SEEN.clear()
    Evolution(_spec(generations=5), evaluator=LocalExecutor(1), fitness=analytic_speed).run()
    assert len(SEEN) == 40
    for task in SEEN:
        assert task.time_s == 1.0 and task.engine == "bullet"
        assert 0.0 <= task.frequency_hz <= TRIPOD_BOUNDS.frequency_max_hz
        for _, amplitude, offset, phase in task.rows:
            assert 0.0 <= amplitude <= 80.0 and abs(offset) <= 45.0 and 0.0 <= phase < 360.0
            assert amplitude + abs(offset) <= 90.0 + 1e-9


@pytest.mark.parametrize("optimizer", ["de", "cmaes"])
def test_state_round_trips_through_json_mid_run_and_continues_identically(optimizer: str) -> None:
    spec = _spec(optimizer=optimizer)
    reference = Evolution(spec, evaluator=LocalExecutor(1), fitness=analytic_speed)
    reference.run()
    interrupted = Evolution(spec, evaluator=LocalExecutor(1), fitness=analytic_speed)
    for _ in range(3):
        interrupted.step_generation()
    text = json.dumps(interrupted.state_dict(), allow_nan=False)
    resumed = Evolution.from_state(
        json.loads(text), evaluator=LocalExecutor(1), fitness=analytic_speed
    )
    assert resumed.generation == 3
    resumed.run()
    assert _comparable(resumed.state_dict()) == _comparable(reference.state_dict())
    assert resumed.best == reference.best
    assert np.array_equal(resumed.optimizer.ask(), reference.optimizer.ask())


def test_failed_evaluations_are_survived_and_counted() -> None:
    evolution = Evolution(_spec(generations=4), evaluator=LocalExecutor(1), fitness=failing_speed)
    evolution.run()
    failed = [r.failed for r in evolution.history]
    assert failed[0] > 0  # about half of a uniform initial population has g0 > 0
    assert evolution.best is not None and evolution.best.genome[0] <= 0.0
    json.dumps(evolution.state_dict(), allow_nan=False)


def test_run_folder_files_and_schemas(tmp_path: Path) -> None:
    out = tmp_path / "run"
    evolution = run_evolution(
        _spec(generations=3), out, executor=LocalExecutor(1), fitness=analytic_speed
    )
    lines = (out / "history.jsonl").read_text().splitlines()
    assert len(lines) == 3
    for number, line in enumerate(lines, start=1):
        record = json.loads(line)
        assert record["generation"] == number and record["evaluations"] == 8 * number
        for key in ("best_cm_s", "mean_cm_s", "worst_cm_s", "wall_s"):
            assert isinstance(record[key], float)
    best = json.loads((out / "best.json").read_text())
    assert {"speed_cm_s", "genome", "gait_table", "frequency_hz", "seed"} <= set(best)
    assert best["speed_cm_s"] == evolution.best.speed_cm_s == json.loads(lines[-1])["best_cm_s"]
    assert (out / "gait-table.txt").read_text() == best["gait_table"]
    from hormodular.controller import load_frequency_table, load_gait_table

    table = load_gait_table(out / "gait-table.txt")
    assert sorted(table.entries) == sorted(set(evolution.genome.module_ids))
    frequencies = load_frequency_table(out / "frequency.txt")
    assert list(frequencies.entries.values()) == pytest.approx([best["frequency_hz"]])
    with pytest.raises(EvolveError) as error:
        run_evolution(_spec(), out, executor=LocalExecutor(1), fitness=analytic_speed)
    assert error.value.field == "out"


def test_crash_then_resume_gives_the_uninterrupted_result(tmp_path: Path) -> None:
    spec = _spec(generations=5)
    run_evolution(spec, tmp_path / "whole", executor=LocalExecutor(1), fitness=analytic_speed)
    SEEN.clear()
    CRASH_AFTER[:] = [8 * 2 + 3]  # dies inside generation 3
    try:
        with pytest.raises(Crash):
            run_evolution(
                spec, tmp_path / "broken", executor=LocalExecutor(1), fitness=crashing_speed
            )
    finally:
        CRASH_AFTER.clear()
    assert len(json.loads((tmp_path / "broken" / "state.json").read_text())["history"]) == 2
    resume_evolution(tmp_path / "broken", executor=LocalExecutor(1), fitness=crashing_speed)
    for name in ("gait-table.txt", "frequency.txt", "best.json"):
        assert (tmp_path / "broken" / name).read_text() == (tmp_path / "whole" / name).read_text()
    whole = json.loads((tmp_path / "whole" / "state.json").read_text())
    broken = json.loads((tmp_path / "broken" / "state.json").read_text())
    assert _comparable(broken) == _comparable(whole)


def test_a_second_writer_of_a_run_folder_is_refused_until_the_first_dies(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import subprocess
    import sys

    from hormodular.cli import main

    out = tmp_path / "run"
    run_evolution(_spec(generations=2), out, executor=LocalExecutor(1), fitness=analytic_speed)
    holder = subprocess.Popen(  # stands for an 'evolve run --out DIR' still going
        [
            sys.executable,
            "-c",
            "import sys, time; from pathlib import Path; "
            "from hormodular.evolve.rundir import run_folder_lock\n"
            "with run_folder_lock(Path(sys.argv[1])):\n"
            "    print('locked', flush=True); time.sleep(120)",
            str(out),
        ],
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        assert holder.stdout.readline().strip() == "locked"
        before = (out / "state.json").read_bytes()
        assert main(["evolve", "resume", str(out), "--workers", "1"]) == 2
        err = capsys.readouterr().err
        assert f"another process (pid {holder.pid}) is writing this run folder" in err
        assert (out / "state.json").read_bytes() == before  # nothing written
    finally:
        holder.kill()  # as kill -9: the kernel drops the lock with the process
        holder.wait()
    state = json.loads((out / "state.json").read_text())
    state["spec"]["generations"] = 3
    (out / "state.json").write_text(json.dumps(state))
    resumed = resume_evolution(out, executor=LocalExecutor(1), fitness=analytic_speed)
    assert resumed.generation == 3
