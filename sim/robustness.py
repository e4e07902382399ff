"""Robustness reports: one gait over many perturbed worlds and one-at-a-time sweeps.

Every episode is an independent job (robot, gait, world), run in the calling process
or a pool of spawned workers; results come back in job order, so the report does not
depend on the worker count.
"""

from __future__ import annotations

import math
import multiprocessing
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np

from hormodular.sim.errors import SimError
from hormodular.sim.perturb import PerturbationModel, World
from hormodular.sim.settings import SimSettings

if TYPE_CHECKING:
    from hormodular.cad import Servo
    from hormodular.controller import Oscillator
    from hormodular.controller.role_table import GaitTables
    from hormodular.robots import Robot
    from hormodular.sim.episode import ControllerName

_T = TypeVar("_T")


@dataclass(frozen=True)
class GaitJob:
    """One episode to run: the gait (a table, or one oscillator per module) in a world.

    ``robot`` and ``servo`` are names or file paths (they cross process boundaries and
    are loaded where the episode runs, as in evolution).
    """

    robot: str
    gait_table: GaitTables | None
    frequency_hz: float
    oscillators: tuple[Oscillator, ...] | None
    controller: ControllerName
    servo: str
    settings: SimSettings
    time_s: float
    world: World


def _loaded(name: str, loader: Callable[[str], _T], cache: dict[str, _T]) -> _T:
    if name not in cache:
        cache[name] = loader(name)
    return cache[name]


_ROBOTS: dict[str, Robot] = {}
_SERVOS: dict[str, Servo] = {}


def run_job(job: GaitJob) -> float:
    """The job's speed (cm/s; NaN when the physics failed)."""
    from hormodular.cad import load_servo
    from hormodular.robots import load_robot
    from hormodular.sim.episode import evaluate_gait, evaluate_oscillators

    robot = _loaded(job.robot, load_robot, _ROBOTS)
    servo = _loaded(job.servo, load_servo, _SERVOS)
    if job.oscillators is not None:
        episode = evaluate_oscillators(
            robot,
            list(job.oscillators),
            time_s=job.time_s,
            servo=servo,
            settings=job.settings,
            world=job.world,
        )
    else:
        episode = evaluate_gait(
            robot,
            job.gait_table,
            job.frequency_hz,
            time_s=job.time_s,
            servo=servo,
            controller=job.controller,
            settings=job.settings,
            world=job.world,
        )
    return float(episode.speed_cm_s)


def run_jobs(
    jobs: Sequence[GaitJob],
    *,
    workers: int = 1,
    on_result: Callable[[int, float], None] | None = None,
) -> list[float]:
    """Speeds of ``jobs`` in order; ``workers > 1`` runs them in spawned processes."""
    if workers < 1:
        raise SimError(f"must be at least 1, got {workers}", field="workers")
    speeds: list[float] = []
    if workers == 1 or len(jobs) <= 1:
        for i, job in enumerate(jobs):
            speeds.append(run_job(job))
            if on_result:
                on_result(i, speeds[-1])
        return speeds
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
        for i, speed in enumerate(pool.map(run_job, jobs)):
            speeds.append(speed)
            if on_result:
                on_result(i, speed)
    return speeds


