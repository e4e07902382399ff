"""The ``hormodular build`` command."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import TypedDict

from hormodular.build import Artifact, available_stages, run_stage
from hormodular.errors import HormodularError


class _ArtifactRow(TypedDict):
    path: str
    description: str


class _StageRow(TypedDict):
    """One stage of the ``--json`` summary."""

    stage: str
    seconds: float
    artifacts: list[_ArtifactRow]


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``build`` to the command line."""
    parser = subparsers.add_parser("build", help="regenerate every artifact from source")
    parser.add_argument("--out", type=Path, default=Path("build"), help="output folder")
    parser.add_argument(
        "--only", action="append", default=None, metavar="STAGE", help="run only these stages"
    )
    parser.add_argument("--json", action="store_true", help="print a JSON summary on stdout")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run every build stage (or those given with ``--only``) and print a summary."""
    stages = available_stages()
    if args.only:
        unknown = sorted(set(args.only) - set(stages))
        if unknown:
            raise HormodularError(
                f"unknown stage(s) {', '.join(unknown)}; known: {', '.join(stages)}",
                field="--only",
            )
        stages = [s for s in stages if s in args.only]
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    summary: list[_StageRow] = []
    for stage in stages:
        start = time.perf_counter()
        artifacts: list[Artifact] = run_stage(stage, out, json_lines=False)
        seconds = time.perf_counter() - start
        summary.append(
            {
                "stage": stage,
                "seconds": round(seconds, 2),
                "artifacts": [
                    {"path": str(a.path), "description": a.description} for a in artifacts
                ],
            }
        )
        print(f"built {stage}: {len(artifacts)} artifact(s) in {seconds:.1f} s", file=sys.stderr)
    if args.json:
        print(json.dumps({"out": str(out), "stages": summary}))
    else:
        _print_table(summary)
    return 0


def _print_table(summary: list[_StageRow]) -> None:
    from rich.console import Console
    from rich.table import Table

    table = Table(title="hormodular build")
    table.add_column("stage")
    table.add_column("artifact")
    table.add_column("what")
    for entry in summary:
        for artifact in entry["artifacts"]:
            table.add_row(str(entry["stage"]), artifact["path"], artifact["description"])
    Console(file=sys.stdout, width=160).print(table)
