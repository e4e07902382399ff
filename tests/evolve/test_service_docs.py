"""docs/service.md stays true: its options exist, its curl session runs on a live service."""

from __future__ import annotations

import json
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from hormodular.evolve.servicecli import register_service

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
    serve = parser._subparsers._group_actions[0].choices["serve"]  # type: ignore[union-attr]
    known = {option for action in serve._actions for option in action.option_strings}
    documented = set(re.findall(r"`(--[a-z-]+)`", DOC.read_text()))
    assert documented - known == set()
    assert {"--host", "--port", "--db", "--executor", "--ray-address", "--workers"} <= documented
    assert {"--token", "--max-runs"} <= documented


def same_shape(documented: str, actual: str) -> None:
    """JSON: same keys; SSE: same event sequence; text tables: same header and module IDs."""
    documented, actual = documented.strip(), actual.strip()
    status = re.search(r"\}(\d{3})$", documented)
    if status:  # curl -w '%{http_code}' after the body
        assert actual.endswith("}" + status.group(1))
    elif documented.startswith(("{", "[")):
        want, got = json.loads(documented), json.loads(actual)
        if isinstance(want, list):
            assert len(got) == len(want)
            want, got = want[0], got[0]
        assert set(got) == set(want)
    elif "event:" in documented:
        events = re.compile(r"^event: (\w+)", re.M)
        assert events.findall(actual) == events.findall(documented)
    elif documented.startswith("#"):
        assert [ln for ln in actual.splitlines() if ln.startswith("#")] == [
            ln for ln in documented.splitlines() if ln.startswith("#")
        ]
        ids = [ln.split()[0] for ln in documented.splitlines() if ln[:1].isdigit()]
        assert [ln.split()[0] for ln in actual.splitlines() if ln[:1].isdigit()] == ids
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
def test_the_systemd_unit_verifies(tmp_path: Path) -> None:
    text = DOC.read_text(encoding="utf-8")
    unit = text.split("```ini\n", 1)[1].split("```", 1)[0]
    # The documented install prefix, pointed at this environment so ExecStart exists.
    unit = unit.replace("/opt/hormodular/.venv", sys.prefix)
    path = tmp_path / "hormodular-evolve.service"
    path.write_text(unit, encoding="utf-8")
    done = subprocess.run(
        ["systemd-analyze", "verify", str(path)], capture_output=True, text=True, timeout=60
    )
    assert done.returncode == 0, done.stdout + done.stderr
