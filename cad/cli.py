"""``hormodular cad build|servos|render|bench|print``: printable parts on the command line."""

from __future__ import annotations

import argparse
import json
import logging
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from hormodular import argtypes

if TYPE_CHECKING:
    from hormodular.cad.pcb import Pcb
    from hormodular.cad.servo import Servo

log = logging.getLogger("hormodular.cad")


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``cad`` command group."""
    parser = subparsers.add_parser("cad", help="generate printable REPY-2.1 module parts")
    commands = parser.add_subparsers(dest="cad_command", metavar="COMMAND")

    def usage(_args: argparse.Namespace) -> int:
        parser.print_help(sys.stderr)
        return 2

    parser.set_defaults(func=usage)

    build = commands.add_parser("build", help="write STLs, collision meshes and parts.json")
    _add_hardware_options(build)
    build.add_argument("--out", type=Path, required=True, help="output folder")
    build.add_argument("--json", action="store_true", help="print parts.json on stdout")
    build.set_defaults(func=run_build)

    servos = commands.add_parser("servos", help="list built-in servos, horns and boards")
    servos.add_argument("--json", action="store_true", help="JSON on stdout")
    servos.set_defaults(func=run_servos)

    render = commands.add_parser("render", help="PNG pictures of every part and the module")
    _add_hardware_options(render)
    render.add_argument("--out", type=Path, required=True, help="output folder")
    render.add_argument("--prefix", default="cad-", help="file name prefix (default cad-)")
    render.add_argument("--size", type=argtypes.pixels, default=360, help="image size in pixels")
    render.add_argument("--json", action="store_true", help="list the files as JSON")
    render.set_defaults(func=run_render)

    bench = commands.add_parser("bench", help="time building both halves of one module")
    _add_hardware_options(bench)
    bench.add_argument(
        "--repeats",
        type=argtypes.integer(minimum=1, maximum=1000),
        default=3,
        help="timed builds (best is reported)",
    )
    bench.add_argument("--json", action="store_true", help="JSON on stdout")
    bench.set_defaults(func=run_bench)

    plan = commands.add_parser(
        "print", help="lay a robot's parts on build plates and slice them with PrusaSlicer"
    )
    plan.add_argument("robot", help="bundled robot name or robot file")
    _add_hardware_options(plan)
    plan.add_argument(
        "--profile", type=Path, default=None, help="PrusaSlicer .ini profile (default: bundled)"
    )
    plan.add_argument("--out", type=Path, required=True, help="output folder")
    plan.add_argument("--json", action="store_true", help="print print.json on stdout")
    plan.set_defaults(func=run_print)


def _add_hardware_options(parser: argparse.ArgumentParser) -> None:
    """``--servo NAME | --servo-file FILE`` and ``--pcb NAME | --pcb-file FILE``."""
    servo = parser.add_mutually_exclusive_group()
    servo.add_argument("--servo", default=None, help="built-in servo (default futaba3003s)")
    servo.add_argument("--servo-file", type=Path, default=None, help="servo YAML/TOML file")
    pcb = parser.add_mutually_exclusive_group()
    pcb.add_argument("--pcb", default=None, help="built-in board (default: the servo's board)")
    pcb.add_argument("--pcb-file", type=Path, default=None, help="board YAML/TOML file")


def hardware_from_args(args: argparse.Namespace) -> tuple[Servo, Pcb]:
    """The ``(Servo, Pcb)`` the options name (raises the spec errors on bad input)."""
    from hormodular.cad.pcb import load_pcb
    from hormodular.cad.servo import load_servo

    servo = load_servo(args.servo_file if args.servo_file else (args.servo or "futaba3003s"))
    pcb = load_pcb(args.pcb_file if args.pcb_file else (args.pcb or servo.default_pcb))
    return servo, pcb


def run_build(args: argparse.Namespace) -> int:
    """Build, check and write one module's parts."""
    from hormodular.cad.export import build_parts

    servo, pcb = hardware_from_args(args)
    document = build_parts(servo, pcb, args.out)
    if args.json:
        print(json.dumps(document))
    else:
        for part in document["parts"]:
            print(
                f"{args.out / part['file']}: {part['volume_mm3'] / 1000:.1f} cm³, "
                f"{part['mass_g']:.1f} g, {part['triangles']} triangles, "
                f"min wall {part['min_wall_mm']:.2f} mm"
            )
        module = document["module"]
        print(
            f"module {module['cross_section_mm']:.1f} × {module['cross_section_mm']:.1f} × "
            f"{module['length_mm']:.2f} mm, hinge {module['axis_to_end_mm']:.2f} mm from each "
            f"end, side connectors at ±{module['side_connector_offset_mm']:.2f} mm"
        )
    return 0


