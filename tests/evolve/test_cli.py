"""``hormodular evolve``: bad arguments exit 2 with a message naming the flag."""

from __future__ import annotations

from pathlib import Path

import pytest

from hormodular.cli import main


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--population", "3"], "--population: must be an integer ≥ 4, got 3"),
        (["--time", "-1"], "--time: must be positive, got -1.0"),
        (["--generations", "0"], "--generations: must be an integer ≥ 1, got 0"),
        (["--amplitude-max", "120"], "--amplitude-max: must be in (0, 90], got 120.0"),
        (["--de-cr", "1.5"], "--de-cr: must be between 0 and 1, got 1.5"),
        (["--de-cr", "-0.5"], "--de-cr: must be between 0 and 1, got -0.5"),
        (["--workers", "0"], "--workers: must be at least 1, got 0"),
    ],
)
def test_bad_values_exit_2_naming_the_flag(
    argv: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    status = main(["evolve", "run", "MultiDof-7-tripod", "--out", str(tmp_path / "r"), *argv])
    assert status == 2
    assert capsys.readouterr().err.strip() == f"hormodular: error: {message}"
    assert not (tmp_path / "r" / "state.json").exists()


def test_unknown_robot_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    status = main(["evolve", "run", "No-Such-Robot", "--out", str(tmp_path / "r")])
    assert status == 2
    err = capsys.readouterr().err
    assert err.startswith("hormodular: error: ROBOT: ") and "No-Such-Robot" in err


@pytest.mark.parametrize(
    "argv",
    [
        ["evolve", "run", "MultiDof-7-tripod", "--optimizer", "pso", "--out", "x"],
        ["evolve", "run", "MultiDof-7-tripod", "--engine", "ode", "--out", "x"],
        ["evolve", "run", "MultiDof-7-tripod", "--population", "many", "--out", "x"],
        ["evolve", "run", "MultiDof-7-tripod"],  # --out is required
    ],
)
def test_usage_errors_exit_2(argv: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stop:
        main(argv)
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert "error: argument" in err or "required" in err


def test_resume_of_an_empty_folder_exits_2(tmp_path: Path, capsys) -> None:
    assert main(["evolve", "resume", str(tmp_path)]) == 2
    assert "state.json missing" in capsys.readouterr().err


def test_resume_of_a_foreign_state_exits_2(tmp_path: Path, capsys) -> None:
    (tmp_path / "state.json").write_text('{"format": "something else"}')
    assert main(["evolve", "resume", str(tmp_path)]) == 2
    assert "format: not a hormodular evolution state" in capsys.readouterr().err


def test_plot_of_an_empty_folder_exits_2(tmp_path: Path, capsys) -> None:
    assert main(["evolve", "plot", str(tmp_path), "--out", str(tmp_path / "f.png")]) == 2
    assert not (tmp_path / "f.png").exists()
