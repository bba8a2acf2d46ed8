"""Benchmarks of the passability referee and the arrangement generator.

The referee is called once per generator candidate that passes the cheap rules and once
per experiment arrangement in tests and experiments: aim well under 0.5 s per call.
"""
from __future__ import annotations

from robot.config import project_path
from robot.sim.groundtruth import passable
from robot.sim.arrangement import load_arrangement
from tools.bench import Bench
from tools.gen_arrangements import generate_all


def benchmarks(cfg) -> list[Bench]:
    w = cfg.world
    root = project_path("data/arrangements/experiment")
    corridor = load_arrangement(root / "corridor-01.yaml", w)
    dead_end = load_arrangement(root / "dead_end-01.yaml", w)
    return [
        Bench("ground truth, corridor (1 cm grid)", lambda: passable(corridor, w.passage_disc_m,
                                                                       w.obstacle_diameter_m),
              n=50, budget_ms=500.0),
        Bench("ground truth, dead end (1 cm grid)", lambda: passable(dead_end, w.passage_disc_m,
                                                                       w.obstacle_diameter_m),
              n=50, budget_ms=500.0),
        Bench("generate all arrangements (seed 0, in memory)", lambda: generate_all(0), n=3, warmup=0,
              note="60 experiment + 120 FM + 6 IM"),
    ]