def run_servos(args: argparse.Namespace) -> int:
    """List built-in servos (with horns) and boards."""
    from hormodular.cad.pcb import builtin_pcbs, load_pcb
    from hormodular.cad.servo import builtin_servos, load_servo

    servos = [load_servo(name) for name in builtin_servos()]
    boards = [load_pcb(name) for name in builtin_pcbs()]
    if args.json:
        print(
            json.dumps(
                {
                    "servos": [
                        {
                            "name": s.name,
                            "description": s.description,
                            "horns": s.horn_names,
                            "body_mm": [s.body_width_mm, s.body_length_mm, s.body_height_mm],
                            "mass_g": s.mass_g,
                            "stall_torque_nm": s.stall_torque_nm,
                            "no_load_speed_rad_s": s.no_load_speed_rad_s,
                            "default_pcb": s.default_pcb,
                        }
                        for s in servos
                    ],
                    "pcbs": [
                        {"name": b.name, "side_mm": b.side_mm, "holes": len(b.holes)}
                        for b in boards
                    ],
                }
            )
        )
        return 0
    for s in servos:
        print(
            f"{s.name:15} {s.body_width_mm:g}×{s.body_length_mm:g}×{s.body_height_mm:g} mm "
            f"{s.mass_g:g} g  board {s.default_pcb}  horns: {', '.join(s.horn_names)}"
        )
    for b in boards:
        print(f"{b.name:15} board {b.side_mm:g}×{b.side_mm:g} mm, {len(b.holes)} holes")
    return 0


def run_render(args: argparse.Namespace) -> int:
    """Write PNG pictures of the parts, the assembled module and the dimension figure."""
    from hormodular.cad.module import REPYModule
    from hormodular.cad.pictures import render_module

    servo, pcb = hardware_from_args(args)
    files = render_module(REPYModule(servo, pcb), args.out, prefix=args.prefix, size_px=args.size)
    if args.json:
        print(json.dumps({"files": [str(f) for f in files]}))
    else:
        for file in files:
            print(file)
    return 0


def run_bench(args: argparse.Namespace) -> int:
    """Time building both halves (lower + default upper, as meshes) of a fresh module."""
    from hormodular.bench.cad import bench_build

    servo, pcb = hardware_from_args(args)
    result = bench_build(servo, pcb, repeats=args.repeats)
    if args.json:
        print(json.dumps(result))
    else:
        print(
            f"{result['servo']}: both halves in {result['build_s']:.3f} s "
            f"(best of {result['repeats']})"
        )
    return 0


def run_print(args: argparse.Namespace) -> int:
    """Write a robot's print plan: plates as 3MF, their G-code and pictures, print.json."""
    from hormodular.cad.printplan import print_plan
    from hormodular.progress import progress

    servo, pcb = hardware_from_args(args)
    with progress(total=None, description="cad print") as bar:
        document = print_plan(
            args.robot,
            servo,
            pcb,
            args.out,
            profile_path=args.profile,
            on_step=lambda record: bar.update(**record),
        )
    if args.json:
        print(json.dumps(document))
        return 0
    for plate in document["plates"]:
        print(
            f"{args.out / plate['gcode']}: {len(plate['parts'])} parts, "
            f"{plate['filament_g']:.1f} g, {plate['filament_m']:.2f} m, "
            f"{_hours(plate['print_time_s'])}{', supports' if plate['supports'] else ''}"
        )
    for part in document["parts"]:
        note = f" (supports: {part['supports']['reason']})" if part["supports"] else ""
        print(
            f"{part['name']} x {part['count']}: {part['filament_g']:.1f} g, "
            f"{_hours(part['print_time_s'])} each (CAD estimate {part['cad_mass_g']:.1f} g){note}"
        )
    total = document["total"]
    print(
        f"{document['robot']} with {document['servo']}: {total['plates']} "
        f"plate{'s' if total['plates'] != 1 else ''}, "
        f"{total['filament_g']:.1f} g, {total['filament_m']:.1f} m, "
        f"{_hours(total['print_time_s'])} ({document['slicer']['name']} "
        f"{document['slicer']['version']})"
    )
    return 0


def _hours(seconds: float) -> str:
    minutes = round(seconds / 60)
    return f"{minutes // 60} h {minutes % 60:02d} min"
