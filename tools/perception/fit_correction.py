"""Refit the correction models of paper Sect. 2.2.2 on segments of the simulated camera.

    python -m tools.fit_correction [--n 13000] [--seed 0] [--out out/fig4] [--config F]

Collects segments of fully visible obstacles as the paper did (13,000 obstacles, distance
d uniform in [0.42, 4.0] m, bearing uniform), rendered by the simulated camera and put
through the robot's own perception (unfold, segment).  Several obstacles share a frame,
spaced in bearing so that none hides another.  Fits

    w = a y + b h + c     for y <= 135 and for y > 135   (paper: R^2 0.97 and 0.80)
    y = a w + b           all segments                   (paper Eq. 1: 0.265, 87.0, R^2 0.98)
    w = a y + b           all segments                   (paper Fig. 4: 3.68, -316.2)

prints the coefficients and R^2 beside the paper's, the rms of the paper's own formulas on
these segments, and writes the relation plots of the paper's Fig. 4 as PNG.
"""
from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from robot.config import load_config
from tools.plot import GREEN, RED, BLACK, BLUE, Figure, hstack, save_png

PX_PER_RAD = 1571 / (2 * math.pi)
PAPER = {"far": (2.12, 1.35, -197.6, 0.97), "near": (3.53, -0.039, -291.4, 0.80),
         "y_from_w": (0.265, 87.0, 0.98), "w_from_y": (3.68, -316.2, float("nan"))}
COLORS = ("red", "green", "yellow")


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


def bearing_px(dx: float, dy: float, theta_deg: float, pan_w: int = 1571) -> float:
    """Panorama x [px] of a world direction (dx, dy) seen from heading theta_deg (+ = right)."""
    alpha = math.atan2(dy, dx) - math.radians(theta_deg)          # CCW from forward, + = left
    x = -alpha * pan_w / (2 * math.pi)
    return (x + pan_w / 2) % pan_w - pan_w / 2


def place(rng: np.random.Generator, k: int, d_range=(0.42, 4.0), radius=0.2, gap_deg=4.0, tries=200):
    """Up to k (distance m, bearing rad CCW) pairs whose angular extents, +-asin(R/d), keep
    gap_deg apart: no obstacle hides another."""
    out = []
    for _ in range(tries):
        if len(out) == k:
            break
        d, b = rng.uniform(*d_range), rng.uniform(-math.pi, math.pi)
        half = math.asin(radius / d)
        ok = all(abs((b - b2 + math.pi) % (2 * math.pi) - math.pi) > half + math.asin(radius / d2)
                 + math.radians(gap_deg) for d2, b2 in out)
        if ok:
            out.append((d, b))
    return out


def match(segs: np.ndarray, truth: list[tuple[str, float, float]], pan_w: int = 1571):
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
            dx = abs((seg["x"] - xt + pan_w / 2) % pan_w - pan_w / 2)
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
            truth.append((col, bearing_px(ox - pose.x, oy - pose.y, pose.theta_deg, pan_w),
                          math.asin(radius / d) * PX_PER_RAD))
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


def paper_rms(c: Collected, split_y: float = 135.0) -> dict:
    """rms residual of the paper's own formulas on these segments [px]."""
    far = c.y <= split_y
    P = PAPER
    rf = c.w - (P["far"][0] * c.y + P["far"][1] * c.h + P["far"][2])
    rn = c.w - (P["near"][0] * c.y + P["near"][1] * c.h + P["near"][2])
    ry = c.y - (P["y_from_w"][0] * c.w + P["y_from_w"][1])

    def rms(v):
        return float(np.sqrt(np.mean(v ** 2))) if v.size else float("nan")
    return {"far": rms(rf[far]), "near": rms(rn[~far]), "y_from_w": rms(ry)}


