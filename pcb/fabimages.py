"""Pictures of the board as the fab sees it: the Gerbers and drill files of the fab zip.

gerbonara (not KiCad) reads ``hormodular-fab.zip`` and draws each side as SVG (solder
mask, copper, silk, drills); headless Chromium rasterises the SVG, because gerbonara's
colouring uses SVG filters that simpler rasterisers drop.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import tempfile
import warnings
from pathlib import Path

from gerbonara import LayerStack

from hormodular.pcb.errors import PcbError

#: Seconds Chromium may take for one picture.
CHROMIUM_TIMEOUT_S = 120
#: Chromium's names on Debian and elsewhere.
CHROMIUM_NAMES = ("chromium", "chromium-browser", "google-chrome")


def _chromium() -> str:
    for name in CHROMIUM_NAMES:
        found = shutil.which(name)
        if found:
            return found
    raise PcbError("chromium not found; install it (scripts/install-system-deps.sh)")


def _svg(stack: LayerStack, side: str, size: int) -> str:
    svg = str(stack.to_pretty_svg(side=side, margin=1))
    # Pixel size instead of the board's millimetres, so the picture fills the window.
    pixels = f'width="{size}px" height="{size}px"'
    return re.sub(r'width="[^"]+" height="[^"]+"', pixels, svg, count=1)


def write_fab_images(
    archive: Path, out_dir: Path, *, size: int = 640, prefix: str = ""
) -> list[Path]:
    """Draw both sides of the board from ``archive`` into ``out_dir/{prefix}fab-{side}.png``.

    Raises:
        PcbError: gerbonara cannot read the zip or Chromium is missing or failed.
    """
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # see hormodular.pcb.fabcheck
            stack = LayerStack.open(archive)
    except (OSError, ValueError) as error:
        raise PcbError(f"gerbonara cannot read {archive.name}: {error}") from error
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    with tempfile.TemporaryDirectory(prefix="hormodular-fab-img-") as folder:
        for side in ("top", "bottom"):
            svg = Path(folder) / f"{side}.svg"
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # see hormodular.pcb.fabcheck
                svg.write_text(_svg(stack, side, size), encoding="utf-8")
            final = out_dir / f"{prefix}fab-{side}.png"
            fd, tmp_name = tempfile.mkstemp(prefix=".fab-", suffix=".png", dir=out_dir)
            os.close(fd)
            command = [
                _chromium(), "--headless=new", "--no-sandbox", "--disable-gpu",
                "--hide-scrollbars", f"--user-data-dir={folder}/profile",
                f"--window-size={size},{size}", f"--screenshot={tmp_name}", svg.as_uri(),
            ]  # fmt: skip
            try:
                result = subprocess.run(
                    command, capture_output=True, text=True, timeout=CHROMIUM_TIMEOUT_S, check=False
                )
                if result.returncode != 0 or Path(tmp_name).stat().st_size == 0:
                    raise PcbError(f"chromium could not draw {final.name}: {result.stderr[-500:]}")
                os.replace(tmp_name, final)
            except subprocess.TimeoutExpired as error:
                raise PcbError(f"chromium timed out drawing {final.name}") from error
            finally:
                Path(tmp_name).unlink(missing_ok=True)
            written.append(final)
    return written
