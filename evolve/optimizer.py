"""The ask/tell optimiser interface every gait optimiser implements.

An :class:`Optimizer` searches the box ``[-1, 1]^dim`` for the point with the HIGHEST fitness.
It never calls the fitness function itself: the caller asks for a batch of candidates,
evaluates them however it likes (in parallel, on other machines, after a crash and a resume)
and tells the optimiser the results. This keeps the optimisers free of processes, files and
simulators, and makes their whole state a small JSON document.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import Any, ClassVar

import numpy as np

from hormodular.evolve.errors import EvolveError

#: Lower and upper bound of every gene.
GENE_LOW = -1.0
GENE_HIGH = 1.0


class Optimizer(ABC):
    """An ask/tell maximiser over ``[-1, 1]^dim``.

    Protocol: call :meth:`ask` to get a ``(population, dim)`` float array of candidates, all
    inside ``[-1, 1]``; evaluate them; call :meth:`tell` with one fitness per row (higher is
    better; ``NaN`` marks a failed evaluation and counts as the worst possible value). Each
    ask/tell pair is one generation. Calling :meth:`ask` twice without a :meth:`tell` returns the
    same candidates (the batch is pending), so a crashed evaluation can simply be repeated.

    :meth:`state_dict` returns a JSON-able dict holding everything (including the random number
    generator) needed by :meth:`from_state` to continue exactly where the optimiser was: the
    continuation is bit-for-bit identical to an uninterrupted run.

    Not thread-safe. Arrays returned by :meth:`ask` are copies the caller owns.
    """

    #: Short name used in run specifications and state files (``"de"``, ``"cmaes"``).
    name: ClassVar[str]

    def __init__(self, dim: int, *, population: int, seed: int) -> None:
        if dim < 1:
            raise EvolveError(f"must be at least 1, got {dim}", field="dim")
        if population < 4:
            raise EvolveError(f"must be at least 4, got {population}", field="population")
        self.dim = int(dim)
        self.population = int(population)
        self.seed = int(seed)

    @property
    @abstractmethod
    def generation(self) -> int:
        """Number of completed generations (ask/tell pairs)."""

    @abstractmethod
    def ask(self) -> np.ndarray:
        """Return the candidates to evaluate next, ``(population, dim)`` float in ``[-1, 1]``."""

    @abstractmethod
    def tell(self, fitness: np.ndarray | list[float]) -> None:
        """Report the fitness of the last asked batch, ``(population,)`` float, NaN = failed.

        Raises:
            EvolveError: nothing was asked, or the number of values does not match.
        """

    @abstractmethod
    def state_dict(self) -> dict[str, Any]:
        """Return the whole state as a JSON-able dict (``{"optimizer": name, ...}``)."""

    @classmethod
    @abstractmethod
    def from_state(cls, state: dict[str, Any]) -> Optimizer:
        """Rebuild an optimiser from :meth:`state_dict` output."""

    def _check_fitness(self, fitness: np.ndarray | list[float]) -> np.ndarray:
        values = np.asarray(fitness, dtype=float).reshape(-1)
        if values.shape != (self.population,):
            raise EvolveError(
                f"expected {self.population} fitness values, got {values.size}", field="fitness"
            )
        return values


def worst_if_failed(fitness: np.ndarray) -> np.ndarray:
    """Map NaN (and +inf, which no honest speed is) to ``-inf`` so failures always lose."""
    values = np.array(fitness, dtype=float)
    values[~np.isfinite(values)] = -np.inf
    return values


def fitness_to_json(values: np.ndarray) -> list[float | None]:
    """JSON has no NaN/inf: failed (non-finite) fitness values are stored as ``null``."""
    return [float(v) if math.isfinite(v) else None for v in np.asarray(values, dtype=float)]


def fitness_from_json(values: list[float | None]) -> np.ndarray:
    """Inverse of :func:`fitness_to_json`; ``null`` becomes ``-inf`` (worst)."""
    return np.array([-np.inf if v is None else float(v) for v in values], dtype=float)


def rng_state_to_json(rng: np.random.Generator) -> dict[str, Any]:
    """The bit generator state of ``rng`` (plain ints and strings, JSON-able)."""
    return dict(rng.bit_generator.state)


def rng_from_json(state: dict[str, Any]) -> np.random.Generator:
    """A :class:`numpy.random.Generator` continuing from :func:`rng_state_to_json` output."""
    name = state.get("bit_generator", "PCG64")
    bit_generator_class = getattr(np.random, name, None)
    if bit_generator_class is None:
        raise EvolveError(f"unknown bit generator {name!r}", field="rng")
    bit_generator = bit_generator_class()
    bit_generator.state = state
    return np.random.Generator(bit_generator)


OPTIMIZERS: tuple[str, ...] = ("de", "cmaes")


def make_optimizer(
    name: str, dim: int, *, population: int, seed: int, **options: float
) -> Optimizer:
    """Create the optimiser called ``name`` (one of :data:`OPTIMIZERS`).

    ``options`` are passed on (``f``, ``cr`` for DE; ``sigma0`` for CMA-ES).

    Raises:
        EvolveError: unknown optimiser name (field ``optimizer``).
    """
    if name == "de":
        from hormodular.evolve.de import DifferentialEvolution

        return DifferentialEvolution(dim, population=population, seed=seed, **options)
    if name == "cmaes":
        from hormodular.evolve.cmaes import CMAES

        return CMAES(dim, population=population, seed=seed, **options)
    raise EvolveError(
        f"unknown optimiser {name!r} (choose from {', '.join(OPTIMIZERS)})", field="optimizer"
    )


def optimizer_from_state(state: dict[str, Any]) -> Optimizer:
    """Rebuild whichever optimiser wrote ``state`` (its ``"optimizer"`` key)."""
    name = state.get("optimizer")
    if name == "de":
        from hormodular.evolve.de import DifferentialEvolution

        return DifferentialEvolution.from_state(state)
    if name == "cmaes":
        from hormodular.evolve.cmaes import CMAES

        return CMAES.from_state(state)
    raise EvolveError(f"unknown optimiser {name!r} in state", field="optimizer")
