"""One evolution run: its specification, the generation stepper, and its records.

:class:`Evolution` is a pure stepper — no files, no printing — so the CLI (:mod:`.rundir`) and the
HTTP service drive the same object: ``step_generation()`` asks the optimiser for a batch, evaluates
it through an :class:`~hormodular.evolve.executor.Executor`, tells the results, and returns a
:class:`GenerationRecord`. ``state_dict()`` after any generation is a JSON document from which
``Evolution.from_state`` continues with bit-identical results.

Generation numbering: generation 1 is the random initial population; a run of ``generations = 16``
with ``population = 40`` costs 640 evaluations (the thesis' budget).
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, ValidationError, model_validator

from hormodular.cad import layout_for, load_pcb
from hormodular.errors import HormodularError
from hormodular.evolve.errors import EvolveError
from hormodular.evolve.executor import Executor
from hormodular.evolve.fitness import (
    DEFAULT_SERVO,
    EvaluationTask,
    evaluate_task,
    load_run_servo,
)
from hormodular.evolve.genome import GaitBounds, GaitGenome, thesis_bounds
from hormodular.evolve.optimizer import Optimizer, make_optimizer, optimizer_from_state
from hormodular.evolve.robust import (
    RobustStatistic,
    generation_worlds,
    robust_fitness,
    worlds_seed,
)
from hormodular.inputs import (
    FromText,
    InputModel,
    Integer,
    Number,
    Text,
    problems_of,
    raise_problems,
)
from hormodular.robots import load_robot
from hormodular.sim.perturb import PERTURBED_ENGINES

if TYPE_CHECKING:
    from hormodular.robots import Robot

log = logging.getLogger("hormodular.evolve")

#: ``format`` tag of :meth:`Evolution.state_dict` documents.
STATE_FORMAT = "hormodular-evolution"
STATE_VERSION = 1

FitnessFunction = Callable[[EvaluationTask], float]
#: Most worlds per individual a run may ask for.
MAX_ROBUST_WORLDS = 1000


def _bounds_dict(value: object) -> object:
    """A :class:`GaitBounds` given in code, as the mapping the model reads."""
    return value.to_dict() if isinstance(value, GaitBounds) else value


class BoundsOverrides(InputModel):
    """Limits that replace thesis Table 7.1's for the run's robot (degrees, Hz)."""

    amplitude_max_deg: Annotated[Number, Field(gt=0, le=90), FromText] | None = None
    offset_max_deg: Annotated[Number, Field(ge=0, le=90), FromText] | None = None
    phase_max_deg: Annotated[Number, Field(gt=0, le=360), FromText] | None = None
    frequency_max_hz: Annotated[Number, Field(gt=0, le=10), FromText] | None = None
    joint_limit_deg: Annotated[Number, Field(gt=0, le=90), FromText] | None = None


class RunSpec(InputModel):
    """What to evolve and with what budget: the one model of ``evolve run`` and the service.

    Numbers may also be given as text (the service's form fields). Constructing one
    validates it; a bad field raises :class:`EvolveError` naming it (every bad field at
    once), then the robot, servo and board are loaded.

    Attributes:
        robot: bundled robot name or robot file path.
        optimizer: ``"de"`` (thesis Algorithm 1) or ``"cmaes"``.
        population: individuals per generation (≥ 4).
        generations: generations including the random initial one (≥ 1).
        time_s: simulated seconds per evaluation (> 0).
        seed: seed of the optimiser's random generator (≥ 0).
        engine: simulator engine, ``"bullet"``, ``"planar"`` or ``"mujoco"``.
        bounds: parameter limits overriding thesis Table 7.1's for this robot.
        de_f, de_cr: DE differential weight and crossover rate (thesis: 1, 0.9).
        cmaes_sigma0: CMA-ES initial step size in gene units.
        servo: the modules' servo, a built-in name or a servo file (an absolute path, so a
            resumed run finds it).
        pcb: the modules' board, a built-in name or a board file; ``None`` = the servo's
            ``default_pcb``.
        genome_key: ``"id"`` (thesis: one row per distinct final module ID) or ``"role"``
            (one row per general-protocol role ID: every position its own parameters).
        robust: worlds per individual (0 = the nominal world only); N > 0 scores every
            individual by ``robust_statistic`` over the same N perturbed worlds of its
            generation (:mod:`hormodular.evolve.robust`; engines ``bullet``/``mujoco``).
        robust_statistic: ``"mean"``, ``"p10"`` or ``"worst"`` of the N speeds.

    Raises:
        EvolveError: naming the field at fault (``population``, ``time_s``, ``robot``...).
    """

    robot: Annotated[Text, Field(max_length=4096, examples=["MultiDof-7-tripod"])]
    optimizer: Literal["de", "cmaes"] = "de"
    population: Annotated[Integer, Field(ge=4), FromText] = 40
    generations: Annotated[Integer, Field(ge=1), FromText] = 16
    time_s: Annotated[Number, Field(gt=0), FromText] = 30.0
    seed: Annotated[Integer, Field(ge=0, lt=2**32), FromText] = 1
    engine: Literal["bullet", "planar", "mujoco"] = "bullet"
    bounds: Annotated[BoundsOverrides | None, BeforeValidator(_bounds_dict)] = None
    de_f: Annotated[Number, Field(ge=0, le=2), FromText] = 1.0
    de_cr: Annotated[Number, Field(ge=0, le=1), FromText] = 0.9
    cmaes_sigma0: Annotated[Number, Field(gt=0), FromText] = 0.5
    servo: Text = DEFAULT_SERVO
    pcb: Text | None = None
    genome_key: Literal["id", "role"] = "id"
    robust: Annotated[Integer, Field(ge=0, le=MAX_ROBUST_WORLDS), FromText] = 0
    robust_statistic: RobustStatistic = "mean"

    def __init__(self, **data: Any) -> None:
        try:
            super().__init__(**data)
        except ValidationError as exc:
            raise_problems(problems_of(exc, type(self)), source=None, error=EvolveError)
            raise

    @model_validator(mode="after")
    def _loads(self) -> RunSpec:
        """The robot, servo and board must load, and the pair must make a module."""
        if self.robust and self.engine not in PERTURBED_ENGINES:
            raise EvolveError(
                f"engine {self.engine!r} cannot simulate perturbed worlds (choose from "
                f"{', '.join(PERTURBED_ENGINES)})",
                field="engine",
            )
        self.load_robot()
        if self.servo != DEFAULT_SERVO or self.pcb is not None:
            # Refuse a servo, board or pair that cannot make a module before any worker
            # starts.
            servo = load_run_servo(self.servo, self.pcb)
            layout_for(servo, load_pcb(servo.default_pcb))
        self.resolved_bounds  # noqa: B018 - refuses overrides that make no GaitBounds
        return self

    def load_robot(self) -> Robot:
        """Load the robot; an unknown name or bad file becomes an EvolveError on ``robot``."""
        try:
            return load_robot(self.robot)
        except HormodularError as error:
            raise EvolveError(error.message, field="robot") from error

    @property
    def resolved_bounds(self) -> GaitBounds:
        """The bounds in force: Table 7.1's for this robot with the overrides applied."""
        base = thesis_bounds(Path(self.robot).stem)
        if self.bounds is None:
            return base
        return base.replace(**self.bounds.model_dump(exclude_none=True))

    def optimizer_options(self) -> dict[str, float]:
        """Keyword options of the chosen optimiser."""
        if self.optimizer == "de":
            return {"f": self.de_f, "cr": self.de_cr}
        return {"sigma0": self.cmaes_sigma0}

    def to_dict(self) -> dict[str, Any]:
        """Plain dict (JSON); ``bounds`` is always the resolved bounds."""
        data = self.model_dump()
        data["bounds"] = self.resolved_bounds.to_dict()
        return data

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> RunSpec:
        """Inverse of :meth:`to_dict`; unknown keys are an error."""
        return cls(**data)


