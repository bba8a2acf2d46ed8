"""The correction models' relations (paper Sect. 2.2.2, Fig. 4) on rendered segments: segments of
the simulated camera matched to the obstacles they came from, the linear fits, the paper's
formulas' residuals, and the Fig. 4 panels; used by the command lines
tools/perception/fit_correction.py and tools/perception/measure_perception.py.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pta import geometry
from tools.plot import GREEN, RED, BLACK, BLUE, Figure

COLORS = ("red", "green", "yellow")
PAPER = {"far": (2.12, 1.35, -197.6, 0.97), "near": (3.53, -0.039, -291.4, 0.80),
         "y_from_w": (0.265, 87.0, 0.98), "w_from_y": (3.68, -316.2, float("nan"))}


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
    y_edge: np.ndarray | None = None   # sub-pixel top edge [px] (pta.segment.edge_rows)
    h_edge: np.ndarray | None = None   # height between the sub-pixel edges [px]
    color: np.ndarray | None = None    # the obstacle's colour name
    w_true: np.ndarray | None = None   # the width its true distance gives, K asin(R / d) [px]

    def features(self, kind: str = "bbox") -> tuple[np.ndarray, np.ndarray]:
        """(y, h) that the w-hat models read: the bbox's (``bbox``) or the sub-pixel edges' (``edges``)."""
        if kind == "bbox":
            return self.y, self.h
        if kind != "edges" or self.y_edge is None or self.h_edge is None:
            raise ValueError(f"features: {kind!r}: not collected (bbox, or edges when collected)")
        return self.y_edge, self.h_edge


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


def collect(cfg, n: int, rng: np.random.Generator, per_frame: int = 4, d_range=(0.42, 4.0),
            perception_cfg=None) -> Collected:
    """Render n fully visible obstacles (per_frame at a time) and measure their segments.

    perception_cfg : the config the perception reads (default ``cfg``), e.g. with the
    camera.calibration that ``calibrate`` found on the rendered camera's frames.
    """
    from robot.perception import Perception
    from robot.sim.omnicam import OmniCamera
    from robot.sim.arrangement import Obstacle, Pose

    cam = OmniCamera.from_config(cfg)
    perception = Perception(cfg if perception_cfg is None else perception_cfg)
    perception.split = None      # the obstacles stand apart, and the split reads the very model fitted here,
    perception.shape = None      # as do the shape rules (pta/shape.py)
    radius = cfg.world.obstacle_diameter_m / 2
    pan_w = cfg.perception.pan_w
    cxr, cyr = cfg.camera.sim.room_center_m
    rows, colors = [], []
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
        raw = cam.render(obs, pose, rng)
        segs = perception.segments(raw)
        edges = perception.edges(raw, segs)
        pairs, miss, ext = match(segs, truth, pan_w)
        placed += len(obs)
        missed += len(miss)
        extra += len(ext)
        for t, s in pairs:
            sg = segs[s]
            rows.append((dist[t], truth[t][1], sg["w"], sg["h"], sg["x"], sg["y"], *edges[s], 2 * truth[t][2]))
            colors.append(truth[t][0])
    a = np.array(rows, float).reshape(-1, 9)
    return Collected(*a.T[:6], n_placed=placed, n_missed=missed, n_extra=extra, y_edge=a[:, 6], h_edge=a[:, 7],
                     color=np.array(colors, dtype=str), w_true=a[:, 8])


def linfit(cols: list[np.ndarray], target: np.ndarray, weights: np.ndarray | None = None) -> tuple[np.ndarray, float]:
    """Least squares target = sum(coef_i col_i) + const, each squared residual times ``weights`` (None:
    all 1); returns (coef with const last, R^2 of the unweighted residuals)."""
    A = np.column_stack(list(cols) + [np.ones(len(target))])
    if weights is None:
        coef, *_ = np.linalg.lstsq(A, target, rcond=None)
    else:
        sw = np.sqrt(np.asarray(weights, np.float64))
        coef, *_ = np.linalg.lstsq(A * sw[:, None], target * sw, rcond=None)
    ss_res = float(np.sum((target - A @ coef) ** 2))
    ss_tot = float(np.sum((target - target.mean()) ** 2))
    return coef, (1.0 - ss_res / ss_tot) if ss_tot > 0 else float("nan")


WEIGHTINGS = ("px", "relative")


def fit_all(c: Collected, split_y: float = 135.0, features: str = "bbox", weighting: str = "px") -> dict:
    """The paper's four relations on collected segments: name -> (coef, R^2, n).

    features : the (y, h) that the far and near w-hat models are fitted on and split by
    (:meth:`Collected.features`); y = a w + b and w = a y + b stay on the bbox's y.
    weighting : what the far and near models' least squares minimise: ``px``, w - w-hat (the paper),
        or ``relative``, (w - w-hat) / w, the relative error of the distance w-hat gives (d ~ 1 / w): a
        px fit is ruled by the near obstacles' wide segments and leaves the far ones' 2-3 % off.
    """
    if weighting not in WEIGHTINGS:
        raise ValueError(f"weighting: {weighting!r} is not one of {', '.join(WEIGHTINGS)}")
    y, h = c.features(features)
    far = y <= split_y
    out = {}
    for name, m in (("far", far), ("near", ~far)):
        wgt = None if weighting == "px" else 1.0 / np.maximum(c.w[m], 1.0) ** 2
        out[name] = (*linfit([y[m], h[m]], c.w[m], wgt), int(m.sum())) if m.sum() >= 4 else \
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
