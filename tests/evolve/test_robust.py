"""``evolve run --robust N``: common random numbers, the statistic, the records, bad input.

The bookkeeping runs on an analytic fitness that reads the task's world (no physics); the
``slow`` tests evolve a two-module robot in MuJoCo and check the fitness against episodes
run independently through ``hormodular.sim.robustness``, the worker count and a kill -9.
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
from collections import defaultdict
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from hormodular.cli import main
from hormodular.evolve import EvaluationTask, Evolution, EvolveError, LocalExecutor, RunSpec
from hormodular.evolve.robust import generation_worlds, robust_fitness, worlds_seed
from hormodular.sim.perturb import PerturbationModel, World

from .test_sim_runs import _hormodular, _results
from .test_store import postgres_cluster, store  # noqa: F401 - fixtures

SEEN: list[EvaluationTask] = []


def world_speed(task: EvaluationTask) -> float:
    """A speed that depends on the genes and on the world (its friction), recording tasks."""
    SEEN.append(task)
    assert task.world is not None
    return 10.0 - float(np.sum((np.asarray(task.genes) - 0.3) ** 2)) + 5.0 * task.world.friction


def test_worlds_seed_depends_on_run_seed_and_generation_only() -> None:
    seeds = {worlds_seed(s, g) for s in (0, 1, 2) for g in range(1, 6)}
    assert len(seeds) == 15 and all(0 <= s < 2**32 for s in seeds)
    assert worlds_seed(1, 3) == worlds_seed(1, 3)
    # The worlds of a seed are sim robustness' samples 0..N-1 of that seed.
    model = PerturbationModel()
    assert generation_worlds(77, 3, 5) == [model.sample(77, i, 5) for i in range(3)]


def test_robust_statistics_by_hand() -> None:
    speeds = [4.0, 1.0, 3.0, 2.0]
    assert robust_fitness(speeds, "mean") == 2.5
    assert robust_fitness(speeds, "worst") == 1.0
    # 10th percentile of 4 values, linear: lowest + 0.3 * (second - lowest).
    assert robust_fitness(speeds, "p10") == pytest.approx(1.3)
    assert math.isnan(robust_fitness([2.0, math.nan], "mean"))  # one failed world fails it


@pytest.mark.parametrize("optimizer", ["de", "cmaes"])
@pytest.mark.parametrize("statistic", ["mean", "p10", "worst"])
def test_every_individual_of_a_generation_meets_the_same_worlds(
    optimizer: str, statistic: str
) -> None:
    SEEN.clear()
    spec = RunSpec(
        robot="MultiDof-7-tripod",
        optimizer=optimizer,
        population=6,
        generations=3,
        time_s=1.0,
        seed=4,
        engine="mujoco",
        robust=3,
        robust_statistic=statistic,
    )
    evolution = Evolution(spec, evaluator=LocalExecutor(1), fitness=world_speed)
    records = []
    told: list[np.ndarray] = []
    tell = evolution.optimizer.tell

    def recording_tell(fitness: np.ndarray | list[float]) -> None:
        told.append(np.array(fitness, float))
        tell(fitness)

    evolution.optimizer.tell = recording_tell  # type: ignore[method-assign]  # spy on the optimiser
    start = 0
    for generation in (1, 2, 3):
        records.append(evolution.step_generation())
        tasks, start = SEEN[start:], len(SEEN)
        seed = worlds_seed(4, generation)
        assert records[-1].worlds_seed == seed
        worlds = generation_worlds(seed, 3, 7)
        # DE re-measures its 6 members with the 6 trials; CMA-ES only its 6 samples.
        batch = 12 if optimizer == "de" and generation > 1 else 6
        assert len(tasks) == 3 * batch
        by_genes: dict[tuple[float, ...], list[World]] = defaultdict(list)
        for task in tasks:
            by_genes[task.genes].append(task.world)
        assert all(seen == worlds for seen in by_genes.values())
        # The fitness told is the statistic of the per-world speeds of each trial.
        trials = [task.genes for task in tasks[:batch]][:6]
        expected = [
            robust_fitness([world_speed_of(g, w) for w in worlds], statistic) for g in trials
        ]
        np.testing.assert_allclose(told[-1], expected, rtol=1e-12)
    assert [r.to_dict()["worlds_seed"] for r in records] == [worlds_seed(4, g) for g in (1, 2, 3)]


def world_speed_of(genes: tuple[float, ...], world: World) -> float:
    """:func:`world_speed` without the recording, by hand."""
    assert world.friction is not None
    return 10.0 - sum((g - 0.3) ** 2 for g in genes) + 5.0 * world.friction


def test_de_compares_trials_with_members_measured_in_the_same_worlds() -> None:
    SEEN.clear()
    spec = RunSpec(
        robot="MultiDof-7-tripod", population=5, generations=2, time_s=1.0, engine="bullet",
        robust=2,
    )  # fmt: skip
    evolution = Evolution(spec, evaluator=LocalExecutor(1), fitness=world_speed)
    evolution.step_generation()
    evolution.step_generation()
    worlds = generation_worlds(worlds_seed(1, 2), 2, 7)
    fitness = evolution.optimizer.fitness  # type: ignore[attr-defined]  # a DE attribute
    survivors = evolution.optimizer.incumbents()
    assert survivors is not None
    for row, value in zip(survivors, fitness, strict=True):
        # Every member, kept or replaced, is scored in generation 2's worlds.
        mean = np.mean([world_speed_of(tuple(row), w) for w in worlds])
        assert value == pytest.approx(mean, rel=1e-12)


def test_a_nominal_run_records_no_worlds_seed() -> None:
    from .test_runner import analytic_speed

    spec = RunSpec(robot="MultiDof-7-tripod", population=4, generations=1, time_s=1.0)
    record = Evolution(spec, evaluator=LocalExecutor(1), fitness=analytic_speed).step_generation()
    assert record.worlds_seed is None


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"robust": -1}, "robust"),
        ({"robust": 1.5}, "robust"),
        ({"robust": 2, "robust_statistic": "median"}, "robust_statistic"),
        ({"robust": 2, "engine": "planar"}, "engine"),
    ],
)
def test_bad_robust_specs_name_the_field(change: dict, field: str) -> None:
    with pytest.raises(EvolveError) as caught:
        RunSpec(robot="MultiDof-7-tripod", **change)
    assert caught.value.field == field


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--robust", "-1"], "--robust"),
        (["--robust", "two"], "--robust"),
        (["--robust", "2", "--robust-statistic", "median"], "--robust-statistic"),
        (["--robust", "2", "--engine", "planar"], "--engine"),
    ],
)
def test_bad_robust_flags_exit_2(argv: list[str], message: str, tmp_path: Path, capsys) -> None:
    out = tmp_path / "run"
    try:
        code = main(["evolve", "run", "Test-2", *argv, "--out", str(out)])
    except SystemExit as exit_:  # refused while parsing
        code = int(exit_.code or 0)
    assert code == 2
    assert message in capsys.readouterr().err
    assert not (out / "state.json").exists()


def test_the_service_takes_robust_runs(tmp_path: Path) -> None:
    from .test_service_api import TINY, error_fields, make_client

    with make_client(tmp_path) as client:
        made = client.post("/api/runs", json={**TINY, "engine": "mujoco", "robust": 3})
        assert made.status_code in (200, 201), made.text
        spec = client.get(f"/api/runs/{made.json()['id']}").json()["spec"]
        assert spec["robust"] == 3 and spec["robust_statistic"] == "mean"
        for change, field in (
            ({"robust": -1}, "robust"),
            ({"robust": 2, "robust_statistic": "median"}, "robust_statistic"),
            ({"robust": 2, "engine": "planar"}, "engine"),
            # 6 x 8 x 1 s x 1000 worlds x 2 (DE) is over the 76 800 s a run may cost.
            ({"robust": 1000, "generations": 8}, "budget"),
        ):
            refused = client.post("/api/runs", json={**TINY, **change})
            assert refused.status_code == 422, (change, refused.text)
            assert field in error_fields(refused), change


def test_the_service_store_keeps_each_generations_worlds_seed(store) -> None:  # noqa: F811
    from hormodular.evolve.runner import GenerationRecord
    from hormodular.evolve.service.store import new_owner_id

    run = store.create_run({"robot": "MultiDof-7-tripod"}, robot_name="MultiDof-7-tripod")
    owner = new_owner_id()
    store.claim_next(owner, lease_s=30)
    for generation, seed in ((1, 2**32 - 1), (2, None)):  # the largest seed; a nominal row
        record = GenerationRecord(
            generation=generation,
            evaluations=4 * generation,
            best_cm_s=1.0,
            mean_cm_s=1.0,
            worst_cm_s=1.0,
            wall_s=0.1,
            worlds_seed=seed,
        )
        assert store.commit_generation(run.id, owner, record=record, state={}, best=None)
    history = [row.to_dict() for row in store.history(run.id)]
    assert [row["worlds_seed"] for row in history] == [2**32 - 1, None]


def test_an_older_database_gets_the_worlds_seed_column(tmp_path: Path) -> None:
    import sqlite3

    from hormodular.evolve.service.sqlstore import SqlRunStore

    url = f"sqlite:///{tmp_path / 'old.db'}"
    SqlRunStore(url).close()
    with sqlite3.connect(tmp_path / "old.db") as db:  # as a version before robust runs
        db.execute("ALTER TABLE evolve_generations DROP COLUMN worlds_seed")
    reopened = SqlRunStore(url)
    try:
        run = reopened.create_run({"robot": "Test-2"}, robot_name="Test-2")
        assert reopened.history(run.id) == []
    finally:
        reopened.close()
    with sqlite3.connect(tmp_path / "old.db") as db:
        columns = {row[1] for row in db.execute("PRAGMA table_info(evolve_generations)")}
    assert "worlds_seed" in columns


# -- against the simulator ----------------------------------------------------------------
ROBOT = "Test-2"
BUDGET = ["--population", "4", "--generations", "3", "--time", "0.5", "--engine", "mujoco"]
ROBUST = [*BUDGET, "--robust", "2"]


@pytest.fixture(scope="module")
def robust_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("robust") / "one-worker"
    done = _hormodular("evolve", "run", ROBOT, *ROBUST, "--workers", "1", "--out", str(out))
    assert done.returncode == 0, done.stderr
    return out


@pytest.mark.slow
def test_the_robust_fitness_is_the_mean_of_independent_per_world_episodes(
    robust_run: Path,
) -> None:
    from hormodular.controller import GaitParameters, GaitTable
    from hormodular.sim.robustness import GaitJob, run_jobs
    from hormodular.sim.settings import SimSettings

    history = [json.loads(x) for x in (robust_run / "history.jsonl").read_text().splitlines()]
    assert [r["generation"] for r in history] == [1, 2, 3]
    assert [r["worlds_seed"] for r in history] == [worlds_seed(1, g) for g in (1, 2, 3)]
    best = json.loads((robust_run / "best.json").read_text())
    seed = history[best["generation"] - 1]["worlds_seed"]
    table = GaitTable(entries={int(i): GaitParameters(a, o, p) for i, a, o, p in best["rows"]})
    base = GaitJob(
        robot=ROBOT,
        gait_table=table,
        frequency_hz=best["frequency_hz"],
        oscillators=None,
        controller="open-loop",
        servo="futaba3003s",
        settings=SimSettings(),
        time_s=0.5,
        world=World(),
        engine="mujoco",
    )
    model = PerturbationModel()
    worlds = [model.sample(seed, i, 2) for i in range(2)]
    speeds = run_jobs([replace(base, world=w) for w in worlds])
    assert speeds[0] != speeds[1]  # the two worlds really differ
    assert best["speed_cm_s"] == pytest.approx(float(np.mean(speeds)), rel=1e-9)
    nominal = run_jobs([base])[0]
    assert nominal != pytest.approx(best["speed_cm_s"], rel=1e-6)


@pytest.mark.slow
def test_a_robust_run_is_the_same_with_two_workers(robust_run: Path, tmp_path: Path) -> None:
    out = tmp_path / "two-workers"
    done = _hormodular("evolve", "run", ROBOT, *ROBUST, "--workers", "2", "--out", str(out))
    assert done.returncode == 0, done.stderr
    assert _results(out) == _results(robust_run)


@pytest.mark.slow
def test_a_robust_run_killed_9_resumes_identically(robust_run: Path, tmp_path: Path) -> None:
    out = tmp_path / "killed"
    command = [sys.executable, "-m", "hormodular.cli", "evolve", "run", ROBOT, *ROBUST]
    command += ["--workers", "1", "--json", "--out", str(out)]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, text=True)
    try:
        assert process.stdout is not None
        for line in process.stdout:
            if json.loads(line).get("generation") == 1:
                break  # generation 1 is on disk; generations 2 and 3 are still to come
        os.kill(process.pid, signal.SIGKILL)
    finally:
        process.wait(timeout=60)
    assert process.returncode == -signal.SIGKILL
    state = json.loads((out / "state.json").read_text())
    assert 1 <= len(state["history"]) < 3  # killed mid-run
    resumed = _hormodular("evolve", "resume", str(out), "--workers", "1", "--json")
    assert resumed.returncode == 0, resumed.stderr
    assert json.loads(resumed.stdout.splitlines()[-1])["generations"] == 3
    assert _results(out) == _results(robust_run)
