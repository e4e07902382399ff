"""Commands ``hormodular firmware build|emulate`` and ``hormodular robot run|upload``."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from hormodular import argtypes
from hormodular.controller.cli import add_protocol_options, check_role_tables

if TYPE_CHECKING:
    from hormodular.controller import FrequencyTable, ProtocolName
    from hormodular.controller.role_table import GaitTables
    from hormodular.robots import Robot


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``firmware`` and ``robot`` command groups."""
    firmware = subparsers.add_parser("firmware", help="build and emulate the board firmware")
    commands = firmware.add_subparsers(dest="firmware_command", metavar="COMMAND")
    build = commands.add_parser("build", help="build the master and slave board images")
    build.add_argument("--out", type=Path, required=True, help="output folder")
    build.add_argument("--json", action="store_true", help="print the result as JSON")
    build.set_defaults(func=run_build)
    emulate = commands.add_parser(
        "emulate",
        help="run the firmware in simavr with its UART on a pty (runs until killed)",
    )
    emulate.add_argument("--elf", type=Path, help="master image (default: build the current one)")
    emulate.add_argument(
        "--slave-elf", type=Path, help="also emulate a slave board joined over I2C"
    )
    emulate.add_argument(
        "--two-boards", action="store_true", help="emulate master and slave (default images)"
    )
    emulate.add_argument("--pulses", type=Path, help="pulse JSON-lines file (default: a temp file)")
    emulate.add_argument(
        "--eeprom", type=Path, help="keep the master's EEPROM in this file across runs"
    )
    emulate.add_argument(
        "--stats", type=Path, help="instrumented run: handler lengths, stack... (JSON at exit)"
    )
    faults = emulate.add_argument_group("faults of the emulated hardware")
    faults.add_argument(
        "--i2c-stretch-us", type=int, default=0, help="the I2C device stretches each byte"
    )
    faults.add_argument(
        "--i2c-hang-after", type=int, help="the I2C device holds SCL from its N-th transfer on"
    )
    faults.add_argument(
        "--framing-error-every", type=int, default=0, help="every N-th byte has no stop bit"
    )
    emulate.add_argument("--json", action="store_true", help='print {"port", "pulses"} as JSON')
    emulate.set_defaults(func=run_emulate)
    plot = commands.add_parser("plot", help="plot pulse widths from an emulator pulse file")
    plot.add_argument("pulses", type=Path, help="the JSON-lines file of 'firmware emulate'")
    plot.add_argument("--out", type=Path, required=True, help="picture file (.png)")
    plot.add_argument(
        "--seconds",
        type=argtypes.number(positive=True),
        default=3.0,
        help="time span shown (last S s)",
    )
    plot.set_defaults(func=run_plot)
    firmware.set_defaults(func=lambda args: _usage(firmware))

    robot = subparsers.add_parser("robot", help="drive a real (or emulated) robot over serial")
    robot_commands = robot.add_subparsers(dest="robot_command", metavar="COMMAND")
    run = robot_commands.add_parser(
        "run", help="drive the robot from this computer (the thesis' evaluate-gaits-serial)"
    )
    run.add_argument("robot", help="bundled robot name or a .yaml/.xml robot file")
    run.add_argument("--port", required=True, help="serial device or pyserial URL")
    source = run.add_mutually_exclusive_group(required=True)
    source.add_argument("--gait", type=Path, help="gait table (ID A O PHI), open-loop gait")
    source.add_argument(
        "--controller", choices=("hormone",), help="run the hormone controller on the host"
    )
    add_protocol_options(run)
    run.add_argument("--frequency", type=float, help="oscillator Hz (default: bundled table)")
    run.add_argument(
        "--time",
        type=argtypes.number(positive=True),
        default=10.0,
        help="seconds to run (default 10)",
    )
    run.add_argument(
        "--step",
        type=argtypes.number(positive=True, maximum=1),
        default=0.02,
        help="joint update period, s",
    )
    run.add_argument(
        "--link-timeout",
        type=argtypes.number(minimum=0, maximum=65.535),
        metavar="S",
        help="the board centres every joint when the host is silent for S s (e.g. it crashed)",
    )
    run.add_argument("--json", action="store_true", help="print a JSON summary")
    run.set_defaults(func=run_robot)
    upload = robot_commands.add_parser(
        "upload", help="upload a gait to the board and switch it to autonomous mode"
    )
    upload.add_argument("robot", help="bundled robot name or a .yaml/.xml robot file")
    upload.add_argument("--port", required=True, help="serial device or pyserial URL")
    upload.add_argument("--gait", type=Path, required=True, help="gait table (ID A O PHI)")
    upload.add_argument("--frequency", type=float, help="oscillator Hz (default: bundled table)")
    upload.add_argument(
        "--save", action="store_true", help="store in EEPROM and start at every power-on"
    )
    upload.add_argument("--json", action="store_true", help="print a JSON summary")
    upload.set_defaults(func=run_upload)
    robot.set_defaults(func=lambda args: _usage(robot))


