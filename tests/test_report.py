"""The HTML report, opened in a real browser (headless Debian chromium through chromedriver).

The report is built once, with two revolutions per flight: every run is unconverged, so the page
must say so in red where the figures are. The browser checks what a reader would see: every image
loaded, no console error, the expected sections, the SYNTHETIC banner on the predictions.
"""
import json
import shutil
from pathlib import Path

import pytest

from rotor_exudyn.cli import main
from rotor_exudyn.report.document import Report, Section

CHROMIUM, CHROMEDRIVER = Path("/usr/bin/chromium"), Path("/usr/bin/chromedriver")
SECTIONS = ("metadata", "validation", "elastica", "princeton", "rotating-beam", "uh60a-frequencies", "swashplate",
            "swashplate-static", "swashplate-frequencies", "flight-uh-60a-counter-8534-high-speed-level-flight",
            "comparison-uh-60a-counter-8534-high-speed-level-flight")


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report") / "report"
    status = main(["report", "--out", str(out), "--max-revolutions", "2"])
    return out, status


@pytest.fixture(scope="module")
def browser():
    for path in (CHROMIUM, CHROMEDRIVER):
        assert path.is_file(), f"{path} missing: the browser test needs Debian's chromium and chromium-driver (make test installs them)"
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = str(CHROMIUM)
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 "--window-size=1280,3000"):
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(str(CHROMEDRIVER)), options=options)
    yield driver
    driver.quit()


def test_the_report_of_unconverged_runs_exits_4_and_writes_the_page(report):
    out, status = report
    assert status == 4
    assert (out / "index.html").is_file()
    compare = json.loads((out / "flights" / "uh-60a-counter-8534-high-speed-level-flight" / "compare.json").read_text())
    assert set(compare["formulations"]) == {"multibody", "fem", "modal"}


def test_the_page_in_a_browser_loads_every_image_logs_no_error_and_flags_the_unconverged_runs(report, browser, tmp_path):
    from selenium.webdriver.support.ui import WebDriverWait

    out, _ = report
    browser.get((out / "index.html").resolve().as_uri())
    # Every image settled, loaded or failed, before it is judged: once in a full test run on the
    # 2-core VM all but the first few were reported not loaded right after the page had loaded, and
    # a rerun loaded them all. A failed image is complete with no width, and fails below.
    WebDriverWait(browser, 30).until(lambda b: b.execute_script("return Array.from(document.images).every(i => i.complete);"))
    images = browser.execute_script(
        "return Array.from(document.images).map(i => [i.getAttribute('src'), i.complete, i.naturalWidth]);")
    assert len(images) >= 30
    broken = [src for src, complete, width in images if not (complete and width > 0)]
    assert not broken, f"images that did not load: {broken}"
    errors = [entry for entry in browser.get_log("browser") if entry["level"] == "SEVERE"]
    assert not errors, f"console errors: {errors}"
    ids = set(browser.execute_script("return Array.from(document.querySelectorAll('section[id]')).map(s => s.id);"))
    assert set(SECTIONS) <= ids, f"missing sections: {set(SECTIONS) - ids}"
    flight = browser.find_element("id", "flight-uh-60a-counter-8534-high-speed-level-flight")
    banner = flight.find_element("css selector", ".banner.synthetic")
    assert banner.is_displayed() and "SYNTHETIC inputs" in banner.text
    flag = flight.find_element("css selector", ".flag")
    assert flag.is_displayed() and "NOT CONVERGED" in flag.text
    assert flag.value_of_css_property("color") == "rgba(183, 28, 28, 1)"   # red, where the figures are
    badges = [b.text for b in browser.find_elements("css selector", "#validation .badge")]
    assert badges and set(badges) == {"PASS"}
    shot = tmp_path / "report.png"
    assert browser.save_screenshot(str(shot))
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and shot.stat().st_size > 50_000


def test_a_failed_check_anywhere_fails_the_report_and_flags_rise_to_the_top():
    ok = Section("a", "a", passed=True)
    failed = Section("b", "b", passed=False)
    flagged = Section("c", "c", flag="NOT CONVERGED")
    assert Report("t", (), (Section("p", "p", subsections=(ok,)),)).all_passed
    assert not Report("t", (), (Section("p", "p", subsections=(ok, Section("q", "q", details=(failed,)))),)).all_passed
    assert Report("t", (), (Section("p", "p", flag="one run NOT CONVERGED", subsections=(flagged,)),)).flags == \
        ["p: one run NOT CONVERGED"]
