"""``hormodular pcb ...``: generate, check and export the control board."""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import asdict
from pathlib import Path

from hormodular import argtypes


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``pcb`` command group."""
    parser = subparsers.add_parser("pcb", help="the SkyMegaSMD-style control board (KiCad 9)")
    commands = parser.add_subparsers(dest="pcb_command", metavar="COMMAND")

    build = commands.add_parser("build", help="ERC + DRC, then Gerbers, drill, BOM, renders...")
    build.add_argument("--out", type=Path, default=Path("build/pcb"), help="output folder")
    build.add_argument(
        "--render-size", type=argtypes.pixels, default=1200, help="render width/height, px"
    )
    build.add_argument(
        "--project", type=Path, default=None, help="KiCad project folder (default: pcb/project)"
    )
    build.add_argument("--json", action="store_true", help="print a JSON summary on stdout")
    build.set_defaults(func=_build)

    generate = commands.add_parser(
        "generate", help="regenerate the KiCad project (schematic, routed board) from pcb/data"
    )
    generate.add_argument("--project", type=Path, default=None, help="project folder")
    generate.set_defaults(func=_generate)

    bom = commands.add_parser("bom", help="the board's parts list (grouped, with MPN)")
    bom.add_argument("--json", action="store_true", help="JSON list on stdout")
    bom.set_defaults(func=_bom)

    images = commands.add_parser(
        "images", help="write the documentation pictures (KiCad renders, drawn from the Gerbers)"
    )
    images.add_argument("--out", type=Path, default=Path("docs/img"), help="image folder")
    images.add_argument("--size", type=argtypes.pixels, default=640, help="width/height, px")
    images.set_defaults(func=_images)

    def show_help(args: argparse.Namespace) -> int:
        parser.print_help(sys.stderr)
        return 2

    parser.set_defaults(func=show_help)


def _build(args: argparse.Namespace) -> int:
    from hormodular.pcb.export import export_board
    from hormodular.pcb.project import PROJECT_DIR

    project = args.project or PROJECT_DIR
    _check_project(project)
    result = export_board(args.out, project_dir=project, render_size=args.render_size)
    if args.json:
        print(
            json.dumps(
                {
                    "out": str(result.out_dir),
                    "erc": result.erc.summary(),
                    "drc": result.drc.summary(),
                    "fab": result.fab.summary(),
                    "fab_warnings": result.fab.warnings,
                    "seconds": round(result.seconds, 1),
                    "files": [str(f.path) for f in result.files],
                }
            )
        )
    else:
        print(result.erc.summary())
        print(result.drc.summary())
        print(result.fab.summary())
        for warning in result.fab.warnings:
            print(f"  warning: {warning}")
        for exported in result.files:
            print(f"{exported.path}  ({exported.description})")
    return 0


def _check_project(project: Path) -> None:
    """Refuse a ``--project`` folder that is missing or holds no board of this name."""
    from hormodular.pcb.errors import PcbError
    from hormodular.pcb.project import PROJECT_NAME

    if not Path(project).is_dir():
        raise PcbError("no such KiCad project folder", source=str(project), field="--project")
    for suffix in (".kicad_pcb", ".kicad_sch"):
        if not (Path(project) / f"{PROJECT_NAME}{suffix}").is_file():
            raise PcbError(
                f"no {PROJECT_NAME}{suffix} in this folder (write one with 'pcb generate')",
                source=str(project),
                field="--project",
            )


def _generate(args: argparse.Namespace) -> int:
    from hormodular.pcb.project import PROJECT_DIR, generate

    files = generate(args.project or PROJECT_DIR)
    for path in files.values():
        print(path)
    return 0


def _bom(args: argparse.Namespace) -> int:
    from hormodular.pcb.parts import board_bom

    lines = board_bom()
    if args.json:
        print(json.dumps([asdict(line) for line in lines]))
        return 0
    for line in lines:
        print(f"{line.quantity:3d}  {line.reference:32s} {line.value:18s} {line.mpn}")
    return 0


def _images(args: argparse.Namespace) -> int:
    from hormodular.pcb.images import write_doc_images

    for path in write_doc_images(args.out, size=args.size):
        print(f"{path}  {path.stat().st_size // 1024} KB")
    return 0
