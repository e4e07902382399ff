"""The evolve service's response models (pydantic): what its HTTP API answers.

A request is a :class:`hormodular.evolve.runner.RunSpec`, the model ``evolve run`` reads too.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, Field

#: A run's status as the API reports it (the store's statuses).
RunStatus = Literal["queued", "running", "done", "failed", "cancelled"]


class RunSummary(BaseModel):
    """One run in the list; speeds in cm/s, times in Unix seconds."""

    id: str
    status: RunStatus
    robot: str
    optimizer: str
    population: int
    generation: int
    generations: int
    evaluations: int
    best_speed_cm_s: float | None
    mean_speed_cm_s: float | None
    created_at: float
    error: str | None


class RunTimings(BaseModel):
    """When the run was created/started/finished (Unix s) and its evaluation wall time (s).

    ``retried_evaluations``: evaluations re-run because their worker process or cluster node
    was lost (they give the same result, only later).
    """

    created_at: float
    started_at: float | None
    finished_at: float | None
    wall_s: float
    wall_s_per_generation: float | None
    retried_evaluations: int = 0


class RunDetail(RunSummary):
    """One run with its request and timings."""

    spec: dict[str, Any]
    timings: RunTimings
    cancel_requested: bool


class BestOut(BaseModel):
    """The best gait so far: table rows ``[id, A, O, Φ]`` (deg), frequency, path ``[t,x,y,z]``.

    A row's key is the module ID, an integer (as in the gait table), or for a run with
    ``genome_key: "role"`` the role ID, a string (``gait_table`` is then the role table);
    the parameters are numbers.
    """

    speed_cm_s: float
    generation: int
    frequency_hz: float
    configuration_id: int | None
    rows: list[tuple[int | str, float, float, float]]
    gait_table: str
    frequency_table: str
    trajectory: list[list[float]] | None
    has_replay: bool = Field(False, description="GET .../replay has its 3-D replay")


class ReplayOut(BaseModel):
    """The best gait's 3-D replay: the viewer's robot model and the recorded episode.

    ``model`` is ``hormodular.sim.viewer.viewer_model`` (bodies, kinematic tree, base64 STL
    meshes); ``recording`` the ``sim run --record`` document (docs/viewer.md).
    """

    model: dict[str, Any]
    recording: dict[str, Any]


class Health(BaseModel):
    """Service status: ``degraded`` while the executor is down (runs wait, nothing fails)."""

    status: Literal["ok", "degraded"]
    database: str
    executor: str
    executor_up: bool = Field(
        description="False while the evaluation executor cannot evaluate (e.g. the Ray head "
        "is unreachable); running runs wait for it"
    )
    workers: int
    max_runs: int
    active_runs: int
    runs: dict[str, int]
