"""The type checker of ``make lint``: its configuration covers the code and it fails on errors."""

from __future__ import annotations

import importlib.util
import re
import subprocess
import sys
import tomllib
from pathlib import Path
from types import ModuleType

import pytest

REPO = Path(__file__).resolve().parents[1]
CONFIG = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))
#: Folders whose every module is checked strictly (the core, the robot model, the controller).
STRICT_FOLDERS = ("hormodular", "robots", "controller")
#: A ``type: ignore`` names its error code(s) and says why in a comment after it.
_IGNORE = re.compile(r"#\s*type:\s*ignore(?P<codes>\[[a-z, -]+\])?(?P<rest>.*)$")


def _typecheck_script() -> ModuleType:
    spec = importlib.util.spec_from_file_location("typecheck", REPO / "scripts" / "typecheck.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _strict_patterns() -> list[str]:
    overrides = CONFIG["tool"]["mypy"]["overrides"]
    strict = [o for o in overrides if o.get("disallow_untyped_defs")]
    assert len(strict) == 1, "one strict override section"
    return list(strict[0]["module"])


def _module_name(path: Path) -> str:
    """The import name of a repository file (``robots/model.py`` -> ``hormodular.robots.model``)."""
    folder_to_package = {
        folder: package for package, folder in CONFIG["tool"]["setuptools"]["package-dir"].items()
    }
    relative = path.relative_to(REPO)
    package = folder_to_package[relative.parts[0]]
    parts = [package, *relative.parts[1:-1]]
    if path.stem != "__init__":
        parts.append(path.stem)
    return ".".join(parts)


def _covered(name: str, patterns: list[str]) -> bool:
    return any(
        name == p or (p.endswith(".*") and (name + ".").startswith(p[:-1])) for p in patterns
    )


def test_every_core_robots_and_controller_module_is_strict() -> None:
    patterns = _strict_patterns()
    files = [f for folder in STRICT_FOLDERS for f in sorted((REPO / folder).rglob("*.py"))]
    assert files
    loose = [str(f.relative_to(REPO)) for f in files if not _covered(_module_name(f), patterns)]
    assert loose == []


def test_every_strict_name_is_a_module_of_the_repository() -> None:
    """A renamed or moved module must not silently drop out of the strict set."""
    names = {
        _module_name(f)
        for folder in CONFIG["tool"]["setuptools"]["package-dir"].values()
        for f in (REPO / folder).rglob("*.py")
    }
    stale = [p for p in _strict_patterns() if not any(_covered(n, [p]) for n in names)]
    assert stale == []


def test_type_ignores_name_a_code_and_a_reason() -> None:
    bad = []
    folders = {*CONFIG["tool"]["setuptools"]["package-dir"].values(), "tests", "scripts"}
    for path in sorted(f for folder in folders for f in (REPO / folder).rglob("*.py")):
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            match = _IGNORE.search(line)
            if match and not (match["codes"] and match["rest"].strip().startswith("#")):
                bad.append(f"{path.relative_to(REPO)}:{number}: {line.strip()}")
    assert bad == []


def test_make_lint_runs_the_type_checker() -> None:
    makefile = (REPO / "Makefile").read_text(encoding="utf-8")
    lint = makefile.split("\nlint:", 1)[1].split("\n\n", 1)[0]
    assert "scripts/typecheck.py" in lint
    assert "make test" in (REPO / ".ci" / "run").read_text(encoding="utf-8")
    assert re.search(r"^test:.*\blint\b", makefile, re.M)


@pytest.mark.slow  # a mypy run: seconds with make lint's cache, about a minute of CPU without
def test_the_checker_fails_on_a_type_error(tmp_path: Path) -> None:
    """mypy with the project's settings resolves ``hormodular.*`` and reports a wrong type."""
    _typecheck_script().link_tree()
    good = tmp_path / "good.py"
    good.write_text(
        "from hormodular.robots import load_robot\n\n"
        'count: int = load_robot("MultiDof-7-tripod").module_count\n'
    )
    bad = tmp_path / "bad.py"
    bad.write_text(
        "from hormodular.robots import load_robot\n\n"
        'count: str = load_robot("MultiDof-7-tripod").module_count\n'
    )
    command = [sys.executable, "-m", "mypy", "--config-file", str(REPO / "pyproject.toml")]
    command += ["--cache-dir", str(REPO / ".mypy_cache"), "--no-error-summary"]
    passed = subprocess.run([*command, str(good)], capture_output=True, text=True, cwd=tmp_path)
    assert passed.returncode == 0, passed.stdout + passed.stderr
    failed = subprocess.run([*command, str(bad)], capture_output=True, text=True, cwd=tmp_path)
    assert failed.returncode == 1, failed.stdout + failed.stderr
    assert 'has type "int", variable has type "str"' in failed.stdout
    assert "[assignment]" in failed.stdout


@pytest.mark.parametrize(
    ("linked", "real"),
    [("robots/model.py", "robots/model.py"), ("cli.py", "hormodular/cli.py")],
)
def test_the_link_tree_mirrors_the_package_dir_map(linked: str, real: str) -> None:
    """``hormodular.robots.model`` is ``robots/model.py``, ``hormodular.cli`` ``hormodular/``."""
    top = _typecheck_script().link_tree()
    assert (top / linked).resolve() == (REPO / real).resolve()
