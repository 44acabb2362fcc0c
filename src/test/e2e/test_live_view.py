"""The live page in a real browser: `./stormslam map data/aces_300.clf --view PORT` (the
topology in local mode, replayed in real time) serves the page, headless Chromium (Selenium)
loads it during the replay, and the page shows map pixels and counters that advance at least
once a second. The screenshot is kept in out/test-artifacts/live-view.png."""

import os
import shutil
import socket
import subprocess
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
ARTIFACTS = ROOT / "out" / "test-artifacts"

# map pixels: black (occupied) and white (free) of the trinary picture; the canvas background
# is mid-grey and unknown cells light grey
COUNT_MAP_PIXELS = """
const c = document.getElementById('world'), d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
let free = 0, occupied = 0;
for (let i = 0; i < d.length; i += 4) {
  if (d[i] === 254 && d[i + 1] === 254 && d[i + 2] === 254) free++;
  if (d[i] === 0 && d[i + 1] === 0 && d[i + 2] === 0) occupied++;
}
return [free, occupied];
"""


def browser():
    if not (shutil.which("chromium") and shutil.which("chromedriver")):
        if os.environ.get("CI") == "true":
            pytest.fail("chromium / chromedriver missing (CI=true: tools/ci-browser.sh installs them)")
        pytest.skip("chromium and chromium-driver are not installed (tools/ci-browser.sh)")
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    options = webdriver.ChromeOptions()
    options.binary_location = shutil.which("chromium")
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--window-size=1280,800"):
        options.add_argument(arg)
    return webdriver.Chrome(service=Service(shutil.which("chromedriver")), options=options)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for(condition, seconds: float, what: str):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if (value := condition()):
            return value
        time.sleep(0.2)
    pytest.fail(f"no {what} within {seconds:g} s")


def test_the_page_shows_the_map_growing_during_a_replay(tmp_path):
    driver = browser()
    port = free_port()
    env = dict(os.environ)
    env.pop("STORMSLAM_BROKER_URL", None)
    run = subprocess.Popen([str(ROOT / "stormslam"), "map", "data/aces_300.clf", "--rate", "realtime",
                            "--view", f"127.0.0.1:{port}", "--no-progress", "--out", str(tmp_path)],
                           cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        def page_loaded():
            try:
                driver.get(f"http://127.0.0.1:{port}/")
            except Exception:  # not listening yet: the topology is still starting
                return False
            return driver.execute_script("return !!window.stormslamView")  # not an error page
        wait_for(page_loaded, 240, "live page")
        state = lambda: driver.execute_script("return window.stormslamView && window.stormslamView.statuses")
        # the first answers wait for the LocalCluster's first tuples and the JIT (tens of seconds
        # on a loaded machine; in real time the scans sent meanwhile are dropped)
        wait_for(state, 240, "status event")
        # the page updates at least once a second: new status events in (nearly) every second
        counts, answered = [], []
        for _ in range(10):
            time.sleep(1.0)
            counts.append(state())
            answered.append(int(driver.find_element("id", "answered").text))
        advancing = sum(b > a for a, b in zip(counts, counts[1:]))
        assert advancing >= 8, f"status events per second: {counts}"
        assert answered[-1] > answered[0], f"answered did not advance: {answered}"
        wait_for(lambda: driver.execute_script("return window.stormslamView.maps"), 60, "map on the page")
        time.sleep(0.5)
        free, occupied = driver.execute_script(COUNT_MAP_PIXELS)
        ARTIFACTS.mkdir(parents=True, exist_ok=True)
        driver.save_screenshot(str(ARTIFACTS / "live-view.png"))
        assert free > 2000 and occupied > 100, f"map pixels on the canvas: free {free}, occupied {occupied}"
        assert driver.find_element("id", "map").text.startswith("step ")
    finally:
        driver.quit()
        try:
            out, _ = run.communicate(timeout=300)
        except subprocess.TimeoutExpired:
            run.kill()
            out, _ = run.communicate()
    assert run.returncode == 0, out
