"""Every ``$ hormodular ...`` example in the core docs runs and prints what the page shows.

The Python examples of the pages in :data:`PYTHON_PAGES` run here too, their commented
values compared to the digits shown.
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from hormodular.cli import main

DOCS = Path(__file__).resolve().parents[2] / "docs"
PAGES = ["robots.md", "hormones.md"]
_BLOCK = re.compile(r"```console\n(.*?)```", re.S)


def _examples() -> list[tuple[str, str, list[str]]]:
    examples = []
    for page in PAGES:
        for block in _BLOCK.findall((DOCS / page).read_text()):
            command: str | None = None
            output: list[str] = []
            for line in block.splitlines():
                if line.startswith("$ "):
                    if command is not None:
                        examples.append((page, command, output))
                    command, output = line[2:], []
                else:
                    output.append(line)
            if command is not None:
                examples.append((page, command, output))
    return examples


EXAMPLES = _examples()


def test_pages_have_examples() -> None:
    assert len(EXAMPLES) >= 7
    for page in [*PAGES, "architecture.md"]:
        for picture in re.findall(r"\]\((img/[^)]+)\)", (DOCS / page).read_text()):
            assert (DOCS / picture).is_file(), f"{page} shows missing {picture}"


@pytest.mark.parametrize(("page", "command", "expected"), EXAMPLES, ids=[e[1] for e in EXAMPLES])
def test_example_output(
    page: str,
    command: str,
    expected: list[str],
    reference_dir: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    reference = "../shared/reference/hormodular"
    arguments = shlex.split(command.replace(reference, str(reference_dir)))
    assert arguments[0] == "hormodular"
    status = main(arguments[1:])
    captured = capsys.readouterr()
    text = (captured.out + captured.err).replace(str(reference_dir), reference)
    assert text.rstrip("\n").splitlines() == expected, f"{page}: {command}"
    assert status == (2 if captured.err.startswith("hormodular: error") else 0)


def _agrees(value: object, shown: object, tolerances: list[float]) -> bool:
    """``value`` equals ``shown``; a float to within the next of ``tolerances``."""
    if isinstance(shown, float):
        return isinstance(value, int | float) and abs(value - shown) <= tolerances.pop(0)
    if isinstance(shown, tuple | list):
        return (
            isinstance(value, tuple | list)
            and len(value) == len(shown)
            and all(_agrees(v, w, tolerances) for v, w in zip(value, shown, strict=True))
        )
    if isinstance(shown, dict):
        return (
            isinstance(value, dict)
            and value.keys() == shown.keys()
            and all(_agrees(value[k], shown[k], tolerances) for k in shown)
        )
    return value == shown


#: Pages with a Python example, how many commented lines it checks, and whether it runs
#: physics (slow).
PYTHON_PAGES = [
    ("hormones.md", 3, False),
    ("robots.md", 4, False),
    ("sim.md", 1, True),
    ("reconfigure.md", 1, True),
]


@pytest.mark.parametrize(
    ("page", "values"),
    [
        pytest.param(page, values, marks=[pytest.mark.slow] if slow else [], id=page)
        for page, values, slow in PYTHON_PAGES
    ],
)
def test_python_example_of_the_page(page: str, values: int, reference_dir: Path) -> None:
    """Lines without a comment run; each commented line must evaluate to its comment.

    A comment's value ends at three spaces (``# {2: (1, 0)}   explanation``). Integers,
    strings and shapes must match exactly; a number with decimals agrees to within one
    unit of its last digit shown (``0.211`` means 0.211 ± 0.001).
    """
    import ast

    (block,) = re.findall(r"```python\n(.*?)```", (DOCS / page).read_text(), re.S)
    block = block.replace("../shared/reference/hormodular", str(reference_dir))
    namespace: dict[str, object] = {}
    checked = 0
    for line in block.splitlines():
        code, _, comment = line.partition("#")
        if not code.strip():
            continue
        if not comment.strip():
            exec(code, namespace)
            continue
        text = comment.split("   ")[0].strip()
        tolerances = [10.0 ** -len(d) for d in re.findall(r"\d\.(\d+)", text)]
        value = eval(code, namespace)
        assert _agrees(value, ast.literal_eval(text), tolerances), f"{line}: got {value!r}"
        checked += 1
    assert checked == values
