"""End-to-end: open the reproduced ``report.html`` from disk in headless Chromium.

Uses Debian's ``chromium`` and ``chromium-driver`` through selenium (no browser
download). Checks that every image loaded, every table has rows, nothing is
wider than a 1280 px window, and saves a screenshot beside the report.
Skipped at collection, loudly, only when no browser, driver or selenium can be found.
"""

from __future__ import annotations

import importlib.util
import shutil
import warnings
from pathlib import Path

import pytest

CHROMIUM = next(
    (p for p in (shutil.which("chromium"), shutil.which("chromium-browser")) if p), None
)
DRIVER = shutil.which("chromedriver") or (
    "/usr/bin/chromedriver" if Path("/usr/bin/chromedriver").exists() else None
)


def _missing() -> str | None:
    """Why the browser test cannot run here, or ``None``."""
    if importlib.util.find_spec("selenium") is None:
        return "selenium is not installed (pip install '.[test]')"
    if CHROMIUM is None or DRIVER is None:
        return f"no Chromium ({CHROMIUM}) or chromedriver ({DRIVER}) on this machine"
    return None


# Decided at collection: a skipped browser test never pays for a reproduce.
MISSING = _missing()
SKIP_REASON = f"BROWSER TEST SKIPPED: {MISSING} (apt-get install -y chromium chromium-driver)"
if MISSING is not None:
    warnings.warn(SKIP_REASON, stacklevel=1)
pytestmark = [
    pytest.mark.skipif(MISSING is not None, reason=SKIP_REASON),
    # one worker runs every test of the paper study, so it is computed once (conftest.py)
    pytest.mark.xdist_group("paper_study"),
    pytest.mark.slow,  # drives a real browser over a reproduced report
]


@pytest.fixture(scope="module")
def browser():
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for arg in (
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-dev-shm-usage",
        "--window-size=1280,1000",
        "--hide-scrollbars",
    ):
        opts.add_argument(arg)
    driver = webdriver.Chrome(service=Service(DRIVER), options=opts)
    driver.set_page_load_timeout(60)
    try:
        yield driver
    finally:
        driver.quit()


def test_report_renders_in_chromium(browser, reproduced):
    out = reproduced.out
    browser.get((out / "report.html").as_uri())
    browser.execute_script("window.scrollTo(0, document.body.scrollHeight)")  # load every image
    images = browser.execute_script(
        "return Array.from(document.images).map(i => [i.getAttribute('src'), i.complete,"
        " i.naturalWidth])"
    )
    assert len(images) >= 9
    for src, complete, width in images:
        assert complete and width > 0, f"image {src} did not load"
    tables = browser.execute_script(
        "return Array.from(document.querySelectorAll('table')).map(t => [t.id,"
        " t.tBodies.length ? t.tBodies[0].rows.length : 0])"
    )
    assert len(tables) >= 10
    for tid, rows in tables:
        assert rows > 0, f"table {tid} has no rows"
    page_width, view_width = browser.execute_script(
        "return [document.documentElement.scrollWidth, document.documentElement.clientWidth]"
    )
    assert view_width <= 1280 and page_width <= view_width, "the page overflows horizontally"
    wide = browser.execute_script(
        "return Array.from(document.querySelectorAll('.table-wrap, figure'))"
        ".filter(e => e.scrollWidth > e.clientWidth + 1).map(e => e.firstChild.id ||"
        " e.firstChild.getAttribute('src'))"
    )
    assert wide == [], f"content wider than its box: {wide}"
    text = browser.find_element("tag name", "body").text
    assert "Paper vs computed" in text and "0.025670" in text
    height = browser.execute_script("return document.documentElement.scrollHeight")
    browser.set_window_size(1280, min(int(height) + 100, 16000))
    shot = out.parent / "report-screenshot.png"
    assert browser.save_screenshot(str(shot))
    assert shot.stat().st_size > 10_000
