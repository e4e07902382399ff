"""Build stage ``evolve``: a tiny, deterministic evolution run and its fitness plot.

Writes ``out/evolve/tiny-run/`` (the run folder of DE on MultiDof-7-tripod, population 4,
2 generations of 0.5 s evaluations, seed 1, one worker) and ``out/evolve/tiny-run-fitness.png``.
It exercises the whole engine — optimiser, genome, simulator, run files, plot — in a few
seconds; the result is the same on every build.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import Any

from hormodular.build import Artifact

TINY_RUN: dict[str, Any] = {
    "robot": "MultiDof-7-tripod",
    "optimizer": "de",
    "population": 4,
    "generations": 2,
    "time_s": 0.5,
    "seed": 1,
}


def build(out: Path, *, json_lines: bool = False) -> list[Artifact]:
    """Run the tiny evolution into ``out/evolve`` and plot it."""
    from hormodular.evolve.executor import LocalExecutor
    from hormodular.evolve.plot import plot_run
    from hormodular.evolve.rundir import run_evolution
    from hormodular.evolve.runner import RunSpec

    folder = Path(out) / "evolve"
    run_dir = folder / "tiny-run"
    shutil.rmtree(run_dir, ignore_errors=True)  # a fresh run every build, never a resume
    spec = RunSpec(**TINY_RUN)
    with LocalExecutor(1) as executor:
        evolution = run_evolution(spec, run_dir, executor=executor)
    png = plot_run(run_dir, folder / "tiny-run-fitness.png")
    best = evolution.best
    speed = "no successful evaluation" if best is None else f"best {best.speed_cm_s:.2f} cm/s"
    if json_lines:
        print(json.dumps({"stage": "evolve", "run": str(run_dir), "plot": str(png)}), flush=True)
    return [
        Artifact(
            run_dir,
            f"tiny DE run on {spec.robot} ({spec.population}×{spec.generations}, "
            f"{spec.time_s:g} s evaluations): {speed}",
        ),
        Artifact(png, "fitness per generation and best trajectory of the tiny run"),
    ]
