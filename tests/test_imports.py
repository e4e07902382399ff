"""A module's dependencies on other packages can be read from its top.

Every import of another hormodular package (or of the core ``hormodular`` modules)
sits at module level, so import-linter and a reader see the whole graph; the only
exception is :data:`LAZY`, each with its reason. Optional third-party extras
(matplotlib, pyserial...) may still be imported where they are used.
"""

from __future__ import annotations

import ast
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: (file, imported module) -> why the import stays inside its function.
LAZY = {
    ("evolve/executor.py", "hormodular.sim"): "a worker pre-imports the simulator at start-up",
    # From main's merge at 07:50, still to move out of the core package robots:
    ("robots/cli.py", "hormodular.cad"): "robots --check's joint ranges need the [sim] extra",
    ("robots/cli.py", "hormodular.sim.joint_ranges"): "the same check",
}


def _packages() -> dict[str, str]:
    """Folder -> top-level package name (a subpackage belongs to its package)."""
    mapping = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    return {
        folder: package
        for package, folder in mapping["package-dir"].items()
        if package.count(".") <= 1
    }


def _owner(module: str, packages: set[str]) -> str | None:
    parts = module.split(".")
    for n in range(len(parts), 0, -1):
        if ".".join(parts[:n]) in packages:
            return ".".join(parts[:n])
    return None


def in_function_imports() -> list[tuple[str, int, str]]:
    """(file, line, module) of every cross-package hormodular import inside a function."""
    folders = _packages()
    packages = set(folders.values())
    found = []
    for folder, package in folders.items():
        for path in sorted((ROOT / folder).rglob("*.py")):
            tree = ast.parse(path.read_text(encoding="utf-8"))
            for function in ast.walk(tree):
                if not isinstance(function, ast.FunctionDef | ast.AsyncFunctionDef):
                    continue
                for node in ast.walk(function):
                    if isinstance(node, ast.Import):
                        names = [alias.name for alias in node.names]
                    elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                        names = [node.module]
                    else:
                        continue
                    for name in names:
                        owner = _owner(name, packages)
                        if owner is not None and owner != package:
                            relative = str(path.relative_to(ROOT))
                            found.append((relative, node.lineno, name))
    return sorted(set(found))


def test_cross_package_imports_sit_at_module_top() -> None:
    stray = [f"{f}:{line} {m}" for f, line, m in in_function_imports() if (f, m) not in LAZY]
    assert stray == [], "move these imports to the module's top (or document them in LAZY)"
