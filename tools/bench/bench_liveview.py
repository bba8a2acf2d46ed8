"""Benchmark of the live view's cost to the control loop (issue 12: under 5 % of cycle time).

What is timed is the real loop: ``python -m robot run`` in its own process, the simulated
Pioneer on its pty, the rendered camera, the configured simulation, exactly as ``make run``
builds them.  A cycle's time is the wall time between two transitions into CAPTURING in the
run's own JSON transition log (its ``t``, time.time() to the ms), the first cycle or few left
out (the simulation's first call compiles, the camera opens).
Each workload runs in three modes:

  * ``none``     no live view (the reference);
  * ``idle``     ``--liveview``, nobody watching (publish stores a reference, the renderer sleeps);
  * ``watched``  ``--liveview`` and a watcher in another process (as a browser is) that polls
                 /status.json 4 times a second and fetches the pictures of every new cycle, as
                 robot/liveview/page.py does, so the live view renders at ``liveview.max_fps``
                 (OpenCV, PNG/JPEG) in its thread beside the loop, and its HTTP threads answer.

Two workloads (:data:`WORKLOADS`): ``stand`` (``--act none``: the robot stays, every cycle
captures, perceives and simulates; tens of ms, the worst case for a relative cost) and ``drive``
(``make run``'s: the straight corridor driven 5 moves a cycle at ``supervisor.sim_time_scale``).
The modes are interleaved, their order rotating from round to round, so that the load of the
shared machine falls on all alike.  A run's figure is the interquartile mean of its cycle times
(robust to the machine's spikes, and finer than their median: the log's stamps are whole ms,
a stand cycle a dozen of them); the cost of a mode is, per round, the relative difference of its
figure to the reference's of the same round, and its cost the median over the rounds (with
their range).  The cycles' median and p10/p90 are printed too.  ``publish`` alone and one full
render are timed as well.

    make bench ARGS=liveview              # within make bench (the figures in the note)
    python -m tools.bench.bench_liveview [--rounds N]   # the same, one line per workload and mode
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import os
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

from robot.config import project_path
from tools.bench.core import Bench

GOAL_PCT = 5.0
MODES = ("none", "idle", "watched")
# workload -> (world, cycles, extra run flags, first cycles left out: the simulation's first call
# compiles, the camera opens)
WORKLOADS = {"stand": ("data/supervisor/corridor-straight.yaml", 200, ["--act", "none"], 3),
             "drive": ("data/supervisor/corridor-straight.yaml", 12, [], 1)}
ROUNDS = {"stand": 8, "drive": 2}

POLLER = """
import json, sys, time, urllib.request
url, shown = sys.argv[1], -1
get = lambda p: urllib.request.urlopen(url + p, timeout=10).read()
while True:
    s = json.loads(get("status.json"))
    print(s["server"]["renders"], flush=True)
    if s["cycle"] != shown:
        shown = s["cycle"]
        for name in s["server"]["pictures"]:
            get("img/" + name + "?cycle=" + str(shown))
    time.sleep(0.25)
