"""Run mypy over the repository with the import names of pyproject's package-dir map.

The folders `robots/`, `sim/`, ... are the packages `hormodular.robots`, `hormodular.sim`, ...
(setuptools' package-dir map); mypy derives a module's name from its folder and cannot follow
setuptools' editable-install import hook. So this script mirrors the map as a tree of symbolic
links under `build/typecheck/src/hormodular/` and runs mypy on it, with pyproject's `[tool.mypy]`
settings, then rewrites the reported paths back to the repository's own (`sim/bullet.py:12`).

Usage: `python scripts/typecheck.py [MYPY_OPTION ...]`; exit status is mypy's.
"""

from __future__ import annotations

import os
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TREE = ROOT / "build" / "typecheck" / "src"
PACKAGE = "hormodular"
# Checked beside the package, under their own names.
EXTRA_TARGETS = ("tests", "scripts")


def package_dirs() -> dict[str, Path]:
    """Return `{subpackage: folder}` from pyproject's package-dir map (`robots` -> `robots/`).

    Nested packages must sit in their parent's folder (`hormodular.evolve.service` in
    `evolve/service/`): the link of the parent brings them along.
    """
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())
    mapping: dict[str, str] = config["tool"]["setuptools"]["package-dir"]
    prefix = PACKAGE + "."
    top: dict[str, Path] = {}
    for name, folder in mapping.items():
        if not name.startswith(prefix):
            continue
        parent, _, child = name.rpartition(".")
        if parent == PACKAGE:
            top[child] = ROOT / folder
        elif parent in mapping and Path(mapping[parent]) / child != Path(folder):
            raise SystemExit(f"typecheck: {name} is not in its parent package's folder")
    return top


def link_tree() -> Path:
    """(Re)build the link tree and return its package folder."""
    top = TREE / PACKAGE
    top.mkdir(parents=True, exist_ok=True)
    wanted: dict[str, Path] = {
        p.name: p
        for p in (ROOT / PACKAGE).iterdir()
        if p.suffix == ".py" or (p.is_dir() and (p / "__init__.py").exists())
    }
    wanted.update(package_dirs())
    for entry in top.iterdir():
        if (
            entry.name not in wanted
            or not entry.is_symlink()
            or entry.readlink() != wanted[entry.name]
        ):
            entry.unlink()
    for name, target in wanted.items():
        link = top / name
        if not link.is_symlink():
            link.symlink_to(target)
    return top


def rewrite(line: str, links: dict[str, str]) -> str:
    """Map a path in the link tree back to the repository's own path."""
    for link, real in links.items():
        if line.startswith(link):
            return real + line[len(link) :]
    return line


def main(argv: list[str]) -> int:
    """Run mypy on the package (through the link tree), the tests and the scripts."""
    from mypy import api

    top = link_tree()
    relative_top = os.path.relpath(top, ROOT)
    links = {
        f"{relative_top}/{entry.name}": os.path.relpath(entry.resolve(), ROOT)
        for entry in sorted(top.iterdir(), key=lambda e: -len(e.name))
    }
    os.chdir(ROOT)
    stdout, stderr, status = api.run([*argv, relative_top, *EXTRA_TARGETS])
    for line in stdout.splitlines():
        print(rewrite(line, links))
    sys.stderr.write(stderr)
    return status


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
