"""The live view of a real ``run`` in a real headless browser (Debian's chromium + chromium-driver, Selenium).

``python -m robot run --liveview`` runs as a user runs it (a separate process, the simulated
Pioneer on its pty, 2 cycles in corridor-01, recording on, ``--keep-serving`` so the page stays
up after the run).  The page is opened as soon as the address is printed and judged against
what the supervisor itself reports -- its JSON transition log (with times), its recording
(the recording's decisions, record/rec-*.mcap) and its ``--json`` summary -- never against
hard-coded values:

* while the robot runs, every state the page shows is one the log says the robot was in at
  that moment (within the page's poll), and every (cycle, label) it shows is the recording's;
* after the run, the page shows the final state and the last cycle's label, trials and FM
  invocations, and its pictures are the last cycle's: the raw frame and the panorama closer to
  that cycle's recorded frame than to the one before, the blob image drawn from that cycle's
  recorded obstacles;
* meanwhile an e-stop without the token and a read from 127.0.0.2 (not local) are refused,
  and the run does all its cycles; SIGTERM then ends the lingering page with exit 0.

Missing browser: the test FAILS and says how to install it (``make test`` installs it where it
runs as root with apt-get).  ``LIVEVIEW_SCREENSHOT=docs/liveview.png`` also saves the
screenshot there (the README's).
"""
import http.client
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import cv2
import numpy as np
import pytest

from pta.blob import draw
from robot.modelfiles.im import blob_mapping_from_config
from robot.config import load_config
from robot.perception import Perception
from tests.helpers.recorded import recorded_decisions

ROOT = Path(__file__).resolve().parents[2]
WORLD = ROOT / "data/arrangements/experiment/corridor-01.yaml"
HAND_IM = ROOT / "models/im-hand.npz"
CYCLES = 2

INSTALL = ("the live view's browser test needs Debian's Chromium and its driver: "
           "apt-get update && apt-get install -y chromium chromium-driver (make test does this as root)")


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


# what the page shows: the bar's texts, and each picture's natural size, its source and its
# pixels drawn at (w, h) (RGBA, row-major; [] when not loaded)
PAGE_STATE = """
const t = (i) => document.getElementById(i).textContent;
const out = {}; for (const i of ["state", "cycle", "label", "trials", "fm", "link", "battery"]) out[i] = t(i);
out.pictures = {};
for (const [id, w, h] of arguments[0]) {
  const img = document.getElementById(id);
  if (!img.complete || !img.naturalWidth) { out.pictures[id] = null; continue; }
  const c = document.createElement("canvas"); c.width = w || img.naturalWidth; c.height = h || img.naturalHeight;
  const g = c.getContext("2d"); g.drawImage(img, 0, 0, c.width, c.height);
  out.pictures[id] = {size: [img.naturalWidth, img.naturalHeight], src: img.src,
                      rgba: Array.from(g.getImageData(0, 0, c.width, c.height).data)};
}
return out;
"""


def shown(drv, pictures=()):
    return drv.execute_script(PAGE_STATE, [list(p) for p in pictures])


def bgr(pic, w, h) -> np.ndarray:
    """A picture of :data:`PAGE_STATE` as a (h, w, 3) BGR array."""
    return np.asarray(pic["rgba"], np.uint8).reshape(h, w, 4)[..., 2::-1].astype(float)


class Run:
    """``python -m robot run`` in a subprocess, its stdout lines kept with the time.time() they came."""

    def __init__(self, out: Path):
        cmd = [sys.executable, "-m", "robot", "run", "--world", str(WORLD), "--cycles", str(CYCLES),
               "--im", str(HAND_IM), "--out", str(out), "--record", "--json",
               "--liveview", "--liveview-port", "0", "--keep-serving", "120"]
        self.proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.lines: list[tuple[float, str]] = []
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        for line in iter(self.proc.stdout.readline, ""):
            self.lines.append((time.time(), line.rstrip("\n")))

    def text(self) -> str:
        return "\n".join(line for _, line in self.lines)[-3000:]

    def wait_line(self, what, pred, timeout=90.0) -> str:
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            hit = next((line for _, line in list(self.lines) if pred(line)), None)
            if hit is not None:
                return hit
            assert self.proc.poll() is None, f"run ended (exit {self.proc.returncode}) before {what}:\n{self.text()}"
            time.sleep(0.05)
        pytest.fail(f"run printed no {what} within {timeout} s:\n{self.text()}")

    def transitions(self) -> list[dict]:
        return [json.loads(line) for _, line in self.lines if line.startswith('{"state": ')]

    def summary(self) -> dict | None:
        hits = [json.loads(line) for _, line in self.lines if line.startswith('{"labels": ')]
        return hits[-1] if hits else None


def request(url: str, path: str, method="GET", source="127.0.0.1"):
    host, port = url.split("//")[1].rstrip("/").rsplit(":", 1)
    conn = http.client.HTTPConnection(host, int(port), timeout=10, source_address=(source, 0))
    try:
        conn.request(method, path)
        r = conn.getresponse()
        return r.status, r.read()
    finally:
        conn.close()


def state_at(transitions: list[dict], t0: float, t1: float) -> set[str]:
    """The states the log says the robot was in at some time in [t0, t1] (time.time())."""
    states, current = set(), None
    for rec in transitions:
        if rec["t"] <= t0:
            current = rec["state"]
        elif rec["t"] <= t1:
            states.add(rec["state"])
    return states | ({current} if current else set())


