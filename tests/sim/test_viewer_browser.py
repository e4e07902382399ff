"""The 3-D replay page in a real headless Chromium (SwiftShader WebGL), opened from file://.

Set ``HORMODULAR_SCREENSHOT_DIR=docs/img`` to also save the documentation screenshot.
"""

from __future__ import annotations

import base64
import io
import os
import time
import warnings
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.support.select import Select
from selenium.webdriver.support.ui import WebDriverWait

from hormodular.robots import load_robot
from hormodular.sim.bullet import SimulatedRobot
from hormodular.sim.episode import cached_simulated_robot, evaluate_gait
from hormodular.sim.gaits import default_gait
from hormodular.sim.viewer import viewer_model, write_viewer_page

pytestmark = pytest.mark.slow

ROBOT = "MultiDof-7-tripod"
SECONDS = 3.0


@pytest.fixture(scope="module")
def page(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, np.ndarray]]:
    """A replay page of the tripod's default gait and PyBullet's link frames at its end."""
    robot = load_robot(ROBOT)
    _, table, frequency = default_gait(robot)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        episode = evaluate_gait(robot, table, frequency, time_s=SECONDS, record_fps=25)
    sim = cached_simulated_robot(robot, engine="bullet", servo="futaba3003s", settings=None)
    assert isinstance(sim, SimulatedRobot)
    p, client, body = sim._p, sim.client, sim.body
    frames = {}
    for j in range(p.getNumJoints(body, physicsClientId=client)):
        name = p.getJointInfo(body, j, physicsClientId=client)[12].decode()
        state = p.getLinkState(body, j, computeForwardKinematics=1, physicsClientId=client)
        frames[name] = np.asarray(state[4])
    out = tmp_path_factory.mktemp("viewer") / "tripod"
    index = write_viewer_page(out, viewer_model(robot), episode.recording)
    return index, frames


def _canvas(driver) -> np.ndarray:
    """(h, w, 3) uint8 of the viewer's canvas as drawn now."""
    url = driver.execute_script(
        "const v = window.hormodularViewer; v.render();"
        "return v.renderer.domElement.toDataURL('image/png');"
    )
    data = base64.b64decode(url.split(",", 1)[1])
    return np.asarray(Image.open(io.BytesIO(data)).convert("RGB"))


def _robot_pixels(image: np.ndarray) -> np.ndarray:
    """Mask of the robot's colours: orange upper halves, near-black lower halves."""
    r, g, b = (image[..., k].astype(int) for k in range(3))
    orange = (r > 150) & (g > 40) & (g < 170) & (b < 90)
    dark = (r < 80) & (g < 80) & (b < 80)
    return orange | dark


def _hover_robot(driver, wait: WebDriverWait):
    """Move the pointer onto a robot pixel; return the tooltip once it shows."""
    image = _canvas(driver)
    ys, xs = np.nonzero(_robot_pixels(image))
    pick = len(xs) // 2
    canvas = driver.find_element(By.CSS_SELECTOR, ".hv-stage canvas")
    scale = image.shape[1] / canvas.size["width"]
    dx = xs[pick] / scale - canvas.size["width"] / 2
    dy = ys[pick] / scale - canvas.size["height"] / 2
    ActionChains(driver).move_to_element_with_offset(canvas, int(dx), int(dy)).perform()
    tooltip = driver.find_element(By.CSS_SELECTOR, ".hv-tooltip")
    wait.until(lambda d: tooltip.is_displayed())
    return tooltip


def _console_errors(driver) -> list[dict]:
    return [entry for entry in driver.get_log("browser") if entry["level"] == "SEVERE"]


