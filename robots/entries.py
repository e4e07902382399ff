"""What ``hormodular.robots`` adds to the CLI and to ``hormodular build``."""

from hormodular.registry import Command, Stage

COMMANDS = (
    Command(
        "robots", "hormodular.robots.cli", "list bundled robots (or check/convert a robot file)"
    ),
)
STAGES = (Stage("robots", "hormodular.robots.build", extra="plot"),)
