"""Build stage ``controller``: the bundled gait tables, checked, and the hormone pictures.

Writes to ``out/controller/``: ``gait-tables/gait-<robot>.txt`` and
``gait-tables/frequencies.txt`` (after checking that each thesis configuration's final
IDs are exactly its table's rows) and the two pictures of docs/hormones.md.
"""

from __future__ import annotations

import json
from pathlib import Path

from hormodular.build import Artifact
from hormodular.controller.diagram import draw_general_example, draw_hormone_flow
from hormodular.controller.tables import bundled_frequency_table, bundled_gait_table
from hormodular.controller.tables_check import check_bundled_tables


def build(out: Path, *, json_lines: bool = False) -> list[Artifact]:
    """Check and write every bundled gait table; redraw the hormone pictures.

    A table whose rows are not its configuration's final IDs stops the build.
    """
    folder = out / "controller"
    artifacts = []
    for name, rows in check_bundled_tables().items():
        path = bundled_gait_table(name).write(folder / "gait-tables" / f"gait-{name}.txt")
        artifacts.append(Artifact(path, f"gait table {name}: {rows} rows = its final module IDs"))
        _progress(json_lines, table=name, path=path)
    path = bundled_frequency_table().write(folder / "gait-tables" / "frequencies.txt")
    artifacts.append(Artifact(path, "frequency table: configuration ID -> Hz"))
    flow = draw_hormone_flow(folder / "hormones-thesis-flow.png")
    general = draw_general_example(folder / "hormones-general-tripod.png")
    artifacts += [
        Artifact(flow, "thesis hormone flow picture (docs/img/hormones-thesis-flow.png)"),
        Artifact(general, "general protocol picture (docs/img/hormones-general-tripod.png)"),
    ]
    return artifacts


def _progress(json_lines: bool, **fields: object) -> None:
    if json_lines:
        print(
            json.dumps({"stage": "controller", **{k: str(v) for k, v in fields.items()}}),
            flush=True,
        )
