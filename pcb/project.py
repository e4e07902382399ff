"""Write the KiCad 9 project (``pcb/project/``) from the circuit description.

``hormodular pcb generate`` calls :func:`generate`; the result is committed (small text
files) so ``hormodular pcb build`` only runs kicad-cli. The layout step runs KiCad's
``pcbnew`` Python module in a child process (see :mod:`hormodular.pcb.layout`).
"""

from __future__ import annotations

import json
import logging
import os
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

from hormodular.fileio import write_text_atomic
from hormodular.pcb.circuit import DEFAULT_TRACK_WIDTH_MM, Circuit, load_circuit
from hormodular.pcb.errors import PcbError
from hormodular.pcb.library import check_pins, write_project_library
from hormodular.pcb.outline import COPPER_EDGE_CLEARANCE_MM, board_outline
from hormodular.pcb.schematic import schematic, stable_uuid
from hormodular.pcb.silkscreen import TEXT_HEIGHT_MM as SILK_TEXT_HEIGHT_MM
from hormodular.pcb.silkscreen import TEXT_STROKE_MM as SILK_TEXT_STROKE_MM

log = logging.getLogger("hormodular.pcb")

PROJECT_NAME = "hormodular"
PROJECT_DIR = Path(__file__).resolve().parent / "project"
#: Where Debian's KiCad installs the ``pcbnew`` Python module.
PCBNEW_DIRS = ("/usr/lib/python3/dist-packages", "/usr/lib/kicad/lib/python3/dist-packages")


def project_files(project_dir: Path = PROJECT_DIR) -> dict[str, Path]:
    """The project's main files by kind: ``pro``, ``sch``, ``pcb``, ``dru`` (design rules)."""
    return {
        "pro": project_dir / f"{PROJECT_NAME}.kicad_pro",
        "sch": project_dir / f"{PROJECT_NAME}.kicad_sch",
        "pcb": project_dir / f"{PROJECT_NAME}.kicad_pcb",
        "dru": project_dir / f"{PROJECT_NAME}.kicad_dru",
    }


def project_settings(circuit: Circuit) -> dict[str, Any]:
    """The ``.kicad_pro`` content: design rules and net classes of the board."""
    classes = [
        {
            "name": "Default",
            "clearance": 0.2,
            "track_width": DEFAULT_TRACK_WIDTH_MM,
            "via_diameter": 0.6,
            "via_drill": 0.3,
            "wire_width": 6,
            "bus_width": 12,
            "line_style": 0,
            "schematic_color": "rgba(0, 0, 0, 0.000)",
            "pcb_color": "rgba(0, 0, 0, 0.000)",
            "priority": 2147483647,
        }
    ]
    assignments = []
    for priority, net_class in enumerate(circuit.net_classes):
        classes.append(
            {**classes[0], "name": net_class.name, "track_width": net_class.width_mm,
             "priority": priority}
        )  # fmt: skip
        assignments += [{"netclass": net_class.name, "pattern": net} for net in net_class.nets]
    return {
        "board": {
            "design_settings": {
                "defaults": {"board_outline_line_width": 0.1, "copper_line_width": 0.2},
                "rules": {
                    "min_clearance": 0.2,
                    "min_track_width": 0.2,
                    "min_via_diameter": 0.5,
                    "min_via_annular_width": 0.1,
                    "min_through_hole_diameter": 0.3,
                    "min_hole_clearance": 0.25,
                    "min_hole_to_hole": 0.25,
                    "min_copper_edge_clearance": COPPER_EDGE_CLEARANCE_MM,
                    "solder_mask_to_copper_clearance": 0.0,
                    "min_silk_clearance": 0.0,
                },
                "track_widths": [
                    0.0,
                    DEFAULT_TRACK_WIDTH_MM,
                    *sorted({c.width_mm for c in circuit.net_classes}),
                ],
                "via_dimensions": [
                    {"diameter": 0.0, "drill": 0.0},
                    {"diameter": 0.6, "drill": 0.3},
                ],
            }
        },
        "boards": [],
        "libraries": {"pinned_footprint_libs": [], "pinned_symbol_libs": []},
        "meta": {"filename": f"{PROJECT_NAME}.kicad_pro", "version": 3},
        "net_settings": {
            "classes": classes,
            "meta": {"version": 4},
            "netclass_assignments": None,
            "netclass_patterns": assignments,
        },
        "pcbnew": {"page_layout_descr_file": ""},
        "schematic": {"legacy_lib_dir": "", "legacy_lib_list": []},
        "sheets": [[stable_uuid("root", circuit.name), "Root"]],
        "text_variables": {},
    }


