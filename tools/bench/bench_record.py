"""Benchmark of the recording's cost to the control loop (issue 24: under 5 % of a cycle) and its
size per hour of driving.

What is timed is the real loop, as for the live view (tools/bench/bench_liveview.py; the shared
parts: tools/bench/runlog.py): ``python -m robot run`` in its own process over the simulated Pioneer's pty,
the rendered camera, the configured simulation, with ``--record`` (``on``) and without (``off``),
the two modes' runs interleaved, their order rotating from round to round.  A cycle's time is the
wall time between two transitions into CAPTURING in the run's JSON log; a run's figure the
interquartile mean of its cycles; the cost 100 * (on / off - 1) % per round, its summary the
median over rounds.  On a shared machine the wall time swings with the others' load, so the
recording's CPU a cycle is given too: the run processes' CPU time (user + system) with recording
on minus off, over the cycles.  Two workloads (:data:`WORKLOADS`, as bench_liveview's): ``drive`` (make run's:
the straight corridor, 5 moves a cycle at ``supervisor.sim_time_scale``) and ``stand`` (``--act
none``: nothing moves, a cycle is a dozen ms of capture, perception and simulation, the worst case
for a relative cost; its standing frames may be left out while the writer is behind, which the
line says); ``stand`` is also measured in this process, the recorder handed to the supervisor
and taken away every 100 cycles (:func:`phases_stand`), at nearly the same load on and off.

The size: bytes per frame of the files (frames, messages and index) times frames per hour at the
supervisor's real cycle rate (one frame a driving cycle) -- a drive of the same corridor at
``supervisor.sim_time_scale`` 1, as a real robot drives it.  Also timed alone: what the loop pays
to hand one cycle to the writer, and what the writer's thread spends on one cycle (PNG, base64,
chunk, fsync).

    make bench ARGS=record                 # within make bench (the figures in the note)
    python -m tools.bench.bench_record [--rounds N]
"""
from __future__ import annotations

import argparse
import json
import os
import resource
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
from tools.bench.runlog import WORKLOADS, cycle_times, im_flags, load_line, trimmed_mean
from tools.bench.core import Bench

GOAL_PCT = 5.0
ROUNDS = {"drive": 3, "stand": 3}
PHASE_CYCLES, PHASE_K, PHASE_SETTLE = 3000, 100, 10   # the in-process stand: 30 phases of 100 cycles


def run_once(workload: str, record: bool, time_scale: float | None = None) -> dict:
    """One ``run`` of ``workload``: {"cycle_ms": [...], "bytes": recording bytes, "frames", "skipped",
    "cycles": cycles recorded}."""
    world, cycles, extra, skip = WORKLOADS[workload]
    with tempfile.TemporaryDirectory(prefix="bench-record-") as out:
        cmd = [sys.executable, "-m", "robot", "run", "--world", str(project_path(world)), "--cycles", str(cycles),
               "--out", out, "--json", *im_flags(), *extra] + (["--record"] if record else [])
        if time_scale is not None:
            conf = Path(out) / "config.yaml"
            data = read_yaml(DEFAULT_CONFIG, "config file", ConfigError)
            data.setdefault("supervisor", {})["sim_time_scale"] = time_scale
            conf.write_text(yaml.safe_dump(data), encoding="utf-8")
            cmd += ["--config", str(conf)]
        ru0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        p = subprocess.run(cmd, cwd=project_path("."), capture_output=True, text=True, timeout=600)
        ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        if p.returncode != 0:
            raise RuntimeError(f"bench run ({' '.join(cmd)}) exit {p.returncode}:\n{p.stderr[-2000:]}")
        lines = p.stdout.splitlines()
        summ = json.loads(lines[-1])
        files = sorted((Path(out) / "record").glob("rec-*.mcap")) if record else []
        size = sum(f.stat().st_size for f in files)
    cycle_ms, _ = cycle_times(lines, skip)
    rec = summ.get("recording") or {}
    cpu_s = (ru1.ru_utime - ru0.ru_utime) + (ru1.ru_stime - ru0.ru_stime)
    return {"cycle_ms": cycle_ms, "all_ms": cycle_times(lines, 0)[0], "bytes": size, "frames": rec.get("frames", 0),
            "skipped": rec.get("frames_skipped", 0), "cycles": summ["cycles"], "cpu_s": cpu_s}


