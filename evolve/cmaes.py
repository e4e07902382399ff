"""CMA-ES (Hansen's ``cma`` package) behind the :class:`Optimizer` ask/tell interface.

Bounds ``[-1, 1]`` are handled by ``cma``'s own ``BoundTransform`` (every asked candidate is
feasible). ``cma`` draws its normal samples from the ``randn`` option, which we point at a private
:class:`numpy.random.Generator`, so the global NumPy RNG is never used or reseeded.

State: ``cma.CMAEvolutionStrategy`` has no JSON form of its own, so :meth:`CMAES.state_dict`
stores a **pickle of the strategy object (with its RNG and the pending batch), base64-encoded,
inside the JSON document**, next to readable fields (generation, mean, sigma). A state file is
therefore only as trustworthy as its author: load state files you wrote yourself.
"""

from __future__ import annotations

import base64
import pickle
from typing import Any, ClassVar

import numpy as np

from hormodular.evolve.errors import EvolveError
from hormodular.evolve.optimizer import GENE_HIGH, GENE_LOW, Optimizer


class _GeneratorRandn:
    """``randn(*shape)`` for ``cma``'s ``randn`` option, drawn from a private Generator."""

    def __init__(self, rng: np.random.Generator) -> None:
        self.rng = rng

    def __call__(self, *shape: int) -> np.ndarray:
        return self.rng.standard_normal(shape)


class CMAES(Optimizer):
    """Covariance matrix adaptation evolution strategy, maximising over ``[-1, 1]^dim``.

    Starts from the centre of the box (every gene 0) with step size ``sigma0``. Failed (NaN)
    evaluations are told to ``cma`` as worse than the worst successful one of the batch
    (``cma`` minimises, so speeds are negated).

    Args:
        dim: genome length.
        population: λ, candidates per generation (≥ 4).
        sigma0: initial step size in gene units (the box is 2 wide).
        seed: seed of the private generator behind ``cma``'s ``randn``.
    """

    name: ClassVar[str] = "cmaes"

    def __init__(self, dim: int, *, population: int = 40, sigma0: float = 0.5, seed: int = 1):
        super().__init__(dim, population=population, seed=seed)
        if not sigma0 > 0:
            raise EvolveError(f"must be positive, got {sigma0}", field="sigma0")
        import cma

        self.sigma0 = float(sigma0)
        self._generation = 0
        self._pending: list[np.ndarray] | None = None
        options = {
            "bounds": [GENE_LOW, GENE_HIGH],
            "popsize": self.population,
            "seed": np.nan,  # nan: cma leaves the global RNG alone
            "randn": _GeneratorRandn(np.random.default_rng(self.seed)),
            "verbose": -9,
            "verb_disp": 0,
            "verb_log": 0,
            # termination is the caller's business (a budget of generations)
            "maxiter": np.inf,
            "tolfun": 0,
            "tolx": 0,
            "tolflatfitness": np.inf,
        }
        self._es = cma.CMAEvolutionStrategy(np.zeros(self.dim), self.sigma0, options)

    @property
    def generation(self) -> int:
        """Number of completed generations."""
        return self._generation

    @property
    def mean(self) -> np.ndarray:
        """Current distribution mean in gene space ``(dim,)`` (clipped into the box)."""
        mean: np.ndarray = np.clip(np.asarray(self._es.mean, dtype=float), GENE_LOW, GENE_HIGH)
        return mean

    @property
    def sigma(self) -> float:
        """Current overall step size."""
        return float(self._es.sigma)

    def ask(self) -> np.ndarray:
        """Sample ``population`` feasible candidates (repeats the pending batch if untold)."""
        if self._pending is None:
            self._pending = [np.asarray(x, dtype=float) for x in self._es.ask()]
        # BoundTransform output is feasible; clip only guards against float round-off
        candidates: np.ndarray = np.clip(np.array(self._pending), GENE_LOW, GENE_HIGH)
        return candidates

    def tell(self, fitness: np.ndarray | list[float]) -> None:
        """Update the distribution with the fitness of the pending batch."""
        if self._pending is None:
            raise EvolveError("tell() without a pending ask()", field="fitness")
        values = self._check_fitness(fitness)
        cost = -values
        finite = np.isfinite(cost)
        worst = float(cost[finite].max()) if finite.any() else 0.0
        spread = float(np.ptp(cost[finite])) if finite.sum() > 1 else 1.0
        cost[~finite] = worst + max(spread, 1.0)
        self._es.tell(self._pending, cost.tolist())
        self._pending = None
        self._generation += 1

    def state_dict(self) -> dict[str, Any]:
        """JSON-able state; ``cma``'s internals are a base64 pickle (see module docstring)."""
        blob = pickle.dumps((self._es, self._pending), protocol=pickle.HIGHEST_PROTOCOL)
        return {
            "optimizer": self.name,
            "dim": self.dim,
            "population": self.population,
            "sigma0": self.sigma0,
            "seed": self.seed,
            "generation": self._generation,
            "mean": self.mean.tolist(),
            "sigma": self.sigma,
            "cma_pickle_base64": base64.b64encode(blob).decode("ascii"),
        }

    @classmethod
    def from_state(cls, state: dict[str, Any]) -> CMAES:
        """Rebuild from :meth:`state_dict`; continues bit-for-bit identically."""
        if state.get("optimizer") != cls.name:
            raise EvolveError(f"not a CMA-ES state: {state.get('optimizer')!r}", field="optimizer")
        try:
            optimizer = cls(
                int(state["dim"]),
                population=int(state["population"]),
                sigma0=float(state["sigma0"]),
                seed=int(state["seed"]),
            )
            optimizer._generation = int(state["generation"])
            blob = base64.b64decode(state["cma_pickle_base64"])
            optimizer._es, optimizer._pending = pickle.loads(blob)
        except (KeyError, TypeError, ValueError, pickle.UnpicklingError) as error:
            raise EvolveError(f"malformed CMA-ES state ({error})", field="state") from error
        return optimizer