def design_rules(circuit: Circuit, *, hole_diameter_mm: float) -> str:
    """The ``.kicad_dru`` custom rules: what ``kicad-cli pcb drc`` enforces beyond defaults.

    One minimum-width rule per net class (its IPC-2221 width), a hole-to-copper clearance
    that keeps every copper item of any net out of the mounting-hole keepout, a courtyard
    rule (parts may touch, never overlap) and the silkscreen text size.
    """
    electrical = circuit.electrical
    lines = ["(version 1)"]
    for c in circuit.net_classes:
        lines += [
            f'(rule "{c.name} minimum width"',
            f"  # {c.current_a:g} A design current, {electrical.copper_oz:g} oz copper: IPC-2221 "
            f"{c.ipc_width_mm:.2f} mm for {electrical.max_temperature_rise_c:g} C rise",
            f"  (condition \"A.NetClass == '{c.name}'\")",
            f"  (constraint track_width (min {c.width_mm:g}mm)))",
        ]
    keepout_gap = electrical.mounting_hole_keepout_mm / 2 - hole_diameter_mm / 2
    lines += [
        '(rule "mounting hole keepout"',
        f"  # no copper of any net within {electrical.mounting_hole_keepout_mm:g} mm "
        "diameter of a screw hole (M3 head and washer)",
        "  (condition \"A.Pad_Type == 'NPTH, mechanical'\")",
        f"  (constraint hole_clearance (min {keepout_gap:g}mm)))",
        '(rule "courtyards"',
        "  (constraint courtyard_clearance (min 0mm)))",
    ]
    for layer in ("F.Silkscreen", "B.Silkscreen"):
        lines += [
            f'(rule "{layer} text size"',
            "  # the common fab minimum for legible silkscreen",
            f'  (layer "{layer}")',
            f"  (constraint text_height (min {SILK_TEXT_HEIGHT_MM:g}mm))",
            f"  (constraint text_thickness (min {SILK_TEXT_STROKE_MM:g}mm)))",
        ]
    return "\n".join(lines) + "\n"


def write_schematic_side(circuit: Circuit, project_dir: Path) -> None:
    """Library, library tables, project file and schematic (everything but the board)."""
    project_dir.mkdir(parents=True, exist_ok=True)
    check_pins(circuit)
    outline = board_outline()
    write_project_library(circuit, project_dir, hole_diameter_mm=outline.hole_diameter_mm)
    files = project_files(project_dir)
    write_text_atomic(files["pro"], json.dumps(project_settings(circuit), indent=2) + "\n")
    write_text_atomic(files["sch"], schematic(circuit, project=PROJECT_NAME))
    write_text_atomic(
        files["dru"], design_rules(circuit, hole_diameter_mm=outline.hole_diameter_mm)
    )


def pcbnew_python_path() -> Path:
    """A folder holding only KiCad's ``pcbnew`` module, to put on a child's ``PYTHONPATH``.

    Only ``pcbnew`` is exposed (not all of Debian's dist-packages) so the child keeps this
    environment's numpy.

    Raises:
        PcbError: KiCad's Python module is not installed.
    """
    for folder in PCBNEW_DIRS:
        module = Path(folder) / "pcbnew.py"
        binaries = sorted(Path(folder).glob("_pcbnew*.so"))
        if module.is_file() and binaries:
            shim = Path(tempfile.gettempdir()) / f"hormodular-pcbnew-{os.getuid()}"
            shim.mkdir(exist_ok=True)
            for source in (module, *binaries):
                link = shim / source.name
                if not link.exists():
                    try:
                        link.symlink_to(source)
                    except FileExistsError:  # another process made it meanwhile
                        pass
            return shim
    raise PcbError("KiCad's Python module pcbnew not found (install kicad 9)")


def generate(project_dir: Path = PROJECT_DIR, *, circuit: Circuit | None = None) -> dict[str, Path]:
    """Regenerate the whole project (library, schematic, routed board) into ``project_dir``.

    Raises:
        PcbError: the circuit is inconsistent or the layout could not be routed.
    """
    circuit = circuit or load_circuit()
    write_schematic_side(circuit, project_dir)
    files = project_files(project_dir)
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(
        [str(pcbnew_python_path()), *filter(None, [env.get("PYTHONPATH")])]
    )
    command = [sys.executable, "-m", "hormodular.pcb.layout", str(files["pcb"])]
    log.info("running %s", " ".join(command))
    result = subprocess.run(command, env=env, capture_output=True, text=True, check=False)
    if result.returncode != 0:
        raise PcbError(f"layout failed: {result.stderr.strip()[-2000:]}", source=str(files["pcb"]))
    if result.stderr.strip():
        log.info("%s", result.stderr.strip())
    # pcbnew rewrites the project file and adds local view settings when it saves: put the
    # generated settings back and drop the per-user file.
    (project_dir / f"{PROJECT_NAME}.kicad_prl").unlink(missing_ok=True)
    write_text_atomic(files["pro"], json.dumps(project_settings(circuit), indent=2) + "\n")
    return files