def robustness_report(
    base: GaitJob,
    *,
    samples: int = 20,
    seed: int = 0,
    workers: int = 1,
    model: PerturbationModel | None = None,
    on_result: Callable[[int, int, float], None] | None = None,
) -> dict[str, Any]:
    """The gait of ``base`` (its world ignored) in nominal, sampled and swept worlds.

    Args:
        base: the gait, robot, controller, servo, settings and episode time.
        samples: number of sampled worlds (at least 1).
        seed: seed of the worlds: sample ``i`` is ``model.sample(seed, i, n)``.
        workers: processes (1 = in this process); the numbers do not depend on it.
        model: the perturbation ranges (default :class:`PerturbationModel`).
        on_result: called ``(done, total, speed)`` after every episode.

    Returns:
        ``nominal_cm_s``, ``mean_cm_s``, ``p10_cm_s`` (10th percentile, linear
        interpolation), ``worst_cm_s`` over the samples whose physics did not fail,
        ``failed`` (their count), ``samples`` (``factors`` and ``speed_cm_s`` each) and
        ``sensitivity`` (factor -> value -> speed, one factor off nominal at a time).
    """
    if samples < 1:
        raise SimError(f"must be at least 1, got {samples}", field="samples")
    model = model or PerturbationModel()
    from hormodular.robots import load_robot

    n = int(load_robot(base.robot).module_count)
    worlds = [model.sample(seed, i, n) for i in range(samples)]
    sweeps = model.sweeps(n, imu=base.controller == "hormone")
    # The nominal value of each sweep is the nominal world: run it once.
    swept = [(name, value, w) for name, points in sweeps.items() for value, w in points]
    unique = [World()] + worlds + [w for _, _, w in swept if w != World()]
    jobs = [_with_world(base, w) for w in unique]
    total = len(jobs)

    def report(i: int, speed: float) -> None:
        if on_result:
            on_result(i + 1, total, speed)

    speeds = run_jobs(jobs, workers=workers, on_result=report)
    nominal = speeds[0]
    sampled = speeds[1 : 1 + samples]
    rest = iter(speeds[1 + samples :])
    sensitivity: dict[str, dict[str, float]] = {}
    for name, value, w in swept:
        sensitivity.setdefault(name, {})[f"{value:g}"] = nominal if w == World() else next(rest)
    good = np.array([s for s in sampled if math.isfinite(s)], float)
    return {
        "nominal_cm_s": nominal,
        "mean_cm_s": float(good.mean()) if good.size else math.nan,
        "p10_cm_s": float(np.percentile(good, 10)) if good.size else math.nan,
        "worst_cm_s": float(good.min()) if good.size else math.nan,
        "failed": int(samples - good.size),
        "seed": int(seed),
        "samples": [
            {"factors": w.factors(), "speed_cm_s": s} for w, s in zip(worlds, sampled, strict=True)
        ],
        "sensitivity": sensitivity,
    }


def _with_world(base: GaitJob, world: World) -> GaitJob:
    from dataclasses import replace

    return replace(base, world=world)


def plot_report(report: dict[str, Any], path: Path, *, title: str) -> None:
    """PNG: histogram of the sampled speeds and one bar group per swept factor."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from hormodular.fileio import write_bytes_atomic

    speeds = [s["speed_cm_s"] for s in report["samples"]]
    speeds = [s for s in speeds if s is not None and math.isfinite(s)]
    sensitivity: dict[str, dict[str, float]] = report["sensitivity"]
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2), width_ratios=(1, 1.6))
    left.hist(speeds, bins=max(5, min(30, len(speeds) // 2)), color="#4878a8")
    for key, style in (("nominal_cm_s", "-"), ("p10_cm_s", "--"), ("mean_cm_s", ":")):
        value = report[key]
        if isinstance(value, float) and math.isfinite(value):
            left.axvline(value, color="k", linestyle=style, label=f"{key[:-5]} {value:.2f}")
    left.set_xlabel("speed (cm/s)")
    left.set_ylabel("worlds")
    left.legend(fontsize=8)
    labels, values, colours = [], [], []
    for i, (name, points) in enumerate(sensitivity.items()):
        for value, speed in points.items():
            labels.append(f"{name} {value}")
            values.append(speed if speed is not None and math.isfinite(speed) else 0.0)
            colours.append("#4878a8" if i % 2 == 0 else "#d0843c")
    right.barh(range(len(values)), values, color=colours)
    right.set_yticks(range(len(values)), labels, fontsize=7)
    right.invert_yaxis()
    nominal = report["nominal_cm_s"]
    if isinstance(nominal, float) and math.isfinite(nominal):
        right.axvline(nominal, color="k", linewidth=0.8)
    right.set_xlabel("speed (cm/s), one factor off nominal")
    fig.suptitle(title)
    fig.tight_layout()
    import io

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=100)
    plt.close(fig)
    write_bytes_atomic(path, buffer.getvalue())
