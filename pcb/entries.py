"""What ``hormodular.pcb`` adds to the CLI and the build."""

from hormodular.registry import Command, Stage

COMMANDS = (
    Command("pcb", "hormodular.pcb.cli", "the SkyMegaSMD-style control board (KiCad 9)", "pcb"),
)
STAGES = (Stage("pcb", "hormodular.pcb.build", extra="pcb"),)
