"""The dashboard in a real headless Chromium: token, create a run, watch a generation, download.

Set ``HORMODULAR_SCREENSHOT=docs/img/service-dashboard.png`` to also save the documentation
screenshot of the finished run (then a longer run, 8 × 8 evaluations of 4 s, makes a fuller
chart).
"""

from __future__ import annotations

import os
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from selenium.common.exceptions import StaleElementReferenceException
from selenium.webdriver.common.by import By
from selenium.webdriver.remote.webdriver import WebDriver
from selenium.webdriver.support.ui import WebDriverWait

from .test_service_runs import ServiceProcess

pytestmark = pytest.mark.slow

TOKEN = "dashboard-test-token"


@pytest.fixture
def browser(webgl_browser, tmp_path: Path) -> Iterator[tuple[WebDriver, Path]]:
    """Headless Chromium (the shared factory) with a download folder."""
    downloads = tmp_path / "downloads"
    downloads.mkdir()
    yield webgl_browser(1280, 1040, downloads=downloads), downloads


def points(driver: WebDriver, selector: str) -> int:
    """How many points a chart's polyline draws.

    Read in one script so a chart redrawn between finding the polyline and reading its
    attribute cannot raise a stale-element error.
    """
    script = (
        "const line = document.querySelector(arguments[0]);"
        "return line ? Number(line.getAttribute('data-points') || 0) : 0;"
    )
    return int(driver.execute_script(script, selector))


def test_dashboard_run_lifecycle(browser: tuple[WebDriver, Path], tmp_path: Path) -> None:
    driver, downloads = browser
    service = ServiceProcess(
        f"sqlite:///{tmp_path / 'runs.db'}",
        tmp_path / "service.log",
        "--token",
        TOKEN,
        "--workers",
        "1",
    )
    try:
        # The page redraws its panels as events arrive: an element found in one poll may be
        # replaced before it is read, so stale references just mean "poll again".
        wait = WebDriverWait(
            driver, 600, poll_frequency=0.2, ignored_exceptions=(StaleElementReferenceException,)
        )
        driver.get(service.url + "/")
        # The API answers 401 without the token: the page asks for it.
        token_field = wait.until(lambda d: d.find_element(By.ID, "token"))
        wait.until(lambda d: token_field.is_displayed())
        token_field.send_keys(TOKEN)
        driver.find_element(By.CSS_SELECTOR, "#token-form button").click()
        wait.until(lambda d: d.find_elements(By.CSS_SELECTOR, "#robot option"))

        screenshot = os.environ.get("HORMODULAR_SCREENSHOT")
        fields = {"population": "6", "generations": "2", "time_s": "1", "seed": "5"}
        if screenshot:
            fields.update(population="8", generations="8", time_s="4")
        for name, value in fields.items():
            element = driver.find_element(By.ID, name)
            element.clear()
            element.send_keys(value)
        driver.find_element(By.ID, "create").click()

        run_id = wait.until(lambda d: d.find_element(By.ID, "run-id").text)
        wait.until(lambda d: points(d, "#fitness-chart polyline.best") >= 1)  # a generation
        # Read the re-rendered tables inside the page in one go (no stale elements).
        listed = "return [...document.querySelectorAll('#runs tbody tr')].map(r => r.dataset.runId)"
        wait.until(lambda d: d.execute_script(listed) == [run_id])

        download = driver.find_element(By.ID, "download-gait")
        wait.until(lambda d: download.is_enabled())
        download.click()
        target = downloads / f"{run_id}-gait-table.txt"
        wait.until(lambda d: target.exists() and target.stat().st_size > 0)
        headers = {"Authorization": f"Bearer {TOKEN}"}
        served = service.client.get(f"/api/runs/{run_id}/gait-table", headers=headers).text
        table = target.read_text()
        # A later generation may have improved the best gait since the click.
        assert table.strip() and (table == served or len(table.splitlines()) > 1)

        wait.until(lambda d: d.find_element(By.ID, "run-status").text == "done")
        generations = int(fields["generations"])
        wait.until(lambda d: points(d, "#fitness-chart polyline.best") == generations)
        wait.until(lambda d: points(d, "#trajectory-chart polyline.path") >= 2)
        final = service.client.get(f"/api/runs/{run_id}/gait-table", headers=headers).text
        expected = [line.split()[0] for line in final.splitlines() if line[:1].isdigit()]
        shown = (
            "return [...document.querySelectorAll('#best-table tbody tr')]"
            ".map(r => r.cells[0].textContent)"
        )
        wait.until(lambda d: d.execute_script(shown) == expected)
        assert not driver.find_element(By.ID, "cancel").is_enabled()

        if screenshot:
            time.sleep(0.5)
            driver.save_screenshot(screenshot)
            return

        # A second, long run started from the page is cancelled with its button.
        generations_field = driver.find_element(By.ID, "generations")
        generations_field.clear()
        generations_field.send_keys("200")
        driver.find_element(By.ID, "create").click()
        wait.until(lambda d: d.find_element(By.ID, "run-id").text not in ("", run_id))
        long_id = driver.find_element(By.ID, "run-id").text
        wait.until(lambda d: d.find_element(By.ID, "run-status").text == "running")
        driver.find_element(By.ID, "cancel").click()
        wait.until(lambda d: d.find_element(By.ID, "run-status").text == "cancelled")
        status = service.client.get(f"/api/runs/{long_id}", headers=headers).json()["status"]
        assert status == "cancelled"
    finally:
        service.stop()


def test_api_docs_render_offline(browser: tuple[WebDriver, Path], tmp_path: Path) -> None:
    driver, _ = browser
    service = ServiceProcess(
        f"sqlite:///{tmp_path / 'runs.db'}", tmp_path / "service.log", "--max-runs", "0"
    )
    try:
        driver.get(service.url + "/docs")
        wait = WebDriverWait(driver, 60, poll_frequency=0.2)
        # Swagger UI drew the operations of the OpenAPI schema: its script and styles loaded.
        operations = wait.until(lambda d: d.find_elements(By.CSS_SELECTOR, ".opblock-summary-path"))
        paths = {element.get_attribute("data-path") for element in operations}
        assert {"/api/runs", "/api/health"} <= paths
        styled = driver.execute_script(
            "return getComputedStyle(document.querySelector('.opblock')).borderStyle"
        )
        assert styled == "solid"  # swagger-ui.css applied
    finally:
        service.stop()
