"""Hypothesis strategies that break input files the ways users and attackers do.

:func:`mutants` draws one of the original files and applies one to three mutations:
truncation, byte flips (invalid UTF-8 included), inserted junk, a duplicated, swapped or
deleted line, an odd numeric token (``nan``, ``inf``, ``1e999``, ``-0``, ``1e30``, ``''``,
``[]``, ``{}``...), deep nesting, a YAML alias bomb or an XML entity bomb (by the file's
syntax); one mutant in 50 is then padded to 10 MB. Each mutant carries the names of its
mutations, so a crash report says how the file was broken.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from hypothesis import strategies as st

#: Values that have broken parsers and validators: not numbers, too big, empty, wrong type.
ODD_TOKENS: tuple[bytes, ...] = (
    b"nan",
    b".nan",
    b"inf",
    b"-inf",
    b".inf",
    b"1e999",
    b"-1e999",
    b"-0",
    b"-0.0",
    b"1e30",
    b"-1e30",
    b"1e-320",
    b"9" * 400,
    b"''",
    b'""',
    b"[]",
    b"{}",
    b"null",
    b"~",
    b"true",
    b"0x1F",
    b"1_000",
    b"2014-06-22",
    b"-1",
    b"0",
    b"\xff",
)
_NUMBER = re.compile(rb"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")
TEN_MB = 10 * 1024 * 1024


@dataclass(frozen=True)
class Mutant:
    """A broken copy of an original file: its name (keeps the suffix) and bytes."""

    name: str
    data: bytes
    mutations: tuple[str, ...]

    def describe(self) -> str:
        """``name (mutation, mutation)`` for reports."""
        return f"{self.name} ({', '.join(self.mutations)})"


Draw = st.DrawFn
Mutation = Callable[[Draw, bytes], tuple[bytes, str]]


def _position(draw: Draw, data: bytes) -> int:
    return int(draw(st.integers(0, len(data))))


def truncate(draw: Draw, data: bytes) -> tuple[bytes, str]:
    """Cut the file at a random byte."""
    at = _position(draw, data)
    return data[:at], f"truncated at {at}"


def flip_bytes(draw: Draw, data: bytes) -> tuple[bytes, str]:
    """Overwrite one to four bytes (0x80-0xff bytes are never valid UTF-8 alone)."""
    out = bytearray(data)
    flips = []
    for _ in range(int(draw(st.integers(1, 4)))):
        if not out:
            break
        at = int(draw(st.integers(0, len(out) - 1)))
        value = int(draw(st.one_of(st.integers(0x80, 0xFF), st.integers(0, 0xFF))))
        out[at] = value
        flips.append(f"{at}=0x{value:02x}")
    return bytes(out), f"bytes {' '.join(flips)}"


def insert_junk(draw: Draw, data: bytes) -> tuple[bytes, str]:
    """Insert 1-64 random bytes or a line of syntax characters."""
    at = _position(draw, data)
    junk = draw(
        st.one_of(
            st.binary(min_size=1, max_size=64),
            st.sampled_from(
                [b": :", b"- -", b"\t", b"<", b"</x>", b"&", b"[", b"}", b"= =", b"\x00"]
            ),
        )
    )
    return data[:at] + junk + data[at:], f"junk {junk[:16]!r} at {at}"


def _lines(data: bytes) -> list[bytes]:
    return data.splitlines(keepends=True) or [b""]


def duplicate_line(draw: Draw, data: bytes) -> tuple[bytes, str]:
    """Write one line twice."""
    lines = _lines(data)
    at = int(draw(st.integers(0, len(lines) - 1)))
    return b"".join([*lines[: at + 1], lines[at], *lines[at + 1 :]]), f"line {at + 1} twice"


def swap_lines(draw: Draw, data: bytes) -> tuple[bytes, str]:
    """Exchange two lines."""
    lines = _lines(data)
    a = int(draw(st.integers(0, len(lines) - 1)))
    b = int(draw(st.integers(0, len(lines) - 1)))
    lines[a], lines[b] = lines[b], lines[a]
    return b"".join(lines), f"lines {a + 1} and {b + 1} swapped"


def delete_line(draw: Draw, data: bytes) -> tuple[bytes, str]:
    """Remove one line."""
    lines = _lines(data)
    at = int(draw(st.integers(0, len(lines) - 1)))
    return b"".join(lines[:at] + lines[at + 1 :]), f"line {at + 1} deleted"


def odd_number(draw: Draw, data: bytes) -> tuple[bytes, str]:
    """Replace one number of the file with an odd token (or insert one where there is none)."""
    token = draw(st.sampled_from(ODD_TOKENS))
    # The first 256 KiB: a 10 MB mutant's padding holds no numbers, and scanning it is slow.
    numbers = list(_NUMBER.finditer(data, 0, min(len(data), 256 * 1024)))
    if not numbers:
        at = _position(draw, data)
        return data[:at] + token + data[at:], f"{token[:12]!r} at {at}"
    match = numbers[int(draw(st.integers(0, len(numbers) - 1)))]
    out = data[: match.start()] + token + data[match.end() :]
    return out, f"{match.group()!r} -> {token[:12]!r}"


def deep_nesting(draw: Draw, data: bytes) -> tuple[bytes, str]:
    """Insert flow brackets (or XML elements) nested 30 to 5000 deep."""
    depth = int(draw(st.sampled_from([30, 33, 100, 1000, 5000])))
    at = _position(draw, data)
    if data.lstrip().startswith(b"<"):
        nested = b"<a>" * depth + b"</a>" * depth
    else:
        nested = b"[" * depth + b"]" * depth
    return data[:at] + nested + data[at:], f"nested {depth} deep at {at}"


def yaml_alias_bomb(draw: Draw, data: bytes) -> tuple[bytes, str]:
    """Put a billion-laughs alias bomb at the top of a YAML file."""
    width = int(draw(st.sampled_from([2, 9, 10])))
    lines = [b"lol0: &lol0 [" + b", ".join([b"lol"] * width) + b"]"]
    for level in range(1, 9):
        refs = b", ".join([b"*lol%d" % (level - 1)] * width)
        lines.append(b"lol%d: &lol%d [%s]" % (level, level, refs))
    return b"\n".join(lines) + b"\n" + data, f"alias bomb of width {width}"


def xml_entity_bomb(draw: Draw, data: bytes) -> tuple[bytes, str]:
    """Put a billion-laughs entity bomb (or an external entity) before the root element."""
    external = bool(draw(st.booleans()))
    if external:
        dtd = b'<!DOCTYPE ModularRobot [<!ENTITY x SYSTEM "file:///etc/passwd">]>'
        ref = b"&x;"
    else:
        entities = [b'<!ENTITY lol0 "lol">']
        for level in range(1, 10):
            entities.append(b'<!ENTITY lol%d "%s">' % (level, b"&lol%d;" % (level - 1) * 10))
        dtd = b"<!DOCTYPE ModularRobot [" + b"".join(entities) + b"]>"
        ref = b"&lol9;"
    body = data.split(b"?>", 1)[-1] if data.startswith(b"<?xml") else data
    body = body.replace(b"<Joint>", b"<Joint>" + ref, 1)
    return dtd + body, "external entity" if external else "entity bomb"


def ten_megabytes(draw: Draw, data: bytes) -> tuple[bytes, str]:
    """Pad the file to 10 MB with a comment (``#`` or ``<!-- -->``)."""
    xml = data.lstrip().startswith(b"<")
    return data + _padding(xml), "padded to 10 MB"


@functools.cache
def _padding(xml: bool) -> bytes:
    return b"<!--" + b"x" * TEN_MB + b"-->" if xml else b"\n#" + b"x" * TEN_MB + b"\n"


#: Mutations for every text format.
COMMON: tuple[Mutation, ...] = (
    truncate,
    flip_bytes,
    insert_junk,
    duplicate_line,
    swap_lines,
    delete_line,
    odd_number,
    odd_number,  # twice: a file's numbers are where validators differ most
    deep_nesting,
)
#: Extra mutations by syntax.
BY_SYNTAX: dict[str, tuple[Mutation, ...]] = {
    "yaml": (yaml_alias_bomb,),
    "xml": (xml_entity_bomb,),
    "toml": (),
    "table": (),
}


def mutants(originals: Sequence[tuple[str, bytes]], *, syntax: str) -> st.SearchStrategy[Mutant]:
    """A strategy of mutated copies of ``originals`` (``(file name, bytes)`` pairs).

    Args:
        syntax: ``yaml``, ``toml``, ``xml`` or ``table``: adds the bombs of that syntax.
    """
    mutations = COMMON + BY_SYNTAX[syntax]

    @st.composite
    def build(draw: Draw) -> Mutant:
        name, data = draw(st.sampled_from(list(originals)))
        applied = []
        for _ in range(int(draw(st.integers(1, 3)))):
            mutation = draw(st.sampled_from(mutations))
            data, what = mutation(draw, data)
            applied.append(what)
        if draw(st.integers(0, 49)) == 17:  # 2 % (not 0: hypothesis favours the bounds)
            data, what = ten_megabytes(draw, data)
            applied.append(what)
        return Mutant(str(name), bytes(data), tuple(applied))

    return build()
