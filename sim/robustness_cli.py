"""Command line: ``hormodular sim robustness``."""

from __future__ import annotations

import argparse
import json
import math
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path


def register_robustness(
    sim_sub: argparse._SubParsersAction[argparse.ArgumentParser], add_episode_options: Callable
) -> None:
    """Add ``sim robustness`` (episode options as ``sim run``)."""
    parser = sim_sub.add_parser(
        "robustness", help="a gait's speed over sampled perturbed worlds and per-factor sweeps"
    )
    add_episode_options(parser)
    parser.set_defaults(seed=0)
    for action in parser._actions:
        if action.dest == "seed":
            action.help = "seed of the sampled worlds (0)"
    parser.add_argument("--samples", type=int, default=20, help="sampled worlds (20)")
    parser.add_argument("--workers", type=int, default=1, help="worker processes (1)")
    parser.add_argument("--json", action="store_true", help="JSON progress lines, then the report")
    parser.add_argument("--plot", type=Path, help="draw the distribution and sweeps into a PNG")
    parser.set_defaults(func=_sim_robustness)


def _sim_robustness(args: argparse.Namespace) -> int:
    from hormodular.progress import progress
    from hormodular.sim.cli import _episode_inputs, _json_safe
    from hormodular.sim.errors import SimError
    from hormodular.sim.gaits import wave_oscillators
    from hormodular.sim.perturb import World
    from hormodular.sim.robustness import GaitJob, plot_report, robustness_report

    if args.engine != "bullet":
        raise SimError(
            f"perturbed worlds are implemented for the bullet engine, not {args.engine!r}",
            field="--engine",
        )
    for name in ("samples", "workers"):
        if getattr(args, name) < 1:
            raise SimError(f"must be at least 1, got {getattr(args, name)}", field=f"--{name}")
    if args.plot is not None and args.plot.suffix.lower() != ".png":
        raise SimError("the plot is written as PNG; name it .png", field="--plot")
    seed = args.seed
    robot, gait_table, frequency, settings, _, wave = _episode_inputs(args)
    settings = replace(settings, seed=None)  # --seed seeds the worlds, not the drop
    oscillators = None
    if wave and args.controller == "open-loop":
        oscillators = tuple(wave_oscillators(robot, *wave, frequency))
    base = GaitJob(
        robot=args.robot,
        gait_table=gait_table,
        frequency_hz=frequency,
        oscillators=oscillators,
        controller=args.controller,
        servo=str(args.servo_file) if args.servo_file else args.servo,
        settings=settings,
        time_s=args.time,
        world=World(),
    )
    with progress(total=None, description="robustness", json_lines=args.json) as bar:
        report = robustness_report(
            base,
            samples=args.samples,
            seed=seed,
            workers=args.workers,
            on_result=lambda done, total, speed: bar.update(
                done=done, total=total, speed_cm_s=speed if math.isfinite(speed) else None
            ),
        )
    report = {"robot": robot.name, "controller": args.controller, "time_s": args.time, **report}
    if args.plot is not None:
        plot_report(
            report, args.plot, title=f"{robot.name} ({args.controller}), {args.samples} worlds"
        )
    if args.json:
        print(json.dumps(_json_safe(report)))
        return 0
    print(
        f"{robot.name} ({args.controller}, {args.time:g} s, {args.samples} worlds, seed {seed}): "
        f"nominal {report['nominal_cm_s']:.2f} cm/s, mean {report['mean_cm_s']:.2f}, "
        f"p10 {report['p10_cm_s']:.2f}, worst {report['worst_cm_s']:.2f}"
        + (f", {report['failed']} failed" if report["failed"] else "")
    )
    for name, points in report["sensitivity"].items():
        row = ", ".join(f"{value}: {speed:.2f}" for value, speed in points.items())
        print(f"  {name}: {row}")
    if args.plot is not None:
        print(f"wrote {args.plot}")
    return 0
