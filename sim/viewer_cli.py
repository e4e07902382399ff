"""Command line: ``hormodular sim view`` (a static 3-D replay page of a gait)."""

from __future__ import annotations

import argparse
import json
from collections.abc import Callable
from pathlib import Path


def register_view(
    sim_sub: argparse._SubParsersAction[argparse.ArgumentParser],
    add_episode_options: Callable[..., None],
) -> None:
    """Add ``sim view`` (episode options as ``sim run``) to the ``sim`` group."""
    view = sim_sub.add_parser(
        "view", help="write a 3-D replay page of a gait (DIR/index.html, opens from file://)"
    )
    add_episode_options(view, default_time=10.0)
    view.add_argument("--out", type=Path, required=True, help="output folder")
    view.add_argument(
        "--recording", type=Path, help="replay this sim run --record file instead of simulating"
    )
    view.add_argument("--fps", type=float, default=25.0, help="recording rate (25)")
    view.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    view.set_defaults(func=_sim_view)


def _sim_view(args: argparse.Namespace) -> int:
    from hormodular.robots import load_robot
    from hormodular.sim.cli import _servo as servo_of
    from hormodular.sim.cli import run_episode
    from hormodular.sim.errors import SimError
    from hormodular.sim.recording import load_recording
    from hormodular.sim.viewer import check_recording_fits, viewer_model, write_viewer_page

    if args.recording:
        robot, servo = load_robot(args.robot), servo_of(args)
        recording = load_recording(args.recording)
        if recording.robot != robot.name:
            raise SimError(
                f"the recording is of {recording.robot!r}, not {robot.name!r}",
                source=str(args.recording),
                field="robot",
            )
        model = viewer_model(robot, servo)
        check_recording_fits(model, recording, source=str(args.recording))
        failed = False
    else:
        robot, servo, episode = run_episode(args, record_fps=args.fps)
        recording, failed = episode.recording, episode.failed
        model = viewer_model(robot, servo)
    page = write_viewer_page(args.out, model, recording)
    frames = len(recording.t)
    if args.json:
        print(json.dumps({"robot": robot.name, "page": str(page), "frames": frames}))
    else:
        print(
            f"wrote {page} ({frames} frames, {recording.t[-1]:.1f} s of {recording.engine})"
            + ("  PHYSICS FAILED" if failed else "")
        )
    return 1 if failed else 0
