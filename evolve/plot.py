"""Fitness per generation (thesis figure 7.1) and the best gait's trajectory, as one PNG."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from hormodular.evolve.errors import EvolveError
from hormodular.evolve.rundir import BEST_FILE, read_history, read_state
from hormodular.fileio import atomic_output_path


def best_trajectory(run_dir: Path) -> np.ndarray | None:
    """Re-simulate the best gait of a run; return its ``(n, 4)`` ``[t, x, y, z]`` trajectory.

    Returns ``None`` when the run has no best individual yet or the simulation failed.
    """
    from hormodular.evolve.fitness import gait_of_rows, simulate_individual
    from hormodular.evolve.runner import RunSpec

    path = Path(run_dir) / BEST_FILE
    if not path.exists():
        return None
    best = json.loads(path.read_text(encoding="utf-8"))
    state = read_state(run_dir)
    spec = RunSpec.from_dict(state["spec"])
    signature = state.get("genome", {}).get("signature")
    table = gait_of_rows(best["rows"], best["frequency_hz"], signature=signature)
    episode = simulate_individual(
        spec.load_robot(),
        table,
        best["frequency_hz"],
        spec.time_s,
        spec.engine,
        servo=spec.servo,
        pcb=spec.pcb,
    )
    return None if episode.failed else episode.trajectory


def plot_run(run_dir: Path, out: Path, *, trajectory: bool = True) -> Path:
    """Draw best/mean speed per generation (and the best gait's XY path) into ``out`` (PNG).

    Raises:
        EvolveError: the folder holds no run or no generation yet.
    """
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot as plt
    from matplotlib.ticker import MaxNLocator

    run_dir = Path(run_dir)
    history = read_history(run_dir)
    if not history:
        raise EvolveError("no completed generation to plot", source=str(run_dir))
    spec = read_state(run_dir)["spec"]
    path = best_trajectory(run_dir) if trajectory else None
    panels = 2 if path is not None else 1
    figure, axes = plt.subplots(1, panels, figsize=(5.2 * panels, 3.8), squeeze=False)
    ax = axes[0][0]
    generations = [r["generation"] for r in history]

    def series(key: str) -> list[float]:
        return [float("nan") if r[key] is None else r[key] for r in history]

    ax.plot(generations, series("best_cm_s"), "o-", label="best so far")
    ax.plot(generations, series("mean_cm_s"), "s--", label="generation mean")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("generation")
    ax.set_ylabel("speed (cm/s)")
    ax.set_title(f"{spec['robot']} — {spec['optimizer']}, population {spec['population']}")
    ax.grid(alpha=0.3)
    ax.legend()
    if path is not None:
        ax2 = axes[0][1]
        ax2.plot(path[:, 1] * 100.0, path[:, 2] * 100.0)
        ax2.plot(path[0, 1] * 100.0, path[0, 2] * 100.0, "go", label="start")
        ax2.plot(path[-1, 1] * 100.0, path[-1, 2] * 100.0, "rx", label="end")
        ax2.set_aspect("equal", adjustable="datalim")
        ax2.set_xlabel("x (cm)")
        ax2.set_ylabel("y (cm)")
        ax2.set_title(f"best gait, {spec['time_s']:g} s")
        ax2.grid(alpha=0.3)
        ax2.legend()
    figure.tight_layout()
    tmp, final = atomic_output_path(out)
    try:
        figure.savefig(tmp, format="png", dpi=90)
        os.replace(tmp, final)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    finally:
        plt.close(figure)
    return final
