"""What ``hormodular.firmware`` adds to the CLI, the build and the benchmarks."""

from hormodular.registry import Bench, Command, Stage

COMMANDS = (
    Command("firmware", "hormodular.firmware.cli", "build and emulate the board firmware"),
    Command(
        "robot",
        "hormodular.firmware.cli",
        "drive a real (or emulated) robot over serial",
        "hardware",
    ),
)
STAGES = (Stage("firmware", "hormodular.firmware.build", extra="plot"),)
BENCHES = (
    Bench(
        "firmware",
        "hormodular.bench.firmware",
        "pulse widths and timing of the emulated firmware",
        "hardware",
    ),
)
