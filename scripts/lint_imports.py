"""Run ``lint-imports`` (import-linter) on the package as it is installed.

The source folders are not laid out like the package (``robots/`` is
``hormodular.robots``; see ``[tool.setuptools.package-dir]`` in pyproject.toml), and
import-linter finds modules by walking the package's folder. So this script links the
folders into a temporary ``hormodular/`` tree shaped like the installed package and
runs ``lint-imports`` against it, with the contracts of pyproject.toml.

    .venv/bin/python scripts/lint_imports.py [lint-imports options]
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def link_tree(target: Path) -> None:
    """Link every package folder of pyproject's package-dir map below ``target``."""
    mapping = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"][
        "package-dir"
    ]
    top = target / "hormodular"
    top.mkdir()
    for source in (ROOT / mapping["hormodular"]).iterdir():
        if source.suffix == ".py" or (source / "__init__.py").is_file():
            (top / source.name).symlink_to(source)
    for package, folder in mapping.items():
        link = target / package.replace(".", "/")
        if not link.exists():  # a subpackage inside a linked folder is there already
            link.symlink_to(ROOT / folder)


def main(argv: list[str]) -> int:
    """Build the tree in a temporary folder and return lint-imports' exit status."""
    lint = Path(sys.executable).with_name("lint-imports")
    with tempfile.TemporaryDirectory(prefix="hormodular-imports-") as tmp:
        link_tree(Path(tmp))
        env = {**os.environ, "PYTHONPATH": tmp}
        command = [str(lint), "--no-cache", *argv, str(ROOT / "pyproject.toml")]
        return subprocess.run(command, cwd=tmp, env=env, check=False).returncode


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
