"""Bad numbers and missing files on every command: exit status 2 and one clear line.

Each case failed with a traceback, ran forever or wrote a useless file before the
command-line converters of :mod:`hormodular.argtypes`.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pytest

from hormodular import argtypes
from hormodular.cli import main

ROBOT_RUN = ["robot", "run", "Kusanagi-2", "--port", "loop://", "--controller", "hormone"]
#: (arguments, words the message must hold). ``{tmp}`` is a fresh folder.
BAD = [
    (["sim", "run", "Kusanagi-2", "--wave", "60,0,120", "--seed", "-1"], "--seed"),
    (["sim", "run", "Kusanagi-2", "--seed", "4294967296"], "--seed"),
    (["sim", "run", "Kusanagi-2", "--seed", "abc"], "--seed"),
    (["sim", "run", "Kusanagi-2", "--time", "1e12"], "--time"),
    (["sim", "run", "Kusanagi-2", "--time", "inf"], "--time"),
    (["sim", "run", "Kusanagi-2", "--friction", "-1"], "--friction"),
    (["sim", "reconfigure", "tripod-quad-tripod", "--seed", "-1"], "--seed"),
    (["sim", "reconfigure", "tripod-quad-tripod", "--time", "0"], "--time"),
    (["sim", "reconfigure", "tripod-quad-tripod", "--imu-noise", "-2"], "--imu-noise"),
    (["sim", "render", "Kusanagi-2", "--out", "{tmp}/x.gif", "--seed", "-1"], "--seed"),
    (["sim", "render", "Kusanagi-2", "--out", "{tmp}/x.gif", "--width", "5"], "--width"),
    (["sim", "render", "Kusanagi-2", "--out", "{tmp}/x.gif", "--fps", "0"], "--fps"),
    (["sim", "bench", "Kusanagi-2", "--time", "0"], "--time"),
    (["cad", "render", "--size", "5", "--out", "{tmp}/r"], "--size"),
    (["cad", "bench", "--repeats", "0"], "--repeats"),
    (["evolve", "run", "Kusanagi-2", "--out", "{tmp}/e", "--time", "1e9"], "--time"),
    (["evolve", "compare", "Kusanagi-2", "--seeds", "-1"], "--seeds"),
    (
        ["evolve", "run", "Kusanagi-2", "--out", "{tmp}/e", "--population", "99999999999"],
        "--population",
    ),
    (["hormone-bench", "--seeds", "99999999999"], "--seeds"),
    (["firmware", "plot", "{tmp}/x.jsonl", "--out", "{tmp}/f.png", "--seconds", "-1"], "--seconds"),
    ([*ROBOT_RUN, "--time", "-1"], "--time"),
    ([*ROBOT_RUN, "--step", "0"], "--step"),
    (["pcb", "build", "--render-size", "0", "--out", "{tmp}/pcb"], "--render-size"),
    (["pcb", "images", "--size", "-1", "--out", "{tmp}/img"], "--size"),
]


@pytest.mark.parametrize(("argv", "flag"), BAD, ids=[" ".join(a) for a, _ in BAD])
def test_bad_number_is_a_usage_error(
    argv: list[str], flag: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    with pytest.raises(SystemExit) as stop:
        main(argv)
    err = capsys.readouterr().err
    assert stop.value.code == 2
    assert f"argument {flag}" in err and "Traceback" not in err
    command = " ".join(a for a in argv[:2] if not a.startswith("-"))
    assert f"usage: hormodular {command} " in err  # the subcommand's usage, not the top's
    assert not any(tmp_path.iterdir())  # nothing written


def test_pcb_build_names_a_missing_project(tmp_path: Path, capsys) -> None:
    assert main(["pcb", "build", "--project", "/no/such/dir", "--out", str(tmp_path / "o")]) == 2
    assert "/no/such/dir: --project: no such KiCad project folder" in capsys.readouterr().err
    assert main(["pcb", "build", "--project", str(tmp_path), "--out", str(tmp_path / "o")]) == 2
    assert "no hormodular.kicad_pcb" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_firmware_plot_says_the_file_is_missing(tmp_path: Path, capsys) -> None:
    missing = tmp_path / "missing.jsonl"
    assert main(["firmware", "plot", str(missing), "--out", str(tmp_path / "f.png")]) == 2
    err = capsys.readouterr().err
    assert f"{missing}: no such pulse file" in err
    assert "no servo pulses" not in err
    assert not (tmp_path / "f.png").exists()


def test_converters_accept_their_range() -> None:
    assert argtypes.seed("0") == 0 and argtypes.seed(str(2**32 - 1)) == 2**32 - 1
    assert argtypes.sim_seconds("3600") == 3600.0
    assert argtypes.pixels("16") == 16
    assert argtypes.number(positive=True)("1e-3") == 0.001
    for convert, text in [
        (argtypes.seed, "-1"),
        (argtypes.sim_seconds, "nan"),
        (argtypes.pixels, "15"),
        (argtypes.number(minimum=0), "-0.1"),
    ]:
        with pytest.raises(argparse.ArgumentTypeError):
            convert(text)


def test_settings_refuse_a_negative_seed() -> None:
    from hormodular.sim.errors import SimError
    from hormodular.sim.settings import SimSettings

    with pytest.raises(SimError, match="seed"):
        SimSettings(seed=-1).validated()
