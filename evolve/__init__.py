"""hormodular.evolve: gaits learnt by differential evolution or CMA-ES, in parallel, resumable.

Data flow: a :class:`RunSpec` names the robot and budget; :class:`Evolution` steps it one
generation at a time — an :class:`Optimizer` (``DifferentialEvolution`` = thesis Algorithm 1, or
``CMAES``) asks for genes in ``[-1, 1]``, :class:`GaitGenome` decodes them into gait tables keyed by
final module ID, an :class:`Executor` evaluates them in the simulator (:func:`evaluate_individual`,
cm/s), and the optimiser is told the speeds. :func:`run_evolution` / :func:`resume_evolution` add
the run folder on disk. Executors: :class:`LocalExecutor` (one run), :class:`ResilientProcessPool`
(shared, survives dying workers), and on Ray ``rayexec.RayExecutor`` and
``raydriver.SupervisedRayExecutor`` (survives losing the head). The HTTP service around the
engine is :mod:`hormodular.evolve.service`.
"""

from hormodular.evolve.cmaes import CMAES
from hormodular.evolve.de import DifferentialEvolution, reflect_into_bounds
from hormodular.evolve.errors import EvolveError
from hormodular.evolve.executor import (
    Executor,
    LocalExecutor,
    ResilientProcessPool,
    RunInterrupted,
    WorkerCrashError,
    default_workers,
)
from hormodular.evolve.fitness import ENGINES, EvaluationTask, evaluate_individual, evaluate_task
from hormodular.evolve.genome import (
    DEFAULT_BOUNDS,
    TRIPOD_BOUNDS,
    DecodedModule,
    GaitBounds,
    GaitGenome,
    thesis_bounds,
)
from hormodular.evolve.optimizer import (
    OPTIMIZERS,
    Optimizer,
    make_optimizer,
    optimizer_from_state,
)
from hormodular.evolve.rundir import (
    read_history,
    read_state,
    resume_evolution,
    run_evolution,
    write_run_files,
)
from hormodular.evolve.runner import BestIndividual, Evolution, GenerationRecord, RunSpec

__all__ = [
    "CMAES",
    "DEFAULT_BOUNDS",
    "ENGINES",
    "OPTIMIZERS",
    "TRIPOD_BOUNDS",
    "BestIndividual",
    "DecodedModule",
    "DifferentialEvolution",
    "EvaluationTask",
    "Evolution",
    "EvolveError",
    "Executor",
    "GaitBounds",
    "GaitGenome",
    "GenerationRecord",
    "LocalExecutor",
    "Optimizer",
    "ResilientProcessPool",
    "RunInterrupted",
    "RunSpec",
    "WorkerCrashError",
    "default_workers",
    "evaluate_individual",
    "evaluate_task",
    "make_optimizer",
    "optimizer_from_state",
    "read_history",
    "read_state",
    "reflect_into_bounds",
    "resume_evolution",
    "run_evolution",
    "thesis_bounds",
    "write_run_files",
]