def test_the_page_shows_the_runs_state_label_and_pictures(tmp_path):
    drv = browser()                                      # up before the run: the page opens at once
    run = Run(tmp_path)
    try:
        address = run.wait_line("live view address", lambda s: s.startswith("live view: http"))
        url = address.split()[2]
        before = [line for _, line in run.lines][:[line for _, line in run.lines].index(address)]
        assert not any('"state": "CAPTURING"' in line for line in before), "the address came after a cycle began"
        drv.get(url)
        # ---- while it runs: sample what the page shows, with the time, until the summary comes
        samples = []
        checked_access = False
        while run.summary() is None:
            assert run.proc.poll() is None, f"run ended before its summary:\n{run.text()}"
            t0 = time.time()
            s = shown(drv)
            samples.append((t0 - 2.0, time.time(), s))   # the page shows its last poll (every 250 ms), or so
            if not checked_access and s["cycle"] not in ("", "0"):
                assert request(url, "/estop", "POST")[0] == 403        # no token: the robot cannot be stopped
                assert request(url, "/status.json", source="127.0.0.2")[0] == 403   # not local: no token, no read
                assert request(url, "/status.json")[0] == 200
                checked_access = True
            time.sleep(0.1)
        live = [x for x in samples if x[2]["cycle"] not in ("", "0")]
        assert live, f"the page showed no cycle while the robot ran ({len(samples)} samples)"
        assert checked_access
        summ = run.summary()
        log = run.transitions()
        records = {r["cycle"]: r for r in recorded_decisions(tmp_path, images=True)}
        for t0, t1, s in samples:
            if s["state"] != "-":
                assert s["state"] in state_at(log, t0, t1), (s["state"], t0, t1, state_at(log, t0, t1))
        for _, _, s in live:                               # every cycle shown is a recorded one, with its label
            rec = records[int(s["cycle"])]
            if rec["label"] is not None:
                assert s["label"] == rec["label"], (s, rec)
        # ---- after the run (the page still served): the final state, the last cycle
        last = max(records)
        simulated = [r for r in log if r["event"] == "simulated"][-1]["cause"]
        told = re.fullmatch(r"(\w+): .*; shown: run \d+ after (\d+) trial\(s\), (\d+) FM invocations", simulated)
        assert told, (f"the supervisor's log says {simulated!r}: expected '<label>: ...; shown: run K after N "
                      f"trial(s), M FM invocations'")
        assert log[-1]["state"] == "STOPPING" and "operator e-stop" not in json.dumps(log)
        assert len(summ["labels"]) == CYCLES and last == CYCLES          # all cycles done, none stopped early

        def final():
            s = shown(drv)
            return s["state"] == log[-1]["state"] and s["cycle"] == str(last) and s

        end = time.monotonic() + 20
        while not (s := final()):
            assert time.monotonic() < end, f"the page did not come to the final state: {shown(drv)}, log {log[-1]}"
            time.sleep(0.1)
        assert s["label"] == summ["labels"][-1] == records[last]["label"]
        assert told.groups() == (s["label"], s["trials"], s["fm"]), (told.groups(), s)
        assert s["link"] == "up" and s["battery"].endswith(" V")
        cfg = load_config()
        sizes = {"raw": (90, 72), "panorama": (cfg.perception.pan_w // 8, cfg.perception.pan_h // 8),
                 "blob": (0, 0), "birdseye": (0, 0)}
        end = time.monotonic() + 20
        while True:
            s = shown(drv, [(k, *v) for k, v in sizes.items()])
            if all(p is not None and f"cycle={last}" in p["src"] for p in s["pictures"].values()):
                break
            assert time.monotonic() < end, {k: p and p["src"] for k, p in s["pictures"].items()}
            time.sleep(0.2)
        pics = s["pictures"]
        frames = {c: records[c]["image"] for c in (last, last - 1)}
        assert pics["raw"]["size"] == [frames[last].shape[1], frames[last].shape[0]]
        perception = Perception(cfg)
        for name, of in (("raw", lambda f: f), ("panorama", perception.panorama)):
            w, h = sizes[name]
            page = bgr(pics[name], w, h)
            d = {c: np.abs(page - cv2.resize(of(f), (w, h), interpolation=cv2.INTER_AREA).astype(float)).mean()
                 for c, f in frames.items()}
            assert d[last] < 8 and d[last] < 0.5 * d[last - 1], (name, d)   # the last cycle's, not the one before
        bw, bh = pics["blob"]["size"]
        blob_page = bgr(pics["blob"], bw, bh)[..., 0] > 127
        mapping = blob_mapping_from_config(cfg)
        blobs = {c: draw(np.asarray(records[c]["obstacles"], float).reshape(-1, 3), mapping) for c in (last, last - 1)}
        assert blob_page.shape == blobs[last].shape
        miss = {c: float(np.mean(blob_page != b)) for c, b in blobs.items()}
        assert miss[last] < 0.01 and miss[last] < miss[last - 1], miss   # obstacles recorded to 0.01 px
        assert pics["birdseye"]["size"] == [cfg.liveview.birdseye_px] * 2
        assert len(set(map(tuple, np.asarray(pics["birdseye"]["rgba"]).reshape(-1, 4)[::97].tolist()))) > 3
        shot = tmp_path / "liveview.png"
        drv.save_screenshot(str(shot))
        assert shot.stat().st_size > 10_000
        if os.environ.get("LIVEVIEW_SCREENSHOT"):
            Path(os.environ["LIVEVIEW_SCREENSHOT"]).write_bytes(shot.read_bytes())
        # ---- the page outlived the run; SIGTERM ends it, exit 0
        assert run.proc.poll() is None
        run.proc.send_signal(signal.SIGTERM)
        assert run.proc.wait(10) == 0, run.text()
    finally:
        drv.quit()
        if run.proc.poll() is None:
            run.proc.kill()
            run.proc.wait(10)
