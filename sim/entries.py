"""What ``hormodular.sim`` adds to the CLI, the build and the benchmarks."""

from hormodular.registry import Bench, Command, Stage

COMMANDS = (
    Command("urdf", "hormodular.sim.cli", "simulation models (URDF) from the CAD modules", "sim"),
    Command("mjcf", "hormodular.sim.cli", "MuJoCo models (MJCF) from the CAD modules", "sim"),
    Command("sim", "hormodular.sim.cli", "simulate gaits and the hormone controller", "sim"),
)
STAGES = (Stage("sim", "hormodular.sim.build", extra="sim"),)
BENCHES = (
    Bench("sim", "hormodular.bench.sim", "the simulators' speed targets and fidelity", "sim"),
    Bench("engines", "hormodular.bench.engines", "the same gaits in PyBullet and MuJoCo", "sim"),
)
