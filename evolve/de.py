"""Differential evolution, rand/1/bin, exactly the thesis' Algorithm 1, as an ask/tell optimiser.

Hand-written rather than taken from ``scipy.optimize.differential_evolution`` because scipy's
solver owns the evaluation loop (no ask/tell, no JSON state to resume from); scipy's version is
run side by side in ``hormodular evolve compare``.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from hormodular.evolve.errors import EvolveError
from hormodular.evolve.optimizer import (
    GENE_HIGH,
    GENE_LOW,
    Optimizer,
    fitness_from_json,
    fitness_to_json,
    rng_from_json,
    rng_state_to_json,
    worst_if_failed,
)


def reflect_into_bounds(
    x: np.ndarray, low: float = GENE_LOW, high: float = GENE_HIGH
) -> np.ndarray:
    """Fold values that left ``[low, high]`` back in, like a mirror at each bound.

    ``a + F·(b − c)`` with F = 1 lands outside the box for about a third of the genes; clipping
    would pile them onto the bounds (maximum amplitude, maximum offset), reflection keeps the
    spread of the mutation. Values inside the box are returned unchanged.
    """
    width = high - low
    shifted = np.mod(np.asarray(x, dtype=float) - low, 2.0 * width)
    reflected: np.ndarray = low + np.where(shifted > width, 2.0 * width - shifted, shifted)
    return reflected


class DifferentialEvolution(Optimizer):
    """Thesis Algorithm 1 (DE/rand/1/bin, Storn & Price 1997), maximising.

    Generation 1 is the random initial population, uniform in ``[-1, 1]^dim``. Every later
    generation builds one trial ``y`` per member ``x``: three distinct members ``a, b, c``
    (all different from ``x``), one forced gene ``R``, and for each gene ``i``
    ``y_i = a_i + F·(b_i − c_i)`` if ``U(0,1) < CR`` or ``i = R``, else ``y_i = x_i``; genes
    outside ``[-1, 1]`` are reflected back in (:func:`reflect_into_bounds`). ``y`` replaces
    ``x`` only if ``J(y) > J(x)`` (strictly, as in the thesis). All trials of a generation are
    built from the same population and evaluated as one batch (the synchronous form of the
    algorithm, so a generation parallelises).

    Args:
        dim: genome length.
        population: NP ≥ 4 (thesis: 40).
        f: differential weight F ∈ [0, 2] (thesis/ECF default 1).
        cr: crossover rate CR ∈ [0, 1] (thesis/ECF default 0.9).
        seed: seed of the private :class:`numpy.random.Generator`.
    """

    name: ClassVar[str] = "de"

    def __init__(
        self, dim: int, *, population: int = 40, f: float = 1.0, cr: float = 0.9, seed: int = 1
    ) -> None:
        super().__init__(dim, population=population, seed=seed)
        if not 0.0 <= f <= 2.0:
            raise EvolveError(f"must be in [0, 2], got {f}", field="f")
        if not 0.0 <= cr <= 1.0:
            raise EvolveError(f"must be in [0, 1], got {cr}", field="cr")
        self.f = float(f)
        self.cr = float(cr)
        self._rng = np.random.default_rng(self.seed)
        self._generation = 0
        self._members: np.ndarray | None = None  # (population, dim)
        self._fitness: np.ndarray | None = None  # (population,), -inf = failed
        self._pending: np.ndarray | None = None  # asked, not yet told

    @property
    def generation(self) -> int:
        """Number of completed generations (1 after the initial population was told)."""
        return self._generation

    @property
    def members(self) -> np.ndarray | None:
        """Current population ``(population, dim)`` (a copy), None before the first tell."""
        return None if self._members is None else self._members.copy()

    @property
    def fitness(self) -> np.ndarray | None:
        """Fitness of :attr:`members` ``(population,)``, ``-inf`` for failed evaluations."""
        return None if self._fitness is None else self._fitness.copy()

    def ask(self) -> np.ndarray:
        """Return the initial population, then one trial per member each generation."""
        if self._pending is None:
            if self._members is None:
                self._pending = self._rng.uniform(GENE_LOW, GENE_HIGH, (self.population, self.dim))
            else:
                self._pending = self._trials()
        return self._pending.copy()

    def _trials(self) -> np.ndarray:
        assert self._members is not None
        n, dim = self.population, self.dim
        trials = np.empty((n, dim))
        for i in range(n):
            others = self._rng.choice(n - 1, size=3, replace=False)
            a, b, c = (self._members[j + (j >= i)] for j in others)  # skip x itself
            forced = self._rng.integers(dim)
            cross = self._rng.random(dim) < self.cr
            cross[forced] = True
            mutant = reflect_into_bounds(a + self.f * (b - c))
            trials[i] = np.where(cross, mutant, self._members[i])
        return trials

    def tell(self, fitness: np.ndarray | list[float]) -> None:
        """Accept the initial population, or keep each trial that beats its parent."""
        if self._pending is None:
            raise EvolveError("tell() without a pending ask()", field="fitness")
        values = worst_if_failed(self._check_fitness(fitness))
        if self._members is None or self._fitness is None:
            self._members, self._fitness = self._pending, values
        else:
            better = values > self._fitness
            self._members[better] = self._pending[better]
            self._fitness[better] = values[better]
        self._pending = None
        self._generation += 1

    def state_dict(self) -> dict[str, Any]:
        """JSON-able state: parameters, population, fitness, pending batch, RNG."""
        return {
            "optimizer": self.name,
            "dim": self.dim,
            "population": self.population,
            "f": self.f,
            "cr": self.cr,
            "seed": self.seed,
            "generation": self._generation,
            "members": None if self._members is None else self._members.tolist(),
            "fitness": None if self._fitness is None else fitness_to_json(self._fitness),
            "pending": None if self._pending is None else self._pending.tolist(),
            "rng": rng_state_to_json(self._rng),
        }

    @classmethod
    def from_state(cls, state: dict[str, Any]) -> DifferentialEvolution:
        """Rebuild from :meth:`state_dict`; continues bit-for-bit identically."""
        if state.get("optimizer") != cls.name:
            raise EvolveError(f"not a DE state: {state.get('optimizer')!r}", field="optimizer")
        try:
            de = cls(
                int(state["dim"]),
                population=int(state["population"]),
                f=float(state["f"]),
                cr=float(state["cr"]),
                seed=int(state["seed"]),
            )
            de._generation = int(state["generation"])
            if state["members"] is not None:
                de._members = np.array(state["members"], dtype=float).reshape(de.population, -1)
                de._fitness = fitness_from_json(state["fitness"])
            if state["pending"] is not None:
                de._pending = np.array(state["pending"], dtype=float).reshape(de.population, -1)
            de._rng = rng_from_json(state["rng"])
        except (KeyError, TypeError, ValueError) as error:
            raise EvolveError(f"malformed DE state ({error})", field="state") from error
        return de
