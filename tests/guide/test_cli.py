"""``hormodular guide`` refuses bad input with exit status 2 and writes nothing."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from hormodular.cad.errors import CadError
from hormodular.cli import main


def _run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    try:
        status = main(argv)
    except SystemExit as stop:
        status = int(stop.code)
    return status, capsys.readouterr().err


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["No-Such-Robot"], "No-Such-Robot"),
        (["{tmp}/missing.yaml"], "no such file"),
        (["MultiDof-7-tripod", "--servo", "no-such-servo"], "no-such-servo"),
        (["MultiDof-7-tripod", "--servo-file", "{tmp}/missing.yaml"], "missing.yaml"),
        (["MultiDof-7-tripod", "--print-plan", "{tmp}/no-plan"], "--print-plan"),
        (["MultiDof-7-tripod", "--pcb", "no-such-board"], "no-such-board"),
    ],
)
def test_bad_input_exits_2_and_writes_nothing(
    args: list[str], words: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "guide"
    argv = ["guide", *(a.replace("{tmp}", str(tmp_path)) for a in args), "--out", str(out)]
    status, err = _run(argv, capsys)
    assert status == 2, err
    assert err.startswith("hormodular: error: ") and words in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1
    assert not out.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_a_print_plan_of_another_robot_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    plan = tmp_path / "plan"
    plan.mkdir()
    (plan / "print.json").write_text(json.dumps({"robot": "Test-2", "servo": "futaba3003s"}))
    out = tmp_path / "guide"
    status, err = _run(
        ["guide", "MultiDof-7-tripod", "--print-plan", str(plan), "--out", str(out)], capsys
    )
    assert status == 2
    assert "print.json: robot: the print plan is of 'Test-2', not 'MultiDof-7-tripod'" in err
    assert not out.exists()


def test_a_failure_midway_leaves_the_old_guide_and_no_temporary_folder(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    out = tmp_path / "guide"
    out.mkdir()
    (out / "index.html").write_text("the old guide")

    def failing_build(servo, pcb, folder, *, module=None):
        Path(folder).mkdir(parents=True)
        (Path(folder) / "lower.stl").write_bytes(b"half a file")
        raise CadError("a part fails its check", source="lower")

    monkeypatch.setattr("hormodular.guide.writer.build_parts", failing_build)
    status, err = _run(["guide", "MultiDof-7-tripod", "--out", str(out)], capsys)
    assert status == 2 and "lower: a part fails its check" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["guide"]
    assert sorted(p.name for p in out.iterdir()) == ["index.html"]
    assert (out / "index.html").read_text() == "the old guide"


def test_without_chromium_the_command_fails_at_once_and_the_stage_writes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    from hormodular.build import available_stages, run_stage

    stages = available_stages()
    assert stages.index("print") < stages.index("bom") < stages.index("guide")
    monkeypatch.setenv("PATH", str(tmp_path))  # no chromium on it
    out = tmp_path / "guide"
    status, err = _run(["guide", "MultiDof-7-tripod", "--out", str(out)], capsys)
    assert status == 2 and "headless Chromium not found" in err and "chromium" in err
    assert not out.exists()
    assert run_stage("guide", tmp_path / "build") == []
    assert not (tmp_path / "build").exists()
