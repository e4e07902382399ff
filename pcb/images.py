"""The documentation pictures of the board (``docs/img/pcb-*.png``).

KiCad's renders (``pcb-top.png``, ``pcb-bottom.png``) and the same sides drawn by gerbonara
from the fab package's Gerbers and drill files (``pcb-fab-top.png``, ``pcb-fab-bottom.png``).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from hormodular.pcb.errors import PcbError
from hormodular.pcb.fab import ZIP_NAME, write_fab_package
from hormodular.pcb.fabimages import write_fab_images
from hormodular.pcb.kicad import run_kicad
from hormodular.pcb.project import PROJECT_DIR, project_files

#: Largest documentation picture the repository accepts.
MAX_IMAGE_BYTES = 300 * 1024


def write_doc_images(
    out_dir: Path, *, size: int = 640, project_dir: Path = PROJECT_DIR
) -> list[Path]:
    """Render both sides with KiCad (``pcb-{side}.png``) and from the Gerbers (``pcb-fab-*``).

    Raises:
        PcbError: the render failed or came out larger than 300 KB.
    """
    out_dir.mkdir(parents=True, exist_ok=True)
    board = project_files(project_dir)["pcb"]
    written = []
    for side in ("top", "bottom"):
        final = out_dir / f"pcb-{side}.png"
        fd, tmp_name = tempfile.mkstemp(prefix=".pcb-", suffix=".png", dir=out_dir)
        os.close(fd)
        tmp = Path(tmp_name)
        try:
            result = run_kicad(
                ["pcb", "render", "--side", side, "-w", str(size), "-h", str(size),
                 "--background", "opaque", "-o", str(tmp), str(board)]
            )  # fmt: skip
            if result.returncode != 0 or tmp.stat().st_size == 0:
                raise PcbError(f"render failed: {result.stderr.strip()}", source=str(board))
            if tmp.stat().st_size > MAX_IMAGE_BYTES:
                raise PcbError(f"{final.name} is {tmp.stat().st_size} bytes, over 300 KB")
            os.replace(tmp, final)
        finally:
            tmp.unlink(missing_ok=True)
        written.append(final)
    with tempfile.TemporaryDirectory(prefix="hormodular-fab-") as folder:
        files = project_files(project_dir)
        write_fab_package(files["pcb"], files["sch"], Path(folder))
        for path in write_fab_images(Path(folder) / ZIP_NAME, out_dir, size=size, prefix="pcb-"):
            if path.stat().st_size > MAX_IMAGE_BYTES:
                path.unlink()
                raise PcbError(f"{path.name} is over 300 KB")
            written.append(path)
    return written