class GenerationRecord(BaseModel):
    """Summary of one generation: one line of ``history.jsonl``, one row of the service's
    store, one item of ``GET /api/runs/{id}/history`` and one SSE ``generation`` event.

    Speeds in cm/s. ``best_cm_s`` is the best speed found so far in the run (what thesis
    figure 7.1 plots); ``generation_best_cm_s``, ``mean_cm_s`` and ``worst_cm_s`` are over
    this generation's successful evaluations (``None`` if all failed); ``failed`` counts
    failed evaluations; ``evaluations`` is the running total; ``wall_s`` the run's wall
    time so far (all sessions). ``worlds_seed`` is the seed of the
    generation's perturbed worlds in a robust run (``None`` in a nominal one).
    """

    model_config = ConfigDict(frozen=True, extra="forbid")

    generation: int
    evaluations: int
    best_cm_s: float | None
    mean_cm_s: float | None
    worst_cm_s: float | None
    wall_s: float
    generation_best_cm_s: float | None = None
    failed: int = 0
    worlds_seed: int | None = None

    def to_dict(self) -> dict[str, Any]:
        """Plain dict (JSON): the ``history.jsonl`` line."""
        return self.model_dump()


@dataclass(frozen=True)
class BestIndividual:
    """The fastest individual of a run so far.

    ``genome`` are the raw genes, ``gait_table`` the controller's gait-table text (keyed by final
    module ID; for a role-keyed run the role-table text), ``generation`` where it was found.
    """

    speed_cm_s: float
    genome: list[float]
    gait_table: str
    frequency_hz: float
    seed: int
    generation: int
    configuration_id: int | None = None
    rows: list[list[int | str | float]] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        """``best.json`` content."""
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> BestIndividual:
        """Inverse of :meth:`to_dict`."""
        return cls(**data)


