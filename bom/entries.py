"""What ``hormodular.bom`` adds to the CLI and the build."""

from hormodular.registry import Command, Stage

COMMANDS = (Command("bom", "hormodular.bom.cli", "bill of materials and cost reports", "cad"),)
STAGES = (Stage("bom", "hormodular.bom.build", extra="cad"),)
