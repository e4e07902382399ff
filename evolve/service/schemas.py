"""The evolve service's request and response models (pydantic): what its HTTP API speaks."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field


class BoundsIn(BaseModel):
    """Overrides of the gait-parameter limits (thesis Table 7.1 by default)."""

    model_config = ConfigDict(extra="forbid")
    amplitude_max_deg: float | None = Field(None, gt=0, le=90)
    offset_max_deg: float | None = Field(None, ge=0, le=90)
    phase_max_deg: float | None = Field(None, gt=0, le=360)
    frequency_max_hz: float | None = Field(None, gt=0, le=10)
    joint_limit_deg: float | None = Field(None, gt=0, le=90)


class RunRequest(BaseModel):
    """A new run. ``robot`` is a bundled robot name, unless a robot file is uploaded."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)
    robot: str | None = Field(None, min_length=1, max_length=200, examples=["MultiDof-7-tripod"])
    optimizer: Literal["de", "cmaes"] = "de"
    population: int = Field(40, ge=4)
    generations: int = Field(16, ge=1)
    time_s: float = Field(30.0, gt=0)
    seed: int = Field(1, ge=0, lt=2**32)
    engine: Literal["bullet", "planar", "mujoco"] = "bullet"
    bounds: BoundsIn | None = None
    robust: int = Field(0, ge=0, le=1000, description="perturbed worlds per individual (0)")
    robust_statistic: Literal["mean", "p10", "worst"] = "mean"


class RunSummary(BaseModel):
    """One run in the list; speeds in cm/s, times in Unix seconds."""

    id: str
    status: Literal["queued", "running", "done", "failed", "cancelled"]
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


class GenerationOut(BaseModel):
    """One line of the history (``history.jsonl`` of ``hormodular evolve run``)."""

    generation: int
    evaluations: int
    best_cm_s: float | None
    mean_cm_s: float | None
    worst_cm_s: float | None
    wall_s: float
    failed: int
    worlds_seed: int | None = None


class BestOut(BaseModel):
    """The best gait so far: table rows ``[id, A, O, Φ]`` (deg), frequency, path ``[t,x,y,z]``.

    A row's module ID is an integer (as in the gait table), the parameters are numbers.
    """

    speed_cm_s: float
    generation: int
    frequency_hz: float
    configuration_id: int | None
    rows: list[tuple[int, float, float, float]]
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
    """Service status."""

    status: Literal["ok"]
    database: str
    executor: str
    workers: int
    max_runs: int
    active_runs: int
    runs: dict[str, int]