"""


def _im_flags() -> list[str]:
    """As make run: the trained IM when there is one, else the hand-set one."""
    return [] if project_path("models/im.npz").exists() else ["--im", str(project_path("models/im-hand.npz"))]


def run_cycles(workload: str, mode: str) -> dict:
    """One ``run`` of ``workload`` in ``mode``: {"cycle_ms": [...], "compute_ms": [...], "renders": int}.

    cycle_ms : the wall times between consecutive CAPTURING transitions, ms (the first few left out).
    compute_ms : capture + perceive + simulate of each cycle that simulated (its ``timings_ms``), ms.
    renders : the live view's renders as the watcher last saw them (its status), else 0.
    """
    world, cycles, extra, skip = WORKLOADS[workload]
    with tempfile.TemporaryDirectory(prefix="bench-liveview-") as out:
        cmd = [sys.executable, "-m", "robot", "run", "--world", str(project_path(world)), "--cycles", str(cycles),
               "--out", out, *_im_flags(), *extra]
        if mode != "none":
            cmd += ["--liveview", "--liveview-port", "0"]
        proc = subprocess.Popen(cmd, cwd=project_path("."), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                text=True)
        lines: list[str] = []
        poller = None
        try:
            for line in iter(proc.stdout.readline, ""):
                lines.append(line)
                if mode == "watched" and poller is None and line.startswith("live view: http"):
                    poller = subprocess.Popen([sys.executable, "-c", POLLER, line.split()[2]],
                                              stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
            rc = proc.wait(60)
        finally:
            seen = ""
            if poller is not None:
                poller.terminate()
                seen = poller.communicate(timeout=5)[0]
            if proc.poll() is None:
                proc.kill()
                proc.wait(5)
    renders = int(seen.split()[-1]) if seen.split() else 0
    if rc != 0:
        raise RuntimeError(f"bench run ({' '.join(cmd)}) exit {rc}:\n{''.join(lines[-20:])}")
    cycle_ms, compute = cycle_times(lines, skip)
    return {"cycle_ms": cycle_ms, "compute_ms": compute, "renders": renders}


def cycle_times(lines: list[str], skip: int) -> tuple[list[float], list[float]]:
    """From ``run``'s stdout lines: each cycle's wall time, ms (one CAPTURING transition to the next:
    the last cycle, which has no next, is not counted), and capture + perceive + simulate, ms, of each
    cycle that simulated (the ``timings_ms`` of its "simulated" transition); the first ``skip`` cycles
    left out of both."""
    recs = [json.loads(x) for x in lines if x.startswith('{"state": ')]
    starts = [r["t"] for r in recs if r["state"] == "CAPTURING"]
    cycle_ms = (np.diff(starts) * 1e3)[skip:]                 # [i]: cycle i + 1, start to next start
    compute = [sum(r["timings_ms"].get(k, 0.0) for k in ("capture", "perceive", "simulate"))
               for r in recs if r["event"] == "simulated"][skip:]
    return cycle_ms.tolist(), compute


def trimmed_mean(x, cut: float = 0.25) -> float:
    """The mean of ``x`` without its lowest and highest ``cut`` fraction."""
    x = np.sort(np.asarray(x, float))
    k = int(len(x) * cut)
    return float(x[k:len(x) - k].mean()) if len(x) > 2 * k else float("nan")


def interleaved(workload: str, rounds: int) -> dict:
    """The three modes of ``workload`` over ``rounds`` rounds, rotating order: per mode the rounds'
    trimmed means of cycle_ms and compute_ms, all cycles pooled, the watcher's renders."""
    per = {m: {"cycle": [], "compute": [], "pooled": [], "renders": []} for m in MODES}
    for r in range(rounds):
        for m in MODES[r % 3:] + MODES[:r % 3]:
            got = run_cycles(workload, m)
            per[m]["cycle"].append(trimmed_mean(got["cycle_ms"]))
            per[m]["compute"].append(trimmed_mean(got["compute_ms"]))
            per[m]["pooled"] += got["cycle_ms"]
            per[m]["renders"].append(got["renders"])
    return per


def costs(per: dict, mode: str, key: str = "cycle") -> list[float]:
    """Per round: 100 * (mode's trimmed mean - reference's) / reference's, %."""
    return [100.0 * (a - b) / b for a, b in zip(per[mode][key], per["none"][key])]


def describe(workload: str, per: dict) -> list[str]:
    out = []
    for m in MODES:
        pooled = np.asarray(per[m]["pooled"])
        line = (f"{workload:5s} {m:8s} cycle median {np.median(pooled):7.1f} ms (p10 {np.percentile(pooled, 10):.1f}, "
                f"p90 {np.percentile(pooled, 90):.1f}; {len(pooled)} cycles), interquartile mean per round "
                f"{', '.join(f'{v:.2f}' for v in per[m]['cycle'])} ms; capture+perceive+simulate "
                f"{np.nanmedian(per[m]['compute']):.2f} ms")
        if m == "watched":
            line += f"; renders per run {', '.join(map(str, per[m]['renders']))}"
        if m != "none":
            c = costs(per, m)
            line += (f"; cost {np.median(c):+.1f} % (rounds {min(c):+.1f} .. {max(c):+.1f} %), goal < {GOAL_PCT:g} %: "
                     f"{'met' if np.median(c) < GOAL_PCT else 'NOT met'}")
        out.append(line)
    return out


