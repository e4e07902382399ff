"""Benchmark: the same gaits in PyBullet and MuJoCo, speed ratio and direction.

For each thesis robot: its thesis gait, a 60/0/120 travelling wave at 1 Hz, and the best
gait of each evolution run folder given with ``--run`` (``best.json``, any engine), 30 s
open loop in both engines with the default settings. Prints the Markdown table of
``docs/sim.md`` and writes the JSON::

    python -m hormodular.bench.engines --run de-tripod --run mj-tripod --out engines.json
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from hormodular.controller import GaitTable, Oscillator
    from hormodular.sim.episode import EngineName

THESIS_ROBOTS: tuple[str, ...] = ("MultiDof-7-tripod", "MultiDof-9-quad", "MultiDof-11-2")
COMPARED_ENGINES: tuple[EngineName, EngineName] = ("bullet", "mujoco")


def _heading_deg(trajectory) -> float:
    """Direction of the centre of mass's XY displacement (degrees from +X)."""
    dx, dy = trajectory[-1, 1:3] - trajectory[0, 1:3]
    return math.degrees(math.atan2(dy, dx))


def _run_gaits(folders: Sequence[Path]) -> dict[str, list[tuple[str, GaitTable, float]]]:
    """Robot name -> ``(label, gait table, frequency)`` of each run folder's best gait."""
    from hormodular.controller import load_gait_table

    gaits: dict[str, list[tuple[str, GaitTable, float]]] = {}
    for folder in folders:
        state = json.loads((folder / "state.json").read_text(encoding="utf-8"))
        best = json.loads((folder / "best.json").read_text(encoding="utf-8"))
        spec = state["spec"]
        label = f"best of {spec.get('engine', 'bullet')} run ({best['speed_cm_s']:.2f} cm/s)"
        table = load_gait_table(folder / "gait-table.txt")
        gaits.setdefault(spec["robot"], []).append((label, table, float(best["frequency_hz"])))
    return gaits


def compare_engines(
    robot_name: str, gaits: Sequence[tuple[str, GaitTable, float]], *, time_s: float = 30.0
) -> list[dict[str, Any]]:
    """One row per gait: speed and heading in each engine, their ratio and angle."""
    from hormodular.controller import OscillatorLimitWarning, oscillators_for
    from hormodular.robots import load_robot
    from hormodular.sim.episode import evaluate_oscillators
    from hormodular.sim.gaits import default_gait, wave_oscillators

    robot = load_robot(robot_name)
    _, thesis_table, thesis_frequency = default_gait(robot)
    drives: list[tuple[str, Sequence[Oscillator]]] = [
        ("thesis", oscillators_for(robot, thesis_table, thesis_frequency)),
        ("wave 60,0,120", wave_oscillators(robot, 60.0, 0.0, 120.0, 1.0)),
    ]
    drives += [(label, oscillators_for(robot, table, f)) for label, table, f in gaits]
    rows = []
    for label, oscillators in drives:
        row: dict[str, Any] = {"robot": robot_name, "gait": label}
        for engine in COMPARED_ENGINES:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", OscillatorLimitWarning)
                episode = evaluate_oscillators(
                    robot, list(oscillators), time_s=time_s, engine=engine
                )
            row[f"{engine}_cm_s"] = round(episode.speed_cm_s, 3)
            row[f"{engine}_heading_deg"] = round(_heading_deg(episode.trajectory), 1)
        row["ratio"] = round(row["mujoco_cm_s"] / row["bullet_cm_s"], 3)
        turn = (row["mujoco_heading_deg"] - row["bullet_heading_deg"] + 180.0) % 360.0 - 180.0
        row["heading_difference_deg"] = round(turn, 1)
        rows.append(row)
    return rows


def main(argv: Sequence[str] | None = None) -> int:
    """Run the comparison and write ``--out``; return the exit status."""
    from hormodular.fileio import write_json_atomic

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", nargs="+", default=list(THESIS_ROBOTS))
    parser.add_argument("--run", type=Path, action="append", default=[], help="run folder")
    parser.add_argument("--time", type=float, default=30.0, dest="time_s")
    parser.add_argument("--out", type=Path, default=Path("build/bench/engines.json"))
    args = parser.parse_args(argv)
    extra = _run_gaits(args.run)
    rows: list[dict[str, Any]] = []
    print("| robot | gait | PyBullet cm/s | MuJoCo cm/s | MuJoCo / PyBullet | headings |")
    print("|---|---|---|---|---|---|")
    for name in args.robots:
        for row in compare_engines(name, extra.get(name, []), time_s=args.time_s):
            rows.append(row)
            print(
                f"| {name} | {row['gait']} | {row['bullet_cm_s']} | {row['mujoco_cm_s']} | "
                f"{row['ratio']} | {row['bullet_heading_deg']}° / {row['mujoco_heading_deg']}° |",
                flush=True,
            )
            write_json_atomic(args.out, {"time_s": args.time_s, "rows": rows})
    print(f"wrote {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
