"""The tripod's build guide in a real headless Chromium, and its PDF read with pypdf.

The page comes from ``hormodular build``'s guide stage when ``HORMODULAR_BUILD_DIR``
holds one, else it is written here (CAD estimates, no slicing). Set
``HORMODULAR_SCREENSHOT_DIR=docs/img`` to also save the documentation screenshots.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from urllib.parse import unquote, urlparse

import pytest
from pypdf import PdfReader
from selenium.webdriver.common.by import By

from hormodular.robots import load_robot

pytestmark = pytest.mark.slow

ROBOT = "MultiDof-7-tripod"
#: A4 with the page's @page margins (14 mm sides, 14 mm top, 16 mm bottom), CSS px.
PX_PER_MM = 96 / 25.4
CONTENT_W_PX = (210 - 2 * 14) * PX_PER_MM
CONTENT_H_PX = (297 - 14 - 16) * PX_PER_MM


@pytest.fixture(scope="module")
def guide(build_dir: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The guide folder of the tripod."""
    built = build_dir / "guide" / ROBOT
    if (built / "index.html").is_file() and (built / "guide.pdf").is_file():
        return built
    from hormodular.cad import load_pcb, load_servo
    from hormodular.guide.writer import write_guide

    servo = load_servo("futaba3003s")
    out = tmp_path_factory.mktemp("guide") / ROBOT
    write_guide(ROBOT, servo, load_pcb(servo.default_pcb), out, slice_parts=False)
    return out


def _console_errors(driver) -> list[dict]:
    return [entry for entry in driver.get_log("browser") if entry["level"] == "SEVERE"]


def _local_target(guide: Path, url: str) -> Path | None:
    """The file a ``file://`` URL of the page names (None for an in-page anchor)."""
    parsed = urlparse(url)
    assert parsed.scheme == "file", f"the guide links outside its folder: {url}"
    path = Path(unquote(parsed.path))
    if path == (guide / "index.html").resolve() and parsed.fragment:
        return None
    return path


def test_the_guide_has_a_step_per_connection_and_everything_resolves(guide, webgl_browser):
    robot = load_robot(ROBOT)
    driver = webgl_browser(1280, 900)
    driver.get((guide / "index.html").resolve().as_uri())
    steps = driver.find_elements(By.CSS_SELECTOR, "section.step")
    connections = driver.find_elements(By.CSS_SELECTOR, "section.step[data-kind=connection]")
    assert len(connections) == len(robot.links) == 6
    headings = [s.find_element(By.TAG_NAME, "h2").text for s in steps]
    assert headings == [h for h in headings if h.startswith("Step ")]
    assert [int(h.split()[1].rstrip(".")) for h in headings] == list(range(1, len(steps) + 1))
    # Each connection names its two modules, and each new module is one not seen before.
    seen = {0}
    for section in connections:
        title = section.find_element(By.TAG_NAME, "h2").text  # "Step 5. Join module 2 to module 0"
        child, parent = int(title.split()[-4]), int(title.split()[-1])
        assert parent in seen and child not in seen, title
        seen.add(child)
        assert section.find_elements(By.TAG_NAME, "img"), title
        assert "×" in section.text  # a screw count
    assert seen == set(range(7))
    for kind in ("print", "buy", "tools", "module", "wiring", "firmware", "run"):
        assert driver.find_elements(By.CSS_SELECTOR, f"section.step[data-kind={kind}]"), kind

    # Every picture loaded, every link leads to something.
    images = driver.execute_script(
        "return [...document.images].map(i => [i.currentSrc, i.complete, i.naturalWidth])"
    )
    assert len(images) >= 2 + len(robot.links)
    for src, complete, width in images:
        assert complete and width > 0, src
        assert _local_target(guide, src).is_file(), src
    links = driver.execute_script("return [...document.links].map(a => a.href)")
    assert links
    for href in links:
        target = _local_target(guide, href)
        if target is None:
            fragment = urlparse(href).fragment
            assert driver.find_elements(By.ID, fragment), href
        else:
            assert target.is_file() and target.stat().st_size > 0, href
    assert _console_errors(driver) == []

    # Wide and narrow windows: nothing scrolls sideways, no step sticks out.
    for width in (1280, 800):
        driver.set_window_size(width, 900)
        inner = driver.execute_script("return document.documentElement.clientWidth")
        overflow = driver.execute_script(
            "const e = document.scrollingElement; return e.scrollWidth - e.clientWidth"
        )
        assert overflow <= 0, (width, overflow)
        for section in driver.find_elements(By.CSS_SELECTOR, "section.step, section.step img"):
            rect = section.rect
            assert rect["x"] >= 0 and rect["x"] + rect["width"] <= inner + 0.5, (width, rect)
    shots = os.environ.get("HORMODULAR_SCREENSHOT_DIR")
    if shots:
        driver.set_window_size(1100, 1000)
        step = driver.find_element(By.ID, "connection-5")
        driver.execute_script("arguments[0].scrollIntoView()", step)
        driver.save_screenshot(str(Path(shots) / "guide-step.png"))
        driver.execute_script("window.scrollTo(0, 0)")
        driver.save_screenshot(str(Path(shots) / "guide-cover.png"))


def test_the_pdf_has_the_pages_the_print_layout_makes(guide, webgl_browser):
    # Lay the page out as print media at the A4 content width and count the pages each
    # block (the cover, then every step, each starting a page) needs; pypdf reads the PDF.
    driver = webgl_browser(800, 900)
    driver.get((guide / "index.html").resolve().as_uri())
    driver.execute_cdp_cmd("Emulation.setEmulatedMedia", {"media": "print"})
    driver.execute_cdp_cmd(
        "Emulation.setDeviceMetricsOverride",
        {
            "width": round(CONTENT_W_PX),
            "height": round(CONTENT_H_PX),
            "deviceScaleFactor": 1,
            "mobile": False,
        },
    )
    blocks = driver.execute_script(
        "return [...document.querySelectorAll('header.cover, section.step')].map(b => {"
        "  const r = b.getBoundingClientRect();"
        "  const h = b.querySelector('h1, h2').textContent;"
        "  return [h, r.height]; })"
    )
    expected = sum(math.ceil(height / CONTENT_H_PX) for _, height in blocks)
    reader = PdfReader(guide / "guide.pdf")
    assert len(reader.pages) == expected
    for page in reader.pages:
        box = page.mediabox
        assert abs(float(box.width) - 595.3) < 1 and abs(float(box.height) - 841.9) < 1  # A4
    if expected == len(blocks):  # one page per block: each page starts with its heading
        texts = [page.extract_text() for page in reader.pages]
        for (heading, _), text in zip(blocks, texts, strict=True):
            first = text.strip().splitlines()[0]
            assert first.replace("ﬁ", "fi") == heading, (first, heading)
    # The steps are laid out to fit a page each; a step that spills over is a layout bug.
    assert all(height <= CONTENT_H_PX for _, height in blocks), blocks
