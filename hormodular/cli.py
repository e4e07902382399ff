"""The ``hormodular`` command: one entry point for every part of the toolkit.

Each folder contributes its commands through a ``cli`` module with
``register(subparsers)``; every command function takes the parsed arguments and
returns an exit status. Errors of the :class:`HormodularError` family become a
one-line message and exit status 2.
"""

from __future__ import annotations

import argparse
import contextlib
import difflib
import importlib
import logging
import os
import sys
import warnings
from collections.abc import Iterator, Sequence
from typing import Any, NoReturn, TextIO

from hormodular import __version__
from hormodular.errors import HormodularError
from hormodular.importable import module_exists

#: Modules that add commands, in the order their commands are listed.
COMMAND_MODULES: tuple[str, ...] = (
    "hormodular.robots.cli",
    "hormodular.controller.cli",
    "hormodular.cad.cli",
    "hormodular.sim.cli",
    "hormodular.evolve.cli",
    "hormodular.firmware.cli",
    "hormodular.pcb.cli",
    "hormodular.bom.cli",
    "hormodular.buildcli",
)

EXIT_OK = 0
EXIT_FAILURE = 1
EXIT_USAGE = 2

log = logging.getLogger("hormodular")


class _Parser(argparse.ArgumentParser):
    """argparse with exit status 2 and a one-line message for usage errors.

    A command without subcommands refuses arguments it does not know itself, with its
    own usage line and the closest option it has (argparse would hand them up to the
    top-level parser, which prints the top-level usage and no suggestion).
    """

    def error(self, message: str) -> NoReturn:
        self.print_usage(sys.stderr)
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")

    def parse_known_args(  # type: ignore[override]  # one signature for typeshed's overloads
        self, args: Sequence[str] | None = None, namespace: Any = None
    ) -> tuple[Any, list[str]]:
        namespace, extras = super().parse_known_args(args, namespace)
        if extras and not self._subparsers:
            self.error(self._unrecognized(extras))
        return namespace, extras

    def _unrecognized(self, extras: list[str]) -> str:
        message = f"unrecognized arguments: {' '.join(extras)}"
        options = [o for action in self._actions for o in action.option_strings]
        for extra in extras:
            if extra.startswith("-"):
                guess = difflib.get_close_matches(extra.split("=", 1)[0], options, n=1)
                if guess:
                    return f"{message}; did you mean {guess[0]}?"
        return message


def build_parser() -> argparse.ArgumentParser:
    """Return the full argument parser with every registered command."""
    parser = _Parser(prog="hormodular", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"hormodular {__version__}")
    parser.add_argument("-v", "--verbose", action="count", default=0, help="more log output")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in COMMAND_MODULES:
        if not module_exists(name):
            continue
        importlib.import_module(name).register(subparsers)
    return parser


@contextlib.contextmanager
def _one_line_warnings() -> Iterator[None]:
    """Show warnings as ``hormodular: warning: ...``: no source path, no code line."""
    previous = warnings.showwarning

    def show(
        message: Warning | str,
        category: type[Warning],
        filename: str,
        lineno: int,
        file: TextIO | None = None,
        line: str | None = None,
    ) -> None:
        ours = category.__module__.startswith("hormodular")
        text = str(message) if ours else f"{category.__name__}: {message}"
        print(f"hormodular: warning: {text}", file=file or sys.stderr)

    warnings.showwarning = show
    try:
        yield
    finally:
        warnings.showwarning = previous


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(
        level=logging.WARNING - 10 * min(args.verbose, 2),
        format="%(levelname)s %(name)s: %(message)s",
        stream=sys.stderr,
    )
    func = getattr(args, "func", None)
    if func is None:
        parser.print_help(sys.stderr)
        return EXIT_USAGE
    try:
        with _one_line_warnings():
            return int(func(args) or EXIT_OK)
    except HormodularError as error:
        print(f"hormodular: error: {error.message}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("hormodular: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # The reader (e.g. `| head`) left: stop quietly, and keep Python from
        # complaining again when it flushes stdout at exit.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_FAILURE


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
