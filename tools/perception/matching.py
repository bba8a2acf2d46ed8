"""Segments of the simulated camera matched to the obstacles they came from, and the linear
fits of the correction models (paper Sect. 2.2.2); used by the command lines
tools/perception/fit_correction.py and tools/perception/measure_perception.py.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pta import geometry

COLORS = ("red", "green", "yellow")


def truth_of(dx: float, dy: float, theta_deg: float, color: str, radius: float, pan_w: int):
    """(colour, x_true px, half-width px) of an obstacle whose centre is (dx, dy) m from the robot
    (world frame) seen from heading theta_deg: the column of its centre (+ = right) and half
    its segment width K asin(R / d)."""
    x = float(geometry.x_of_world(dx, dy, theta_deg, pan_w))
    half = float(geometry.width_at(math.hypot(dx, dy), radius, pan_w)) / 2
    return color, x, half


@dataclass
class Collected:
    """Segments matched to the obstacles they came from; arrays of shape (n,)."""

    d: np.ndarray          # true centre distance [m]
    x_true: np.ndarray     # true bearing as panorama x [px], + = robot's right
    w: np.ndarray
    h: np.ndarray
    x: np.ndarray
    y: np.ndarray
    n_placed: int          # obstacles rendered
    n_missed: int          # obstacles without a matching segment
    n_extra: int           # segments matching no obstacle


def place(rng: np.random.Generator, k: int, d_range=(0.42, 4.0), radius=0.2, gap_deg=4.0, tries=200):
    """Up to k (distance m, bearing rad CCW) pairs whose angular extents, +-asin(R/d), keep
    gap_deg apart: no obstacle hides another."""
    out = []
    for _ in range(tries):
        if len(out) == k:
            break
        d, b = rng.uniform(*d_range), rng.uniform(-math.pi, math.pi)
        half = float(geometry.half_width_rad(d, radius))
        ok = all(abs(float(geometry.wrap_angle(b - b2))) > half + float(geometry.half_width_rad(d2, radius))
                 + math.radians(gap_deg) for d2, b2 in out)
        if ok:
            out.append((d, b))
    return out


def match(segs: np.ndarray, truth: list[tuple[str, float, float]], pan_w: int):
    """Pair segments with true obstacles by colour and nearest bearing.

    truth : [(colour, x_true px, half-width px), ...].  A segment matches the obstacle of
    its colour with the nearest bearing if it lies within the obstacle's half-width (+4 px).
    Returns (pairs [(truth index, segment index)], unmatched truth indices, unmatched segment
    indices).  Each obstacle takes at most one segment (the nearest in bearing).
    """
    pairs, used = [], set()
    cand = []
    for t, (col, xt, half) in enumerate(truth):
        for s, seg in enumerate(segs):
            if seg["color"] != col:
                continue
            dx = abs(geometry.wrap_x_one(seg["x"] - xt, pan_w))
            if dx <= half + 4.0:
                cand.append((dx, t, s))
    taken_t = set()
    for dx, t, s in sorted(cand):
        if t in taken_t or s in used:
            continue
        pairs.append((t, s))
        taken_t.add(t)
        used.add(s)
    miss = [t for t in range(len(truth)) if t not in taken_t]
    extra = [s for s in range(len(segs)) if s not in used]
    return pairs, miss, extra


def collect(cfg, n: int, rng: np.random.Generator, per_frame: int = 4, d_range=(0.42, 4.0)) -> Collected:
    """Render n fully visible obstacles (per_frame at a time) and measure their segments."""
    from robot.perception import Perception
    from robot.sim.omnicam import OmniCamera
    from robot.sim.world import Obstacle, Pose

    cam = OmniCamera(cfg.camera.sim, cfg.camera.calibration, cfg.camera.width, cfg.camera.height,
                     cfg.world.obstacle_diameter_m, cfg.world.obstacle_height_m)
    perception = Perception(cfg)
    radius = cfg.world.obstacle_diameter_m / 2
    pan_w = cfg.perception.pan_w
    cxr, cyr = cfg.camera.sim.room_center_m
    rows = []
    placed = missed = extra = 0
    while placed < n:
        # robot near the room's centre, random heading: every obstacle stays inside the lab
        pose = Pose(cxr + rng.uniform(-0.5, 0.5), cyr + rng.uniform(-0.5, 0.5), rng.uniform(0, 360))
        spots = place(rng, min(per_frame, n - placed), d_range, radius)
        obs, truth, dist = [], [], []
        for d, b in spots:
            a = math.radians(pose.theta_deg) + b
            ox, oy = pose.x + d * math.cos(a), pose.y + d * math.sin(a)
            col = COLORS[int(rng.integers(len(COLORS)))]
            obs.append(Obstacle(ox, oy, col))
            truth.append(truth_of(ox - pose.x, oy - pose.y, pose.theta_deg, col, radius, pan_w))
            dist.append(d)
        segs = perception.segments(cam.render(obs, pose, rng))
        pairs, miss, ext = match(segs, truth, pan_w)
        placed += len(obs)
        missed += len(miss)
        extra += len(ext)
        for t, s in pairs:
            sg = segs[s]
            rows.append((dist[t], truth[t][1], sg["w"], sg["h"], sg["x"], sg["y"]))
    a = np.array(rows, float).reshape(-1, 6)
    return Collected(*a.T, n_placed=placed, n_missed=missed, n_extra=extra)


def linfit(cols: list[np.ndarray], target: np.ndarray) -> tuple[np.ndarray, float]:
    """Least squares target = sum(coef_i col_i) + const; returns (coef with const last, R^2)."""
    A = np.column_stack(list(cols) + [np.ones(len(target))])
    coef, *_ = np.linalg.lstsq(A, target, rcond=None)
    ss_res = float(np.sum((target - A @ coef) ** 2))
    ss_tot = float(np.sum((target - target.mean()) ** 2))
    return coef, (1.0 - ss_res / ss_tot) if ss_tot > 0 else float("nan")


def fit_all(c: Collected, split_y: float = 135.0) -> dict:
    """The paper's four relations on collected segments: name -> (coef, R^2, n)."""
    far = c.y <= split_y
    out = {}
    for name, m in (("far", far), ("near", ~far)):
        out[name] = (*linfit([c.y[m], c.h[m]], c.w[m]), int(m.sum())) if m.sum() >= 4 else \
            (np.full(3, np.nan), float("nan"), int(m.sum()))
    out["y_from_w"] = (*linfit([c.w], c.y), len(c.y))
    out["w_from_y"] = (*linfit([c.y], c.w), len(c.y))
    return out
