"""docs/pcb.md shows real output: its examples are re-run or checked against measurements."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from hormodular.cli import main

DOC = Path(__file__).resolve().parents[2] / "docs" / "pcb.md"


def _console_blocks() -> dict[str, list[str]]:
    """``$ command`` -> the output lines shown under it in the doc."""
    blocks: dict[str, list[str]] = {}
    for block in re.findall(r"```console\n(.*?)```", DOC.read_text(), re.S):
        lines = block.rstrip("\n").split("\n")
        blocks[lines[0].removeprefix("$ ")] = lines[1:]
    return blocks


def test_bom_example_is_current(capsys):
    shown = _console_blocks()["hormodular pcb bom"]
    assert main(["pcb", "bom"]) == 0
    assert capsys.readouterr().out.rstrip("\n").split("\n") == shown


def test_doc_images_exist_and_are_small():
    for name in re.findall(r"\((img/pcb-[\w-]+\.png)\)", DOC.read_text()):
        path = DOC.parent / name
        assert path.is_file() and path.stat().st_size < 300 * 1024, name


@pytest.mark.slow
def test_build_and_drill_examples_match_the_export(board_export):
    blocks = _console_blocks()
    build = blocks["hormodular pcb build --out build/pcb"]
    assert build[0] == board_export.erc.summary()
    assert build[1] == board_export.drc.summary()
    assert build[2].startswith("fab check (gerbonara): ok;")
    assert board_export.fab.summary().startswith("fab check (gerbonara): ok;")
    files = [line for line in build[3:] if not line.startswith("  warning:")]
    shown_files = [line.split("  (")[0] for line in files if line != "..."]
    exported = {f"build/pcb/{f.path.relative_to(board_export.out_dir)}" for f in board_export.files}
    assert set(shown_files) <= exported
    drill = next(f.path for f in board_export.files if f.path.name.endswith("NPTH.drl"))
    text = [line for line in drill.read_text().splitlines() if not line.startswith(";")]
    assert text == blocks["grep -v '^;' build/pcb/fab/gerber/hormodular-NPTH.drl"]


@pytest.mark.slow
def test_fab_check_example_runs(board_export, capsys):
    block = next(
        b for b in re.findall(r"```python\n(.*?)```", DOC.read_text(), re.S) if "check_fab" in b
    )
    repo = DOC.parents[1]
    code = block.replace('"build/pcb', f'"{board_export.out_dir}').replace(
        '"pcb/project', f'"{repo}/pcb/project'
    )
    exec(compile(code, str(DOC), "exec"), {})
    assert capsys.readouterr().out.startswith("fab check (gerbonara): ok;")


def test_python_examples_run(capsys):
    """Every Python example that needs no build output (the fab check has its own test)."""
    for block in re.findall(r"```python\n(.*?)```", DOC.read_text(), re.S):
        if "check_fab" in block:
            continue
        exec(compile(block, str(DOC), "exec"), {})
    out = capsys.readouterr().out
    # the design review's figures: 4 A per supply, 1.4 mm servo tracks at 18.5 C rise
    assert "A J1 4 4.0" in out and "Servo_A 1.4 18.5" in out
