"""Side-by-side comparison: our DE, our CMA-ES and ``scipy.optimize.differential_evolution``.

All three see the same fitness (simulated speed, cm/s), the same genome and bounds, the same
budget (``population × generations`` evaluations) and the same executor (worker pool). For each
run we report the best speed after the budget and the number of evaluations after which the best
so far first reached the thesis' speed for that robot (counted per generation, i.e. in multiples
of the population; ``None`` if never reached).
"""

from __future__ import annotations

import logging
import math
import statistics
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from hormodular.evolve.errors import EvolveError
from hormodular.evolve.executor import Executor
from hormodular.evolve.fitness import evaluate_task
from hormodular.evolve.genome import GaitGenome
from hormodular.evolve.runner import Evolution, FitnessFunction, RunSpec, make_task

if TYPE_CHECKING:
    from hormodular.sim.episode import EngineName

log = logging.getLogger("hormodular.evolve")

#: Best speeds the thesis reached with DE (§7.2), cm/s.
THESIS_SPEEDS_CM_S: dict[str, float] = {
    "multidof-7-tripod": 9.06,
    "multidof-9-quad": 9.57,
    "multidof-11-2": 8.53,
}

COMPARED: tuple[str, ...] = ("de", "cmaes", "scipy")


def thesis_speed(robot: str) -> float | None:
    """The thesis' best speed for a robot name (or file), None if the thesis has none."""
    return THESIS_SPEEDS_CM_S.get(Path(robot).stem.lower())


class _ScipyCost:
    """Picklable cost for scipy (minimises): ``-speed``; a failed evaluation costs ``+inf``."""

    def __init__(self, genome: GaitGenome, spec: RunSpec, fitness: FitnessFunction) -> None:
        self.genome = genome
        self.spec = spec
        self.fitness = fitness

    def __call__(self, x: np.ndarray) -> float:
        speed = self.fitness(make_task(self.genome, np.asarray(x, dtype=float), self.spec))
        return -speed if math.isfinite(speed) else math.inf


def _reached(curve: list[float | None], population: int, target: float | None) -> int | None:
    if target is None:
        return None
    for generation, best in enumerate(curve, start=1):
        if best is not None and best >= target:
            return generation * population
    return None


def _run_ours(spec: RunSpec, executor: Executor, fitness: FitnessFunction) -> list[float | None]:
    evolution = Evolution(spec, evaluator=executor, fitness=fitness)
    evolution.run()
    return [record.best_cm_s for record in evolution.history]


def _run_scipy(spec: RunSpec, executor: Executor, fitness: FitnessFunction) -> list[float | None]:
    from scipy.optimize import Bounds, differential_evolution

    genome = GaitGenome.for_robot(spec.load_robot(), spec.resolved_bounds)
    curve: list[float | None] = []

    def pool_map(func: Any, items: Any) -> list[float]:
        costs = executor.map(func, list(items))
        finite = [-c for c in costs if math.isfinite(c)]
        previous = curve[-1] if curve else None
        best = max([*finite, *([] if previous is None else [previous])], default=None)
        curve.append(best)
        return costs

    rng = np.random.default_rng(spec.seed)
    differential_evolution(
        _ScipyCost(genome, spec, fitness),
        Bounds(-np.ones(genome.dim), np.ones(genome.dim)),
        strategy="rand1bin",
        maxiter=spec.generations - 1,  # the initial population is the first generation
        mutation=spec.de_f,
        recombination=spec.de_cr,
        rng=rng,
        tol=0.0,
        atol=0.0,
        polish=False,
        init=rng.uniform(-1.0, 1.0, (spec.population, genome.dim)),
        updating="deferred",
        workers=pool_map,
    )
    return curve


