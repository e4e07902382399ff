"""What ``hormodular.evolve`` adds to the CLI, the build and the benchmarks."""

from hormodular.registry import Bench, Command, Stage

COMMANDS = (Command("evolve", "hormodular.evolve.cli", "learn gaits with DE or CMA-ES", "sim"),)
STAGES = (Stage("evolve", "hormodular.evolve.build", extra="sim"),)
BENCHES = (
    Bench("evolve", "hormodular.bench.evolve", "DE vs CMA-ES vs scipy on the thesis robots", "sim"),
    Bench(
        "service", "hormodular.bench.service", "evolve service API latency under load", "service"
    ),
    Bench("cluster", "hormodular.bench.cluster", "a Ray cluster that loses a node mid-run", "ray"),
)
