"""What ``hormodular.bench`` adds to the CLI: ``hormone-bench`` and ``bench``."""

from hormodular.registry import Command

COMMANDS = (
    Command(
        "hormone-bench",
        "hormodular.bench.cli",
        "concurrent modules on lossy links: convergence and wrong-gait time (bench)",
    ),
    Command("bench", "hormodular.bench.cli", "list the benchmarks, or run one"),
)