def _usage(parser: argparse.ArgumentParser) -> int:
    parser.print_help(sys.stderr)
    return 2


def run_build(args: argparse.Namespace) -> int:
    """Build both images; fails (exit 2) when flash > 90 % or RAM > 75 %."""
    from hormodular.firmware.toolchain import build_all

    images = build_all(args.out)
    if args.json:
        print(
            json.dumps(
                {
                    image.role: {
                        "elf": str(image.elf),
                        "hex": str(image.hex),
                        "size_json": str(image.size_json),
                        **image.size.to_json(),
                    }
                    for image in images
                }
            )
        )
    else:
        for image in images:
            size = image.size
            print(
                f"{image.role}: {image.elf}  flash {size.flash_bytes} B ({size.flash_pct} %)  "
                f"RAM {size.ram_bytes} B ({size.ram_pct} %)"
            )
    return 0


def run_emulate(args: argparse.Namespace) -> int:
    """Build what is missing, then become the harness (so killing us stops it)."""
    import os
    import tempfile

    from hormodular.firmware.emulator import build_harness, default_images, harness_command

    elf, slave_elf = args.elf, args.slave_elf
    if elf is None or (args.two_boards and slave_elf is None):
        default_master, default_slave = default_images()
        elf = elf or default_master
        if args.two_boards and slave_elf is None:
            slave_elf = default_slave
    for path in (elf, slave_elf):
        if path is not None and not Path(path).is_file():
            from hormodular.firmware.errors import FirmwareError

            raise FirmwareError("no such firmware image", source=str(path))
    pulses = args.pulses
    if pulses is None:
        fd, name = tempfile.mkstemp(prefix="hormodular-pulses-", suffix=".jsonl")
        os.close(fd)
        pulses = Path(name)
    command = harness_command(
        elf=Path(elf),
        pulses=Path(pulses),
        slave_elf=Path(slave_elf) if slave_elf else None,
        text=not args.json,
        eeprom=args.eeprom,
        harness=build_harness(),
        stats=args.stats,
        i2c_stretch_us=args.i2c_stretch_us,
        i2c_hang_after=args.i2c_hang_after,
        framing_error_every=args.framing_error_every,
    )
    sys.stdout.flush()
    os.execv(command[0], command)
    return 0  # not reached


def _frequency_for(robot: Robot, gait_source: str, frequency: float | None) -> float:
    """The given frequency, or the bundled one of the robot's configuration."""
    if frequency is not None:
        return frequency
    from hormodular.controller import bundled_frequency_table, discover
    from hormodular.firmware.errors import FirmwareError

    discovery = discover(robot, protocol="thesis")  # the table's key
    table = bundled_frequency_table()
    if discovery.configuration_id is None or discovery.configuration_id not in table:
        raise FirmwareError(
            "no bundled frequency for this robot's configuration; pass --frequency",
            source=gait_source,
            field="--frequency",
        )
    return table.lookup(discovery.configuration_id)


def _hormone_tables(
    args: argparse.Namespace, robot: Robot
) -> tuple[ProtocolName, GaitTables, FrequencyTable]:
    """``(protocol, gait tables, frequency table)`` of ``robot run --controller hormone``.

    General (default): the bundled role tables and the ``--role-table`` files; thesis:
    the bundled tables keyed by module ID and the bundled frequency table.

    Raises:
        FirmwareError: ``--role-table`` with ``--protocol thesis``.
        ControllerError: ``--role-table`` files none of which is for ``robot``.
    """
    from hormodular.controller import (
        DEFAULT_PROTOCOL,
        FrequencyTable,
        bundled_frequency_table,
        bundled_gait_tables,
    )
    from hormodular.controller.role_table import bundled_role_library, load_role_tables
    from hormodular.firmware.errors import FirmwareError

    protocol = args.protocol or DEFAULT_PROTOCOL
    if protocol == "thesis":
        if args.role_table:
            raise FirmwareError("role tables need --protocol general", field="--role-table")
        return protocol, bundled_gait_tables(), bundled_frequency_table()
    given = load_role_tables(args.role_table)
    check_role_tables(robot, given, args.role_table)
    tables = {**bundled_role_library(), **given}
    return protocol, tables, FrequencyTable({})


