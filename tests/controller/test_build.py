"""The ``controller`` build stage: the bundled gait tables and the hormone pictures."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hormodular.controller.build import build


def test_build_writes_the_gait_tables_and_the_pictures(tmp_path: Path, reference_dir: Path) -> None:
    artifacts = build(tmp_path)
    assert {a.path for a in artifacts} == {
        *(tmp_path / "controller" / "gait-tables").iterdir(),
        tmp_path / "controller" / "hormones-thesis-flow.png",
        tmp_path / "controller" / "hormones-general-tripod.png",
    }
    for name in ("hormones-thesis-flow.png", "hormones-general-tripod.png"):
        picture = tmp_path / "controller" / name
        assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert picture.stat().st_size < 300_000
        # docs/ shows exactly what the build draws (refresh: copy from build/controller/).
        shown = Path(__file__).resolve().parents[2] / "docs" / "img" / name
        assert picture.read_bytes() == shown.read_bytes(), f"docs/img/{name} is stale"
    tables = tmp_path / "controller" / "gait-tables"
    assert sorted(p.name for p in tables.iterdir()) == [
        "frequencies.txt",
        "gait-MultiDof-11-2.txt",
        "gait-MultiDof-7-tripod.txt",
        "gait-MultiDof-9-quad.txt",
    ]
    # Each written table has a row for exactly the final module IDs of the original
    # project's table for that robot (its own text files; the gait values differ).
    original = reference_dir / "gait_tables"
    for robot in ("MultiDof-7-tripod", "MultiDof-9-quad", "MultiDof-11-2"):
        written = np.loadtxt(tables / f"gait-{robot}.txt", comments="#")
        expected = np.loadtxt(original / f"{robot.lower()}-gaittable.txt", comments="#")
        assert sorted(written[:, 0]) == sorted(expected[:, 0])
