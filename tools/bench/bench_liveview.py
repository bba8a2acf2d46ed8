"""Benchmark of the live view's cost to the control loop (issue 12: under 5 % of cycle time).

How it is measured: a cycle-like workload runs in the calling thread as the control loop
would -- perception of one simulated 720 x 576 frame (unfold, segment, correct) and the blob
image of its state, then ``publish`` of a snapshot of it -- timed per cycle

  * without a live view (the reference),
  * with a live view nobody watches (publish stores a reference and sets an event),
  * with a watcher: another process (as a browser is) polls /status.json 4 times a second and
    fetches the four pictures on every new cycle, as the page does, so the renderer thread renders
    at ``liveview.max_fps`` (OpenCV, PNG/JPEG) beside the loop and the HTTP threads share its GIL.

Each mode runs N cycles (about a second) after a warm-up, so the time shares of the renders and
requests (a fixed rate per second, whatever the cycle's length) average out over the window.

The snapshot carries no panorama: the live view unfolds one from the raw frame in its renderer
thread (``LiveView.from_config``), so the loop needs to unfold only the rows it segments.  The
workload leaves out the long-term simulation and the motion, which a real cycle also
spends (tens of ms of search, about a second of driving): the percentages are therefore an
upper bound of the live view's share.  ``publish`` alone and one full render are timed too.

    python -m tools.bench liveview        # within make bench
    python -m tools.bench.bench_liveview  # the same, and the overhead in percent
"""
from __future__ import annotations

import dataclasses
import sys
import subprocess

import numpy as np

from pta.blob import draw
from robot.liveview import LiveView
from robot.liveview.pictures import render_all
from robot.im_model import blob_mapping_from_config
from robot.perception import Perception
from robot.snapshot import CycleSnapshot
from tools.bench.core import Bench, run_bench

N = 400        # ~1 s of cycles: several polls and renders fall in the window
WARMUP = 100   # the first poll and render happen during the warm-up
SEQUENCES = ("FFFFLLFFFRRR", "FFFFFFFLFFFFFFRFFFFF", "F" * 30)


POLLER = """
import json, sys, time, urllib.request
url, shown = sys.argv[1], -1
get = lambda p: urllib.request.urlopen(url + p, timeout=10).read()
while True:
    s = json.loads(get("status.json"))
    if s["cycle"] != shown:
        shown = s["cycle"]
        for name in s["server"]["pictures"]:
            get("img/" + name + "?cycle=" + str(shown))
    time.sleep(0.25)
"""


class _Poller:
    """A browser-like watcher in its own process (as a browser is): status 4 times a second, the
    pictures on each new cycle, as robot/liveview/page.py does."""

    def __init__(self, url: str):
        self.proc = subprocess.Popen([sys.executable, "-c", POLLER, url], stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL)

    def close(self):
        self.proc.terminate()
        self.proc.wait(5)


class _Cycles:
    """The timed cycle: perceive + blob + (optionally) publish.  With ``watch`` the live view and the
    poller start on the first call and stop after the last one (so no thread outlives the bench)."""

    def __init__(self, cfg, raw: np.ndarray, mode: str, total: int = N + WARMUP):
        self.cfg, self.raw, self.mode, self.total = cfg, raw, mode, total
        self.perception = Perception(cfg)
        self.mapping = blob_mapping_from_config(cfg)
        self.calls, self.view, self.poller = 0, None, None

    def _start(self):
        lv = dataclasses.replace(self.cfg.liveview, port=0, host="127.0.0.1")
        self.view = LiveView.from_config(dataclasses.replace(self.cfg, liveview=lv))
        url = self.view.start()
        self.poller = _Poller(url) if self.mode == "watched" else None

    def _stop(self):
        if self.poller:
            self.poller.close()
        self.view.close()
        self.view = None

    def __call__(self):
        if self.mode != "none" and self.calls == 0:
            self._start()
        self.calls += 1
        segs, s0 = self.perception.perceive(self.raw)
        blob = draw(s0, self.mapping)
        segments = tuple({"w": float(s["w"]), "h": float(s["h"]), "x": float(s["x"]), "y": float(s["y"]),
                          "color": str(s["color"])} for s in segs)
        snap = CycleSnapshot(state="ACTING", cycle=self.calls, label="corridor", trials=3, sequences=SEQUENCES,
                             obstacles=s0, raw=self.raw, segments=segments, blob=blob)   # no panorama: see below
        if self.view is not None:
            self.view.publish(snap)
        if self.view is not None and self.calls == self.total:
            self._stop()
            self.calls = 0


