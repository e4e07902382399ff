"""Bench: how long the ``hormodular`` command takes to start and answer.

Runs each command a few times in a fresh interpreter (the installed ``hormodular``
script next to this Python) and reports the median, minimum and maximum wall time, the
median CPU time (user + system, which a busy machine inflates less than wall time) and
the 1-minute load average before the runs, since the machine may be shared::

    .venv/bin/python -m hormodular.bench.startup [--runs 5] [--json] [--program PATH]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import time
from collections.abc import Sequence
from pathlib import Path

#: The commands timed: the help screen, a module ID, a full hormone discovery.
COMMANDS: tuple[tuple[str, ...], ...] = (
    ("--help",),
    ("id", "((L,90), X, (R, 270), X)"),
    ("discover", "MultiDof-7-tripod"),
)


def executable() -> Path:
    """The ``hormodular`` script installed beside the running Python."""
    return Path(sys.executable).with_name("hormodular")


def time_command(
    arguments: Sequence[str], runs: int, program: Path | None = None
) -> dict[str, object]:
    """Run ``hormodular ARGUMENTS`` ``runs`` times; return the wall times in seconds.

    ``program`` is the ``hormodular`` script to run (default: :func:`executable`).

    Raises:
        RuntimeError: the command exited with a status other than 0.
    """
    times, cpu = [], []
    for _ in range(runs):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        done = subprocess.run(
            [str(program or executable()), *arguments],
            capture_output=True,
            text=True,
            check=False,
        )
        times.append(time.perf_counter() - start)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu.append(after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)
        if done.returncode != 0:
            raise RuntimeError(f"hormodular {' '.join(arguments)}: {done.stderr.strip()}")
    return {
        "command": " ".join(["hormodular", *arguments]),
        "median_s": round(statistics.median(times), 3),
        "min_s": round(min(times), 3),
        "max_s": round(max(times), 3),
        "cpu_median_s": round(statistics.median(cpu), 3),
        "runs": runs,
    }


def main(argv: Sequence[str] | None = None) -> int:
    """Time every command of :data:`COMMANDS` and print a table or one JSON document."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5, help="runs per command (default 5)")
    parser.add_argument("--json", action="store_true", help="one JSON document on stdout")
    parser.add_argument(
        "--program",
        type=Path,
        default=None,
        help="the hormodular script to time (default: the one beside this Python)",
    )
    args = parser.parse_args(argv)
    if args.runs < 1:
        parser.error(f"--runs must be >= 1, got {args.runs}")
    load = os.getloadavg()[0]
    results = [time_command(command, args.runs, args.program) for command in COMMANDS]
    if args.json:
        print(json.dumps({"load_1min": round(load, 2), "cpus": os.cpu_count(), "results": results}))
    else:
        print(f"load average (1 min) {load:.2f} on {os.cpu_count()} CPUs")
        for result in results:
            print(
                f"{result['median_s']:6.3f} s median ({result['min_s']:.3f}-{result['max_s']:.3f}),"
                f" {result['cpu_median_s']:.3f} s CPU  {result['command']}"
            )
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
