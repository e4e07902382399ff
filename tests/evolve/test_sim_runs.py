"""Evolution against the real simulator, short evaluations: workers, kill -9 + resume, plot."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow

ROBOT = "Test-2"  # two modules: cheap episodes, same engine code paths
BUDGET = ["--population", "4", "--generations", "2", "--time", "0.5"]
RESULT_FILES = ("gait-table.txt", "frequency.txt", "best.json", "history.jsonl")


def _hormodular(*args: str, **kwargs) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "hormodular.cli", *args],
        capture_output=True,
        text=True,
        timeout=240,
        check=False,
        **kwargs,
    )


def _results(run: Path) -> dict[str, object]:
    results: dict[str, object] = {}
    for name in RESULT_FILES:
        text = (run / name).read_text()
        if name == "history.jsonl":  # wall times differ from run to run
            records = [json.loads(line) for line in text.splitlines()]
            results[name] = [{k: v for k, v in r.items() if k != "wall_s"} for r in records]
        else:
            results[name] = text
    return results


@pytest.fixture(scope="module")
def reference_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("evolve") / "one-worker"
    done = _hormodular("evolve", "run", ROBOT, *BUDGET, "--workers", "1", "--out", str(out))
    assert done.returncode == 0, done.stderr
    return out


def test_evaluate_individual_gives_a_finite_speed() -> None:
    from hormodular.controller import GaitParameters, GaitTable, discover
    from hormodular.evolve import evaluate_individual
    from hormodular.robots import load_robot

    ids = discover(load_robot("MultiDof-7-tripod"), protocol="thesis").ids
    table = GaitTable(
        entries={i: GaitParameters(30.0, 0.0, 90.0 * k) for k, i in enumerate(ids.values())}
    )
    speed = evaluate_individual("MultiDof-7-tripod", table, 1.0, 1.0, "bullet")
    assert 0.0 <= speed < 100.0
    # the same gait again (same process, after another episode): the very same number
    assert evaluate_individual("MultiDof-7-tripod", table, 1.0, 1.0, "bullet") == speed


def test_run_writes_every_file_and_json_lines(reference_run: Path) -> None:
    records = [
        json.loads(line) for line in (reference_run / "history.jsonl").read_text().splitlines()
    ]
    assert [r["generation"] for r in records] == [1, 2]
    assert [r["evaluations"] for r in records] == [4, 8]
    best = json.loads((reference_run / "best.json").read_text())
    assert best["speed_cm_s"] == records[-1]["best_cm_s"] > 0.0
    assert best["seed"] == 1


def test_worker_count_does_not_change_results(reference_run: Path, tmp_path: Path) -> None:
    out = tmp_path / "two-workers"
    done = _hormodular("evolve", "run", ROBOT, *BUDGET, "--workers", "2", "--out", str(out))
    assert done.returncode == 0, done.stderr
    assert _results(out) == _results(reference_run)


def test_kill_9_then_resume_gives_the_uninterrupted_result(
    reference_run: Path, tmp_path: Path
) -> None:
    out = tmp_path / "killed"
    command = [sys.executable, "-m", "hormodular.cli", "evolve", "run", ROBOT, *BUDGET]
    command += ["--workers", "1", "--json", "--out", str(out)]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, text=True)
    try:
        assert process.stdout is not None
        for line in process.stdout:
            if json.loads(line).get("generation") == 1:
                break  # generation 1 is on disk; the process is busy with generation 2
        os.kill(process.pid, signal.SIGKILL)
    finally:
        process.wait(timeout=60)
    assert process.returncode == -signal.SIGKILL
    state = json.loads((out / "state.json").read_text())
    assert len(state["history"]) == 1
    resumed = _hormodular("evolve", "resume", str(out), "--workers", "1", "--json")
    assert resumed.returncode == 0, resumed.stderr
    last = json.loads(resumed.stdout.splitlines()[-1])
    assert last["event"] == "done" and last["generations"] == 2
    assert _results(out) == _results(reference_run)


def test_plot_draws_fitness_and_trajectory(reference_run: Path, tmp_path: Path) -> None:
    png = tmp_path / "fitness.png"
    done = _hormodular("evolve", "plot", str(reference_run), "--out", str(png))
    assert done.returncode == 0, done.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    from PIL import Image

    with Image.open(png) as image:
        assert image.width > 1.5 * image.height  # two panels side by side


def test_run_writes_a_role_keyed_table_the_general_protocol_reads(reference_run: Path) -> None:
    from hormodular.controller import discover, load_gait_table
    from hormodular.controller.role_table import load_role_gait_table
    from hormodular.robots import load_robot

    robot = load_robot(ROBOT)
    by_id = load_gait_table(reference_run / "gait-table.txt")
    by_role = load_role_gait_table(reference_run / "role-gait-table.txt")
    general = discover(robot, protocol="general")
    thesis = discover(robot, protocol="thesis")
    assert by_role.signature == general.signature
    best = json.loads((reference_run / "best.json").read_text())
    assert by_role.frequency_hz == pytest.approx(best["frequency_hz"], rel=1e-5)
    for with_id, with_role in zip(thesis.modules, general.modules, strict=True):
        assert by_role.lookup(with_role.role_id) == by_id.lookup(with_id.id)


def test_role_table_replay_with_the_default_protocol(reference_run: Path) -> None:
    """``--role-table role-gait-table.txt`` walks as ``--gait gait-table.txt`` re-keyed."""
    replay = ["sim", "run", ROBOT, "--controller", "hormone", "--time", "1", "--json"]
    by_role = _hormodular(*replay, "--role-table", str(reference_run / "role-gait-table.txt"))
    by_id = _hormodular(
        *replay,
        "--gait",
        str(reference_run / "gait-table.txt"),
        "--frequency-table",
        str(reference_run / "frequency.txt"),
    )
    assert by_role.returncode == 0 and by_id.returncode == 0, by_role.stderr + by_id.stderr
    role_run, id_run = json.loads(by_role.stdout), json.loads(by_id.stdout)
    assert role_run["protocol"] == id_run["protocol"] == "general"
    assert role_run["safe_gait"] == [] and role_run["distance_m"] > 0
    assert role_run["distance_m"] == pytest.approx(id_run["distance_m"], rel=1e-6)


def test_a_mujoco_run_is_the_same_with_one_and_two_workers(tmp_path: Path) -> None:
    runs = []
    for workers in ("1", "2"):
        out = tmp_path / f"mujoco-{workers}"
        done = _hormodular(
            "evolve", "run", ROBOT, *BUDGET, "--engine", "mujoco", "--workers", workers,
            "--out", str(out),
        )  # fmt: skip
        assert done.returncode == 0, done.stderr
        runs.append(_results(out))
    assert runs[0] == runs[1]
    spec = json.loads((tmp_path / "mujoco-1" / "state.json").read_text())["spec"]
    assert spec["engine"] == "mujoco"
