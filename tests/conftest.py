"""Shared pytest setup: where the reference data and a prebuilt artifact folder live."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import pytest

REPO = Path(__file__).resolve().parents[1]


def _find_shared() -> Path:
    """``shared/`` beside the clone (CI), or beside any parent folder (a git worktree)."""
    for folder in REPO.parents:
        candidate = folder / "shared"
        if (candidate / "reference").is_dir():
            return candidate
    return REPO.parent / "shared"


SHARED = _find_shared()
REFERENCE = SHARED / "reference" / "hormodular"


@pytest.fixture(scope="session")
def reference_dir() -> Path:
    """The original project's data files (``../shared/reference/hormodular``)."""
    if not REFERENCE.is_dir():
        pytest.fail(f"reference data missing at {REFERENCE}")
    return REFERENCE


@pytest.fixture(scope="session")
def build_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The folder ``make test`` built every artifact into, or a fresh one."""
    given = os.environ.get("HORMODULAR_BUILD_DIR")
    if given:
        return Path(given)
    return tmp_path_factory.mktemp("build")


CHROMIUM = Path("/usr/bin/chromium")
CHROMEDRIVER = Path("/usr/bin/chromedriver")


@pytest.fixture
def webgl_browser(tmp_path: Path):
    """Factory of headless Chromiums with SwiftShader WebGL: ``webgl_browser(width, height)``.

    Each has a fresh profile and keeps the console log (``driver.get_log("browser")``);
    ``downloads=FOLDER`` saves downloads there without asking. All are closed after the test.
    """
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    if not (CHROMIUM.exists() and CHROMEDRIVER.exists()):
        pytest.fail("Debian's chromium and chromium-driver are needed")
    drivers: list[Any] = []

    def make(width: int = 1280, height: int = 900, *, downloads: Path | None = None):
        options = webdriver.ChromeOptions()
        options.binary_location = str(CHROMIUM)
        for flag in (
            "--headless",
            "--no-sandbox",
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-first-run",
            f"--user-data-dir={tmp_path / f'profile-{len(drivers)}'}",
            f"--window-size={width},{height}",
            # offline, as on a robot's laptop: only loopback resolves, so no page may need a CDN
            "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1",
        ):
            options.add_argument(flag)
        options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
        if downloads is not None:
            prefs = {
                "download.default_directory": str(downloads),
                "download.prompt_for_download": False,
            }
            options.add_experimental_option("prefs", prefs)
        driver = webdriver.Chrome(service=Service(str(CHROMEDRIVER)), options=options)
        drivers.append(driver)
        return driver

    yield make
    for driver in drivers:
        driver.quit()
