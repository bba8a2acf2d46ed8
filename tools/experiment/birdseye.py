"""Bird's-eye views of a simulation run (paper Fig. 7), drawn with OpenCV.

Frame: the robot's start, metres, ``ahead`` along its initial heading and ``left`` to its left.
* perceived obstacles: from the corrected (w, x) of the initial state through
  :func:`pta.geometry.robot_frame_xy` (the robot's "perception", not the real places);
* true obstacles: the arrangement's, drawn faintly;
* movement sequences: dead-reckoned from the moves alone (each F advances ``step_m`` along the
  current heading, each L / R turns by +- ``turn_deg``), one polyline per trial, the
  successful trial thick;
* the robot at the start: its body circle and its heading.
Image: ``View.to_px`` maps (ahead, left) to pixel (column, row): ahead is up, left is left.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from pta.geometry import robot_frame_xy
from pta.moves import dead_reckon

COLORS = {"red": (40, 40, 220), "green": (40, 160, 40), "yellow": (0, 200, 230)}  # BGR
FAINT = (215, 215, 215)
TRIAL = (170, 170, 170)
SUCCESS = (200, 90, 30)
ROBOT = (0, 0, 0)


@dataclass(frozen=True)
class View:
    """Pixel mapping: ``scale`` px per m, the start at pixel (cx, cy)."""

    scale: float
    cx: float
    cy: float
    width: int
    height: int

    def to_px(self, ahead, left) -> np.ndarray:
        """(..., 2) (column, row) float px of points (ahead, left) m."""
        ahead, left = np.asarray(ahead, np.float64), np.asarray(left, np.float64)
        return np.stack([self.cx - left * self.scale, self.cy - ahead * self.scale], axis=-1)


def perceived_xy(s0, radius_m: float, pan_w: int, w_offset: float) -> np.ndarray:
    """(n, 2) (ahead, left) m of the corrected initial state s0 (n, 3) (w, x, y) px."""
    s0 = np.asarray(s0, np.float64).reshape(-1, 3)
    return robot_frame_xy(s0[:, 0], s0[:, 1], radius_m, pan_w, w_offset)


def true_xy(arrangement) -> np.ndarray:
    """(n, 2) (ahead, left) m of the arrangement's obstacles seen from its start pose."""
    r = arrangement.robot
    th = math.radians(r.theta_deg)
    d = np.array([[o.x - r.x, o.y - r.y] for o in arrangement.obstacles], np.float64).reshape(-1, 2)
    return np.stack([d[:, 0] * math.cos(th) + d[:, 1] * math.sin(th),
                     -d[:, 0] * math.sin(th) + d[:, 1] * math.cos(th)], axis=-1)


def path_xy(sequence: str, step_m: float, turn_deg: float) -> np.ndarray:
    """(len(F moves) + 1, 2) (ahead, left) m: the dead-reckoned positions after each forward move."""
    path = dead_reckon(sequence, step_m, turn_deg)
    return path[[0] + [i + 1 for i, m in enumerate(sequence) if m == "F"]]


def fit_view(points: np.ndarray, scale: float = 120.0, margin_m: float = 0.6) -> View:
    """A view that holds all points (k, 2) (ahead, left) m and the start, ``scale`` px per m."""
    pts = np.vstack([points.reshape(-1, 2), [[0.0, 0.0]]])
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    a_lo, a_hi = min(pts[:, 0].min(), -0.5) - margin_m, pts[:, 0].max() + margin_m
    l_lo, l_hi = pts[:, 1].min() - margin_m, pts[:, 1].max() + margin_m
    width, height = int(math.ceil((l_hi - l_lo) * scale)), int(math.ceil((a_hi - a_lo) * scale))
    return View(scale, cx=l_hi * scale, cy=a_hi * scale, width=width, height=height)


def draw(perceived: np.ndarray, colors, true: np.ndarray, paths: list[np.ndarray], success: int | None,
         obstacle_r: float, robot_r: float, title: str = "", scale: float = 120.0) -> tuple[np.ndarray, View]:
    """The picture (H, W, 3) uint8 BGR and its view.  ``success``: index of the successful trial or None."""
    view = fit_view(np.vstack([perceived.reshape(-1, 2), true.reshape(-1, 2), *[p for p in paths]]), scale)
    img = np.full((view.height, view.width, 3), 255, np.uint8)
    r_px = max(int(round(obstacle_r * scale)), 1)

    def pt(xy):
        c = view.to_px(xy[..., 0], xy[..., 1])
        return np.round(c).astype(np.int32)

    for q in pt(true):
        cv2.circle(img, tuple(int(v) for v in q), r_px, FAINT, -1, cv2.LINE_AA)
    order = [i for i in range(len(paths)) if i != success] + ([success] if success is not None else [])
    for i in order:
        poly = pt(paths[i]).reshape(-1, 1, 2)
        thick = 3 if i == success else 1
        cv2.polylines(img, [poly], False, SUCCESS if i == success else TRIAL, thick, cv2.LINE_AA)
    for q, c in zip(pt(perceived), colors):
        cv2.circle(img, tuple(int(v) for v in q), r_px, COLORS.get(str(c), (90, 90, 90)), -1, cv2.LINE_AA)
    o = pt(np.zeros((1, 2)))[0]
    cv2.circle(img, (int(o[0]), int(o[1])), max(int(round(robot_r * scale)), 1), ROBOT, 1, cv2.LINE_AA)
    tip = pt(np.array([[robot_r, 0.0]]))[0]
    cv2.line(img, (int(o[0]), int(o[1])), (int(tip[0]), int(tip[1])), ROBOT, 2, cv2.LINE_AA)
    lines = title.splitlines()
    need = max((cv2.getTextSize(line, cv2.FONT_HERSHEY_SIMPLEX, 0.45, 1)[0][0] + 16 for line in lines), default=0)
    if need > img.shape[1]:                      # a narrow arrangement: widen to the right so the title fits
        img = cv2.copyMakeBorder(img, 0, 0, 0, need - img.shape[1], cv2.BORDER_CONSTANT, value=(255, 255, 255))
    for k, line in enumerate(lines):
        cv2.putText(img, line, (8, 18 + 18 * k), cv2.FONT_HERSHEY_SIMPLEX, 0.45, ROBOT, 1, cv2.LINE_AA)
    return img, view
