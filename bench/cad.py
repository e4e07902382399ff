"""Benchmark: how long one module's two printed halves take to build.

``hormodular cad bench --json`` prints ``{"servo", "build_s", ...}``; ``build_s`` is
the best of ``repeats`` fresh builds of the lower half and the default-horn upper
half, from servo description to triangle meshes (the issue's budget: < 2 s), once the
module's fasteners are planned; ``fastener_plan_s`` is that planning (sweeps of every
candidate fastener over the joint range, done once per servo, board and fit)::

    python -m hormodular.bench.cad --servo towerpro-sg90
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Sequence
from typing import Any


def bench_build(servo, pcb, *, repeats: int = 3) -> dict[str, Any]:
    """Time ``repeats`` fresh builds of both halves; report the best and every run.

    Args:
        servo: a :class:`hormodular.cad.Servo`.
        pcb: a :class:`hormodular.cad.Pcb`.
        repeats: number of timed builds (at least 1).
    """
    from hormodular.cad.module import REPYModule

    start = time.perf_counter()
    plan = REPYModule(servo, pcb).fastener_plan  # planned once per process, then shared
    plan_s = time.perf_counter() - start
    times = []
    for _ in range(max(1, repeats)):
        start = time.perf_counter()
        module = REPYModule(servo, pcb)
        lower = module.lower_mesh()
        upper = module.upper_mesh()
        times.append(time.perf_counter() - start)
    return {
        "servo": servo.name,
        "build_s": round(min(times), 4),
        "pcb": pcb.name,
        "horn": servo.horns[0].name,
        "repeats": len(times),
        "runs_s": [round(t, 4) for t in times],
        "fastener_plan_s": round(plan_s, 4),
        "fasteners": len(plan.fasteners),
        "triangles": {"lower": len(lower.faces), "upper": len(upper.faces)},
    }


def main(argv: Sequence[str] | None = None) -> int:
    """Run the benchmark for one servo and print the JSON result."""
    from hormodular.cad.pcb import load_pcb
    from hormodular.cad.servo import load_servo

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--servo", default="futaba3003s")
    parser.add_argument("--pcb", default=None)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)
    servo = load_servo(args.servo)
    pcb = load_pcb(args.pcb or servo.default_pcb)
    print(json.dumps(bench_build(servo, pcb, repeats=args.repeats)))
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
