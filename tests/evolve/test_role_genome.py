"""Role-keyed genomes: every position of a snake gets its own genes, and the
best gait is a role table the hormone controller replays to the same speed."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from hormodular.cli import main
from hormodular.controller import discover
from hormodular.controller.role_table import load_role_tables
from hormodular.evolve import EvolveError, GaitGenome
from hormodular.evolve.runner import RunSpec
from hormodular.robots import load_robot


def test_a_snake_gets_one_row_per_module_keyed_by_role() -> None:
    snake = load_robot("Kusanagi-8")
    by_id = GaitGenome.for_robot(snake)
    by_role = GaitGenome.for_robot(snake, key="role")
    # The thesis protocol gives the six middle modules one ID (78882): 3 rows, 10 genes.
    assert len(by_id.ids) == 3 and by_id.dim == 10
    general = discover(snake, protocol="general")
    assert by_role.ids == [m.role_id for m in sorted(general.modules, key=lambda m: m.index)]
    assert len(set(by_role.ids)) == 8 and by_role.dim == 25
    assert by_role.signature == general.signature


def test_a_role_genome_decodes_into_a_role_table_and_survives_its_state() -> None:
    genome = GaitGenome.for_robot(load_robot("Kusanagi-8"), key="role")
    genes = np.linspace(-0.9, 0.9, genome.dim)
    table = genome.decode_role_table(genes)
    rows, frequency = genome.decode_parameters(genes)
    assert table.signature == genome.signature and table.frequency_hz == frequency
    assert [(k, p.amplitude_deg) for k, p in table.entries.items()] == [
        (r.module_id, r.amplitude_deg) for r in rows
    ]
    again = GaitGenome.from_dict(json.loads(json.dumps(genome.to_dict())))
    assert again.decode_role_table(genes) == table
    with pytest.raises(EvolveError, match="role table"):
        genome.decode(genes)
    with pytest.raises(EvolveError) as refused:
        RunSpec(robot="Kusanagi-8", genome_key="position")
    assert refused.value.field == "genome_key"


@pytest.mark.slow
def test_the_evolved_role_table_replays_to_the_same_speed(tmp_path: Path, capsys) -> None:
    out = tmp_path / "run"
    budget = ["--population", "4", "--generations", "2", "--time", "2", "--workers", "1"]
    argv = ["evolve", "run", "Kusanagi-8", "--engine", "mujoco", "--genome-key", "role"]
    assert main([*argv, *budget, "--out", str(out)]) == 0
    assert "role table in" in capsys.readouterr().out
    assert not (out / "gait-table.txt").exists()  # no final-ID table can hold this gait
    best = json.loads((out / "best.json").read_text())
    table = next(iter(load_role_tables([out / "role-gait-table.txt"]).values()))
    assert len(table.entries) == 8 and table.robot == "Kusanagi-8"
    replay = ["sim", "run", "Kusanagi-8", "--engine", "mujoco", "--controller", "hormone"]
    replay += ["--role-table", str(out / "role-gait-table.txt"), "--time", "2", "--json"]
    assert main(replay) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed["protocol"] == "general" and printed["signature"] == table.signature
    assert printed["speed_cm_s"] == best["speed_cm_s"]  # the very episode that was scored
    state = json.loads((out / "state.json").read_text())
    assert state["spec"]["genome_key"] == "role" and state["genome"]["key"] == "role"
    from hormodular.evolve.plot import best_trajectory

    path = best_trajectory(out)  # re-simulated from the role-keyed rows of best.json
    assert path is not None
    assert 100 * np.hypot(*(path[-1, 1:3] - path[0, 1:3])) / 2.0 == pytest.approx(
        best["speed_cm_s"]
    )