def interleaved(workload: str, rounds: int) -> dict:
    per = {m: {"cycle": [], "pooled": [], "bytes": [], "frames": [], "skipped": [], "cycles": [], "cpu_s": []}
           for m in ("off", "on")}
    for r in range(rounds):
        for mode in (("off", "on") if r % 2 == 0 else ("on", "off")):
            got = run_once(workload, mode == "on")
            per[mode]["cycle"].append(trimmed_mean(got["cycle_ms"]))
            per[mode]["pooled"] += got["cycle_ms"]
            for k in ("bytes", "frames", "skipped", "cycles", "cpu_s"):
                per[mode][k].append(got[k])
    return per


def costs(per: dict) -> list[float]:
    """Per round: 100 * (on's interquartile mean / off's - 1), %."""
    return [100.0 * (a / b - 1.0) for a, b in zip(per["on"]["cycle"], per["off"]["cycle"])]


def cpu_cost(per: dict) -> tuple[float, float]:
    """The recording's CPU a cycle, ms (the run processes' CPU time, user + system, on minus off, over
    the cycles: the machine's load does not change it as it does wall time), and that as % of off's
    cycle (its interquartile mean, the rounds' median)."""
    a = np.sum(per["on"]["cpu_s"]) / max(1, np.sum(per["on"]["cycles"]))
    b = np.sum(per["off"]["cpu_s"]) / max(1, np.sum(per["off"]["cycles"]))
    ms = 1e3 * (a - b)
    return ms, 100.0 * ms / float(np.median(per["off"]["cycle"]))


def describe(workload: str, per: dict) -> list[str]:
    out = []
    for m in ("off", "on"):
        pooled = np.asarray(per[m]["pooled"])
        line = (f"{workload:5s} {m:3s} cycle median {np.median(pooled):7.1f} ms (p10 {np.percentile(pooled, 10):.1f}, "
                f"p90 {np.percentile(pooled, 90):.1f}; {len(pooled)} cycles), interquartile mean per round "
                f"{', '.join(f'{v:.2f}' for v in per[m]['cycle'])} ms")
        if m == "on":
            c = costs(per)
            cpu_ms, cpu_pct = cpu_cost(per)
            line += (f"; frames {sum(per[m]['frames'])} of {sum(per[m]['cycles'])} cycles, left out "
                     f"{sum(per[m]['skipped'])}; cost {np.median(c):+.1f} % (rounds {min(c):+.1f} .. {max(c):+.1f} %), "
                     f"goal < {GOAL_PCT:g} %: {'met' if np.median(c) < GOAL_PCT else 'NOT met'}; its CPU "
                     f"{cpu_ms:+.2f} ms a cycle ({cpu_pct:+.1f} % of a cycle)")
        out.append(line)
    return out


