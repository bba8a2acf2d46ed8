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
captures, perceives and simulates; about a dozen ms, the worst case for a relative cost) and
``drive`` (``make run``'s: the straight corridor driven 5 moves a cycle at
``supervisor.sim_time_scale``).  The shared machine's load swings from second to second, so the
with / without comparison is interleaved twice:

* within one run (:func:`phases_run`, the finest interleave): a stand ``run --liveview`` of
  :data:`PHASE_CYCLES` cycles whose watcher watches :data:`PHASE_S` s, pauses as long, and so on;
  each watch phase's cycles against those of the pauses before and after it (``liveview.idle_s``
  set to 0.5 s for this run, so that the renderer is idle soon after a pause begins);
* across runs (:func:`interleaved`): each workload in the three modes, their order rotating from
  round to round; per round each mode against the reference of the same round.

A phase's or a run's figure is the interquartile mean of its cycle times (robust to the
machine's spikes, and finer than their median: the log's stamps are whole ms, a stand cycle a
dozen of them); a cost is 100 * (figure / reference's - 1) %, and its summary the median over
phases or rounds, with their range.  The cycles' median and p10/p90 are printed too, and the
watcher's renders (it must have made the live view render at ``liveview.max_fps``).
``publish`` alone and one full render are timed as well.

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
import time
from pathlib import Path

import numpy as np
import yaml

from robot.config import DEFAULT_CONFIG, project_path
from robot.errors import ConfigError
from robot.files.yamlfile import read_yaml
from tools.bench.core import Bench
from tools.bench.runlog import WORKLOADS, cycle_times, im_flags, load_line, trimmed_mean

GOAL_PCT = 5.0
MODES = ("none", "idle", "watched")
ROUNDS = {"stand": 4, "drive": 2}
PHASE_CYCLES, PHASE_S = 3000, 2.5        # the in-run alternation: ~35 s of stand cycles, 2.5 s phases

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


PHASE_POLLER = """
import json, sys, time, urllib.request
url, period, shown = sys.argv[1], float(sys.argv[2]), -1
get = lambda p: urllib.request.urlopen(url + p, timeout=10).read()
try:
    while True:
        print("watch", time.time(), flush=True)
        end = time.time() + period
        while time.time() < end:
            s = json.loads(get("status.json"))
            if s["cycle"] != shown:
                shown = s["cycle"]
                for name in s["server"]["pictures"]:
                    get("img/" + name + "?cycle=" + str(shown))
            time.sleep(0.25)
        print("pause", time.time(), s["server"]["renders"], flush=True)
        time.sleep(period)
except Exception:
    pass
"""


def _run_watched(cmd: list[str], poller_args) -> tuple[int, list[str], str]:
    """Run ``cmd`` (a ``run``), start the watcher ``poller_args(url)`` (argv after the interpreter, or
    None for no watcher) once the live view's address is printed; (exit code, stdout lines, what the
    watcher printed)."""
    proc = subprocess.Popen(cmd, cwd=project_path("."), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True)
    lines: list[str] = []
    poller = None
    seen = ""
    try:
        for line in iter(proc.stdout.readline, ""):
            lines.append(line)
            if poller is None and line.startswith("live view: http"):
                argv = poller_args(line.split()[2])
                if argv is not None:
                    poller = subprocess.Popen([sys.executable, "-c", *argv], stdout=subprocess.PIPE,
                                              stderr=subprocess.DEVNULL, text=True)
        rc = proc.wait(60)
    finally:
        if poller is not None:
            poller.terminate()
            seen = poller.communicate(timeout=5)[0]
        if proc.poll() is None:
            proc.kill()
            proc.wait(5)
    return rc, lines, seen


def run_cycles(workload: str, mode: str) -> dict:
    """One ``run`` of ``workload`` in ``mode``: {"cycle_ms": [...], "compute_ms": [...], "renders": int}.

    cycle_ms : the wall times between consecutive CAPTURING transitions, ms (the first few left out).
    compute_ms : capture + perceive + simulate of each cycle that simulated (its ``timings_ms``), ms.
    renders : the live view's renders as the watcher last saw them (its status), else 0.
    """
    world, cycles, extra, skip = WORKLOADS[workload]
    with tempfile.TemporaryDirectory(prefix="bench-liveview-") as out:
        cmd = [sys.executable, "-m", "robot", "run", "--world", str(project_path(world)), "--cycles", str(cycles),
               "--out", out, *im_flags(), *extra]
        if mode != "none":
            cmd += ["--liveview", "--liveview-port", "0"]
        rc, lines, seen = _run_watched(cmd, lambda url: [POLLER, url] if mode == "watched" else None)
    renders = int(seen.split()[-1]) if seen.split() else 0
    if rc != 0:
        raise RuntimeError(f"bench run ({' '.join(cmd)}) exit {rc}:\n{''.join(lines[-20:])}")
    cycle_ms, compute = cycle_times(lines, skip)
    return {"cycle_ms": cycle_ms, "compute_ms": compute, "renders": renders}


def phases_run(cycles: int = PHASE_CYCLES, period_s: float = PHASE_S) -> dict:
    """One stand ``run --liveview`` whose watcher watches ``period_s`` s, pauses ``period_s`` s, and so on.

    ``liveview.idle_s`` is set to its least (0.5 s) so that the renderer stops soon after a pause
    begins.  Returns {"watched": [[cycle ms, ...] per watch phase], "unwatched": [... per pause],
    "renders": [renders by the end of each watch phase]}: a watch phase's cycles are those that begin
    0.3 s after it began (the first pictures asked for) and end before it ends; a pause's, those that
    begin ``idle_s`` + 0.5 s after it began (the renderer idle) and end before it ends.
    """
    world, _, extra, skip = WORKLOADS["stand"]
    with tempfile.TemporaryDirectory(prefix="bench-liveview-") as out:
        conf = Path(out) / "config.yaml"
        data = read_yaml(DEFAULT_CONFIG, "config file", ConfigError)
        data.setdefault("liveview", {})["idle_s"] = 0.5
        conf.write_text(yaml.safe_dump(data), encoding="utf-8")
        cmd = [sys.executable, "-m", "robot", "run", "--config", str(conf), "--world", str(project_path(world)),
               "--cycles", str(cycles), "--out", out, *im_flags(), *extra, "--liveview", "--liveview-port", "0"]
        rc, lines, seen = _run_watched(cmd, lambda url: [PHASE_POLLER, url, str(period_s)])
    if rc != 0:
        raise RuntimeError(f"bench run ({' '.join(cmd)}) exit {rc}:\n{''.join(lines[-20:])}")
    return split_phases(lines, seen.splitlines(), skip, idle_s=0.5)


def split_phases(run_lines: list[str], poller_lines: list[str], skip: int, idle_s: float) -> dict:
    """The cycles of ``run_lines`` (its transition log) by the poller's phases ("watch T" / "pause T N")."""
    recs = [json.loads(x) for x in run_lines if x.startswith('{"state": ')]
    starts = np.array([r["t"] for r in recs if r["state"] == "CAPTURING"])[skip:]
    begin, end, ms = starts[:-1], starts[1:], np.diff(starts) * 1e3
    marks = [(w.split()[0], float(w.split()[1]), w.split()[2:]) for w in poller_lines if w.split()]
    out: dict = {"watched": [], "unwatched": [], "renders": []}
    for (kind, t0, extra), nxt in zip(marks, marks[1:] + [("end", float("inf"), [])]):
        lead = 0.3 if kind == "watch" else idle_s + 0.5
        sel = (begin >= t0 + lead) & (end <= nxt[1])
        if kind == "watch" and nxt[0] == "pause":
            out["watched"].append(ms[sel].tolist())
            out["renders"].append(int(nxt[2][0]) if nxt[2] else -1)
        elif kind == "pause" and nxt[0] == "watch":
            out["unwatched"].append(ms[sel].tolist())
    return out


def phase_costs(ph: dict) -> list[float]:
    """Per watch phase k: 100 * (its interquartile mean / the mean of the pauses before and after it
    (those there are) - 1), %; phases with fewer than 20 cycles left out."""
    w = [trimmed_mean(c) if len(c) >= 20 else float("nan") for c in ph["watched"]]
    u = [trimmed_mean(c) if len(c) >= 20 else float("nan") for c in ph["unwatched"]]
    out = []
    for k, wk in enumerate(w):                       # pause k follows watch k; pause k - 1 precedes it
        ref = [u[j] for j in (k - 1, k) if 0 <= j < len(u) and not np.isnan(u[j])]
        if ref and not np.isnan(wk):
            out.append(100.0 * (wk / float(np.mean(ref)) - 1.0))
    return out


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
    from robot.modelfiles.im import blob_mapping_from_config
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
        lines, summary = report()
        loop.note = f"{summary}; {time.perf_counter() - t0:.0f} s; median column: the whole measurement"

    loop.fn = measure
    return [Bench("liveview: publish (unwatched: a store)", publish_only, n=2000, warmup=10,
                  note="what the control loop pays per cycle"),
            Bench("liveview: render all pictures (its thread)", render_once, n=20, warmup=2,
                  note="raw JPEG, boxed panorama JPEG, blob PNG, bird's-eye PNG of one cycle"),
            loop]


def describe_phases(ph: dict) -> list[str]:
    w = [trimmed_mean(c) for c in ph["watched"]]
    u = [trimmed_mean(c) for c in ph["unwatched"]]
    c = phase_costs(ph)
    renders = np.diff([0] + ph["renders"]).tolist()
    pooled_w = np.concatenate([np.asarray(x) for x in ph["watched"]] or [np.empty(0)])
    pooled_u = np.concatenate([np.asarray(x) for x in ph["unwatched"]] or [np.empty(0)])
    out = [f"stand in one run, a watcher on and off every {PHASE_S:g} s ({PHASE_CYCLES} cycles):"]
    for name, pooled, per in (("watched", pooled_w, w), ("unwatched", pooled_u, u)):
        out.append(f"  {name:9s} cycle median {np.median(pooled):6.1f} ms (p10 {np.percentile(pooled, 10):.1f}, "
                   f"p90 {np.percentile(pooled, 90):.1f}; {len(pooled)} cycles; interquartile mean "
                   f"{trimmed_mean(pooled):.2f} ms); per phase "
                   f"{', '.join(f'{v:.2f}' for v in per)} ms")
    out.append(f"  renders per watch phase {', '.join(map(str, renders))}; cost per watch phase "
               f"{', '.join(f'{v:+.1f}' for v in c)} %; median {np.median(c):+.1f} % "
               f"(range {min(c):+.1f} .. {max(c):+.1f}), goal < {GOAL_PCT:g} %: "
               f"{'met' if np.median(c) < GOAL_PCT else 'NOT met'}")
    return out


def report(rounds: dict | None = None, workloads=None) -> tuple[list[str], str]:
    """Every measurement: the stand loop watched / unwatched within one run (the finest interleave),
    then each workload's three modes across runs.  (printable lines, a one-line summary)."""
    rounds = {**ROUNDS, **(rounds or {})}
    lines = [f"machine: {os.cpu_count()} cores; {load_line()}"]
    ph = phases_run()
    lines += describe_phases(ph)
    c = phase_costs(ph)
    summary = [f"stand {np.median(sum(ph['unwatched'], [])):.0f} ms cycle: watched {np.median(c):+.1f} % "
               f"({min(c):+.1f}..{max(c):+.1f}) in one run"]
    for w in workloads or WORKLOADS:
        world, cycles, extra, skip = WORKLOADS[w]
        lines.append(f"{w} across runs: run --world {world} --cycles {cycles} {' '.join(extra)}, {rounds[w]} rounds "
                     f"x {len(MODES)} modes, interleaved (first {skip} cycle(s) of each run left out)")
        per = interleaved(w, rounds[w])
        lines += describe(w, per)
        cw, ci = costs(per, "watched"), costs(per, "idle")
        summary.append(f"{w} {np.median(per['none']['cycle']):.0f} ms: watched {np.median(cw):+.1f} % "
                       f"({min(cw):+.1f}..{max(cw):+.1f}), idle {np.median(ci):+.1f} % ({min(ci):+.1f}..{max(ci):+.1f})"
                       f" across runs")
    lines.append(f"({load_line()})")
    return lines, f"{'; '.join(summary)}; goal < {GOAL_PCT:g} %; {lines[0].split('; ')[1]} -> {load_line()}"


def main(argv: list[str] | None = None) -> int:
    from tools.bench.core import machine

    p = argparse.ArgumentParser(prog="python -m tools.bench.bench_liveview", description=__doc__.splitlines()[0])
    p.add_argument("--rounds", type=int, default=None, help="rounds per workload across runs (default: "
                   + ", ".join(f"{w} {n}" for w, n in ROUNDS.items()) + ")")
    p.add_argument("--workload", choices=tuple(WORKLOADS), action="append", help="only this workload across runs")
    args = p.parse_args(argv)
    print(f"machine: {machine()}", flush=True)
    lines, summary = report({w: args.rounds for w in WORKLOADS} if args.rounds else None, args.workload)
    print("\n".join(lines))
    print(f"summary: {summary}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
