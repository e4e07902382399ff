"""docs/service.md stays true: its options exist, its curl session runs on a live service."""

from __future__ import annotations

import json
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from hormodular.evolve.service.cli import register_service

from .test_service_runs import ServiceProcess

DOC = Path(__file__).resolve().parents[2] / "docs" / "service.md"
DOC_URL = "http://127.0.0.1:8765"


def console_blocks() -> list[str]:
    """The ```console blocks of the page."""
    return re.findall(r"```console\n(.*?)```", DOC.read_text(), flags=re.S)


def session() -> list[tuple[str, str]]:
    """``(command, documented output)`` pairs of the first console block."""
    pairs: list[tuple[str, str]] = []
    for line in console_blocks()[0].splitlines(keepends=True):
        if line.startswith("$ "):
            pairs.append((line[2:].strip(), ""))
        elif pairs:
            pairs[-1] = (pairs[-1][0], pairs[-1][1] + line)
    return pairs


def test_every_documented_option_exists() -> None:
    import argparse

    parser = argparse.ArgumentParser()
    register_service(parser.add_subparsers())
    commands = parser._subparsers._group_actions[0]
    assert isinstance(commands, argparse._SubParsersAction)
    serve = commands.choices["serve"]
    known = {option for action in serve._actions for option in action.option_strings}
    documented = set(re.findall(r"`(--[a-z-]+)`", DOC.read_text()))
    assert documented - known == set()
    assert {"--host", "--port", "--db", "--executor", "--ray-address", "--workers"} <= documented
    assert {"--token", "--max-runs"} <= documented


#: Results of the seeded run the page shows: compared to ``REL_TOLERANCE``. Ids, clocks and
#: wall times differ from session to session and are compared by shape only.
NUMBERS = {"generation", "evaluations", "best_cm_s", "mean_cm_s", "worst_cm_s"}
NUMBERS |= {"generation_best_cm_s"}
NUMBERS |= {"best_speed_cm_s", "mean_speed_cm_s", "population", "generations"}
#: The physics is deterministic for a seed; the tolerance allows another CPU's last digits.
REL_TOLERANCE = 1e-3


def same_numbers(documented: Any, actual: Any) -> None:
    """The values of :data:`NUMBERS` keys (in nested JSON and SSE payloads) agree."""
    if isinstance(documented, list):
        for want, got in zip(documented, actual, strict=True):
            same_numbers(want, got)
    elif isinstance(documented, dict):
        for key, want in documented.items():
            got = actual[key]
            if key in NUMBERS and want is None:
                assert got is None, (key, got)
            elif key in NUMBERS:
                assert got == pytest.approx(want, rel=REL_TOLERANCE), (key, got, want)
            elif isinstance(want, dict | list):
                same_numbers(want, got)


def same_shape(documented: str, actual: str) -> None:
    """JSON: same keys and numbers; SSE: same events and numbers; gait tables: same rows.

    Gait-table parameters agree to :data:`REL_TOLERANCE` (absolute 1e-3 degrees near 0).
    """
    documented, actual = documented.strip(), actual.strip()
    status = re.search(r"\}(\d{3})$", documented)
    if status:  # curl -w '%{http_code}' after the body
        assert actual.endswith("}" + status.group(1))
    elif documented.startswith(("{", "[")):
        want, got = json.loads(documented), json.loads(actual)
        same_numbers(want, got)
        if isinstance(want, list):
            assert len(got) == len(want)
            want, got = want[0], got[0]
        assert set(got) == set(want)
    elif "event:" in documented:
        events = re.compile(r"^event: (\w+)", re.M)
        assert events.findall(actual) == events.findall(documented)
        payloads = re.compile(r"^data: (.*)$", re.M)
        same_numbers(
            [json.loads(d) for d in payloads.findall(documented)],
            [json.loads(d) for d in payloads.findall(actual)],
        )
    elif documented.startswith("#"):
        assert [ln for ln in actual.splitlines() if ln.startswith("#")] == [
            ln for ln in documented.splitlines() if ln.startswith("#")
        ]
        rows = [ln.split() for ln in documented.splitlines() if ln[:1].isdigit()]
        got_rows = [ln.split() for ln in actual.splitlines() if ln[:1].isdigit()]
        assert [r[0] for r in got_rows] == [r[0] for r in rows]
        for want_row, got_row in zip(rows, got_rows, strict=True):
            assert [float(v) for v in got_row[1:]] == pytest.approx(
                [float(v) for v in want_row[1:]], rel=REL_TOLERANCE, abs=1e-3
            ), got_row[0]
    else:
        raise AssertionError(f"unexpected documented output: {documented[:80]!r}")


@pytest.mark.slow
def test_the_curl_session_runs(tmp_path: Path) -> None:
    pairs = session()
    assert pairs[0][0].startswith("hormodular evolve serve")
    # One worker: half the start-up cost; the session is the same.
    service = ServiceProcess(
        f"sqlite:///{tmp_path / 'evolve.db'}", tmp_path / "log", "--workers", "1"
    )
    documented_id = json.loads(pairs[2][1])["id"]
    run_id = None
    try:
        for command, documented in pairs[1:]:
            command = command.replace(DOC_URL, service.url)
            if run_id is not None:
                command = command.replace(documented_id, run_id)
            argv = shlex.split(command)
            assert argv[0] == "curl"
            result = subprocess.run(argv, capture_output=True, text=True, timeout=300)
            assert result.returncode == 0, result.stderr
            same_shape(documented, result.stdout)
            if run_id is None and '"status":"queued"' in result.stdout:
                run_id = json.loads(result.stdout)["id"]
    finally:
        service.stop()
    assert run_id is not None


@pytest.mark.skipif(shutil.which("systemd-analyze") is None, reason="needs systemd-analyze")
def test_the_systemd_units_verify(tmp_path: Path) -> None:
    text = DOC.read_text(encoding="utf-8")
    units = [block.split("```", 1)[0] for block in text.split("```ini\n")[1:]]
    names = [unit.splitlines()[0].removeprefix("# /etc/systemd/system/") for unit in units]
    assert names == ["ray-head.service", "ray-worker.service", "hormodular-evolve.service"]
    paths = []
    for name, unit in zip(names, units, strict=True):
        # The documented install prefix, pointed at this environment so ExecStart exists.
        path = tmp_path / name
        path.write_text(unit.replace("/opt/hormodular/.venv", sys.prefix), encoding="utf-8")
        paths.append(str(path))
    done = subprocess.run(
        ["systemd-analyze", "verify", *paths], capture_output=True, text=True, timeout=60
    )
    assert done.returncode == 0, done.stdout + done.stderr
