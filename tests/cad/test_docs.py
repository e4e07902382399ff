"""docs/cad.md: every command it shows runs, and prints what the page says."""

from __future__ import annotations

import contextlib
import io
import json
import re
import shlex
from pathlib import Path

import pytest

from hormodular.cli import main

DOC = Path(__file__).resolve().parents[2] / "docs" / "cad.md"


def _console_blocks(text: str) -> list[list[tuple[str, list[str]]]]:
    """``[(command, expected output lines), ...]`` per ```console block."""
    blocks = []
    for body in re.findall(r"```console\n(.*?)```", text, flags=re.S):
        commands: list[tuple[str, list[str]]] = []
        for line in body.splitlines():
            if line.startswith("$ "):
                commands.append((line[2:], []))
            elif commands:
                commands[-1][1].append(line)
        blocks.append(commands)
    return blocks


def _run(command: str) -> tuple[int, list[str]]:
    argv = shlex.split(command)
    assert argv[0] == "hormodular"
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv[1:])
    return code, (out.getvalue() + err.getvalue()).splitlines()


@pytest.fixture()
def doc_folder(tmp_path, monkeypatch) -> Path:
    text = DOC.read_text(encoding="utf-8")
    servo_yaml = re.search(r"`my-servo.yaml`:\n\n```yaml\n(.*?)```", text, flags=re.S)
    assert servo_yaml, "docs/cad.md lost its servo file example"
    (tmp_path / "my-servo.yaml").write_text(servo_yaml.group(1), encoding="utf-8")
    bad = servo_yaml.group(1).replace("width_mm: 4.85", "width_mm: 0")
    (tmp_path / "bad-servo.yaml").write_text(bad, encoding="utf-8")
    typo = servo_yaml.group(1).replace("width_mm: 12.2", "widht_mm: 12.2")
    typo = typo.replace("mass_g: 13.4", "mass_g: -1")
    (tmp_path / "bad-servo-typo.yaml").write_text(typo, encoding="utf-8")
    board_yaml = re.search(r"`my-board.yaml`:\n\n```yaml\n(.*?)```", text, flags=re.S)
    assert board_yaml, "docs/cad.md lost its board file example"
    (tmp_path / "my-board.yaml").write_text(board_yaml.group(1), encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_doc_commands_print_what_the_page_shows(doc_folder):
    commands = [c for block in _console_blocks(DOC.read_text(encoding="utf-8")) for c in block]
    assert len(commands) >= 7
    for command, expected in commands:
        code, lines = _run(command)
        if " bench " in f" {command} ":
            assert code == 0
            shown, got = json.loads(expected[0]), json.loads(lines[0])
            assert set(shown) == set(got) and got["servo"] == shown["servo"]
            assert got["build_s"] < 2.0
            continue
        refused = "bad-servo" in command or ("my-servo" in command and "--pcb" not in command)
        assert code == (2 if refused else 0), command
        assert lines == expected, command
    pictures = sorted(p.name for p in (doc_folder / "build" / "cad-pictures").glob("*.png"))
    assert "cad-futaba3003s-assembly.png" in pictures
    assert "cad-futaba3003s-dimensions.png" in pictures
    # The page shows exactly what the command draws.
    for name in pictures:
        drawn = (doc_folder / "build" / "cad-pictures" / name).read_bytes()
        assert drawn == (DOC.parent / "img" / name).read_bytes(), f"docs/img/{name} is stale"
    assert not (doc_folder / "build" / "cad" / "bad").exists()


def test_doc_pictures_exist_and_are_small():
    text = DOC.read_text(encoding="utf-8")
    images = set(re.findall(r"\(img/(cad-[^)]+\.png)\)", text))
    assert len(images) >= 13
    for name in images:
        path = DOC.parent / "img" / name
        assert path.is_file(), name
        assert path.stat().st_size < 300 * 1024, name
