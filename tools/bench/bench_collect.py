"""Benchmark of collect-fm in the simulated world: one 10-step sequence, end to end (budget 3 s).

Each call records one sequence into a fresh folder: connect to the in-process simulated
Pioneer at collect_fm.time_scale, place the set-up, then 10 x (move or turn, render, perceive,
associate) and the crash-safe write.  About 1 s of it is start-up (camera rays, 120 set-up
files, the P2OS handshake), paid once per collection; the steps' 2 s (200 ms a step) keep
the paper-sized collection (120 sequences of ~55 steps) under ~22 minutes.
"""
from __future__ import annotations

import dataclasses
import itertools
import shutil
import tempfile
from pathlib import Path

from tools.bench import Bench

STEPS = 10


def benchmarks(cfg) -> list[Bench]:
    from robot.collect import collect_fm

    c = dataclasses.replace(cfg.collect_fm, steps_min=STEPS, steps_max=STEPS)
    cfg = dataclasses.replace(cfg, collect_fm=c, robot=dataclasses.replace(cfg.robot, port="sim://bench-collect"))
    counter = itertools.count()

    def one():
        tmp = Path(tempfile.mkdtemp(prefix="bench-collect-"))
        try:
            # sequence 0 (set-up fm-001, an obstacle 0.5 m ahead), another seed each call
            k = next(counter)
            collect_fm(cfg, tmp / "ds", 1, seed=k, progress=False)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    return [Bench(f"collect-fm: one {STEPS}-step sequence (time scale {c.time_scale:g})", one, n=5, warmup=1,
                  budget_ms=3000.0, note="connect + set-up + 10 x (motion, render, perceive, associate) + write")]
