"""A synthetic forward-model dataset from the camera geometry alone (no rendering); the module
docstring of tools/fm/synth_fm.py (its command line) tells what it is and is not."""
from __future__ import annotations

import math

import numpy as np

from pta import geometry
from pta.moves import Move
from robot.datasets.fm import DatasetWriter, SequenceBuilder
from tools.fm.camera import Camera

COLORS = ("red", "green", "yellow")


def _noisy(seg: np.ndarray, rng: np.random.Generator, sd: float, pan_w: int) -> np.ndarray:
    """Independent jitter of the four bbox edges, rounded to pixels: (n, 4) -> (n, 4)."""
    e = rng.normal(0.0, sd, (len(seg), 4))  # left, right, top, bottom
    w, h, x, y = seg.T
    w2 = np.maximum(np.round(w + e[:, 1] - e[:, 0]), 1)
    x2 = np.round(2 * (x + (e[:, 0] + e[:, 1]) / 2)) / 2
    y2 = np.round(y + e[:, 2])
    h2 = np.maximum(np.round(h + e[:, 3] - e[:, 2]), 1)
    x2 = geometry.wrap_x(x2, pan_w)
    return np.stack([w2, h2, x2, y2], axis=1)


def perceive(cam: Camera, pose, obstacles: np.ndarray, rng: np.random.Generator, noise_sd: float,
             horizon_row: float = 85.0, min_area: float = 150.0, min_gap_m: float = 0.02):
    """Visible segments of ``obstacles`` (n, 2) world m from ``pose`` (x_m, y_m, theta_deg).
    Returns (indices of the visible obstacles, (k, 4) noisy (w, h, x, y))."""
    dx, dy = obstacles[:, 0] - pose[0], obstacles[:, 1] - pose[1]
    d = np.hypot(dx, dy)
    alpha = np.angle(np.exp(1j * (np.arctan2(dy, dx) - math.radians(pose[2]))))
    seg = cam.segment(np.maximum(d, cam.radius_m + 1e-6), alpha)
    vis = (d > cam.radius_m + min_gap_m) & (seg[:, 3] >= horizon_row) & (seg[:, 0] * seg[:, 1] >= min_area)
    idx = np.flatnonzero(vis)
    return idx, _noisy(seg[idx], rng, noise_sd, cam.pan_w)


def make_sequence(i: int, cam: Camera, rng: np.random.Generator, step_m: float = 0.077,
                  turn_deg: float = 13.7, motion_noise: float = 0.03, noise_sd: float = 1.0,
                  mean_len: int = 55, contact_m: float = 0.5):
    """Sequence number ``i``: one or two obstacles, distance and heading varied systematically
    with i (golden-ratio spread), random moves (F 1/2, L 1/4, R 1/4; a turn instead of a
    forward move that would bring an obstacle centre within ``contact_m``)."""
    frac = (i * 0.6180339887) % 1.0
    d0 = 0.8 + 3.2 * frac
    heading = 90.0 + (i * 47.0) % 360.0 - 180.0
    bear0 = math.radians(heading + rng.uniform(-40, 40))
    obst = [(d0 * math.cos(bear0), d0 * math.sin(bear0))]
    if i % 2:
        d1, b1 = rng.uniform(0.8, 4.0), bear0 + rng.choice([-1, 1]) * rng.uniform(0.3, 1.5)
        obst.append((d1 * math.cos(b1), d1 * math.sin(b1)))
    obst = np.array(obst)
    colors = rng.choice(len(COLORS), size=len(obst), replace=len(obst) > len(COLORS))
    pose = np.array([0.0, 0.0, heading])
    b = SequenceBuilder(info={"generator": "tools.synth_fm", "index": str(i), "d0_m": f"{d0:.3f}"})
    n = int(rng.integers(mean_len - 10, mean_len + 11))
    track = np.arange(len(obst))       # current track id of each obstacle
    seen_last = np.zeros(len(obst), bool)
    next_id = len(obst)
    for t in range(n + 1):
        idx, seg = perceive(cam, pose, obst, rng, noise_sd)
        seen = np.zeros(len(obst), bool)
        seen[idx] = True
        for j in np.flatnonzero(seen & ~seen_last & (t > 0)):  # reappeared: a new track
            track[j], next_id = next_id, next_id + 1
        seen_last = seen
        b.observe(seg, colors[idx], track[idx], true_pose=pose.copy())
        if t == n:
            break
        m = Move(int(rng.choice(3, p=[0.5, 0.25, 0.25])))
        th = math.radians(pose[2])
        if m == Move.FORWARD:
            ahead = pose[:2] + step_m * np.array([math.cos(th), math.sin(th)])
            if np.min(np.hypot(*(obst - ahead).T)) < contact_m:
                m = Move(int(rng.choice([Move.LEFT, Move.RIGHT])))
        if m == Move.FORWARD:
            s = step_m * (1 + motion_noise * rng.normal())
            pose[:2] += s * np.array([math.cos(th), math.sin(th)])
        else:
            sign = 1.0 if m == Move.LEFT else -1.0
            pose[2] = (pose[2] + sign * turn_deg * (1 + motion_noise * rng.normal())) % 360.0
        b.move(m)
    return b.build()


def write_dataset(out, n: int, seed: int, cam: Camera | None = None, **kw) -> DatasetWriter:
    """Write (or resume) a synthetic dataset of ``n`` sequences; sequence i uses seed (seed, i)."""
    cam = cam or Camera.from_config()
    meta = {"source": "tools.synth_fm", "seed": seed, "sequences": n} | {k: v for k, v in kw.items()}
    writer = DatasetWriter(out, COLORS, meta=meta, pan_w=cam.pan_w)
    for i in writer.pending(n):
        writer.write(i, make_sequence(i, cam, np.random.default_rng([seed, i]), **kw))
    return writer
