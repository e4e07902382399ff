"""How long one module's two printed halves take to build (``hormodular cad bench``)."""

from __future__ import annotations

import time
from typing import Any

from hormodular.cad.module import REPYModule
from hormodular.cad.pcb import Pcb
from hormodular.cad.servo import Servo


def bench_build(servo: Servo, pcb: Pcb, *, repeats: int = 3) -> dict[str, Any]:
    """Time ``repeats`` fresh builds of both halves; report the best and every run.

    Args:
        servo: the servo the module is built around.
        pcb: the board the module carries.
        repeats: number of timed builds (at least 1).
    """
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
