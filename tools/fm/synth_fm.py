"""A synthetic forward-model dataset from the camera geometry alone (no rendering).

For trying the fit and the 50-step test before ``collect-fm`` runs, and for tests:
obstacles are cylinders seen by the sim-camera.md set-A camera, measured with the
closed-form segment model of sim-camera.md Sect. 6 (w = 2K asin(R/d), the top row at the
silhouette "horn", the bottom at the floor contact or the chassis edge), with Gaussian
jitter on every bounding-box edge; the robot moves by the executed step and turn with
relative noise.  It is a stand-in for the simulated world, not a replacement: segmentation
artefacts, occlusion and association errors are absent.

    python -m tools.synth_fm --out runs/fm-synth --sequences 120 --seed 0
"""
from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass

import numpy as np

from pta.moves import Move
from robot.dataset import DatasetWriter, SequenceBuilder

COLORS = ("red", "green", "yellow")


@dataclass(frozen=True)
class Camera:
    """The omnidirectional camera and obstacle geometry (sim-camera.md Sect. 2, set A)."""

    xi: float = 0.86
    f_px: float = 142.0
    viewpoint_m: float = 0.465
    chassis_r_m: float = 0.18
    chassis_z_m: float = 0.237
    radius_m: float = 0.20
    height_m: float = 0.30
    pan_w: int = 1571
    r_out: float = 250.0

    @classmethod
    def from_config(cls, cfg) -> "Camera":
        c = cfg.camera.sim
        return cls(xi=c.xi, f_px=c.f_px, viewpoint_m=c.viewpoint_m, chassis_r_m=c.chassis_r_m,
                   chassis_z_m=c.chassis_z_m, radius_m=cfg.world.obstacle_diameter_m / 2,
                   height_m=cfg.world.obstacle_height_m, pan_w=cfg.perception.pan_w)

    @property
    def px_per_rad(self) -> float:
        return self.pan_w / (2 * math.pi)

    def row(self, dep):
        """Depression (rad, + = below the horizon) -> continuous panorama row (sim-camera.md Sect. 3)."""
        return self.r_out - self.f_px * np.cos(dep) / (self.xi + np.sin(dep))

    def segment(self, d, alpha):
        """Noise-free segment (w, h, x, y) px of an obstacle at centre distance d (m), bearing alpha
        (rad, + = left).  Arrays of one shape -> (..., 4)."""
        d = np.asarray(d, np.float64)
        k, r = self.px_per_rad, self.radius_m
        beta = np.arcsin(np.clip(r / d, 0, 1))
        ph = np.maximum(beta - 0.5 / k, 0.0)                       # the horn, 0.5 px inside the tangent
        t_top = d * np.cos(ph) - np.sqrt(np.maximum(r * r - (d * np.sin(ph)) ** 2, 0.0))
        y = self.row(np.arctan2(self.viewpoint_m - self.height_m, t_top))  # top row (continuous)
        dep_c = math.atan2(self.viewpoint_m - self.chassis_z_m, self.chassis_r_m)
        dep_b = np.minimum(np.arctan2(self.viewpoint_m, np.maximum(d - r, 1e-6)), dep_c)
        h = self.row(dep_b) - y
        x = -k * np.asarray(alpha, np.float64)
        return np.stack(np.broadcast_arrays(2 * k * beta, h, x, y), axis=-1)

    def distance_at_width(self, w: float) -> float:
        """Centre distance (m) at which the segment is w px wide (w = 2K asin(R/d))."""
        return self.radius_m / math.sin(w / (2 * self.px_per_rad))


def _noisy(seg: np.ndarray, rng: np.random.Generator, sd: float, pan_w: int) -> np.ndarray:
    """Independent jitter of the four bbox edges, rounded to pixels: (n, 4) -> (n, 4)."""
    e = rng.normal(0.0, sd, (len(seg), 4))  # left, right, top, bottom
    w, h, x, y = seg.T
    w2 = np.maximum(np.round(w + e[:, 1] - e[:, 0]), 1)
    x2 = np.round(2 * (x + (e[:, 0] + e[:, 1]) / 2)) / 2
    y2 = np.round(y + e[:, 2])
    h2 = np.maximum(np.round(h + e[:, 3] - e[:, 2]), 1)
    x2 = np.mod(x2 + pan_w / 2, pan_w) - pan_w / 2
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
    cam = cam or Camera()
    meta = {"source": "tools.synth_fm", "seed": seed, "sequences": n} | {k: v for k, v in kw.items()}
    writer = DatasetWriter(out, COLORS, meta=meta, pan_w=cam.pan_w)
    for i in writer.pending(n):
        writer.write(i, make_sequence(i, cam, np.random.default_rng([seed, i]), **kw))
    return writer


def main(argv: list[str] | None = None) -> int:
    from robot.config import load_config
    from robot.errors import BadInputError

    ap = argparse.ArgumentParser(prog="python -m tools.synth_fm", description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="dataset folder (resumed if it exists)")
    ap.add_argument("--sequences", type=int, default=120)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--step", type=float, default=0.077, help="executed forward step, m")
    ap.add_argument("--noise", type=float, default=1.0, help="bbox edge jitter, px (s.d.)")
    ap.add_argument("--config", default=None)
    args = ap.parse_args(argv)
    try:
        cam = Camera.from_config(load_config(args.config))
        w = write_dataset(args.out, args.sequences, args.seed, cam, step_m=args.step, noise_sd=args.noise)
    except BadInputError as err:
        print(f"synth_fm: {err}", file=sys.stderr)
        return 2
    print(f"{args.out}: {len(w.completed)} sequences")
    return 0


if __name__ == "__main__":
    sys.exit(main())