def phases_stand(cycles: int = PHASE_CYCLES, k: int = PHASE_K) -> list[tuple[bool, list[float]]]:
    """The stand loop in this process (``act: none``, run's parts as run wires them), its recorder
    handed to the supervisor for ``k`` cycles and taken away for the next ``k``, and so on: the
    finest interleave, each phase against the ones beside it at nearly the same load.  Returns
    [(recording on, [cycle ms, ...]) per phase], each phase's first :data:`PHASE_SETTLE` cycles
    left out."""
    from robot.camera import open_camera
    from robot.config import load_config, with_overrides
    from robot.perception import Perception
    from robot.supervisor.loop import Supervisor, supervisor_simulation
    from robot.supervisor.recorder import Recorder
    from robot.supervisor.simlink import SimLink, simulated_world

    over: dict = {"supervisor": {"act": "none", "stop_when_clear": False}}
    if im_flags():
        over["im"] = {"model": str(project_path("models/im-hand.npz"))}
    cfg = with_overrides(load_config(), over)
    world = simulated_world(cfg, project_path(WORKLOADS["stand"][0]), 0)
    link = SimLink(cfg, world)
    marks: list[tuple[float, bool]] = []
    with tempfile.TemporaryDirectory(prefix="bench-record-") as out:
        rec = Recorder(Path(out), cfg.supervisor.record_max_mb, still_s=cfg.supervisor.record_still_s)
        sup = Supervisor(cfg, link.open, lambda: open_camera(cfg, world=world), supervisor_simulation(cfg),
                         Perception(cfg), np.random.default_rng(0), cycles=cycles, referee=link)

        def flip(r):                                   # in the loop's thread, as each cycle begins
            if r["state"] == "CAPTURING":
                on = (len(marks) // k) % 2 == 1
                sup.recorder = rec if on else None
                marks.append((time.perf_counter(), on))
        sup.machine.listeners.append(flip)
        try:
            sup.run()
        finally:
            link.close()
            rec.close()
    phases: list[tuple[bool, list[float]]] = []
    for i, ((t0, on), (t1, _)) in enumerate(zip(marks, marks[1:])):
        if i % k == 0:
            phases.append((on, []))
        if i % k >= PHASE_SETTLE:
            phases[-1][1].append((t1 - t0) * 1e3)
    return phases


def phase_costs(phases: list[tuple[bool, list[float]]]) -> list[float]:
    """Per phase with recording on: 100 * (its interquartile mean / the mean of the phases without
    before and after it - 1), %; phases of fewer than 20 cycles left out."""
    means = [(on, trimmed_mean(c) if len(c) >= 20 else float("nan")) for on, c in phases]
    out = []
    for j, (on, m) in enumerate(means):
        ref = [means[i][1] for i in (j - 1, j + 1) if 0 <= i < len(means) and not means[i][0]
               and not np.isnan(means[i][1])]
        if on and ref and not np.isnan(m):
            out.append(100.0 * (m / float(np.mean(ref)) - 1.0))
    return out


def size_figures(real: dict, per_drive: dict) -> dict:
    """Bytes a frame (all bytes of the files over the frames in them: messages and index included) of
    the time-scale-1 drive ``real`` and of the drive runs ``per_drive`` with recording on; a driving
    cycle's mean wall time in ``real`` (every interval between two captures, the first included):
    one frame each; frames and MB (1e6 bytes) an hour."""
    b = sum(per_drive["on"]["bytes"]) / max(1, sum(per_drive["on"]["frames"]))
    real_b = real["bytes"] / max(1, real["frames"])
    cycle_s = float(np.mean(real["all_ms"])) / 1e3
    per_h = 3600.0 / cycle_s
    return {"bytes_per_frame": b, "bytes_per_frame_real": real_b, "cycle_s": cycle_s, "frames_per_h": per_h,
            "mb_per_h": per_h * real_b / 1e6}


def size_per_hour(per_drive: dict) -> tuple[list[str], dict]:
    """The size figures, with a drive of the corridor at sim_time_scale 1 (as a real robot drives)."""
    real = run_once("drive", True, time_scale=1.0)
    fig = size_figures(real, per_drive)
    return [f"size: {fig['bytes_per_frame'] / 1e3:.0f} kB a frame in the drive runs ({fig['bytes_per_frame_real'] / 1e3:.0f} kB "
            f"in a drive at time scale 1: {real['frames']} frames, {real['bytes'] / 1e6:.1f} MB); a driving cycle "
            f"(one frame) every {fig['cycle_s']:.2f} s there: {fig['frames_per_h']:.0f} frames, "
            f"{fig['mb_per_h']:.0f} MB an hour of driving"], fig


def _cycle_item(cfg):
    """() -> a new Item as the loop hands one over: a rendered frame of corridor-01, its segments, 5 moves."""
    from robot.commands.perceive import render_world
    from robot.perception import Perception
    from robot.supervisor.recorder import Item, segments_of

    raw = render_world(str(project_path("data/arrangements/experiment/corridor-01.yaml")), cfg, np.random.default_rng(0))
    segs, s0 = Perception(cfg).perceive(raw)
    moves = [{"move": "F", "commanded": 100.0, "ok": True, "odometry": {"x_mm": 1.0, "y_mm": 0.0, "theta_deg": 0.0},
              "true_pose": None}] * 5
    n = [0]

    def item():
        n[0] += 1
        return Item(n[0], time.time_ns(), raw, {"x_mm": 0.0, "y_mm": 0.0, "theta_deg": 0.0}, None, segments_of(segs),
                    np.asarray(s0, float).round(3).tolist(), {"state": "ACTING", "label": "corridor", "executed": "FFFFF"},
                    list(moves))
    return item


def report(rounds: dict | None = None) -> tuple[list[str], str]:
    rounds = {**ROUNDS, **(rounds or {})}
    lines = [f"machine: {os.cpu_count()} cores; {load_line()}"]
    summary = []
    drive = None
    for w in ("drive", "stand"):
        world, cycles, extra, skip = WORKLOADS[w]
        lines.append(f"{w} across runs: run --world {world} --cycles {cycles} {' '.join(extra)}, {rounds[w]} rounds "
                     f"x 2 modes, interleaved (first {skip} cycle(s) of each run left out)")
        per = interleaved(w, rounds[w])
        lines += describe(w, per)
        c = costs(per)
        summary.append(f"{w} {np.median(per['off']['cycle']):.0f} ms: {np.median(c):+.1f} % ({min(c):+.1f}..{max(c):+.1f}), "
                       f"CPU {cpu_cost(per)[0]:+.2f} ms a cycle")
        drive = per if w == "drive" else drive
    ph = phases_stand()
    pc = phase_costs(ph)
    on = [x for o, c in ph if o for x in c]
    off = [x for o, c in ph if not o for x in c]
    lines.append(f"stand in one process, the recorder handed over and taken away every {PHASE_K} cycles "
                 f"({PHASE_CYCLES} cycles): on {trimmed_mean(on):.2f} ms, off {trimmed_mean(off):.2f} ms "
                 f"(interquartile means); cost per phase {', '.join(f'{v:+.1f}' for v in pc)} %; median "
                 f"{np.median(pc):+.1f} % (range {min(pc):+.1f} .. {max(pc):+.1f}), goal < {GOAL_PCT:g} %: "
                 f"{'met' if np.median(pc) < GOAL_PCT else 'NOT met'}")
    summary.append(f"stand in one process {trimmed_mean(off):.0f} ms: {np.median(pc):+.1f} % ({min(pc):+.1f}..{max(pc):+.1f})")
    size_lines, fig = size_per_hour(drive)
    lines += size_lines
    lines.append(f"({load_line()})")
    return lines, (f"{'; '.join(summary)}; goal < {GOAL_PCT:g} %; {fig['bytes_per_frame_real'] / 1e3:.0f} kB a frame, "
                   f"{fig['frames_per_h']:.0f} frames/h driving at time scale 1: {fig['mb_per_h']:.0f} MB/h; "
                   f"{lines[0].split('; ')[1]} -> {load_line()}")


def benchmarks(cfg) -> list[Bench]:
    import atexit
    import shutil

    from robot.supervisor.recorder import Recorder

    state: dict = {}

    def folder() -> Path:
        d = Path(tempfile.mkdtemp(prefix="bench-record-"))
        atexit.register(shutil.rmtree, d, True)
        return d

    def hand_setup():
        state["item"] = state.get("item") or _cycle_item(cfg)
        state["hand"] = Recorder(folder(), max_frames_queued=10 ** 6)      # its queue never full

    def hand():
        state["hand"].cycle(state["item"]())

    def work_setup():
        state["hand"].close()                  # its backlog written before the writer's work is timed
        state["work"] = Recorder(folder())
        state["work"]._queue.put(None)         # its thread stopped: the work is timed in this one
        state["work"]._thread.join()

    def work():
        state["work"]._write(state["item"]())

    loop = Bench("record: cost to run's loop, size an hour (the note)", lambda: None, n=1, warmup=0)

    def measure():
        if "work" in state:
            state["work"]._finish_file()
        t0 = time.perf_counter()
        _, summary = report()
        loop.note = f"{summary}; {time.perf_counter() - t0:.0f} s; median column: the whole measurement"

    loop.fn = measure
    return [Bench("record: hand one cycle to the writer (the loop)", hand, n=50, warmup=2, setup=hand_setup,
                  note="what the control loop pays per cycle: the writer's queue had room"),
            Bench("record: the writer's work for one cycle (its thread)", work, n=30, warmup=2, setup=work_setup,
                  note="PNG (Huffman), base64, one zstd chunk, fsync: a 720 x 576 frame and 5 moves"),
            loop]


def main(argv: list[str] | None = None) -> int:
    from tools.bench.core import machine

    p = argparse.ArgumentParser(prog="python -m tools.bench.bench_record", description=__doc__.splitlines()[0])
    p.add_argument("--rounds", type=int, default=None, help="rounds per workload (default: "
                   + ", ".join(f"{w} {n}" for w, n in ROUNDS.items()) + ")")
    args = p.parse_args(argv)
    print(f"machine: {machine()}", flush=True)
    lines, summary = report({w: args.rounds for w in ROUNDS} if args.rounds else None)
    print("\n".join(lines))
    print(f"summary: {summary}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
