"""Long work is not silent when stderr is not a terminal (nohup, CI, a pipe)."""

from __future__ import annotations

import time

import pytest

from hormodular.progress import heartbeat, progress


def test_plain_lines_at_the_start_first_step_interval_and_end(
    capsys: pytest.CaptureFixture[str],
) -> None:
    with progress(total=4, description="evolve", interval_s=0.2) as bar:
        bar.update(1, best_cm_s=1.5)
        bar.update(1, best_cm_s=2.0)  # within the interval: no line
        time.sleep(0.25)
        bar.update(1, best_cm_s=2.25)
        bar.update(1, best_cm_s=3.0)  # the last step: always a line
    captured = capsys.readouterr()
    assert captured.out == ""  # stdout stays the command's result
    lines = captured.err.splitlines()
    assert [line.split(",")[0] for line in lines] == [
        "evolve: 0/4 (0 %)",
        "evolve: 1/4 (25 %) best_cm_s=1.5",
        "evolve: 3/4 (75 %) best_cm_s=2.25",
        "evolve: 4/4 (100 %) best_cm_s=3",
    ]
    assert all(line.endswith(" s elapsed") for line in lines)


def test_json_mode_keeps_stderr_quiet(capsys: pytest.CaptureFixture[str]) -> None:
    with progress(total=2, description="evolve", json_lines=True) as bar:
        bar.update(1, generation=1)
    captured = capsys.readouterr()
    assert captured.out == '{"generation": 1}\n' and captured.err == ""


def test_heartbeat_beats_while_the_block_runs(capsys: pytest.CaptureFixture[str]) -> None:
    with heartbeat("sim bench", interval_s=0.1):
        time.sleep(0.35)
    lines = capsys.readouterr().err.splitlines()
    assert lines[0] == "sim bench: running, 0 s elapsed"
    assert 3 <= len(lines) <= 5
    assert all(line.startswith("sim bench: running, ") for line in lines)