def run_robot(args: argparse.Namespace) -> int:
    """Drive the robot for ``--time`` s with an open-loop gait or the hormone controller."""
    from hormodular.controller import (
        ModularRobot,
        load_gait_table,
        oscillators_for,
        run_open_loop,
    )
    from hormodular.firmware.serial_robot import SerialRobot
    from hormodular.robots import load_robot

    robot = load_robot(args.robot)
    summary: dict[str, Any] = {"robot": robot.name, "port": args.port, "seconds": args.time}
    oscillators = None
    if args.gait is not None:  # everything slow happens before the link opens
        if args.protocol == "general" or args.role_table:
            from hormodular.firmware.errors import FirmwareError

            raise FirmwareError(
                "--protocol general and --role-table need --controller hormone",
                field="--protocol",
            )
        table = load_gait_table(args.gait)
        frequency = _frequency_for(robot, str(args.gait), args.frequency)
        oscillators = oscillators_for(robot, table, frequency)
        summary.update(mode="open-loop", frequency_hz=frequency)
    else:
        protocol, tables, frequencies = _hormone_tables(args, robot)
        summary.update(mode="hormone", protocol=protocol)
    interface = SerialRobot(robot.joint_count, args.port)
    with interface:
        if args.link_timeout is not None:
            interface.set_link_timeout(args.link_timeout, "centre")
        if oscillators is not None:
            run_open_loop(interface, oscillators, args.time, t_step=args.step)
        else:
            controller = ModularRobot(
                robot,
                interface,
                tables,
                frequencies,
                t_step=args.step,
                protocol=protocol,
            )
            interface.reset()
            result = controller.run(args.time)
            summary.update(
                ids={str(k): v for k, v in result.ids.items()},
                configuration_id=result.configuration_id,
                signature=result.signature,
            )
        summary.update(
            frames_sent=interface.frames_sent,
            updates_dropped=interface.updates_dropped,
            board=interface.status(),
        )
    failed = summary["board"].get("relay_failed", 0)
    if failed:
        print(
            f"warning: {failed} relay(s) to the slave board failed (joints 8.. did not all "
            "move): is the slave connected and powered?",
            file=sys.stderr,
        )
    if args.json:
        print(json.dumps(summary))
    else:
        board = summary["board"]
        counters = " ".join(f"{k}={v}" for k, v in board.items())
        mode = summary["mode"] if oscillators is not None else f"hormone/{summary['protocol']}"
        print(
            f"{robot.name}: {mode} for {args.time:g} s on {args.port}, "
            f"{interface.frames_sent} frames sent; board: {counters}"
        )
    return 0


def run_upload(args: argparse.Namespace) -> int:
    """Upload the gait's oscillators and start the board's autonomous mode."""
    from hormodular.controller import load_gait_table, oscillators_for
    from hormodular.firmware.serial_robot import OscillatorParameters, SerialRobot
    from hormodular.robots import load_robot

    robot = load_robot(args.robot)
    table = load_gait_table(args.gait)
    frequency = _frequency_for(robot, str(args.gait), args.frequency)
    oscillators = oscillators_for(robot, table, frequency)
    parameters = [
        OscillatorParameters(o.amplitude_deg, o.offset_deg, o.phase_deg) for o in oscillators
    ]
    with SerialRobot(robot.joint_count, args.port) as interface:
        interface.upload_autonomous(parameters, frequency, save=args.save)
        board = interface.status()
    summary = {
        "robot": robot.name,
        "port": args.port,
        "frequency_hz": frequency,
        "joints": len(parameters),
        "saved": bool(args.save),
        "board": board,
    }
    if args.json:
        print(json.dumps(summary))
    else:
        print(
            f"{robot.name}: {len(parameters)} oscillators at {frequency:g} Hz uploaded to "
            f"{args.port}; the board runs the gait by itself (mode {board.get('mode')})"
        )
    return 0


def run_plot(args: argparse.Namespace) -> int:
    """Write a picture of the pulse trains."""
    from hormodular.firmware.plot import plot_pulses

    print(plot_pulses(args.pulses, args.out, seconds=args.seconds))
    return 0
