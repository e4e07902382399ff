"""docs/bom.md: every ``console`` example runs and prints what the page shows."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

DOC = Path(__file__).resolve().parents[2] / "docs" / "bom.md"


def _examples() -> list[list[tuple[str, str]]]:
    """Each console block as a list of (command, expected output)."""
    blocks = re.findall(r"```console\n(.*?)```", DOC.read_text(encoding="utf-8"), flags=re.S)
    examples = []
    for block in blocks:
        steps: list[tuple[str, list[str]]] = []
        for line in block.splitlines():
            if line.startswith("$ "):
                steps.append((line[2:], []))
            elif steps:
                steps[-1][1].append(line)
        examples.append([(cmd, "\n".join(out).strip()) for cmd, out in steps])
    return examples


def test_the_page_has_examples() -> None:
    assert len(_examples()) >= 2


def _own_servo_files(folder: Path) -> None:
    """docs/cad.md's MG90S servo (naming its board file) and board, as the page says."""
    cad = (DOC.parent / "cad.md").read_text(encoding="utf-8")
    for name in ("my-servo.yaml", "my-board.yaml"):
        text = re.search(rf"`{name}`:\n\n```yaml\n(.*?)```", cad, flags=re.S).group(1)
        text = text.replace("default_pcb: skymega-mini", "default_pcb: my-board.yaml")
        (folder / name).write_text(text, encoding="utf-8")


@pytest.mark.parametrize("index", range(len(_examples())))
def test_console_example_runs_as_shown(index: int, tmp_path: Path) -> None:
    _own_servo_files(tmp_path)
    env = dict(os.environ)
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    for command, expected in _examples()[index]:
        result = subprocess.run(
            ["bash", "-o", "pipefail", "-c", command],
            cwd=tmp_path,
            env=env,
            capture_output=True,
            text=True,
            timeout=120,
        )
        assert result.returncode == 0, f"{command!r} failed:\n{result.stderr}"
        assert result.stdout.strip() == expected, f"output of {command!r} changed"


def test_the_report_says_which_board_a_robot_carries_and_where() -> None:
    from hormodular.bom.report import bom_report

    sg90 = bom_report("Kusanagi-2", servo="towerpro-sg90").notes
    (note,) = [n for n in sg90 if n.startswith("the control board priced here")]
    assert "SkyMegaSMD-style board of pcb/project (52 x 52 mm)" in note
    assert "35 mm skymega-mini outline, which has no PCB of its own" in note
    assert "ride outside the modules" in note
    futaba = bom_report("Kusanagi-2", servo="futaba3003s").notes
    assert any("screws onto the base of a futaba3003s module" in n for n in futaba)