def figures(c: Collected, fits: dict, split_y: float = 135.0) -> list[np.ndarray]:
    """Paper Fig. 4: h over y (split marked), w over h, w over y with the fitted lines."""
    far = c.y <= split_y
    lab_f, lab_n = f"y <= {split_y:g}", f"y > {split_y:g}"
    f1 = Figure(title="h over y", xlabel="y [px]", ylabel="h [px]", width=960, height=360, legend="upper left")
    f1.scatter(c.y[far], c.h[far], RED, lab_f, size=1).scatter(c.y[~far], c.h[~far], GREEN, lab_n, size=1)
    hmax = float(np.max(c.h)) if c.h.size else 1.0
    f1.line([split_y, split_y], [0, hmax * 1.05], BLACK, "", size=1)
    f2 = Figure(title="w over h", xlabel="h [px]", ylabel="w [px]", width=480, height=360, legend="upper left")
    f2.scatter(c.h[far], c.w[far], RED, lab_f, size=1).scatter(c.h[~far], c.w[~far], GREEN, lab_n, size=1)
    f3 = Figure(title="w over y", xlabel="y [px]", ylabel="w [px]", width=480, height=360, legend="upper left")
    f3.scatter(c.y[far], c.w[far], RED, lab_f, size=1).scatter(c.y[~far], c.w[~far], GREEN, lab_n, size=1)
    ys = np.array([float(np.min(c.y)), float(np.max(c.y))]) if c.y.size else np.array([85.0, 200.0])
    a, b = fits["w_from_y"][0]
    f3.line(ys, a * ys + b, BLACK, f"fit w = {a:.2f} y {b:+.1f}")
    f3.line(ys, PAPER["w_from_y"][0] * ys + PAPER["w_from_y"][1], BLUE, "paper w = 3.68 y - 316.2", size=1)
    return [f1.render(), f2.render(), f3.render()]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tools.fit_correction", description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=None)
    ap.add_argument("--n", type=int, default=13000, help="obstacles to collect (paper: 13,000)")
    ap.add_argument("--per-frame", type=int, default=4, help="obstacles per rendered frame")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default="out/fig4", help="PNG prefix (writes PREFIX.png and PREFIX-*.png)")
    args = ap.parse_args(argv)
    cfg = load_config(args.config)
    rng = np.random.default_rng(args.seed)
    c = collect(cfg, args.n, rng, args.per_frame)
    split = cfg.correction.split_y
    fits, rms = fit_all(c, split), paper_rms(c, split)
    print(f"obstacles rendered {c.n_placed}, segments matched {len(c.w)}, missed {c.n_missed}, "
          f"unmatched segments {c.n_extra} (seed {args.seed})")
    print(f"{'relation':30s} | {'paper':32s} | {'this camera':40s} | n     | paper formula rms")
    names = {"far": f"w = a y + b h + c, y <= {split:g}", "near": f"w = a y + b h + c, y > {split:g}",
             "y_from_w": "y = a w + b (all)", "w_from_y": "w = a y + b (all)"}
    for key in ("far", "near", "y_from_w", "w_from_y"):
        coef, r2, n = fits[key]
        p = PAPER[key]
        ptxt = ", ".join(f"{v:g}" for v in p[:-1]) + (f"  R2 {p[-1]:.2f}" if not math.isnan(p[-1]) else "")
        otxt = ", ".join(f"{v:.3f}" if abs(v) < 10 else f"{v:.1f}" for v in coef) + f"  R2 {r2:.3f}"
        rtxt = f"{rms[key]:.2f} px" if key in rms else ""
        print(f"{names[key]:30s} | {ptxt:32s} | {otxt:40s} | {n:5d} | {rtxt}")
    print("config lines (correction section) for these fits:")
    print(f"  far: [{fits['far'][0][0]:.3f}, {fits['far'][0][1]:.3f}, {fits['far'][0][2]:.1f}]")
    print(f"  near: [{fits['near'][0][0]:.3f}, {fits['near'][0][1]:.3f}, {fits['near'][0][2]:.1f}]")
    print(f"  y_from_w: [{fits['y_from_w'][0][0]:.4f}, {fits['y_from_w'][0][1]:.2f}]")
    imgs = figures(c, fits, split)
    out = Path(args.out)
    for img, suffix in zip(imgs, ("y-h", "h-w", "y-w")):
        save_png(out.with_name(out.name + f"-{suffix}.png"), img)
    import cv2

    bottom = hstack(imgs[1:])
    top = cv2.copyMakeBorder(imgs[0], 0, 0, 0, max(0, bottom.shape[1] - imgs[0].shape[1]),
                             cv2.BORDER_CONSTANT, value=(255, 255, 255))
    save_png(out.with_name(out.name + ".png"), np.vstack([top, bottom]))
    print(f"wrote {out}.png and {out}-y-h.png, -h-w.png, -y-w.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
