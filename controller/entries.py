"""What ``hormodular.controller`` adds to the CLI, the build and the benchmarks."""

from hormodular.registry import Bench, Command, Stage

COMMANDS = (
    Command(
        "id",
        "hormodular.controller.cli",
        "module ID from the IDcalculator notation (or the notation of an ID)",
    ),
    Command(
        "discover",
        "hormodular.controller.cli",
        "run the hormone protocol (no physics) and report IDs, roles, configuration",
    ),
)
STAGES = (Stage("controller", "hormodular.controller.build", extra="plot"),)
BENCHES = (
    Bench(
        "hormones",
        "hormodular.bench.hormones",
        "concurrent modules on lossy links: convergence and wrong-gait time",
    ),
)