def _raw(cfg) -> np.ndarray:
    from robot.commands.perceive import render_world
    from robot.config import project_path

    return render_world(str(project_path("data/arrangements/experiment/corridor-01.yaml")), cfg,
                        np.random.default_rng(0))


def benchmarks(cfg) -> list[Bench]:
    state: dict = {}

    def raw():
        if "raw" not in state:
            state["raw"] = _raw(cfg)
        return state["raw"]

    class Lazy:
        """Builds its _Cycles (a rendered frame, perception maps) on the first call only."""

        def __init__(self, mode):
            self.mode, self.fn = mode, None

        def __call__(self):
            if self.fn is None:
                self.fn = _Cycles(cfg, raw(), self.mode)
            self.fn()

    view: dict = {}

    def publish_only():
        if "v" not in view:
            lv = dataclasses.replace(cfg.liveview, port=0)
            view["v"] = LiveView.from_config(dataclasses.replace(cfg, liveview=lv))   # not started: no socket
            view["snap"] = CycleSnapshot(state="ACTING", cycle=1)
        view["v"].publish(view["snap"])

    def render_once():
        if "snap" not in state:
            c = _Cycles(cfg, raw(), "none")
            segs, s0 = c.perception.perceive(raw())
            state["snap"] = CycleSnapshot(state="ACTING", cycle=1, sequences=SEQUENCES, obstacles=s0, raw=raw(),
                                          panorama=c.perception.panorama(raw()), segments=tuple(
                                              {k: (str(s[k]) if k == "color" else float(s[k]))
                                               for k in ("w", "h", "x", "y", "color")} for s in segs),
                                          blob=draw(s0, c.mapping))
        render_all(state["snap"], cfg.world.obstacle_diameter_m / 2, cfg.perception.pan_w)

    def unfold_once():
        if "perception" not in state:
            state["perception"] = Perception(cfg)
        state["perception"].panorama(raw())

    note = "perceive + blob of one simulated frame, in the calling thread"
    return [Bench("liveview: publish (store + wake)", publish_only, n=2000, warmup=10,
                  note="what the control loop pays per cycle"),
            Bench("liveview: cycle, no live view", Lazy("none"), n=N, warmup=WARMUP, note=note),
            Bench("liveview: cycle + publish, nobody watching", Lazy("idle"), n=N, warmup=WARMUP, note=note),
            Bench("liveview: cycle + publish, a watcher polling", Lazy("watched"), n=N, warmup=WARMUP,
                  note=note + "; renders at max_fps in another thread"),
            Bench("liveview: render all pictures (its thread)", render_once, n=20, warmup=2,
                  note="raw JPEG, boxed panorama JPEG, blob PNG, bird's-eye PNG"),
            Bench("liveview: full panorama unfold (its thread)", unfold_once, n=20, warmup=2,
                  note="what a snapshot without panorama costs the renderer, not the loop")]


def main(rounds: int = 6, n: int = N) -> int:
    """The benches, then the three cycle modes interleaved over ``rounds`` rounds of ``n`` cycles
    (rotating order, so that the load of a shared machine falls on all three alike); the
    overhead is the median over rounds of each mode's median against the reference's."""
    from robot.config import load_config
    from tools.bench.core import machine

    cfg = load_config(None)
    print(f"machine: {machine()}")
    for b in benchmarks(cfg):
        med, p10, p90 = run_bench(b)
        print(f"{b.name:48s} median {med:8.3f} ms  (p10 {p10:.3f}, p90 {p90:.3f})")
    raw = _raw(cfg)
    modes = ("none", "idle", "watched")
    per: dict[str, list[float]] = {m: [] for m in modes}
    for r in range(rounds):
        for m in modes[r % 3:] + modes[:r % 3]:
            fn = _Cycles(cfg, raw, m, total=n + WARMUP)
            med, _, _ = run_bench(Bench(m, fn, n=n, warmup=WARMUP))
            per[m].append(med)
    ref = float(np.median(per["none"]))
    print(f"interleaved, {rounds} rounds x {n} cycles: reference cycle median {ref:.3f} ms "
          f"(rounds {', '.join(f'{v:.2f}' for v in per['none'])})")
    for m in ("idle", "watched"):
        rel = [100.0 * (a - b) / b for a, b in zip(per[m], per["none"])]
        print(f"  {m:8s} median {np.median(per[m]):.3f} ms; overhead per round {', '.join(f'{v:+.1f}' for v in rel)} %;"
              f" median {np.median(rel):+.1f} %")
    return 0


if __name__ == "__main__":
    sys.exit(main())
