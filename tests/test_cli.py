"""The top-level command line: usage errors and the error family map to exit status 2."""

from __future__ import annotations

import pytest

from hormodular.cli import main
from hormodular.errors import HormodularError


def test_unknown_command_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stop:
        main(["no-such-command"])
    assert stop.value.code == 2
    assert "invalid choice" in capsys.readouterr().err


def test_build_rejects_unknown_stage(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["build", "--only", "nonsense", "--out", "unused"]) == 2
    err = capsys.readouterr().err
    assert "--only" in err and "nonsense" in err


def test_error_message_names_source_and_field() -> None:
    error = HormodularError("must be positive", source="servo.yaml", field="body.width_mm")
    assert error.message == "servo.yaml: body.width_mm: must be positive"


def test_a_closed_pipe_is_not_a_traceback() -> None:
    import subprocess
    import sys

    script = (
        "import sys; from hormodular.cli import main; "
        "sys.exit(main(['id', '((L,90), X, (R, 270), X)']))"
    )
    reader = subprocess.Popen(
        [sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE
    )
    reader.stdout.close()  # nobody reads: the write fails with EPIPE
    _, err = reader.communicate(timeout=60)
    assert b"Traceback" not in err


def test_a_warning_is_one_clean_line(capsys: pytest.CaptureFixture[str]) -> None:
    # The thesis tripod gait asks for |O| + A > 90 deg on some joints.
    argv = ["sim", "run", "MultiDof-7-tripod", "--time", "0.1"]
    assert main(argv) == 0
    err = [line for line in capsys.readouterr().err.splitlines() if "warning" in line.lower()]
    assert err, "the tripod gait no longer clamps: pick another example"
    for line in err:
        assert line.startswith("hormodular: warning: |O| + A = "), line
        assert ".py:" not in line and "OscillatorLimitWarning" not in line


@pytest.mark.parametrize(
    ("argv", "usage", "hint"),
    [
        (["sim", "run", "Kusanagi-2", "--tme", "3"], "hormodular sim run", "--time"),
        (["cad", "build", "--out", "x", "--jsn"], "hormodular cad build", "--json"),
        (
            ["evolve", "run", "Kusanagi-2", "--out", "x", "--populaton=8"],
            "hormodular evolve run",
            "--population",
        ),
    ],
)
def test_a_mistyped_flag_gets_the_subcommands_usage_and_a_suggestion(
    argv: list[str], usage: str, hint: str, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as stop:
        main(argv)
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith(f"usage: {usage} ")
    assert err.rstrip().endswith(f"did you mean {hint}?")
    assert f"{usage}: error: unrecognized arguments: " in err