def compare(
    robot: str,
    *,
    optimizers: list[str] | tuple[str, ...] = COMPARED,
    seeds: list[int] | tuple[int, ...] = (1, 2, 3),
    population: int = 40,
    generations: int = 16,
    time_s: float = 30.0,
    engine: EngineName = "bullet",
    executor: Executor,
    fitness: FitnessFunction = evaluate_task,
) -> dict[str, Any]:
    """Run every optimiser with every seed on one robot; return the comparison (JSON-able).

    Returns:
        ``{"robot", "thesis_speed_cm_s", "budget", "runs": [...], "summary": [...]}``; each run
        has ``optimizer, seed, best_cm_s, evaluations, evaluations_to_thesis, wall_s, curve``.
    """
    unknown = sorted(set(optimizers) - set(COMPARED))
    if unknown:
        raise EvolveError(f"unknown optimiser(s) {unknown}", field="optimizers")
    if "scipy" in optimizers and population < 5:
        raise EvolveError(
            f"scipy's differential_evolution needs at least 5 individuals, got {population}",
            field="population",
        )
    target = thesis_speed(robot)
    runs = []
    for name in optimizers:
        for seed in seeds:
            spec = RunSpec(
                robot=robot,
                optimizer="de" if name == "scipy" else name,
                population=population,
                generations=generations,
                time_s=time_s,
                seed=seed,
                engine=engine,
            )
            start = time.monotonic()
            curve = (_run_scipy if name == "scipy" else _run_ours)(spec, executor, fitness)
            wall = time.monotonic() - start
            runs.append(
                {
                    "optimizer": name,
                    "seed": seed,
                    "best_cm_s": curve[-1] if curve else None,
                    "evaluations": len(curve) * population,
                    "evaluations_to_thesis": _reached(curve, population, target),
                    "wall_s": round(wall, 2),
                    "curve": curve,
                }
            )
            log.info("compare %s seed %d: best %s cm/s in %.1f s", name, seed, curve[-1], wall)
    return {
        "robot": robot,
        "thesis_speed_cm_s": target,
        "budget": {
            "population": population,
            "generations": generations,
            "time_s": time_s,
            "engine": engine,
            "workers": executor.workers,
        },
        "runs": runs,
        "summary": [
            _summarise(name, [r for r in runs if r["optimizer"] == name], target)
            for name in optimizers
        ],
    }


def _summarise(name: str, runs: list[dict[str, Any]], target: float | None) -> dict[str, Any]:
    """One optimiser's row; ``reached_thesis`` is None when the thesis has no speed here."""
    bests = [r["best_cm_s"] for r in runs if r["best_cm_s"] is not None]
    reached = [r["evaluations_to_thesis"] for r in runs if r["evaluations_to_thesis"] is not None]
    return {
        "optimizer": name,
        "runs": len(runs),
        "best_cm_s_mean": statistics.fmean(bests) if bests else None,
        "best_cm_s_min": min(bests, default=None),
        "best_cm_s_max": max(bests, default=None),
        "reached_thesis": None if target is None else len(reached),
        "evaluations_to_thesis_median": statistics.median(reached) if reached else None,
        "wall_s": round(sum(r["wall_s"] for r in runs), 2),
    }


def format_table(result: dict[str, Any]) -> str:
    """A Markdown table of a :func:`compare` result's summary."""
    target = result["thesis_speed_cm_s"]
    budget = result["budget"]
    lines = [
        f"{result['robot']}: population {budget['population']} × {budget['generations']} "
        f"generations, {budget['time_s']:g} s per evaluation, {budget['engine']}, "
        f"{budget['workers']} workers; thesis speed {target if target is not None else 'n/a'} cm/s",
        "",
        "| optimiser | best cm/s (mean, min–max) | reached thesis | evaluations to thesis (median) "
        "| wall s |",
        "|---|---|---|---|---|",
    ]

    def fmt(value: float | None) -> str:
        return "–" if value is None else f"{value:.2f}"

    def reached(row: dict[str, Any]) -> str:  # no thesis speed: nothing to reach
        return "n/a" if row["reached_thesis"] is None else f"{row['reached_thesis']}/{row['runs']}"

    for row in result["summary"]:
        to_thesis = row["evaluations_to_thesis_median"]
        lines.append(
            f"| {row['optimizer']} | {fmt(row['best_cm_s_mean'])} ({fmt(row['best_cm_s_min'])}–"
            f"{fmt(row['best_cm_s_max'])}) | {reached(row)} | "
            f"{'–' if to_thesis is None else f'{to_thesis:g}'} | {row['wall_s']:.1f} |"
        )
    return "\n".join(lines)
