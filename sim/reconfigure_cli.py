"""Command line: ``hormodular sim reconfigure`` and the hormone options of ``sim run``.

``register_beyond(sim_subparsers)`` adds ``sim reconfigure SCENARIO`` and gives the
existing ``sim run`` the options ``--protocol general|thesis`` (default general),
``--role-table PATH`` and ``--imu-noise DEG``. Every ``--controller hormone`` run goes to
:func:`sim_run_hormone`; open-loop runs go to ``sim run``'s own handler unchanged.
Calling it twice is harmless.
"""

from __future__ import annotations

import argparse
import functools
import json
import logging
import math
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from hormodular import argtypes
from hormodular.controller.cli import add_protocol_options, check_role_tables

if TYPE_CHECKING:
    from hormodular.controller import ProtocolName

log = logging.getLogger("hormodular.sim")


def register_beyond(sim_subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``sim reconfigure`` and the ``--protocol``/``--imu-noise`` options of ``sim run``."""
    choices = sim_subparsers.choices
    if "reconfigure" in choices:
        return
    parser = sim_subparsers.add_parser(
        "reconfigure",
        help="live reconfiguration: modules join and leave a walking robot",
        description="Run a reconfiguration scenario (bundled name or YAML file) in PyBullet "
        "and report each event's detection latency and the speed before and after.",
    )
    parser.add_argument(
        "scenario", nargs="?", help="bundled scenario name or scenario file (.yaml)"
    )
    parser.add_argument(
        "--list", action="store_true", help="list the bundled scenarios (with --json: as JSON)"
    )
    parser.add_argument(
        "--protocol",
        choices=("general", "thesis"),
        default=None,
        help="hormone protocol (default: the scenario's, usually general)",
    )
    _add_imu_option(parser)
    parser.add_argument("--seed", type=argtypes.seed, default=0, help="IMU noise seed (0)")
    parser.add_argument("--time", type=argtypes.sim_seconds, default=None, help="simulated seconds")
    parser.add_argument("--plot", type=Path, help="draw distance, phases and events into a PNG")
    parser.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    parser.set_defaults(func=reconfigure_command)
    run = choices.get("run")
    if run is not None:
        add_hormone_options(run)
        original = run.get_default("func")
        run.set_defaults(func=functools.partial(_run_dispatch, original))


def add_hormone_options(parser: argparse.ArgumentParser) -> None:
    """``--protocol``, ``--role-table`` and ``--imu-noise`` for a ``sim run``-like parser."""
    add_protocol_options(parser)
    _add_imu_option(parser)


def _add_imu_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--imu-noise",
        type=argtypes.number(minimum=0),
        default=None,
        metavar="DEG",
        help="read module orientations from the simulated IMU with this noise (degrees); "
        "default: from the robot file",
    )


def hormone_protocol(args: argparse.Namespace) -> ProtocolName:
    """The protocol of a ``--controller hormone`` run: ``--protocol``, else general.

    Raises:
        SimError: ``--role-table`` with ``--protocol thesis``.
    """
    from hormodular.controller import DEFAULT_PROTOCOL
    from hormodular.sim.errors import SimError

    protocol = args.protocol or DEFAULT_PROTOCOL
    if args.role_table and protocol != "general":
        raise SimError(
            "role tables are the general protocol's; drop --protocol thesis, or give a table "
            "keyed by module ID with --gait",
            field="--role-table",
        )
    return protocol


def _run_dispatch(original: Callable[[argparse.Namespace], int], args: argparse.Namespace) -> int:
    """``--controller hormone`` goes to :func:`sim_run_hormone`; open loop to ``sim run``'s."""
    if args.controller == "hormone":
        return sim_run_hormone(args)
    if args.protocol == "general" or args.imu_noise is not None or args.role_table:
        from hormodular.sim.errors import SimError

        raise SimError(
            "--protocol general, --role-table and --imu-noise need --controller hormone",
            field="--protocol",
        )
    return original(args)


def sim_run_hormone(args: argparse.Namespace) -> int:
    """``sim run ROBOT --controller hormone [--protocol P] [--role-table F] [--imu-noise D]``.

    General protocol (default): the bundled role tables, the ``--role-table`` files, and
    the ``--gait``/``--wave`` table (keyed by final module ID) re-keyed by role for this
    robot; a robot none of them holds keeps every joint at 0 and reports its signature.
    Thesis protocol: the ``--gait``/``--wave`` table or the robot's default gait.
    """
    from hormodular.controller.role_table import load_role_tables
    from hormodular.fileio import write_text_atomic
    from hormodular.sim.cli import _episode_inputs, _json_safe
    from hormodular.sim.hormone_episode import evaluate_hormone

    protocol = hormone_protocol(args)
    robot, gait_table, frequency, settings, servo, _ = _episode_inputs(args)
    role_tables = load_role_tables(args.role_table)
    check_role_tables(robot, role_tables, args.role_table)
    own_table = bool(args.gait or args.wave)
    if protocol == "general" and not own_table and (args.frequency or args.frequency_table):
        log.warning(
            "--frequency and --frequency-table set the frequency of a --gait or --wave table; "
            "the role tables carry their own"
        )
    episode = evaluate_hormone(
        robot,
        gait_table if (own_table or protocol == "thesis") else None,
        frequency,
        protocol=protocol,
        imu_noise_deg=args.imu_noise,
        imu_seed=args.seed if args.seed is not None else 0,
        role_tables=role_tables,
        time_s=args.time,
        servo=servo,
        settings=settings,
        engine=args.engine,
        record_fps=args.record_fps if getattr(args, "record", None) else None,
    )
    if episode.recording is not None:
        from hormodular.sim.recording import write_recording

        write_recording(args.record, episode.recording)
    if args.trajectory:
        lines = ["t_s,x_m,y_m,z_m"] + [
            ",".join(f"{v:.6f}" for v in row) for row in episode.trajectory.tolist()
        ]
        write_text_atomic(args.trajectory, "\n".join(lines) + "\n")
    result = {
        "robot": robot.name,
        "engine": args.engine,
        "controller": "hormone",
        "protocol": protocol,
        "imu_noise_deg": args.imu_noise,
        "distance_m": episode.distance_m,
        "speed_cm_s": episode.speed_cm_s,
        "sim_time_s": episode.sim_time_s,
        "wall_s": episode.wall_s,
        "real_time_factor": episode.real_time_factor,
        "configuration_id": episode.configuration_id,
        "signature": episode.extra.get("signature"),
        "safe_gait": episode.extra.get("safe_gait"),
        "ids": None if episode.ids is None else {str(k): v for k, v in episode.ids.items()},
    }
    if episode.failed:
        log.warning("the physics failed during this episode")
    if args.json:
        print(json.dumps(_json_safe(result)))
        return 1 if episode.failed else 0
    imu = "robot-file orientations" if args.imu_noise is None else f"IMU ±{args.imu_noise:g}°"
    print(
        f"{robot.name} ({args.engine}, hormone/{protocol}, {imu}): {episode.distance_m:.3f} m "
        f"in {episode.sim_time_s:.1f} s = {episode.speed_cm_s:.2f} cm/s; wall "
        f"{episode.wall_s:.2f} s ({episode.real_time_factor:.0f}x real time)"
        + ("  PHYSICS FAILED" if episode.failed else "")
    )
    if result["signature"]:
        print(f"signature {result['signature']}")
    if result["safe_gait"]:
        print(f"safe gait (joint at 0) on modules {result['safe_gait']}")
    if episode.ids is not None:
        print("final IDs: " + ", ".join(f"{k}:{v}" for k, v in sorted(episode.ids.items())))
    return 1 if episode.failed else 0


def reconfigure_command(args: argparse.Namespace) -> int:
    """``sim reconfigure SCENARIO``: run it, print the events and phases."""
    from hormodular.sim.errors import SimError
    from hormodular.sim.reconfigure import run_scenario
    from hormodular.sim.scenario import load_scenario

    if args.list:
        return list_scenarios(json_output=args.json)
    if args.scenario is None:
        raise SimError("give a scenario (bundled name or .yaml file), or --list", field="SCENARIO")
    if args.imu_noise is not None and not (math.isfinite(args.imu_noise) and args.imu_noise >= 0):
        raise SimError(f"must be >= 0 degrees, got {args.imu_noise}", field="--imu-noise")
    if args.time is not None and not (math.isfinite(args.time) and args.time > 0):
        raise SimError(f"must be positive, got {args.time}", field="--time")
    scenario = load_scenario(args.scenario)
    run = run_scenario(
        scenario,
        protocol=args.protocol,
        imu_noise_deg=args.imu_noise,
        seed=args.seed,
        time_s=args.time,
    )
    if args.plot:
        from hormodular.sim.reconfigure_plot import plot_scenario_run

        log.info("wrote %s", plot_scenario_run(run, args.plot))
    if args.json:
        print(json.dumps(run.to_json()))
        return 1 if run.failed else 0
    print(
        f"{run.scenario}: protocol {run.protocol}, {run.sim_time_s:g} s simulated in "
        f"{run.wall_s:.1f} s" + ("  PHYSICS FAILED" if run.failed else "")
    )
    print("phase        modules  configuration       speed cm/s  recognised  safe gait")
    for phase in run.phases:
        span = f"{phase.start_s:g}-{phase.end_s:g} s"
        print(
            f"{span:<12} {len(phase.modules):>7}  {phase.configuration or phase.signature:<18}"
            f"  {phase.speed_cm_s:>10.2f}  {'yes' if phase.recognised else 'no':>10}"
            f"  {', '.join(map(str, phase.safe_gait)) or '-'}"
        )
    print("event                          at s  latency s  bound s  speed before -> after cm/s")
    for event in run.events:
        bound = f"{event.bound_s:.1f}" if event.bound_s is not None else "-"
        mark = {True: " ok", False: " LATE", None: ""}[event.within_bound]
        mark = mark if event.recognised else " NOT RECOGNISED"
        print(
            f"{event.action + ' ' + event.link:<30} {event.time_s:>4g}  {event.latency_s:>9.1f}"
            f"  {bound:>7}  {event.speed_before_cm_s:>6.2f} -> {event.speed_after_cm_s:.2f}{mark}"
        )
    return 1 if run.failed else 0


def list_scenarios(*, json_output: bool = False) -> int:
    """``sim reconfigure --list``: name, robot, length and description of each bundled one."""
    import textwrap

    from hormodular.sim.scenario import bundled_scenario_names, load_scenario

    scenarios = [load_scenario(name) for name in bundled_scenario_names()]
    rows = [
        {
            "name": s.name,
            "robot": s.robot.name,
            "time_s": s.time_s,
            "events": len(s.events),
            "description": " ".join(s.description.split()),
        }
        for s in scenarios
    ]
    if json_output:
        print(json.dumps(rows))
        return 0
    for row in rows:
        print(f"{row['name']}: {row['robot']}, {row['time_s']:g} s, {row['events']} event(s)")
        print(textwrap.indent(textwrap.fill(str(row["description"]), 86), "  "))
    return 0
