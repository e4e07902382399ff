"""Benchmark: ``cad print`` of one robot, CAD and PrusaSlicer slicing included.

Prints ``{"robot", "servo", "wall_s", "cpu_s", "plates", ...}``: ``wall_s`` is the
elapsed time of one whole print plan (the issue's budget for MultiDof-7-tripod:
< 60 s on the project's 2-core machine), ``cpu_s`` the processor time of hormodular
and the PrusaSlicer processes it ran (a figure that depends less on other load)::

    python -m hormodular.bench.print --robot MultiDof-7-tripod --servo futaba3003s
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from hormodular.cad.pcb import load_pcb
from hormodular.cad.printplan import print_plan
from hormodular.cad.servo import load_servo


def bench_print(robot: str, servo, pcb) -> dict[str, Any]:
    """Time one print plan of ``robot`` into a temporary folder.

    Args:
        robot: bundled robot name or robot file.
        servo: a :class:`hormodular.cad.Servo`.
        pcb: a :class:`hormodular.cad.Pcb`.
    """

    def cpu() -> float:
        own = resource.getrusage(resource.RUSAGE_SELF)
        children = resource.getrusage(resource.RUSAGE_CHILDREN)
        return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime

    with tempfile.TemporaryDirectory(prefix="hormodular-bench-print-") as tmp:
        cpu0, start = cpu(), time.perf_counter()
        document = print_plan(robot, servo, pcb, Path(tmp) / "plan")
        wall, used = time.perf_counter() - start, cpu() - cpu0
    return {
        "robot": document["robot"],
        "servo": servo.name,
        "wall_s": round(wall, 2),
        "cpu_s": round(used, 2),
        "plates": document["total"]["plates"],
        "parts": sum(p["count"] for p in document["parts"]),
        "filament_g": document["total"]["filament_g"],
        "print_time_s": document["total"]["print_time_s"],
        "slicer": f"{document['slicer']['name']} {document['slicer']['version']}",
        "load_average_1min": round(_load(), 2),
    }


def _load() -> float:
    return os.getloadavg()[0]


def main(argv: Sequence[str] | None = None) -> int:
    """Run the benchmark for one robot and servo and print the JSON result."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default="MultiDof-7-tripod")
    parser.add_argument("--servo", default="futaba3003s")
    parser.add_argument("--pcb", default=None)
    args = parser.parse_args(argv)
    servo = load_servo(args.servo)
    pcb = load_pcb(args.pcb or servo.default_pcb)
    print(json.dumps(bench_print(args.robot, servo, pcb)))
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
