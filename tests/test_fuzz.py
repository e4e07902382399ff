"""Fuzz suite: mutated input files load or fail with the folder's error, never a traceback.

Hypothesis profiles: ``ci`` (the default; derandomised, so every run draws the same
examples) and ``dev`` (seeded from the clock: ``HYPOTHESIS_PROFILE=dev``). Examples per
target: 500 for each file format's loader, 50 per CLI command, 100 uploads.
"""

from __future__ import annotations

import codecs
import contextlib
import os
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from hypothesis import settings

from hormodular.bench import fuzz
from hormodular.robots import bundled_robot_text

settings.register_profile("ci", derandomize=True, database=None, deadline=None)
settings.register_profile("dev", derandomize=False, database=None, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

FORMAT_EXAMPLES = 500
CLI_EXAMPLES = 50
UPLOAD_EXAMPLES = 100


def _assert_clean(stats: fuzz.Stats, examples: int) -> None:
    assert stats.examples >= examples
    assert stats.crashes == 0, "\n".join(stats.first_crashes)
    assert stats.slowest_s <= fuzz.TIME_LIMIT_S


@pytest.mark.parametrize("fmt", fuzz.FORMATS, ids=[f.name for f in fuzz.FORMATS])
def test_mutated_files_give_an_object_or_the_folders_error(fmt: fuzz.FileFormat) -> None:
    stats = fuzz.fuzz_format(
        fmt, examples=FORMAT_EXAMPLES, derandomize=settings.default.derandomize
    )
    _assert_clean(stats, FORMAT_EXAMPLES)
    assert stats.loaded < stats.examples  # the mutations do break files


def test_odd_sim_settings_give_settings_or_a_sim_error() -> None:
    stats = fuzz.fuzz_settings(examples=FORMAT_EXAMPLES, derandomize=settings.default.derandomize)
    _assert_clean(stats, FORMAT_EXAMPLES)


@pytest.mark.parametrize(
    "command",
    fuzz.CLI_COMMANDS,
    ids=[f"{c.fmt}-{c.argv(Path('f'), Path('o'))[0]}" for c in fuzz.CLI_COMMANDS],
)
def test_cli_commands_exit_0_or_2_and_leave_no_partial_output(command: fuzz.CliCommand) -> None:
    stats = fuzz.fuzz_cli(command, examples=CLI_EXAMPLES, derandomize=settings.default.derandomize)
    _assert_clean(stats, CLI_EXAMPLES)


def test_uploads_answer_like_the_cli() -> None:
    stats = fuzz.fuzz_service(examples=UPLOAD_EXAMPLES, derandomize=settings.default.derandomize)
    _assert_clean(stats, UPLOAD_EXAMPLES)


def test_the_bench_reports_every_target(capsys: pytest.CaptureFixture[str]) -> None:
    assert fuzz.main(["--examples", "10", "--only", "servo", "--only", "cli:servo", "--json"]) == 0
    import json

    report = json.loads(capsys.readouterr().out)
    assert set(report) == {"servo", "cli:servo"}
    assert report["servo"]["examples"] == 10 and report["servo"]["crashes"] == 0
    assert set(report["servo"]) == {"examples", "crashes", "slowest_s"}


# -- the reproduction: one byte that is not UTF-8 ----------------------------------
def _not_utf8(text: str) -> bytes:
    """The text with its second line's first letter replaced by byte 0xE9 (Latin-1 'é')."""
    lines = text.encode().split(b"\n")
    lines[1] = b"\xe9" + lines[1][1:]
    return b"\n".join(lines)


def _file(tmp_path: Path, name: str, data: bytes) -> Path:
    path = tmp_path / name
    path.write_bytes(data)
    return path


SERVO = (Path(__file__).parents[1] / "cad" / "data" / "servos" / "futaba3003s.yaml").read_text()
BOARD = (Path(__file__).parents[1] / "cad" / "data" / "pcbs" / "skymega.yaml").read_text()
GAIT = (
    Path(__file__).parents[1] / "controller" / "data" / "gait-MultiDof-7-tripod.txt"
).read_text()


@pytest.mark.parametrize(
    ("name", "text", "argv"),
    [
        ("robot.yaml", bundled_robot_text("Test-2"), ["discover", "{}"]),
        ("robot.yaml", bundled_robot_text("Test-2"), ["sim", "run", "{}", "--time", "1"]),
        ("robot.yaml", bundled_robot_text("Test-2"), ["bom", "report", "{}"]),
        ("servo.yaml", SERVO, ["cad", "build", "--servo-file", "{}", "--out", "out"]),
        ("board.yaml", BOARD, ["cad", "build", "--pcb-file", "{}", "--out", "out"]),
        ("servo.yaml", SERVO, ["sim", "run", "Test-2", "--servo-file", "{}"]),
        ("servo.yaml", SERVO, ["bom", "report", "Test-2", "--servo-file", "{}"]),
        ("gait.txt", GAIT, ["sim", "run", "MultiDof-7-tripod", "--gait", "{}"]),
    ],
)
def test_an_undecodable_byte_exits_2_naming_line_and_column(
    tmp_path: Path, name: str, text: str, argv: list[str]
) -> None:
    path = _file(tmp_path, name, _not_utf8(text))
    with contextlib.chdir(tmp_path):
        status, stderr = fuzz.run_cli([a.replace("{}", name) for a in argv])
    assert status == 2, stderr
    assert stderr.strip().splitlines()[-1] == (
        f"hormodular: error: {name}: line 2 column 1: not UTF-8 text: byte 0xe9 cannot be "
        "decoded (save the file as UTF-8)"
    )
    assert not (tmp_path / "out").exists()
    assert path.exists()


@pytest.mark.parametrize(
    ("name", "data"),
    [
        ("robot.yaml", _not_utf8(bundled_robot_text("Test-2"))),
        ("robot.yaml", codecs.BOM_UTF16_LE + bundled_robot_text("Test-2").encode("utf-16-le")),
        ("robot.yaml", b"modules:\n- {index: 0, rol: 90}\n- {index: 1}\n"),
        ("robot.xml", b"<ModularRobot><Module><Joint>0</Joint></ModularRobot>"),
        ("robot.xml", b'<!DOCTYPE r [<!ENTITY a "a">]><ModularRobot/>'),
    ],
)
def test_the_service_answers_422_with_the_clis_text(tmp_path: Path, name: str, data: bytes) -> None:
    _file(tmp_path, name, data)
    with contextlib.chdir(tmp_path):
        status, stderr = fuzz.run_cli(["robots", "--check", name])
    assert status == 2
    with fuzz.service_client(tmp_path / "service") as client:
        assert isinstance(client, TestClient)
        files = {"robot_file": (name, data, "application/octet-stream")}
        response = client.post("/api/runs", data=fuzz.TINY_RUN, files=files)
    assert response.status_code == 422
    [detail] = response.json()["detail"]
    assert detail["loc"] == ["body", "robot_file"]
    assert f"hormodular: error: {detail['msg']}" == stderr.strip().splitlines()[-1]
