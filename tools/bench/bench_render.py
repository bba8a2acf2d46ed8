"""Benchmark of the rendered omnidirectional camera (issue 3: at most 30 ms per raw frame).

An experiment-like arrangement (paper Sect. 4.2): 10 obstacles over about 3 x 4 m, the
robot standing in the entrance, level with the first pair.  Each timed call renders one
full 720 x 576 frame: background, obstacles, lighting, blur and sensor noise.
"""
from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from robot.sim.omnicam import OmniCamera
from tools.bench import Bench

# a funnel-shaped corridor: (x, y) in m, world frame; the robot at (0, 0) facing +y
ARRANGEMENT = ((-0.62, 0.00, "red"), (0.62, 0.00, "green"), (-0.70, 0.75, "yellow"), (0.68, 0.72, "red"),
               (-0.85, 1.45, "green"), (0.80, 1.50, "yellow"), (-1.05, 2.15, "red"), (0.98, 2.20, "green"),
               (-1.40, 2.80, "yellow"), (1.30, 2.90, "red"))


def benchmarks(cfg) -> list[Bench]:
    cam = OmniCamera.from_config(cfg)
    obstacles = [SimpleNamespace(x=x, y=y, color=c) for x, y, c in ARRANGEMENT]
    rng = np.random.default_rng(cfg.camera.sim.seed)
    poses = [SimpleNamespace(x=0.01 * k, y=0.077 * k, theta_deg=90.0 + 3.0 * k) for k in range(8)]
    state = {"k": 0}

    def render_one():
        state["k"] = (state["k"] + 1) % len(poses)      # a few poses, as a drive would give
        return cam.render(obstacles, poses[state["k"]], rng)

    return [Bench("render raw frame (10 obstacles, 720x576)", render_one, n=100, warmup=5, budget_ms=30.0,
                  note="docs/simulated-world.md set A, noise + blur + lighting")]
