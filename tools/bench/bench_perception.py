"""Benchmark of perception: unfold + segment + correct of one raw frame (budget 5 ms).

Frames are rendered once by the simulated camera (the experiment arrangements' start frames
when they exist, else random placements) and cycled, so the median runs over many frames.
"""
from __future__ import annotations

import glob
import itertools
import math

import numpy as np

from tools.bench import Bench


def _frames(cfg, k: int = 20) -> list[np.ndarray]:
    from robot.config import project_path
    from robot.sim.omnicam import OmniCamera
    from robot.sim.arrangement import Obstacle, Pose, load_arrangement

    cam = OmniCamera.from_config(cfg)
    rng = np.random.default_rng(0)
    paths = sorted(glob.glob(str(project_path("data/arrangements/experiment") / "*.yaml")))[:k]
    frames = []
    for p in paths:
        arr = load_arrangement(p, cfg.world)
        frames.append(cam.render(arr.obstacles, arr.robot, rng))
    while len(frames) < k:                      # random arrangements of 6 obstacles
        obs = []
        for _ in range(6):
            d, b = rng.uniform(0.6, 3.5), rng.uniform(-math.pi, math.pi)
            obs.append(Obstacle(d * math.cos(b), 1.5 + d * math.sin(b), ("red", "green", "yellow")[len(obs) % 3]))
        frames.append(cam.render(obs, Pose(0.0, 1.5, 90.0), rng))
    return frames


def benchmarks(cfg) -> list[Bench]:
    from robot.perception import Perception

    perception = Perception(cfg)
    frames = _frames(cfg)
    cycle = itertools.cycle(frames)

    def one():
        return perception.perceive(next(cycle))

    return [Bench("perception: unfold + segment + correct", one, n=200, warmup=5, budget_ms=5.0,
                  note=f"{len(frames)} frames cycled, {cfg.perception.interpolation} unfolding")]