def _snapshot(cfg):
    """A snapshot as the supervisor publishes one, of a rendered frame of corridor-01 (with its panorama)."""
    from pta.blob import draw
    from robot.commands.perceive import render_world
    from robot.im_model import blob_mapping_from_config
    from robot.perception import Perception
    from robot.snapshot import CycleSnapshot

    raw = render_world(str(project_path("data/arrangements/experiment/corridor-01.yaml")), cfg,
                       np.random.default_rng(0))
    perception = Perception(cfg)
    segs, s0 = perception.perceive(raw)
    segments = tuple({k: (str(g[k]) if k == "color" else float(g[k])) for k in ("w", "h", "x", "y", "color")}
                     for g in segs)
    return CycleSnapshot(state="ACTING", cycle=1, label="corridor", trials=3,
                         sequences=("FFFFLLFFFRRR", "FFFFFFFLFFFFFFRFFFFF", "F" * 30), success=True, obstacles=s0,
                         raw=raw, panorama=perception.panorama(raw), segments=segments,
                         blob=draw(s0, blob_mapping_from_config(cfg)))


def _load() -> str:
    a, b, c = os.getloadavg()
    return f"load average {a:.2f} {b:.2f} {c:.2f} on {os.cpu_count()} cores"


def benchmarks(cfg) -> list[Bench]:
    from robot.liveview import LiveView
    from robot.liveview.pictures import render_all
    from robot.snapshot import CycleSnapshot

    state: dict = {}

    def publish_only():
        if "v" not in state:
            lv = dataclasses.replace(cfg.liveview, port=0)
            state["v"] = LiveView.from_config(dataclasses.replace(cfg, liveview=lv))   # not started: no socket
            state["s"] = CycleSnapshot(state="ACTING", cycle=1)
        state["v"].publish(state["s"])

    def render_once():
        if "snap" not in state:
            state["snap"] = _snapshot(cfg)
        render_all(state["snap"], cfg.world.obstacle_diameter_m / 2, cfg.perception.pan_w)

    loop = Bench("liveview: cost to run's loop (the note)", lambda: None, n=1, warmup=0)

    def measure():
        t0 = time.perf_counter()
        load0 = _load()
        parts = []
        for w in WORKLOADS:
            per = interleaved(w, ROUNDS[w])
            ref = np.median(per["none"]["cycle"])
            c = costs(per, "watched")
            ci = costs(per, "idle")
            parts.append(f"{w}: cycle {ref:.1f} ms, watched {np.median(c):+.1f} % ({min(c):+.1f}..{max(c):+.1f}), "
                         f"idle {np.median(ci):+.1f} %")
        loop.note = (f"{'; '.join(parts)}; goal < {GOAL_PCT:g} %; {time.perf_counter() - t0:.0f} s, "
                     f"{load0} -> {_load()}; median column: the whole measurement")

    loop.fn = measure
    return [Bench("liveview: publish (store + wake)", publish_only, n=2000, warmup=10,
                  note="what the control loop pays per cycle"),
            Bench("liveview: render all pictures (its thread)", render_once, n=20, warmup=2,
                  note="raw JPEG, boxed panorama JPEG, blob PNG, bird's-eye PNG of one cycle"),
            loop]


def main(argv: list[str] | None = None) -> int:
    from tools.bench.core import machine

    p = argparse.ArgumentParser(prog="python -m tools.bench.bench_liveview", description=__doc__.splitlines()[0])
    p.add_argument("--rounds", type=int, default=None, help="rounds per workload (default: stand 5, drive 3)")
    p.add_argument("--workload", choices=tuple(WORKLOADS), action="append", help="only this workload (repeatable)")
    args = p.parse_args(argv)
    print(f"machine: {machine()}; {_load()}")
    for w in args.workload or WORKLOADS:
        rounds = args.rounds or ROUNDS[w]
        world, cycles, extra, skip = WORKLOADS[w]
        print(f"{w}: run --world {world} --cycles {cycles} {' '.join(extra)}, {rounds} rounds x {len(MODES)} modes "
              f"(first {skip} cycle(s) of each run left out)", flush=True)
        for line in describe(w, interleaved(w, rounds)):
            print(line, flush=True)
        print(f"  ({_load()})", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
