"""The live view in a real headless browser (Debian's chromium + chromium-driver, via Selenium).

A feed publishes cycles of the simulated world as the supervisor would; the page, opened
once, must follow by itself (no reload): the state, cycle and label of the newest cycle, and
pictures of the right size with real content.  Missing browser: the test FAILS and says how
to install it (``make test`` installs it where it runs as root with apt-get).

``LIVEVIEW_SCREENSHOT=docs/liveview.png`` also saves the screenshot there (the README's).
"""
import dataclasses
import os
import shutil
import time
from pathlib import Path

import pytest

from robot.liveview import LiveView

INSTALL = ("the live view's browser test needs Debian's Chromium and its driver: "
           "apt-get update && apt-get install -y chromium chromium-driver (make test does this as root)")

SIZES = {"raw": (720, 576), "panorama": (1571, 214), "blob": (197, 42)}


def browser():
    chromium, driver = shutil.which("chromium"), shutil.which("chromedriver")
    if not chromium or not driver:
        pytest.fail(f"{INSTALL}; found chromium={chromium}, chromedriver={driver}")
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = chromium
    for arg in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--disable-gpu",
                "--window-size=1600,1000", "--no-first-run", "--disable-extensions"):
        opts.add_argument(arg)
    return webdriver.Chrome(service=Service(executable_path=driver), options=opts)


def wait_for(what, fn, timeout=20.0):
    t_end = time.monotonic() + timeout
    while time.monotonic() < t_end:
        value = fn()
        if value:
            return value
        time.sleep(0.1)
    pytest.fail(f"the page did not show {what} within {timeout} s")


IMAGE_INFO = """
const img = document.getElementById(arguments[0]);
if (!img.complete || !img.naturalWidth) return null;
const c = document.createElement("canvas"); c.width = img.naturalWidth; c.height = img.naturalHeight;
const g = c.getContext("2d"); g.drawImage(img, 0, 0);
const d = g.getImageData(0, 0, c.width, c.height).data;
const seen = new Set(); for (let i = 0; i < d.length; i += 4 * 97) seen.add(d[i] + 256 * d[i + 1] + 65536 * d[i + 2]);
return [img.naturalWidth, img.naturalHeight, seen.size, img.src];
"""


def test_the_page_follows_the_cycles(cfg, lv_cfg, feed, tmp_path):
    view = LiveView(dataclasses.replace(lv_cfg, max_fps=5.0), cfg.world.obstacle_diameter_m / 2, 1571)
    url = view.start()
    drv = browser()
    try:
        drv.get(url)
        text = lambda i: drv.find_element("id", i).text  # noqa: E731
        wait_for("the empty status", lambda: text("cycle") == "0" and text("state") == "-")
        view.publish(feed.snapshot(1, "SIMULATING", None))
        wait_for("cycle 1", lambda: text("cycle") == "1" and text("state") == "SIMULATING")
        for k in range(2, 6):                            # a few cycles, then it stays on cycle 5
            view.publish(feed.snapshot(k, "ACTING", "dead_end" if k == 5 else "corridor"))
            time.sleep(0.05)
        wait_for("cycle 5", lambda: text("cycle") == "5")
        assert (text("state"), text("label"), text("trials"), text("fm")) == ("ACTING", "dead_end", "3", "61")
        assert text("link") == "up" and text("battery") == "12.6 V"
        for name, (w, h) in SIZES.items():
            info = wait_for(f"the {name} picture of cycle 5",
                            lambda: (i := drv.execute_script(IMAGE_INFO, name)) and "cycle=5" in i[3] and i)
            assert info[:2] == [w, h], name
            assert info[2] > 1, f"{name} is blank"       # more than one colour: a real picture
        info = wait_for("the bird's-eye picture", lambda: drv.execute_script(IMAGE_INFO, "birdseye"))
        assert info[:2] == [view.cfg.birdseye_px] * 2 and info[2] > 3
        shot = tmp_path / "liveview.png"
        drv.save_screenshot(str(shot))
        assert shot.stat().st_size > 10_000
        if os.environ.get("LIVEVIEW_SCREENSHOT"):
            Path(os.environ["LIVEVIEW_SCREENSHOT"]).write_bytes(shot.read_bytes())
    finally:
        drv.quit()
        view.close()