def check_state_header(state: Any, *, source: str | None = None) -> None:
    """Raise EvolveError unless ``state`` is an evolution state of a supported version."""
    if not isinstance(state, dict) or state.get("format") != STATE_FORMAT:
        raise EvolveError("not a hormodular evolution state", source=source, field="format")
    if state.get("version") != STATE_VERSION:
        raise EvolveError(
            f"unsupported state version {state.get('version')!r}", source=source, field="version"
        )


def make_task(genome: GaitGenome, genes: np.ndarray, spec: RunSpec) -> EvaluationTask:
    """The evaluation task of one genome under a run specification."""
    rows, frequency = genome.decode_parameters(genes)
    return EvaluationTask(
        robot=spec.robot,
        genes=tuple(float(g) for g in genes),
        rows=tuple((r.module_id, r.amplitude_deg, r.offset_deg, r.phase_deg) for r in rows),
        frequency_hz=frequency,
        time_s=float(spec.time_s),
        engine=spec.engine,
        servo=spec.servo,
        pcb=spec.pcb,
        signature=genome.signature,
    )


def _finite_or_none(value: float) -> float | None:
    return float(value) if math.isfinite(value) else None


class Evolution:
    """Steps one evolution run a generation at a time.

    Args:
        spec: the run specification.
        evaluator: where the fitness evaluations run (e.g. ``LocalExecutor(workers)``).
        fitness: picklable module-level function scoring one :class:`EvaluationTask` (cm/s,
            higher is better, NaN = failed); the simulator by default.
    """

    def __init__(
        self, spec: RunSpec, *, evaluator: Executor, fitness: FitnessFunction = evaluate_task
    ) -> None:
        self.spec = spec
        self.evaluator = evaluator
        self.fitness = fitness
        self.genome = GaitGenome.for_robot(
            spec.load_robot(), spec.resolved_bounds, key=spec.genome_key
        )
        self.optimizer: Optimizer = make_optimizer(
            spec.optimizer,
            self.genome.dim,
            population=spec.population,
            seed=spec.seed,
            **spec.optimizer_options(),
        )
        self.history: list[GenerationRecord] = []
        self.best: BestIndividual | None = None
        self._wall_before_s = 0.0  # wall time of earlier sessions (before a resume)
        self._session_start = time.monotonic()
        log.info("evolution of %s with %s, seed %d", spec.robot, spec.optimizer, spec.seed)

    @property
    def generation(self) -> int:
        """Completed generations."""
        return self.optimizer.generation

    @property
    def evaluations(self) -> int:
        """Completed evaluations."""
        return self.generation * self.spec.population

    @property
    def finished(self) -> bool:
        """True when the budget of generations is spent."""
        return self.generation >= self.spec.generations

    @property
    def wall_s(self) -> float:
        """Wall time of the run so far, all sessions together."""
        return self._wall_before_s + (time.monotonic() - self._session_start)

    def tasks(self, population: np.ndarray) -> list[EvaluationTask]:
        """Decode a ``(n, dim)`` batch of genes into evaluation tasks."""
        return [make_task(self.genome, genes, self.spec) for genes in population]

    def step_generation(self) -> GenerationRecord:
        """Ask, evaluate, tell one generation; return its record.

        Raises:
            EvolveError: the run is already finished.
        """
        if self.finished:
            raise EvolveError(
                f"run already finished ({self.spec.generations} generations)", field="generations"
            )
        population = self.optimizer.ask()
        seed = None
        if self.spec.robust:
            seed = worlds_seed(self.spec.seed, self.generation + 1)
            speeds = self._robust_speeds(population, seed)
        else:
            speeds = np.array(self.evaluator.map(self.fitness, self.tasks(population)), float)
        failed = ~np.isfinite(speeds)
        if failed.any():
            log.warning(
                "generation %d: %d of %d evaluations failed (scored as worst)",
                self.generation + 1,
                int(failed.sum()),
                speeds.size,
            )
        self.optimizer.tell(speeds)
        ok = speeds[~failed]
        if ok.size:
            top = int(np.argmax(np.where(failed, -np.inf, speeds)))
            if self.best is None or speeds[top] > self.best.speed_cm_s:
                self.best = self._best_of(population[top], float(speeds[top]))
        record = GenerationRecord(
            generation=self.generation,
            evaluations=self.evaluations,
            best_cm_s=None if self.best is None else self.best.speed_cm_s,
            mean_cm_s=_finite_or_none(float(ok.mean())) if ok.size else None,
            worst_cm_s=_finite_or_none(float(ok.min())) if ok.size else None,
            wall_s=round(self.wall_s, 3),
            generation_best_cm_s=_finite_or_none(float(ok.max())) if ok.size else None,
            failed=int(failed.sum()),
            worlds_seed=seed,
        )
        self.history.append(record)
        return record

    def _robust_speeds(self, population: np.ndarray, seed: int) -> np.ndarray:
        """Robust fitness of ``population`` over the worlds of ``seed``, one batch for all.

        The optimiser's incumbents (DE's members) are re-measured in the same worlds and
        re-scored, so every comparison of the generation is between speeds of one set of
        worlds. Tasks go out world by world, so a worker meets one world many times.
        """
        incumbents = self.optimizer.incumbents()
        everyone = population if incumbents is None else np.vstack([population, incumbents])
        worlds = generation_worlds(seed, self.spec.robust, len(self.genome.module_ids))
        base = self.tasks(everyone)
        tasks = [replace(task, world=world) for world in worlds for task in base]
        per_world = np.array(self.evaluator.map(self.fitness, tasks), float).reshape(
            len(worlds), len(base)
        )
        fitness = np.array(
            [robust_fitness(column, self.spec.robust_statistic) for column in per_world.T]
        )
        if incumbents is not None:
            self.optimizer.rescore(fitness[len(population) :])
        return fitness[: len(population)]

    def run(self, *, on_generation: Callable[[GenerationRecord], None] | None = None) -> None:
        """Step until the budget is spent, calling ``on_generation`` after each generation."""
        while not self.finished:
            record = self.step_generation()
            if on_generation is not None:
                on_generation(record)

    def _best_of(self, genes: np.ndarray, speed: float) -> BestIndividual:
        rows, frequency = self.genome.decode_parameters(genes)
        if self.genome.key == "role":
            table = self.genome.decode_role_table(genes)
            table.robot = self.spec.load_robot().name
            text = table.to_text()
        else:
            text = self.genome.decode(genes)[0].to_text()
        return BestIndividual(
            speed_cm_s=speed,
            genome=[float(g) for g in genes],
            gait_table=text,
            frequency_hz=frequency,
            seed=self.spec.seed,
            generation=self.generation,
            configuration_id=self.genome.configuration_id,
            rows=[[r.module_id, r.amplitude_deg, r.offset_deg, r.phase_deg] for r in rows],
        )

    def state_dict(self) -> dict[str, Any]:
        """The whole run as a JSON-able dict (``state.json``)."""
        return {
            "format": STATE_FORMAT,
            "version": STATE_VERSION,
            "spec": self.spec.to_dict(),
            "genome": self.genome.to_dict(),
            "optimizer": self.optimizer.state_dict(),
            "history": [record.to_dict() for record in self.history],
            "best": None if self.best is None else self.best.to_dict(),
            "wall_s": self.wall_s,
        }

    @classmethod
    def from_state(
        cls,
        state: dict[str, Any],
        *,
        evaluator: Executor,
        fitness: FitnessFunction = evaluate_task,
        source: str | None = None,
    ) -> Evolution:
        """Continue a run from :meth:`state_dict` output.

        Raises:
            EvolveError: not an evolution state, or a malformed one (``source`` names the file).
        """
        check_state_header(state, source=source)
        try:
            spec = RunSpec.from_dict(state["spec"])
            evolution = cls.__new__(cls)
            evolution.spec = spec
            evolution.evaluator = evaluator
            evolution.fitness = fitness
            evolution.genome = GaitGenome.from_dict(state["genome"])
            evolution.optimizer = optimizer_from_state(state["optimizer"])
            evolution.history = [GenerationRecord(**r) for r in state["history"]]
            best = state["best"]
            evolution.best = None if best is None else BestIndividual.from_dict(best)
            evolution._wall_before_s = float(state["wall_s"])
            evolution._session_start = time.monotonic()
        except EvolveError as error:
            raise EvolveError(error.problem, source=source, field=error.field) from error
        except (KeyError, TypeError, ValueError) as error:
            raise EvolveError(f"malformed state ({error})", source=source, field="state") from error
        if len(evolution.history) != evolution.optimizer.generation:
            raise EvolveError("history and optimiser disagree", source=source, field="history")
        return evolution
