"""Read the shared protocol test vectors (``firmware/data/protocol-vectors.txt``).

The same file drives the C++ parser tests (``src/vector_runner.cpp``); the Python driver
tests use the ``host`` lines (encoder calls and the bytes they must produce) and the
``expect reply`` lines (board replies the host must understand).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from hormodular.firmware.errors import FirmwareError
from hormodular.firmware.toolchain import data_dir


@dataclass(frozen=True)
class Step:
    """One directive of a case: its words and its line in the file."""

    line: int
    words: tuple[str, ...]


@dataclass(frozen=True)
class VectorCase:
    """A named sequence of directives run on a fresh board."""

    name: str
    role: str
    steps: tuple[Step, ...] = field(default_factory=tuple)

    def host_frames(self) -> list[tuple[str, tuple[str, ...], bytes, int]]:
        """``(method, args, expected bytes, line)`` for each ``host`` line and the
        ``send`` lines that follow it."""
        found = []
        for i, step in enumerate(self.steps):
            if step.words[0] != "host":
                continue
            sends: list[str] = []
            for following in self.steps[i + 1 :]:
                if following.words[0] != "send":
                    break
                sends.extend(following.words[1:])
            if not sends:
                raise FirmwareError("host line without a send line", field=f"line {step.line}")
            expected = bytes(int(word, 16) for word in sends)
            found.append((step.words[1], step.words[2:], expected, step.line))
        return found

    def replies(self) -> list[str]:
        """Every ``expect reply`` text of the case."""
        return [
            " ".join(step.words[2:]) for step in self.steps if step.words[:2] == ("expect", "reply")
        ]


def vectors_path() -> Path:
    """The installed vectors file."""
    return data_dir() / "protocol-vectors.txt"


def load_vectors(path: Path | None = None) -> list[VectorCase]:
    """Parse the vectors file into cases."""
    path = path or vectors_path()
    cases: list[VectorCase] = []
    name: str | None = None
    role = "master"
    steps: list[Step] = []
    for number, raw in enumerate(path.read_text().splitlines(), start=1):
        words = tuple(raw.split("#", 1)[0].split())
        if not words:
            continue
        if words[0] == "case":
            name, role, steps = words[1], "master", []
        elif name is None:
            raise FirmwareError(
                "directive outside a case", source=str(path), field=f"line {number}"
            )
        elif words[0] == "end":
            cases.append(VectorCase(name=name, role=role, steps=tuple(steps)))
            name = None
        elif words == ("slave",):
            role = "slave"
        else:
            steps.append(Step(line=number, words=words))
    if name is not None:
        raise FirmwareError(f"case {name} has no end", source=str(path))
    return cases
