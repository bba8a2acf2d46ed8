"""A bird's-eye picture of one run (OpenCV; world frame, metres): obstacles, the true path, the moves.

Obstacles are filled discs of their diameter in their colour, the robot's true path a
polyline with the body outline (radius ``robot_radius_m``) at the start and at the end and a
heading tick; the title line gives the arrangement, the labels and the outcome.
"""
from __future__ import annotations

import math
from pathlib import Path

import cv2
import numpy as np

from robot.files.imagefile import write_image

_COLORS = {"red": (40, 40, 220), "green": (40, 160, 40), "yellow": (0, 200, 230)}
_FONT = cv2.FONT_HERSHEY_SIMPLEX


def draw_run(arr, path, world_cfg, title: str, px_per_m: float = 120.0, margin_m: float = 0.6) -> np.ndarray:
    """(H, W, 3) uint8 BGR picture of ``path`` ((k, 3) x m, y m, theta deg) in arrangement ``arr``."""
    pts = np.array([(o.x, o.y) for o in arr.obstacles] + [tuple(p[:2]) for p in path], float).reshape(-1, 2)
    lo, hi = pts.min(axis=0) - margin_m, pts.max(axis=0) + margin_m
    w = max(int(math.ceil((hi[0] - lo[0]) * px_per_m)), 8 * len(title) + 8)   # room for the title
    lo[0] = (lo[0] + hi[0]) / 2 - w / px_per_m / 2
    hi[0] = lo[0] + w / px_per_m
    h = int(math.ceil((hi[1] - lo[1]) * px_per_m)) + 24
    img = np.full((h, w, 3), 255, np.uint8)

    def px(x, y):   # y up in the world, down in the image
        return int(round((x - lo[0]) * px_per_m)), int(round((hi[1] - y) * px_per_m)) + 24

    r_obs = int(round(world_cfg.obstacle_diameter_m / 2 * px_per_m))
    for o in arr.obstacles:
        cv2.circle(img, px(o.x, o.y), r_obs, _COLORS.get(o.color, (90, 90, 90)), -1, cv2.LINE_AA)
    r_body = int(round(world_cfg.robot_radius_m * px_per_m))
    if len(path):
        poly = np.array([px(p[0], p[1]) for p in path], np.int32)
        cv2.polylines(img, [poly], False, (200, 90, 30), 2, cv2.LINE_AA)
        for p, col in ((path[0], (150, 150, 150)), (path[-1], (0, 0, 0))):
            c = px(p[0], p[1])
            cv2.circle(img, c, r_body, col, 1, cv2.LINE_AA)
            t = math.radians(p[2])
            cv2.line(img, c, px(p[0] + world_cfg.robot_radius_m * math.cos(t),
                                p[1] + world_cfg.robot_radius_m * math.sin(t)), col, 2, cv2.LINE_AA)
    cv2.putText(img, title, (4, 16), _FONT, 0.4, (0, 0, 0), 1, cv2.LINE_AA)
    return img


def save_run_picture(out: Path, arr, path, world_cfg, title: str, px_per_m: float = 120.0) -> Path:
    out = Path(out)
    write_image(out, draw_run(arr, path, world_cfg, title, px_per_m))
    return out
