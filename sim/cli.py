"""Command line: ``hormodular urdf|mjcf build`` and ``hormodular sim run|render|bench``."""

from __future__ import annotations

import argparse
import json
import logging
import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

from hormodular import argtypes
from hormodular.sim.episode import ENGINES as ENGINE_NAMES

if TYPE_CHECKING:
    from hormodular.cad import Servo
    from hormodular.controller.role_table import GaitTables
    from hormodular.robots import Robot
    from hormodular.sim.settings import SimSettings

log = logging.getLogger("hormodular.sim")


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``urdf``, ``mjcf`` and ``sim`` command groups."""
    urdf = subparsers.add_parser("urdf", help="simulation models (URDF) from the CAD modules")
    urdf_sub = urdf.add_subparsers(dest="urdf_command", metavar="COMMAND", required=True)
    build = urdf_sub.add_parser("build", help="write ROBOT.urdf and its meshes into --out")
    build.add_argument("robot", help="bundled robot name or robot file")
    _add_servo_options(build)
    build.add_argument("--out", type=Path, required=True, help="output folder")
    build.add_argument("--no-check", action="store_true", help="skip the validity checks")
    build.add_argument("--json", action="store_true", help="print a JSON summary on stdout")
    build.set_defaults(func=_urdf_build)

    mjcf = subparsers.add_parser("mjcf", help="MuJoCo models (MJCF) from the CAD modules")
    mjcf_sub = mjcf.add_subparsers(dest="mjcf_command", metavar="COMMAND", required=True)
    mjcf_build = mjcf_sub.add_parser("build", help="write ROBOT.xml and its meshes into --out")
    mjcf_build.add_argument("robot", help="bundled robot name or robot file")
    _add_servo_options(mjcf_build)
    mjcf_build.add_argument("--out", type=Path, required=True, help="output folder")
    mjcf_build.add_argument("--json", action="store_true", help="print a JSON summary on stdout")
    mjcf_build.set_defaults(func=_mjcf_build)

    sim = subparsers.add_parser("sim", help="simulate gaits and the hormone controller")
    sim_sub = sim.add_subparsers(dest="sim_command", metavar="COMMAND", required=True)
    run = sim_sub.add_parser("run", help="simulate one episode and report distance and speed")
    _add_episode_options(run)
    run.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    run.add_argument("--trajectory", type=Path, help="write the trajectory (t,x,y,z) as CSV")
    run.add_argument(
        "--record",
        type=Path,
        help="write base pose and joint angles per frame (JSON, for sim view)",
    )
    run.add_argument("--record-fps", type=float, default=25.0, help="recording rate (25)")
    run.set_defaults(func=_sim_run)

    render = sim_sub.add_parser("render", help="headless GIF/PNG of a gait")
    _add_episode_options(render, default_time=8.0)
    render.add_argument("--out", type=Path, required=True, help=".gif or .png (filmstrip)")
    render.add_argument("--plot", type=Path, help="also draw the trajectory into this PNG")
    render.add_argument(
        "--fps",
        type=argtypes.number(positive=True, maximum=100),
        default=6.0,
        help="GIF frames per second",
    )
    render.add_argument("--width", type=argtypes.pixels, default=320, help="px (320)")
    render.add_argument("--height", type=argtypes.pixels, default=240, help="px (240)")
    from hormodular.controller.cli import add_protocol_options

    add_protocol_options(render)
    render.set_defaults(func=_sim_render)

    bench = sim_sub.add_parser("bench", help="wall time and real-time factor of an episode")
    bench.add_argument("robot", help="bundled robot name or robot file")
    bench.add_argument("--engine", choices=ENGINE_NAMES, default="bullet")
    bench.add_argument(
        "--time", type=argtypes.sim_seconds, default=30.0, help="simulated seconds (30)"
    )
    bench.add_argument("--no-fidelity", action="store_true", help="skip the fidelity check")
    _add_servo_options(bench)
    bench.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    bench.set_defaults(func=_sim_bench)

    from hormodular.sim.reconfigure_cli import register_beyond
    from hormodular.sim.robustness_cli import register_robustness
    from hormodular.sim.viewer_cli import register_view

    register_beyond(sim_sub)
    register_view(sim_sub, _add_episode_options)
    register_robustness(sim_sub, _add_episode_options)


def _add_servo_options(parser: argparse.ArgumentParser) -> None:
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--servo", default="futaba3003s", help="built-in servo (futaba3003s)")
    group.add_argument("--servo-file", type=Path, help="servo description file")
    board = parser.add_mutually_exclusive_group()
    board.add_argument("--pcb", help="built-in board (default: the servo's default_pcb)")
    board.add_argument("--pcb-file", type=Path, help="board description file")


def _add_episode_options(parser: argparse.ArgumentParser, *, default_time: float = 30.0) -> None:
    parser.add_argument("robot", help="bundled robot name or robot file")
    gait = parser.add_mutually_exclusive_group()
    gait.add_argument("--gait", type=Path, help="gait table file (ID A O PHI)")
    gait.add_argument(
        "--wave", metavar="A,O,DPHI", help="travelling wave: module i gets phase i*DPHI"
    )
    freq = parser.add_mutually_exclusive_group()
    freq.add_argument("--frequency", type=float, help="oscillation frequency in Hz (default 1)")
    freq.add_argument("--frequency-table", type=Path, help="configuration ID -> Hz table")
    parser.add_argument(
        "--controller",
        choices=("open-loop", "hormone"),
        default="open-loop",
        help="open-loop oscillators (default) or the hormone controller",
    )
    parser.add_argument(
        "--time", type=argtypes.sim_seconds, default=default_time, help="simulated seconds"
    )
    parser.add_argument(
        "--seed", type=argtypes.seed, default=None, help="jitter the drop pose with this seed"
    )
    parser.add_argument("--engine", choices=ENGINE_NAMES, default="bullet")
    parser.add_argument(
        "--friction",
        type=argtypes.number(minimum=0),
        default=None,
        help="ground friction coefficient",
    )
    _add_servo_options(parser)


# ------------------------------------------------------------------ helpers
def _servo(args: argparse.Namespace) -> Servo:
    """The servo of the options, its ``default_pcb`` set to ``--pcb``/``--pcb-file`` if given.

    The board travels with the servo, so every module geometry (URDF, simulation,
    episode workers) is built around it.
    """
    import dataclasses

    from hormodular.cad import load_pcb, load_servo

    servo = load_servo(args.servo_file if args.servo_file else args.servo)
    board = args.pcb_file.resolve() if args.pcb_file else args.pcb
    if board is None:
        return servo
    load_pcb(board)  # a bad board is named now, not inside a worker
    return dataclasses.replace(servo, default_pcb=str(board))


def _episode_inputs(
    args: argparse.Namespace,
) -> tuple[Robot, GaitTables, float, SimSettings, Servo, tuple[float, float, float] | None]:
    """(robot, gait table, frequency Hz, settings, servo, wave) from the episode options.

    ``wave`` is ``(A, O, Δφ)`` when ``--wave`` was given: open loop it drives module
    ``i`` with phase ``i·Δφ``; the hormone controller gets it as a table by final ID.
    """
    from hormodular.controller import discover, load_frequency_table, load_gait_table
    from hormodular.robots import load_robot
    from hormodular.sim.errors import SimError
    from hormodular.sim.gaits import default_gait, parse_wave, wave_gait
    from hormodular.sim.settings import SimSettings

    robot = load_robot(args.robot)
    default_name, default_table, default_frequency = default_gait(robot)
    wave = parse_wave(args.wave) if args.wave else None
    if wave:
        gait_table = wave_gait(robot, *wave)
    elif args.gait:
        gait_table = load_gait_table(args.gait)
    else:
        log.info("using the default gait %s", default_name)
        gait_table = default_table
    if args.frequency_table:
        table = load_frequency_table(args.frequency_table)
        configuration = discover(robot, protocol="thesis").configuration_id  # the table's key
        entries = table.entries
        if configuration in entries:
            frequency = float(entries[configuration])
        elif len(entries) == 1:
            frequency = float(next(iter(entries.values())))
        else:
            raise SimError(
                f"no frequency for configuration {configuration}",
                source=str(args.frequency_table),
                field=str(configuration),
            )
    elif args.frequency is not None:
        frequency = float(args.frequency)
    else:
        frequency = default_frequency if not (args.gait or args.wave) else 1.0
    if not (0 < frequency <= 10 and math.isfinite(frequency)):
        raise SimError(f"frequency must be in (0, 10] Hz, got {frequency}", field="--frequency")
    changes = {"seed": args.seed}
    if args.friction is not None:
        changes["friction"] = args.friction
    settings = SimSettings(**changes).validated()
    return robot, gait_table, frequency, settings, _servo(args), wave


# ----------------------------------------------------------------- commands
def _urdf_build(args: argparse.Namespace) -> int:
    from hormodular.robots import load_robot
    from hormodular.sim.errors import SimError
    from hormodular.sim.urdf import build_urdf
    from hormodular.sim.validate import urdf_problems

    robot = load_robot(args.robot)
    path = build_urdf(robot, _servo(args), args.out)
    problems = [] if args.no_check else urdf_problems(path)
    if problems:
        raise SimError("; ".join(problems), source=str(path))
    if args.json:
        print(json.dumps({"robot": robot.name, "urdf": str(path), "checked": not args.no_check}))
    else:
        print(f"wrote {path}" + ("" if args.no_check else " (valid)"))
    return 0


def _mjcf_build(args: argparse.Namespace) -> int:
    from hormodular.robots import load_robot
    from hormodular.sim.errors import SimError
    from hormodular.sim.mjcf import build_mjcf
    from hormodular.sim.mujoco_engine import import_mujoco

    robot = load_robot(args.robot)
    path = build_mjcf(robot, _servo(args), args.out)
    try:  # MuJoCo's own compiler reads the file back
        import_mujoco().MjModel.from_xml_path(str(path))
    except ValueError as error:
        raise SimError(f"MuJoCo rejects the model: {error}", source=str(path)) from None
    if args.json:
        print(json.dumps({"robot": robot.name, "mjcf": str(path), "checked": True}))
    else:
        print(f"wrote {path} (MuJoCo compiles it)")
    return 0


def run_episode(args: argparse.Namespace, *, record_fps: float | None = None):
    """``(robot, servo, episode)`` of the episode options (``sim run``, ``sim view``)."""
    from hormodular.sim.episode import evaluate_gait, evaluate_oscillators
    from hormodular.sim.gaits import wave_oscillators

    robot, gait_table, frequency, settings, servo, wave = _episode_inputs(args)
    if wave and args.controller == "open-loop":
        episode = evaluate_oscillators(
            robot,
            wave_oscillators(robot, *wave, frequency),
            time_s=args.time,
            engine=args.engine,
            servo=servo,
            settings=settings,
            record_fps=record_fps,
        )
    else:
        episode = evaluate_gait(
            robot,
            gait_table,
            frequency,
            time_s=args.time,
            engine=args.engine,
            servo=servo,
            controller=args.controller,
            settings=settings,
            record_fps=record_fps,
        )
    return robot, servo, episode


def _sim_run(args: argparse.Namespace) -> int:
    from hormodular.fileio import write_text_atomic
    from hormodular.sim.recording import write_recording

    robot, _, episode = run_episode(args, record_fps=args.record_fps if args.record else None)
    if args.record:
        write_recording(args.record, episode.recording)
    if args.trajectory:
        lines = ["t_s,x_m,y_m,z_m"] + [
            ",".join(f"{v:.6f}" for v in row) for row in episode.trajectory.tolist()
        ]
        write_text_atomic(args.trajectory, "\n".join(lines) + "\n")
    result = {
        "robot": robot.name,
        "engine": args.engine,
        "distance_m": episode.distance_m,
        "speed_cm_s": episode.speed_cm_s,
        "sim_time_s": episode.sim_time_s,
        "wall_s": episode.wall_s,
        "real_time_factor": episode.real_time_factor,
        "ids": None if episode.ids is None else {str(k): v for k, v in episode.ids.items()},
    }
    if episode.failed:
        log.warning("the physics failed during this episode")
    if args.json:
        print(json.dumps(_json_safe(result)))
    else:
        print(
            f"{robot.name} ({args.engine}, {args.controller}): {episode.distance_m:.3f} m in "
            f"{episode.sim_time_s:.1f} s = {episode.speed_cm_s:.2f} cm/s; wall "
            f"{episode.wall_s:.2f} s ({episode.real_time_factor:.0f}x real time)"
            + ("  PHYSICS FAILED" if episode.failed else "")
        )
        if episode.ids is not None:
            print("final IDs: " + ", ".join(f"{k}:{v}" for k, v in sorted(episode.ids.items())))
    return 1 if episode.failed else 0


def _sim_render(args: argparse.Namespace) -> int:
    from hormodular.controller.cli import check_role_tables
    from hormodular.controller.role_table import load_role_tables
    from hormodular.sim.errors import SimError
    from hormodular.sim.gaits import wave_oscillators
    from hormodular.sim.reconfigure_cli import hormone_protocol
    from hormodular.sim.render import plot_trajectory, render_episode

    if args.controller != "hormone" and (args.protocol == "general" or args.role_table):
        raise SimError(
            "--protocol general and --role-table need --controller hormone", field="--protocol"
        )
    protocol = hormone_protocol(args)
    robot, table, frequency, settings, servo, wave = _episode_inputs(args)
    gait_table: GaitTables | None = table
    role_tables = load_role_tables(args.role_table)
    check_role_tables(robot, role_tables, args.role_table)
    if args.controller == "hormone" and protocol == "general" and not (args.gait or args.wave):
        gait_table = None  # the role tables only, as sim run
    episode = render_episode(
        robot,
        gait_table,
        frequency,
        args.out,
        time_s=args.time,
        engine=args.engine,
        servo=servo,
        controller=args.controller,
        settings=settings,
        fps=args.fps,
        size=(args.width, args.height),
        oscillators=wave_oscillators(robot, *wave, frequency) if wave else None,
        protocol=protocol,
        role_tables=role_tables,
    )
    print(f"wrote {args.out} ({episode.distance_m:.3f} m in {episode.sim_time_s:.1f} s)")
    if args.plot:
        plot_trajectory(episode.trajectory, args.plot, title=f"{robot.name} ({args.engine})")
        print(f"wrote {args.plot}")
    return 0


def _sim_bench(args: argparse.Namespace) -> int:
    from hormodular.progress import heartbeat
    from hormodular.robots import load_robot
    from hormodular.sim.benchmark import bench_engine, bench_planar

    robot = load_robot(args.robot)
    servo = _servo(args)
    with heartbeat("sim bench"):
        if args.engine == "planar":
            result = bench_planar(robot, time_s=args.time, servo=servo)
        else:
            result = bench_engine(
                robot,
                engine=args.engine,
                time_s=args.time,
                servo=servo,
                fidelity=not args.no_fidelity,
            )
    if args.json:
        print(json.dumps(_json_safe(result)))
    else:
        print(bench_text(result))
    return 0


def bench_text(result: dict[str, Any]) -> str:
    """The benchmark result as text: ``key: value`` lines, then one table per group.

    Scalars come first; mappings of numbers (one per timed episode) share one table, a row
    each; a mapping of such mappings or a list of them becomes a table of its own.
    """
    scalars = [(k, v) for k, v in result.items() if not isinstance(v, dict | list)]
    width = max((len(k) for k, _ in scalars), default=0)
    lines = [f"{k + ':':<{width + 1}} {_cell(v)}" for k, v in scalars]
    flat = {k: v for k, v in result.items() if isinstance(v, dict) and not _nested(v)}
    if flat:
        lines += ["", *_table("episode", flat)]
    for key, value in result.items():
        if isinstance(value, dict) and _nested(value):
            lines += ["", f"{key}:", *_table("", value)]
        elif isinstance(value, list) and all(isinstance(row, dict) for row in value):
            lines += ["", f"{key}:", *_table("", {str(i + 1): row for i, row in enumerate(value)})]
    return "\n".join(lines)


def _nested(mapping: dict) -> bool:
    return any(isinstance(v, dict) for v in mapping.values())


def _table(title: str, rows: dict[str, dict]) -> list[str]:
    """Rows named by key, one column per field any row has ("-" where a row lacks it)."""
    columns = list(dict.fromkeys(c for row in rows.values() for c in row))
    cells = [[title, *columns]] + [
        [name, *(_cell(row.get(c, "-")) for c in columns)] for name, row in rows.items()
    ]
    widths = [max(len(line[i]) for line in cells) for i in range(len(cells[0]))]
    return [
        "  ".join(
            cell.ljust(w) if i == 0 or not _numeric(cell) else cell.rjust(w)
            for i, (cell, w) in enumerate(zip(line, widths, strict=True))
        ).rstrip()
        for line in cells
    ]


def _cell(value: object) -> str:
    if isinstance(value, float):
        if not math.isfinite(value):
            return "-"
        return f"{value:.1f}" if abs(value) >= 100 else f"{value:.4g}"
    return "-" if value is None else str(value)


def _numeric(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return text == "-"
    return True


def _json_safe(value: object) -> object:
    """NaN/inf are not JSON: they become null."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_json_safe(v) for v in value]
    return value
