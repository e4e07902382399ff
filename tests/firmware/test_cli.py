"""Command-line errors of the firmware and robot commands (no emulator needed)."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import pytest

from hormodular.cli import main

TRIPOD_GAIT = str(resources.files("hormodular.controller") / "data" / "gait-MultiDof-7-tripod.txt")


def test_robot_run_on_a_missing_port_is_a_one_line_error(capsys):
    status = main(
        ["robot", "run", "MultiDof-7-tripod", "--port", "/dev/no-such-tty", "--gait", TRIPOD_GAIT]
    )
    assert status == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("hormodular: error: /dev/no-such-tty: cannot open")


def test_robot_run_needs_a_frequency_when_none_is_bundled(capsys):
    status = main(["robot", "run", "Test-2", "--port", "loop://", "--gait", TRIPOD_GAIT])
    assert status == 2
    assert "--frequency" in capsys.readouterr().err


def test_robot_run_wants_a_gait_or_the_hormone_controller(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["robot", "run", "MultiDof-7-tripod", "--port", "loop://"])
    assert stop.value.code == 2


def test_robot_run_protocol_options_belong_to_the_hormone_controller(capsys, tmp_path):
    run = ["robot", "run", "MultiDof-7-tripod", "--port", "/dev/no-such-tty"]
    assert main([*run, "--gait", TRIPOD_GAIT, "--protocol", "general"]) == 2
    assert "need --controller hormone" in capsys.readouterr().err
    table = tmp_path / "role.txt"
    table.write_text("# signature: s\n# frequency_hz: 1\nH 1 2 3\n")
    hormone = [*run, "--controller", "hormone", "--role-table", str(table)]
    assert main([*hormone, "--protocol", "thesis"]) == 2
    assert "role tables need --protocol general" in capsys.readouterr().err
    # A table for another configuration is refused before the port is opened.
    assert main(hormone) == 2
    assert "no role table for this robot" in capsys.readouterr().err
    # The default (general) protocol takes this robot's role table; then the port is missing.
    own = Path(__file__).resolve().parents[2] / "controller/data/roles/role-MultiDof-7-tripod.txt"
    assert main([*run, "--controller", "hormone", "--role-table", str(own)]) == 2
    assert "/dev/no-such-tty: cannot open" in capsys.readouterr().err


def test_emulate_with_a_missing_image_is_an_error(capsys, tmp_path):
    status = main(["firmware", "emulate", "--elf", str(tmp_path / "none.elf"), "--json"])
    assert status == 2
    assert "no such firmware image" in capsys.readouterr().err


def test_firmware_without_a_command_shows_its_help(capsys):
    assert main(["firmware"]) == 2
    assert "build" in capsys.readouterr().err
