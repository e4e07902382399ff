"""The commands of docs/sim.md, performance.md, reconfigure.md, viewer.md and robustness.md
run and print what they show.

docs/reconfigure.md's table of measured events is re-run row by row, too.
"""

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
    """The part of an output line that does not depend on the machine's load.

    Everything else, every number included, must match to the digits printed.
    """
    return re.sub(r" simulated in [\d.]+ s", " simulated", line.split("; wall")[0])


@pytest.mark.slow
@pytest.mark.parametrize(
    "page", ["sim.md", "performance.md", "reconfigure.md", "viewer.md", "robustness.md"]
)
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


def _table_rows(page: str) -> list[dict[str, str]]:
    """The rows of the first Markdown table of ``page`` as ``{header: cell}``."""
    lines = [ln for ln in (DOCS / page).read_text(encoding="utf-8").splitlines()]
    start = next(i for i, ln in enumerate(lines) if ln.startswith("| scenario |"))
    header = [c.strip() for c in lines[start].strip("|").split("|")]
    rows = []
    for line in lines[start + 2 :]:
        if not line.startswith("|"):
            break
        rows.append(dict(zip(header, (c.strip() for c in line.strip("|").split("|")), strict=True)))
    return rows


@pytest.mark.slow
def test_reconfigure_table_is_what_the_scenarios_measure():
    """Speeds to the two decimals shown (±0.01 cm/s), latencies to 0.1 s."""
    from hormodular.sim.reconfigure import run_scenario
    from hormodular.sim.scenario import load_scenario

    runs: dict[tuple[str, str, float | None], object] = {}
    rows = _table_rows("reconfigure.md")
    assert len(rows) >= 8
    for group in dict.fromkeys((r["scenario"], r["protocol"]) for r in rows):
        scenario, cell = group
        protocol = "thesis" if cell.startswith("thesis") else "general"
        noise = 3.0 if "IMU" in cell else None
        key = (scenario, protocol, noise)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            runs[key] = run_scenario(
                load_scenario(scenario), protocol=protocol, imu_noise_deg=noise
            )
        events = runs[key].events
        shown = [r for r in rows if (r["scenario"], r["protocol"]) == group]
        if shown[0]["event"] == "both":  # "same numbers" as without the IMU
            plain = runs[(scenario, protocol, None)].events
            got = [
                v for e in events for v in (e.latency_s, e.speed_before_cm_s, e.speed_after_cm_s)
            ]
            want = [
                v for e in plain for v in (e.latency_s, e.speed_before_cm_s, e.speed_after_cm_s)
            ]
            assert got == pytest.approx(want, abs=0.01)
            continue
        assert len(shown) <= len(events), group
        for row, event in zip(shown, events, strict=False):
            assert row["event"].split()[0] == event.action, (group, row["event"])
            before, after = re.findall(r"\d+\.\d\d", row["speed before → after (cm/s)"])[:2]
            assert event.speed_before_cm_s == pytest.approx(float(before), abs=0.01), row
            assert event.speed_after_cm_s == pytest.approx(float(after), abs=0.01), row
            if row["latency"].endswith(" s"):
                assert event.recognised and event.latency_s == pytest.approx(
                    float(row["latency"][:-2]), abs=0.05
                ), row
            else:  # "never settles", "not recognised"
                assert not event.recognised, row
