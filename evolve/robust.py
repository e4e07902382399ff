"""Robust fitness: an individual scored over N perturbed worlds with common random numbers.

With ``RunSpec.robust = N`` every individual of generation ``g`` is simulated in the same
N worlds, ``PerturbationModel().sample(worlds_seed(seed, g), i, modules)`` for
``i < N`` (the worlds ``hormodular sim robustness --seed worlds_seed(seed, g)`` samples
first), and its fitness is one statistic of the N speeds (:data:`STATISTICS`). The
seed of generation ``g`` depends on the run seed and ``g`` alone, so a run is
deterministic, independent of the worker count and resumes identically.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Literal, get_args

import numpy as np

from hormodular.sim.perturb import PerturbationModel, World

#: Robust statistics of the N per-world speeds: the mean (default), the 10th percentile
#: (linear interpolation, as ``numpy.percentile`` and ``sim robustness``' ``p10_cm_s``),
#: the worst world.
RobustStatistic = Literal["mean", "p10", "worst"]
#: The names of :data:`RobustStatistic`.
STATISTICS: tuple[str, ...] = get_args(RobustStatistic)
#: Separates the worlds' seed stream from every other use of the run seed.
_WORLDS_TAG = 0x574F524C  # "WORL"


def worlds_seed(run_seed: int, generation: int) -> int:
    """Seed of the worlds of ``generation`` (1-based) of a run seeded ``run_seed``.

    A 32-bit integer from ``numpy.random.SeedSequence([tag, run_seed, generation])``,
    whose output numpy keeps stable across versions.
    """
    sequence = np.random.SeedSequence([_WORLDS_TAG, int(run_seed), int(generation)])
    return int(sequence.generate_state(1, np.uint32)[0])


def generation_worlds(seed: int, count: int, module_count: int) -> list[World]:
    """The ``count`` worlds of a worlds seed (sample ``i`` of ``PerturbationModel()``)."""
    model = PerturbationModel()
    return [model.sample(seed, i, module_count) for i in range(count)]


def robust_fitness(speeds: Sequence[float], statistic: str = "mean") -> float:
    """One individual's fitness from its per-world speeds (cm/s).

    NaN when any world's physics failed: a gait that breaks the simulation in one world
    of N is scored as the worst, as a failed nominal episode is.
    """
    values = np.asarray(speeds, float)
    if values.size == 0 or not np.all(np.isfinite(values)):
        return math.nan
    if statistic == "mean":
        return float(values.mean())
    if statistic == "p10":
        return float(np.percentile(values, 10))
    if statistic == "worst":
        return float(values.min())
    raise ValueError(f"unknown robust statistic {statistic!r}")
