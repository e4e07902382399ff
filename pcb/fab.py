"""The board house's package: Gerbers, drill, job file, IPC-D-356, placement and BOM.

:func:`write_fab_package` runs KiKit's JLCPCB preset on KiCad's ``pcbnew`` in a child
process (:mod:`hormodular.pcb.fabjob`), ``kicad-cli pcb export ipcd356`` for the netlist
and zips the layers a board house asks for into ``hormodular-fab.zip``.

One coordinate frame for every file: millimetres from the board centre (the board file's
drill/aux origin), x to the right and y up as seen from the top. Gerbers, Excellon files,
the IPC-D-356 netlist, ``pos.csv`` and the STEP model all use it.
"""

from __future__ import annotations

import logging
import os
import subprocess
import sys
import zipfile
from pathlib import Path

from hormodular.pcb.errors import PcbError
from hormodular.pcb.kicad import run_kicad
from hormodular.pcb.project import PROJECT_NAME, pcbnew_python_path

log = logging.getLogger("hormodular.pcb")

ZIP_NAME = f"{PROJECT_NAME}-fab.zip"
IPC_NAME = f"{PROJECT_NAME}.ipc"
#: Fixed time stamp of the zip entries, so the archive depends only on the files.
ZIP_DATE = (2014, 6, 13, 0, 0, 0)
#: Seconds the KiKit child process may take.
FAB_TIMEOUT_S = 300


def _describe(name: str) -> str:
    if name.endswith(".gbrjob"):
        return "Gerber job file"
    if name.endswith(".drl"):
        return "Excellon drill file (" + ("non-plated" if "NPTH" in name else "plated") + ")"
    if "drl_map" in name:
        return "drill map (Gerber)"
    if name.endswith(".rpt"):
        return "drill report"
    return "Gerber layer"


def _run_kikit(board: Path, schematic: Path, out: Path) -> None:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(
        [str(pcbnew_python_path()), *filter(None, [env.get("PYTHONPATH")])]
    )
    env.pop("DISPLAY", None)  # KiCad's plotter needs no GUI; keep wx from looking for one
    command = [sys.executable, "-m", "hormodular.pcb.fabjob", str(board), str(schematic), str(out)]
    log.info("running %s", " ".join(command))
    try:
        result = subprocess.run(
            command, env=env, capture_output=True, text=True, timeout=FAB_TIMEOUT_S, check=False
        )
    except subprocess.TimeoutExpired as error:
        raise PcbError(f"KiKit fab export timed out after {FAB_TIMEOUT_S} s") from error
    if result.returncode != 0:
        message = f"KiKit fab export failed: {result.stderr.strip()[-2000:]}"
        raise PcbError(message, source=str(board))


def _zip(out: Path, members: list[Path]) -> Path:
    archive = out / ZIP_NAME
    with zipfile.ZipFile(archive, "w", compression=zipfile.ZIP_DEFLATED) as bundle:
        for path in sorted(members, key=lambda p: p.name):
            info = zipfile.ZipInfo(path.name, date_time=ZIP_DATE)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            bundle.writestr(info, path.read_bytes())
    return archive


def write_fab_package(board: Path, schematic: Path, out: Path) -> list[tuple[Path, str]]:
    """Write the fab package of ``board`` into the (new or empty) folder ``out``.

    Returns:
        ``(path, description)`` of every file written, the zip first.

    Raises:
        PcbError: KiKit or kicad-cli failed.
    """
    out.mkdir(parents=True, exist_ok=True)
    _run_kikit(board, schematic, out)
    ipc = out / IPC_NAME
    result = run_kicad(["pcb", "export", "ipcd356", "-o", str(ipc), str(board)])
    if result.returncode != 0 or not ipc.is_file():
        raise PcbError(f"kicad-cli IPC-D-356 export failed: {result.stderr.strip()}")
    gerbers = sorted((out / "gerber").iterdir())
    # The board house gets the layers, the drill files and the job file, plus the netlist
    # for its electrical test; the drill maps and report stay beside the zip for people.
    members = [p for p in gerbers if "drl_map" not in p.name and p.suffix != ".rpt"]
    archive = _zip(out, [*members, ipc])
    files = [(archive, "fab package for the board house (Gerber, Excellon, job, IPC-D-356)")]
    files.append((ipc, "IPC-D-356 netlist (electrical test)"))
    files.append((out / "pos.csv", "pick-and-place (mm from the board centre, y up)"))
    files.append((out / "bom.csv", "assembly BOM (grouped, with MPN)"))
    files.extend((path, _describe(path.name)) for path in gerbers)
    return files
