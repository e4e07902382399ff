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
from collections.abc import Sequence

from hormodular.cad.buildtime import bench_build
from hormodular.cad.pcb import load_pcb
from hormodular.cad.servo import load_servo


def main(argv: Sequence[str] | None = None) -> int:
    """Run the benchmark for one servo and print the JSON result."""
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
