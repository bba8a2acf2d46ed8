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


def _frames_14(cfg, k: int = 20) -> list[np.ndarray]:
    """Frames of 14 obstacles of colours drawn freely (seed 1): a wide arrangement ahead, two
    rows of seven at 1-4 m, so that obstacles of one colour overlap in view and the split works."""
    from robot.sim.omnicam import OmniCamera
    from robot.sim.arrangement import Obstacle, Pose

    cam = OmniCamera.from_config(cfg)
    rng = np.random.default_rng(1)
    cx, cy = cfg.camera.sim.room_center_m
    frames = []
    while len(frames) < k:
        obs = []
        while len(obs) < 14:
            d, b = rng.uniform(0.8, 4.0), rng.uniform(-math.pi * 0.6, math.pi * 0.6)
            o = Obstacle(cx + d * math.sin(-b), cy - 1.5 + d * math.cos(b), ("red", "green", "yellow")[rng.integers(3)])
            if all(math.hypot(o.x - q.x, o.y - q.y) > 0.45 for q in obs):
                obs.append(o)
        frames.append(cam.render(obs, Pose(cx, cy - 1.5, 90.0), rng))
    return frames


def benchmarks(cfg) -> list[Bench]:
    from robot.perception import Perception

    perception = Perception(cfg)
    frames = _frames(cfg)
    cycle = itertools.cycle(frames)

    def one():
        return perception.perceive(next(cycle))

    frames_14 = _frames_14(cfg)
    cycle_14 = itertools.cycle(frames_14)
    n_parts = sum(int((perception.segments(f)["merged"] >= 0).sum()) for f in frames_14)

    def one_14():
        return perception.perceive(next(cycle_14))

    split = "on" if perception.split is not None else "off"
    return [Bench("perception: unfold + segment + correct", one, n=200, warmup=5, budget_ms=5.0,
                  note=f"{len(frames)} frames cycled, {cfg.perception.interpolation} unfolding"),
            Bench("perception: a frame of 14 obstacles, split included", one_14, n=200, warmup=5, budget_ms=5.0,
                  note=f"{len(frames_14)} frames cycled, split {split}, {n_parts} split parts in them")]
