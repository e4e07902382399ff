"""The registry of commands, build stages and benchmarks, and the extras they need."""

from __future__ import annotations

import argparse
import importlib
import importlib.metadata
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from hormodular import registry
from hormodular.cli import _Parser, main

ROOT = Path(__file__).resolve().parents[1]


def test_every_command_module_adds_its_commands_with_the_tables_help() -> None:
    by_module: dict[str, dict[str, str]] = {}
    for command in registry.commands():
        by_module.setdefault(command.module, {})[command.name] = command.help
    for module, expected in by_module.items():
        subparsers = _Parser(prog="t").add_subparsers(parser_class=_Parser)
        importlib.import_module(module).register(subparsers)
        added = {action.dest: action.help for action in subparsers._choices_actions}
        assert added == expected, module


def test_every_stage_and_bench_module_has_its_function() -> None:
    for stage in registry.stages():
        assert callable(importlib.import_module(stage.module).build), stage
    for bench in registry.benches():
        assert callable(importlib.import_module(bench.module).main), bench
    names = [s.name for s in registry.stages()]
    assert names[:3] == ["schemas", "robots", "controller"]
    assert names.index("pcb") < names.index("bom")


def test_help_imports_no_command_module() -> None:
    code = (
        "import sys, contextlib, io\n"
        "from hormodular.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()), contextlib.suppress(SystemExit):\n"
        "    main(['--help'])\n"
        "print(sorted(m for m in sys.modules if m.startswith('hormodular.')))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    loaded = eval(out.stdout)
    commands = {c.module for c in registry.commands()}
    assert "hormodular.registry" in loaded
    assert not commands & set(loaded), sorted(commands & set(loaded))


def test_a_wrong_module_name_is_an_error_not_a_missing_command(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    wrong = registry.Command("robots", "hormodular.robots.clii", "list bundled robots")
    monkeypatch.setattr(registry, "CORE_COMMANDS", (wrong,))
    monkeypatch.setattr(registry, "PACKAGES", ())
    assert main(["robots"]) == 2
    assert "module hormodular.robots.clii does not exist" in capsys.readouterr().err
    monkeypatch.setattr(registry, "PACKAGES", ("hormodular.robotz",))
    assert main(["--version"]) == 2
    assert "package hormodular.robotz does not exist" in capsys.readouterr().err


def test_a_table_with_an_unknown_key_is_an_error(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    package = tmp_path / "fakepkg_xyz"
    package.mkdir()
    (package / "__init__.py").write_text("raise RuntimeError('the table is read, not imported')\n")
    (package / "entries.toml").write_text('[[command]]\nname = "x"\nmodul = "y"\n')
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(registry.RegistryError, match=r"a \[\[command\]\] has the keys"):
        registry._table("fakepkg_xyz")
    (package / "entries.toml").write_text(
        '[[command]]\nname = "x"\nmodule = "fakepkg_xyz.cli"\nhelp = "h"\n'
    )
    registry._table.cache_clear()
    assert registry._table("fakepkg_xyz")["command"][0].module == "fakepkg_xyz.cli"
    registry._table.cache_clear()


def test_a_missing_extra_names_the_extra_in_one_line(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setitem(registry.EXTRAS, "sim", ("pybullet", "no_such_module_xyz"))
    assert main(["sim", "run", "MultiDof-7-tripod"]) == 2
    err = capsys.readouterr().err
    assert err == (
        "hormodular: error: command sim needs the [sim] extra (no_such_module_xyz is not "
        "installed): pip install 'hormodular[sim]'\n"
    )
    assert main(["build", "--only", "sim", "--out", "/nonexistent/never-written"]) == 2
    assert "stage sim needs the [sim] extra" in capsys.readouterr().err
    assert not Path("/nonexistent/never-written").exists()


def test_a_module_missing_at_import_names_its_extra(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    (tmp_path / "needs_pybullet_xyz.py").write_text("import pybullet_missing_xyz\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setitem(registry.EXTRAS, "sim", ("pybullet_missing_xyz",))
    command = registry.Command("urdf", "needs_pybullet_xyz", "x")
    with pytest.raises(registry.MissingExtraError, match=r"needs the \[sim\] extra"):
        registry.load(command)


def _extras() -> dict[str, list[str]]:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    return project["optional-dependencies"]


def _distributions(extra: str, extras: dict[str, list[str]]) -> set[str]:
    """Normalised distribution names an extra installs, self-references followed."""
    names: set[str] = set()
    for requirement in extras[extra]:
        name = re.split(r"[\[<>=!~; ]", requirement, maxsplit=1)[0].lower().replace("_", "-")
        if name == "hormodular":
            for inner in re.search(r"\[(.*)\]", requirement).group(1).split(","):
                names |= _distributions(inner.strip(), extras)
        else:
            names.add(name)
    return names


def _top_level(distribution: str) -> set[str]:
    """Top-level import names in the files an installed distribution holds."""
    files = importlib.metadata.distribution(distribution).files or ()
    return {f.parts[0].split(".")[0] for f in files if not f.parts[0].endswith("-info")}


def test_every_extra_module_is_installed_by_that_extra() -> None:
    extras = _extras()
    assert set(registry.EXTRAS) <= set(extras)
    for extra, modules in registry.EXTRAS.items():
        provided = set().union(*(_top_level(d) for d in _distributions(extra, extras)))
        for module in modules:
            assert module in provided, f"[{extra}] does not install {module}"
    assert _distributions("all", extras) >= set().union(
        *(_distributions(e, extras) for e in extras if e not in ("all", "dev"))
    )


def test_bench_lists_and_runs_a_registered_benchmark(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench"]) == 0
    listed = capsys.readouterr().out.split("\n")
    assert {line.split()[0] for line in listed if line} == {b.name for b in registry.benches()}
    assert main(["bench", "nope"]) == 2
    assert "unknown benchmark 'nope'" in capsys.readouterr().err
    with pytest.raises(SystemExit) as stop:
        main(["bench", "startup", "--runs", "0"])
    assert stop.value.code == 2


def test_build_parser_all_has_every_command() -> None:
    from hormodular.cli import ALL, build_parser

    parser = build_parser(ALL)
    actions = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    assert set(actions[0].choices) == {c.name for c in registry.commands()}


def test_a_handler_missing_an_extra_names_it(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    import hormodular.controller.cli as controller_cli

    def needs_pybullet(args: argparse.Namespace) -> int:
        raise ModuleNotFoundError("No module named 'pybullet'", name="pybullet")

    monkeypatch.setattr(controller_cli, "run_id", needs_pybullet)
    assert main(["id", "82644"]) == 2
    assert capsys.readouterr().err == (
        "hormodular: error: command id needs the [sim] extra (pybullet is not installed): "
        "pip install 'hormodular[sim]'\n"
    )
