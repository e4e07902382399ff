"""RunSpec validation: every bad field is named in the error."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from hormodular.evolve import EvolveError, RunSpec


@pytest.mark.parametrize(
    ("overrides", "field"),
    [
        ({"population": 3}, "population"),
        ({"population": 0}, "population"),
        ({"time_s": -1.0}, "time_s"),
        ({"time_s": 0.0}, "time_s"),
        ({"time_s": float("nan")}, "time_s"),
        ({"generations": 0}, "generations"),
        ({"optimizer": "pso"}, "optimizer"),
        ({"engine": "ode"}, "engine"),
        ({"seed": -2}, "seed"),
        ({"robot": "No-Such-Robot"}, "robot"),
        ({"robot": ""}, "robot"),
    ],
)
def test_bad_fields_are_named(overrides: dict, field: str) -> None:
    values: dict[str, Any] = {
        "robot": "MultiDof-7-tripod",
        "population": 8,
        "generations": 2,
        "time_s": 1.0,
    }
    values.update(overrides)
    with pytest.raises(EvolveError) as error:
        RunSpec(**values)
    assert error.value.field == field


def _mg90s_files(folder: Path) -> tuple[Path, Path]:
    """docs/cad.md's own servo (MG90S) and board files."""
    import re

    text = (Path(__file__).resolve().parents[2] / "docs" / "cad.md").read_text(encoding="utf-8")
    paths = []
    for name in ("my-servo.yaml", "my-board.yaml"):
        body = re.search(rf"`{name}`:\n\n```yaml\n(.*?)```", text, flags=re.S).group(1)
        (folder / name).write_text(body, encoding="utf-8")
        paths.append(folder / name)
    return paths[0], paths[1]


def test_a_run_names_its_servo_and_board_and_refuses_a_pair_that_makes_no_module(
    tmp_path: Path,
) -> None:
    from hormodular.cad import CadError
    from hormodular.evolve.genome import GaitGenome
    from hormodular.evolve.runner import make_task

    servo, board = _mg90s_files(tmp_path)
    with pytest.raises(CadError, match=r"side_mm 36\.4 would be enough"):
        RunSpec(robot="Kusanagi-2", servo=str(servo))  # its default board is too small
    spec = RunSpec(robot="Kusanagi-2", servo=str(servo), pcb=str(board), population=4)
    again = RunSpec.from_dict(spec.to_dict())
    assert (again.servo, again.pcb) == (str(servo), str(board))
    old = {k: v for k, v in spec.to_dict().items() if k not in ("servo", "pcb")}
    assert RunSpec.from_dict(old).servo == "futaba3003s"  # states written before the option
    genome = GaitGenome.for_robot(spec.load_robot(), spec.resolved_bounds)
    task = make_task(genome, np.zeros(genome.dim), spec)
    assert (task.servo, task.pcb) == (str(servo), str(board))


@pytest.mark.slow
def test_the_named_servo_is_the_one_simulated(tmp_path: Path) -> None:
    import dataclasses

    from hormodular.evolve import evaluate_task
    from hormodular.evolve.genome import GaitGenome
    from hormodular.evolve.runner import make_task

    servo, board = _mg90s_files(tmp_path)
    speeds = []
    extras: tuple[dict[str, Any], ...] = ({}, {"servo": str(servo), "pcb": str(board)})
    for extra in extras:
        spec = RunSpec(robot="Kusanagi-2", population=4, time_s=1.0, **extra)
        genome = GaitGenome.for_robot(spec.load_robot(), spec.resolved_bounds)
        task = make_task(genome, np.full(genome.dim, 0.5), spec)
        speeds.append(evaluate_task(dataclasses.replace(task)))
    assert speeds[0] > 0 and speeds[1] > 0
    assert speeds[0] != pytest.approx(speeds[1], rel=0.01)  # a smaller, lighter module