def test_the_page_replays_the_robot_from_file_url(page, webgl_browser) -> None:
    index, pybullet_frames = page
    driver = webgl_browser(960, 640)
    driver.get(index.as_uri())
    wait = WebDriverWait(driver, 60)
    wait.until(lambda d: d.execute_script("return document.querySelector('#viewer').dataset.ready"))
    assert _console_errors(driver) == []
    driver.execute_script("window.hormodularViewer.pause(); window.hormodularViewer.setTime(0.5)")
    first = _canvas(driver)
    background = np.array([0xEE, 0xF2, 0xF6])
    assert (np.abs(first.astype(int) - background).sum(axis=2) < 6).mean() > 0.3  # mostly sky
    robot_share = _robot_pixels(first).mean()
    assert robot_share > 0.01, f"only {robot_share:.2%} of the canvas is robot"

    driver.execute_script("window.hormodularViewer.setTime(2.5)")
    second = _canvas(driver)
    changed = (np.abs(first.astype(int) - second.astype(int)).sum(axis=2) > 40).mean()
    assert changed > 0.005, f"only {changed:.2%} of the pixels changed between 0.5 s and 2.5 s"

    # The end of the replay puts every body where PyBullet had it.
    script = (
        "const v = window.hormodularViewer; v.setTime(v.duration);"
        "return [v.model.bodies.map(b => `m${b.module}_${b.half}`), v.bodyWorldPositions()];"
    )
    names, positions = driver.execute_script(script)
    shown = dict(zip(names, np.asarray(positions), strict=True))
    assert pybullet_frames and set(pybullet_frames) <= set(shown)
    for name, frame in pybullet_frames.items():
        assert np.allclose(shown[name], frame, atol=1e-4), (name, shown[name], frame)

    # Scrubbing with the mouse: a click at 80 % of the slider jumps there and moves the robot.
    driver.execute_script("window.hormodularViewer.setTime(0)")
    before = np.asarray(
        driver.execute_script("return window.hormodularViewer.bodyWorldPositions()")
    )
    scrubber = driver.find_element(By.CSS_SELECTOR, ".hv-scrub")
    width = scrubber.size["width"]
    ActionChains(driver).move_to_element_with_offset(
        scrubber, int(0.3 * width), 0
    ).click().perform()
    t = driver.execute_script("return window.hormodularViewer.time")
    assert 0.65 * SECONDS < t < 0.95 * SECONDS
    assert driver.find_element(By.CSS_SELECTOR, ".hv-play").text == "Play"  # scrubbing pauses
    after = np.asarray(driver.execute_script("return window.hormodularViewer.bodyWorldPositions()"))
    assert np.abs(after - before).max() > 0.005
    time.sleep(0.3)
    assert driver.execute_script("return window.hormodularViewer.time") == t  # paused

    # Play at 2x: the clock runs (loops at the end); pause stops it.
    Select(driver.find_element(By.CSS_SELECTOR, ".hv-speed")).select_by_value("2")
    driver.execute_script("window.hormodularViewer.setTime(0)")
    driver.find_element(By.CSS_SELECTOR, ".hv-play").click()
    start = time.monotonic()
    wait.until(lambda d: d.execute_script("return window.hormodularViewer.time") > 0.5)
    assert time.monotonic() - start < 0.5 / 2 + 5  # at 2x, 0.25 s of wall time (slack: load)
    assert driver.execute_script("return window.hormodularViewer.speed") == 2

    # Hovering a module names it.
    driver.find_element(By.CSS_SELECTOR, ".hv-play").click()  # pause
    tooltip = _hover_robot(driver, wait)
    assert tooltip.text.startswith("module ") and "half" in tooltip.text
    module = int(tooltip.text.split()[1])
    assert 0 <= module < 7
    assert _console_errors(driver) == []

    # Narrow and wide windows: the page never scrolls sideways, the canvas fills it.
    for width in (800, 1280):
        driver.set_window_size(width, 760)
        inner = driver.execute_script("return window.innerWidth")
        overflow = driver.execute_script(
            "const e = document.scrollingElement; return e.scrollWidth - e.clientWidth"
        )
        assert overflow <= 0, (width, overflow)
        canvas = driver.find_element(By.CSS_SELECTOR, ".hv-stage canvas")
        assert canvas.size["width"] > 0.9 * (inner - 40) and canvas.size["height"] > 300
        controls = driver.find_element(By.CSS_SELECTOR, ".hv-controls")
        assert controls.rect["x"] + controls.rect["width"] <= inner

    shots = os.environ.get("HORMODULAR_SCREENSHOT_DIR")
    if shots:
        driver.set_window_size(1000, 640)
        driver.execute_script("window.hormodularViewer.setTime(1.6)")
        time.sleep(0.5)  # the resize is observed and drawn
        _hover_robot(driver, wait)
        time.sleep(0.5)
        driver.save_screenshot(str(Path(shots) / "viewer-tripod.png"))
