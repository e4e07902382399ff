"""Print a page to PDF with headless Chromium (``chromium --headless --print-to-pdf``).

Chromium lays the page out with the page's print style sheet (``@page`` size A4, one
step per page) and waits for its images before printing.
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path

from hormodular.guide.errors import GuideError

#: Names the Chromium binary goes by (Debian: ``chromium``).
CHROMIUM_NAMES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")
#: Seconds Chromium may take to print.
PRINT_TIMEOUT_S = 180.0


def find_chromium() -> str:
    """The Chromium command.

    Raises:
        GuideError: no Chromium on PATH (the message names the Debian package).
    """
    for name in CHROMIUM_NAMES:
        found = shutil.which(name)
        if found:
            return found
    raise GuideError(
        "headless Chromium not found: install the Debian package chromium "
        "(apt-get install --no-install-recommends chromium, or scripts/install-system-deps.sh)"
    )


def print_to_pdf(chromium: str, page: Path, pdf: Path) -> Path:
    """Print the HTML file ``page`` to ``pdf``.

    Raises:
        GuideError: Chromium failed or wrote no PDF (its last output lines say why).
    """
    with tempfile.TemporaryDirectory(prefix="hormodular-chromium-") as profile:
        command = [
            chromium,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-component-update",
            "--no-first-run",
            f"--user-data-dir={profile}",
            "--no-pdf-header-footer",
            f"--print-to-pdf={pdf}",
            Path(page).resolve().as_uri(),
        ]
        try:
            done = subprocess.run(
                command, capture_output=True, text=True, timeout=PRINT_TIMEOUT_S, check=False
            )
        except subprocess.TimeoutExpired:
            raise GuideError(
                f"Chromium did not print within {PRINT_TIMEOUT_S:g} s", source=str(page)
            ) from None
    if done.returncode != 0 or not pdf.is_file() or pdf.stat().st_size == 0:
        tail = " ".join((done.stderr or done.stdout).strip().splitlines()[-3:])
        raise GuideError(
            f"Chromium could not print the page (exit {done.returncode}): {tail}",
            source=str(page),
        )
    return pdf
