"""The dashboard's 3-D replay of the best gait and its layout, in headless Chromium (WebGL).

Set ``HORMODULAR_SCREENSHOT_DIR=docs/img`` to also save the documentation screenshots.
"""

from __future__ import annotations

import base64
import functools
import io
import os
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image
from selenium.common.exceptions import StaleElementReferenceException
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import WebDriverWait

from .test_service_runs import ServiceProcess

pytestmark = pytest.mark.slow

#: Run ids are 12 hex digits; robot names up to "MultiDof-11-2"; the longest status.
LONG_ROBOT = "MultiDof-11-2"


def _robot_share(driver) -> float:
    """Share of the 3-D panel's canvas in the robot's colours (orange and near-black)."""
    url = driver.execute_script(
        "const v = window.dashboardViewer(); v.render();"
        "return v.renderer.domElement.toDataURL('image/png');"
    )
    image = np.asarray(
        Image.open(io.BytesIO(base64.b64decode(url.split(",", 1)[1]))).convert("RGB")
    ).astype(int)
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    orange = (r > 150) & (g > 40) & (g < 170) & (b < 90)
    dark = (r < 80) & (g < 80) & (b < 80)
    return float((orange | dark).mean())


def _overflow(driver) -> dict[str, float]:
    """How far the runs table and the page stick out of their boxes (px; <= 0 is fine)."""
    script = """
      const table = document.querySelector('#runs');
      const card = document.querySelector('#left');
      const style = getComputedStyle(card);
      const inner = card.getBoundingClientRect().right - parseFloat(style.paddingRight);
      const page = document.scrollingElement;
      const cells = [...table.querySelectorAll('tbody td')];
      return {
        table: table.getBoundingClientRect().right - inner,
        scroll: table.parentElement.scrollWidth - table.parentElement.clientWidth,
        page: page.scrollWidth - page.clientWidth,
        best: Math.max(...cells.filter((c, i) => i % 6 === 5)
          .map(c => c.getBoundingClientRect().right - inner)),
        clipped: cells.filter((c, i) => i % 6 !== 0 && c.scrollWidth > c.clientWidth + 1)
          .map(c => `${c.textContent} ${c.scrollWidth}>${c.clientWidth}`),
      };
    """
    return driver.execute_script(script)


def test_the_best_gait_replays_in_3d_and_the_runs_table_fits(webgl_browser, tmp_path) -> None:
    # Two workers and two concurrent runs (ServiceProcess's defaults).
    service = ServiceProcess(f"sqlite:///{tmp_path / 'runs.db'}", tmp_path / "service.log")
    try:
        runs = []
        for robot in ("MultiDof-7-tripod", LONG_ROBOT):
            body = {"robot": robot, "population": 4, "generations": 1, "time_s": 1.5, "seed": 3}
            response = service.client.post("/api/runs", json=body)
            assert response.status_code in (200, 201), response.text
            runs.append(response.json()["id"])
        wait_api = WebDriverWait(None, 600, poll_frequency=0.5)
        wait_api.until(
            lambda _: all(
                service.client.get(f"/api/runs/{r}").json()["status"] == "done" for r in runs
            )
        )
        best = service.client.get(f"/api/runs/{runs[0]}/best").json()
        assert best["has_replay"]
        replay = service.client.get(f"/api/runs/{runs[0]}/replay").json()
        recording = replay["recording"]
        assert recording["robot"] == "MultiDof-7-tripod" and recording["t"][-1] == 1.5
        assert len(replay["model"]["bodies"]) == 14 and set(replay["model"]["meshes"]) == {
            "lower",
            "upper",
        }
        assert service.client.get("/api/runs/nosuchrun/replay").status_code == 404

        driver = webgl_browser(1280, 1000)
        wait = WebDriverWait(
            driver, 120, poll_frequency=0.2, ignored_exceptions=(StaleElementReferenceException,)
        )
        driver.get(service.url + "/")
        listed = "return [...document.querySelectorAll('#runs tbody tr')].length"
        wait.until(lambda d: d.execute_script(listed) == 2)
        select = "document.querySelector(`#runs tr[data-run-id='${arguments[0]}']`).click()"
        driver.execute_script(select, runs[0])  # in one go: the table redraws every 2 s
        wait.until(
            lambda d: d.execute_script("return document.querySelector('#replay').dataset.ready")
        )
        # The panel's viewer: the one live instance.
        driver.execute_script(
            "window.dashboardViewer = () => window.HormodularViewer.instances.at(-1);"
        )
        assert driver.execute_script("return window.dashboardViewer().duration") == 1.5
        assert _robot_share(driver) > 0.01
        # Beside the fitness chart at 1280 px.
        chart = driver.find_element(By.ID, "fitness-chart").rect
        panel = driver.find_element(By.ID, "replay").rect
        assert panel["x"] > chart["x"] + chart["width"] - 1 and abs(panel["y"] - chart["y"]) < 60
        assert [e for e in driver.get_log("browser") if e["level"] == "SEVERE"] == []

        shots = os.environ.get("HORMODULAR_SCREENSHOT_DIR")
        for width in (1280, 800):
            driver.set_window_size(width, 1000)
            wait.until(functools.partial(_inner_width_at_most, width=width))
            overflow = _overflow(driver)
            assert overflow["table"] <= 0.5 and overflow["best"] <= 0.5, (width, overflow)
            assert overflow["scroll"] <= 0 and overflow["page"] <= 0, (width, overflow)
            assert overflow["clipped"] == [], (width, overflow)  # only ids are cut
            if shots:
                driver.execute_script("window.dashboardViewer().setTime(1.0)")
                if width == 1280:
                    driver.save_screenshot(str(Path(shots) / "service-dashboard-replay.png"))
        # Selecting the other run replaces the replay (one WebGL context at a time).
        driver.execute_script(select, runs[1])
        wait.until(
            lambda d: d.execute_script(
                "const v = window.dashboardViewer();"
                "return v && v.model.robot === arguments[0] && v.container.dataset.ready",
                LONG_ROBOT,
            )
        )
        assert (
            driver.execute_script("return document.querySelectorAll('#replay canvas').length") == 1
        )
        assert driver.execute_script("return window.HormodularViewer.instances.length") == 1
    finally:
        service.stop()


def _inner_width_at_most(driver: Any, *, width: int) -> bool:
    """The browser window's ``innerWidth`` has shrunk to ``width`` px."""
    return bool(driver.execute_script("return window.innerWidth") <= width)
