"""The commands in docs/sim.md, performance.md, viewer.md and robustness.md run as shown."""

from __future__ import annotations

import re
import shlex
import warnings
from pathlib import Path

import pytest

from hormodular.cli import main

DOCS = Path(__file__).resolve().parents[2] / "docs"
#: Renders and benchmarks run shortened here (the last --time wins); the rest as shown.
SHORTENED = {"render": ["--time", "1"], "bench": ["--time", "1", "--no-fidelity"]}


def _console_commands(page: str) -> list[tuple[list[str], list[str]]]:
    """``(argv, expected output lines)`` of every ``$ hormodular`` line in console blocks."""
    text = (DOCS / page).read_text(encoding="utf-8")
    commands = []
    for block in re.findall(r"```console\n(.*?)```", text, re.S):
        lines = block.splitlines()
        for i, line in enumerate(lines):
            if line.startswith("$ hormodular "):
                output = []
                for following in lines[i + 1 :]:
                    if following.startswith("$ "):
                        break
                    output.append(following)
                commands.append((shlex.split(line[2:])[1:], output))
    return commands


def _comparable(line: str) -> str:
    """The part of an output line that does not depend on the machine's load."""
    return line.split("; wall")[0]


@pytest.mark.slow
@pytest.mark.parametrize("page", ["sim.md", "performance.md", "viewer.md", "robustness.md"])
def test_documented_commands_run_and_print_what_the_page_shows(page, tmp_path, monkeypatch, capsys):
    commands = _console_commands(page)
    assert commands, f"no commands found in {page}"
    monkeypatch.chdir(tmp_path)
    for argv, expected in commands:
        shortened = argv[1] in SHORTENED and argv[0] == "sim"
        run = argv + SHORTENED[argv[1]] if shortened else argv
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            assert main(run) == 0, argv
        printed = capsys.readouterr().out.splitlines()
        if shortened or "--json" in argv:
            continue  # numbers of a shortened run differ from the page's
        assert [_comparable(x) for x in printed] == [_comparable(x) for x in expected], argv
