"""What ``hormodular.cad`` adds to the CLI, the build and the benchmarks."""

from hormodular.registry import Bench, Command, Stage

COMMANDS = (
    Command("cad", "hormodular.cad.cli", "generate printable REPY-2.1 module parts", "cad"),
)
STAGES = (
    Stage("cad", "hormodular.cad.build", extra="cad"),
    Stage("print", "hormodular.cad.printbuild", extra="cad"),
)
BENCHES = (
    Bench("cad", "hormodular.bench.cad", "time building one module's two printed halves", "cad"),
    Bench("print", "hormodular.bench.print", "slice a robot's print plan and time it", "cad"),
)
