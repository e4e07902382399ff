"""``hormodular guide``: a robot's build guide as a web page and a PDF."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from hormodular.cad.cli import _add_hardware_options, hardware_from_args
from hormodular.progress import progress


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``guide`` command."""

    guide = subparsers.add_parser(
        "guide", help="write a robot's build guide (DIR/index.html and DIR/guide.pdf)"
    )
    guide.add_argument("robot", help="bundled robot name or robot file")
    _add_hardware_options(guide)
    guide.add_argument("--out", type=Path, required=True, help="output folder")
    plan = guide.add_mutually_exclusive_group()
    plan.add_argument(
        "--print-plan",
        type=Path,
        default=None,
        help="use this 'hormodular cad print' folder (or its print.json) instead of slicing",
    )
    plan.add_argument(
        "--no-slice",
        action="store_true",
        help="CAD estimates for the print figures even when PrusaSlicer is installed",
    )
    guide.add_argument("--catalog", type=Path, default=None, help="BOM catalog (default: bundled)")
    guide.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    guide.set_defaults(func=run_guide)


def run_guide(args: argparse.Namespace) -> int:
    """Write the guide and say where it is."""
    from hormodular.guide.errors import GuideError
    from hormodular.guide.page import plural
    from hormodular.guide.writer import write_guide

    for option, path in (("--print-plan", args.print_plan), ("--catalog", args.catalog)):
        if path is not None and not path.exists():
            raise GuideError("no such file or folder", source=str(path), field=option)
    servo, pcb = hardware_from_args(args)
    with progress(total=None, description="guide", json_lines=args.json) as bar:
        result = write_guide(
            args.robot,
            servo,
            pcb,
            args.out,
            servo_arg=str(args.servo_file) if args.servo_file else servo.name,
            print_plan=args.print_plan,
            slice_parts=not args.no_slice,
            catalog=args.catalog,
            on_step=lambda text: bar.update(stage=text),
        )
    if args.json:
        print(
            json.dumps(
                {
                    "page": str(result.page),
                    "pdf": str(result.pdf),
                    "steps": result.steps,
                    "connections": result.connections,
                    "print_figures": result.print_source,
                }
            )
        )
    else:
        print(
            f"wrote {result.page} and {result.pdf} ({result.steps} steps, "
            f"{plural(result.connections, 'connection')}; print figures: "
            f"{'PrusaSlicer' if result.print_source == 'slicer' else 'CAD estimates'})"
        )
    return 0
