"""How much IMU noise discovery tolerates: ``python -m hormodular.sim.imu_bench``.

Each thesis configuration is settled once in PyBullet; for every noise level and seed
the simulated IMU is read in that rest pose and both protocols discover the robot from
the readings. A run counts when every module gets the IDs (and, general protocol, the
signature) of the robot file's exact orientations.
"""

from __future__ import annotations

import argparse
import json
import logging
from collections.abc import Sequence
from typing import TYPE_CHECKING

from hormodular.controller import (
    FrequencyTable,
    KinematicRobotInterface,
    ModularRobot,
    bundled_gait_tables,
    discover,
)
from hormodular.controller.role_table import bundled_role_library
from hormodular.errors import HormodularError
from hormodular.robots import load_robot
from hormodular.sim.imu import ImuSimulatedRobot, SimulatedIMU

if TYPE_CHECKING:
    from hormodular.controller.network import ProtocolName
    from hormodular.robots import Robot

THESIS_ROBOTS = ("MultiDof-7-tripod", "MultiDof-9-quad", "MultiDof-11-2")


class _Readings(KinematicRobotInterface):
    """A physics-free robot reporting fixed IMU readings (the controller reads them once)."""

    def __init__(self, readings: list[tuple[float, float, float]]):
        super().__init__(len(readings))
        self.readings = readings

    def module_orientations(self) -> list[tuple[float, float, float]]:
        """The fixed readings."""
        return self.readings


def discovery_success(
    noise_levels_deg: Sequence[float],
    *,
    seeds: int = 20,
    robots: Sequence[str] = THESIS_ROBOTS,
) -> dict[ProtocolName, dict[str, int]]:
    """``{protocol: {noise: runs with the exact IDs}}`` over ``seeds`` seeds per robot."""
    counts: dict[ProtocolName, dict[str, int]] = {"thesis": {}, "general": {}}
    for name in robots:
        robot = load_robot(name)
        sim = ImuSimulatedRobot(robot)
        try:
            for noise in noise_levels_deg:
                for seed in range(seeds):
                    readings = SimulatedIMU(sim, noise_deg=noise, seed=seed).read()
                    for protocol, tally in counts.items():
                        tally.setdefault(f"{noise:g}", 0)
                        tally[f"{noise:g}"] += _same_ids(robot, readings, protocol)
        finally:
            sim.close()
    return counts


def _same_ids(
    robot: Robot, readings: list[tuple[float, float, float]], protocol: ProtocolName
) -> bool:
    tables = bundled_role_library() if protocol == "general" else bundled_gait_tables()
    reference = discover(robot, protocol=protocol)
    try:
        run = ModularRobot(
            robot,
            _Readings(readings),
            tables,
            FrequencyTable({0: 1.0}),
            protocol=protocol,
            use_imu=True,
        ).run(0.8)  # at most 7 periods on these robots
    except HormodularError:  # a reading no quarter turn matches: discovery refuses it
        return False
    return run.ids == reference.ids and run.signature == reference.signature


def main(argv: Sequence[str] | None = None) -> int:
    """Print the table (or ``--json``)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--noise", default="2,5,8,10,15", help="noise levels, degrees")
    parser.add_argument("--seeds", type=int, default=20, help="seeds per robot (20)")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    logging.getLogger("hormodular.controller").setLevel(logging.ERROR)
    levels = [float(x) for x in args.noise.split(",")]
    counts = discovery_success(levels, seeds=args.seeds)
    total = args.seeds * len(THESIS_ROBOTS)
    if args.json:
        print(json.dumps({"runs": total, "exact": counts}))
        return 0
    print("noise deg  " + "  ".join(f"{p:>8}" for p in counts))
    for level in levels:
        key = f"{level:g}"
        print(f"{key:>9}  " + "  ".join(f"{counts[p][key]:>4}/{total}" for p in counts))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
