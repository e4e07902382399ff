"""Run ``kicad-cli`` in a clean, temporary home and read its ERC/DRC reports."""

from __future__ import annotations

import json
import logging
import os
import shutil
import subprocess
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hormodular.pcb.errors import PcbError

log = logging.getLogger("hormodular.pcb")

#: Seconds one kicad-cli call may take before it is considered hung.
KICAD_TIMEOUT_S = 300


def kicad_cli() -> str:
    """Path of ``kicad-cli`` (``KICAD_CLI`` overrides the one on ``PATH``).

    Raises:
        PcbError: kicad-cli is not installed.
    """
    found = os.environ.get("KICAD_CLI") or shutil.which("kicad-cli")
    if not found:
        raise PcbError("kicad-cli not found; install KiCad 9 (scripts/install-system-deps.sh)")
    return found


def run_kicad(args: Sequence[str], *, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    """Run ``kicad-cli ARGS`` with ``HOME`` (and KiCad's config) in a temporary folder.

    A fresh home keeps the user's KiCad settings and library tables out of the result; the
    project's own ``sym-lib-table``/``fp-lib-table`` name every library it needs.
    """
    with tempfile.TemporaryDirectory(prefix="hormodular-kicad-home-") as home:
        env = dict(os.environ)
        env.update(
            {
                "HOME": home,
                "XDG_CONFIG_HOME": str(Path(home) / ".config"),
                "XDG_CACHE_HOME": str(Path(home) / ".cache"),
                "XDG_DATA_HOME": str(Path(home) / ".local" / "share"),
            }
        )
        env.pop("KICAD_CONFIG_HOME", None)
        command = [kicad_cli(), *args]
        log.info("running %s", " ".join(command))
        try:
            return subprocess.run(
                command,
                cwd=cwd,
                env=env,
                capture_output=True,
                text=True,
                timeout=KICAD_TIMEOUT_S,
                check=False,
            )
        except subprocess.TimeoutExpired as error:
            raise PcbError(f"kicad-cli timed out after {KICAD_TIMEOUT_S} s: {args[:3]}") from error


@dataclass(frozen=True)
class Violation:
    """One ERC/DRC finding."""

    type: str
    severity: str
    description: str
    items: tuple[str, ...]

    def __str__(self) -> str:
        where = "; ".join(self.items)
        return f"[{self.severity}] {self.type}: {self.description}" + (
            f" ({where})" if where else ""
        )


@dataclass(frozen=True)
class CheckReport:
    """What ERC or DRC found; ``clean`` when nothing (and nothing unconnected)."""

    kind: str  # "erc" or "drc"
    violations: tuple[Violation, ...]
    unconnected: tuple[Violation, ...]
    parity: tuple[Violation, ...]
    report_path: Path

    @property
    def clean(self) -> bool:
        """True when the check found no violation of any kind."""
        return not (self.violations or self.unconnected or self.parity)

    def summary(self) -> str:
        """One line with the counts."""
        return (
            f"{self.kind.upper()}: {len(self.violations)} violation(s), "
            f"{len(self.unconnected)} unconnected, {len(self.parity)} parity issue(s)"
        )


def _violations(entries: list[dict[str, Any]]) -> tuple[Violation, ...]:
    return tuple(
        Violation(
            type=str(v.get("type", "")),
            severity=str(v.get("severity", "")),
            description=str(v.get("description", "")),
            items=tuple(str(i.get("description", "")) for i in v.get("items", [])),
        )
        for v in entries
    )


def read_report(kind: str, path: Path) -> CheckReport:
    """Parse a kicad-cli ``--format json`` ERC or DRC report."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as error:
        raise PcbError(f"cannot read {kind.upper()} report: {error}", source=str(path)) from error
    if kind == "erc":
        violations = [v for sheet in data.get("sheets", []) for v in sheet.get("violations", [])]
        return CheckReport("erc", _violations(violations), (), (), path)
    return CheckReport(
        "drc",
        _violations(data.get("violations", [])),
        _violations(data.get("unconnected_items", [])),
        _violations(data.get("schematic_parity", [])),
        path,
    )


def run_erc(schematic: Path, report: Path) -> CheckReport:
    """ERC of ``schematic`` (every severity) into the JSON file ``report``."""
    result = run_kicad(
        ["sch", "erc", "--format", "json", "--severity-all", "-o", str(report), str(schematic)]
    )
    if not report.is_file():
        raise PcbError(f"ERC did not run: {result.stderr.strip() or result.stdout.strip()}")
    return read_report("erc", report)


def run_drc(board: Path, report: Path, *, schematic_parity: bool = True) -> CheckReport:
    """DRC of ``board`` (every severity, optionally schematic parity) into ``report``."""
    args = ["pcb", "drc", "--format", "json", "--severity-all", "-o", str(report)]
    if schematic_parity:
        args.append("--schematic-parity")
    result = run_kicad([*args, str(board)])
    if not report.is_file():
        raise PcbError(f"DRC did not run: {result.stderr.strip() or result.stdout.strip()}")
    return read_report("drc", report)
