"""The passability referee: is an arrangement a corridor or a dead end? (docs/design.md, Files)

Definition: a disc of ``disc_d`` (0.70 m: the paper's 0.60 m bumper ring plus a margin) can
move from the robot's start, inside the convex hull of the start and the obstacle centres,
to a hull edge other than the entrance: it leaves through a gap, not back the way it came.
The entrance is the two hull edges at the start when the start is a corner of the hull
(robot before the mouth), else the hull edge behind the robot (robot in or inside the mouth):
the one the ray from the start opposite to its heading leaves the hull by.  A robot placed
by hand faces into the arrangement, maybe some degrees off its axis; the edge behind it is
the mouth it came in by, also where a side wall slants in closer to it than the mouth is.

Method: flood fill in configuration space.  The plane is sampled on a square grid of
``cell`` metres whose origin is the start; a cell is free when its centre is at least
disc_r + obstacle_r from every obstacle centre and inside the hull (with half a cell of
tolerance).  The region reachable from the start (4-connected) is passable when one of its
cells comes within one cell of a non-entrance hull edge.  If the disc does not fit at the
start at all, nothing is reachable: not passable.
"""
from __future__ import annotations

import math

import cv2
import numpy as np

from robot.sim.arrangement import Arrangement

_TOL = 1e-6  # m: the start counts as a hull corner only when it sticks out by more than this


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Convex hull, counter-clockwise, collinear points dropped (Andrew's monotone chain).

    points: (n, 2) float, m.  Returns (k, 2); k < 3 when the points are (nearly) collinear.
    """
    pts = sorted(set(map(tuple, np.asarray(points, dtype=float))))
    if len(pts) <= 2:
        return np.array(pts, dtype=float).reshape(-1, 2)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 1e-12:
            lower.pop()
        lower.append(p)
    upper: list = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 1e-12:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1], dtype=float)


def _signed_dist_to_lines(hull: np.ndarray, px: np.ndarray, py: np.ndarray) -> np.ndarray:
    """Signed distance (m, + inside) of points to each CCW hull edge's line: (k, *px.shape)."""
    a = hull
    b = np.roll(hull, -1, axis=0)
    e = b - a
    n_len = np.hypot(e[:, 0], e[:, 1])
    # inward normal of a CCW polygon edge is the edge direction rotated +90 deg
    nx, ny = -e[:, 1] / n_len, e[:, 0] / n_len
    shape = (-1,) + (1,) * px.ndim
    return ((px - a[:, 0].reshape(shape)) * nx.reshape(shape)
            + (py - a[:, 1].reshape(shape)) * ny.reshape(shape))


def _seg_dist(a: np.ndarray, b: np.ndarray, px: np.ndarray, py: np.ndarray) -> np.ndarray:
    """Distance (m) of points (px, py) from segment a-b."""
    ex, ey = b[0] - a[0], b[1] - a[1]
    t = ((px - a[0]) * ex + (py - a[1]) * ey) / (ex * ex + ey * ey)
    t = np.clip(t, 0.0, 1.0)
    return np.hypot(px - a[0] - t * ex, py - a[1] - t * ey)


def hull_and_entrance(arr: Arrangement) -> tuple[np.ndarray, list[int]]:
    """The convex hull of start + obstacle centres (CCW, (k, 2)) and the entrance edge indices.

    Edge i runs from hull[i] to hull[(i + 1) % k].  Raises ValueError when the hull is
    degenerate (fewer than two obstacles, or all collinear with the start).
    """
    start = np.array([arr.robot.x, arr.robot.y])
    centres = np.array([(o.x, o.y) for o in arr.obstacles], dtype=float).reshape(-1, 2)
    hull = convex_hull(np.vstack([start[None], centres]))
    if len(hull) < 3:
        raise ValueError(f"{arr.name}: passability needs obstacles that span an area with the start "
                         f"(got {len(centres)} obstacle(s) collinear with it)")
    k = len(hull)
    is_corner = np.hypot(*(hull - start).T) < 1e-12
    if np.any(is_corner):
        obst_hull = convex_hull(centres)
        if len(obst_hull) >= 3:
            inside = _signed_dist_to_lines(obst_hull, np.array([start[0]]), np.array([start[1]]))
            sticks_out = float(np.min(inside)) < -_TOL
        else:
            sticks_out = True
        if sticks_out:
            i = int(np.flatnonzero(is_corner)[0])
            return hull, [(i - 1) % k, i]
        hull = obst_hull  # the start lies on the obstacles' hull: it is no corner
        k = len(hull)
    return hull, [behind_edge(hull, start, arr.robot.theta_deg)]


def behind_edge(hull: np.ndarray, start: np.ndarray, theta_deg: float) -> int:
    """The index of the CCW hull edge behind a robot at ``start`` (inside or on the hull) heading
    ``theta_deg``: the edge through which the ray from the start, opposite to the heading, leaves
    the hull (the way a robot placed facing into the arrangement came in).  Ties (the ray through
    a corner): the first such edge."""
    th = math.radians(theta_deg)
    back = np.array([-math.cos(th), -math.sin(th)])
    a = hull
    e = np.roll(hull, -1, axis=0) - a
    n_len = np.hypot(e[:, 0], e[:, 1])
    n_in = np.stack([-e[:, 1], e[:, 0]], axis=1) / n_len[:, None]        # inward normals (CCW hull)
    depth = np.maximum(np.sum((start - a) * n_in, axis=1), 0.0)          # the start's distance inside each line
    towards = -(n_in @ back)                                             # > 0: the ray heads out through that line
    t = np.where(towards > 1e-12, depth / np.where(towards > 1e-12, towards, 1.0), np.inf)
    return int(np.argmin(t))


def passable(arr: Arrangement, disc_d: float = 0.70, obstacle_d: float = 0.40, cell: float = 0.01) -> bool:
    """Ground truth: True for a corridor, False for a dead end (see the module docstring).

    disc_d, obstacle_d: diameters in m; cell: grid step in m (answers are exact to about one cell).
    """
    return bool(reachable_exit(arr, disc_d, obstacle_d, cell)[0])


def reachable_exit(arr: Arrangement, disc_d: float = 0.70, obstacle_d: float = 0.40,
                   cell: float = 0.01) -> tuple[bool, np.ndarray | None]:
    """(passable, exit point): the exit is a reachable disc centre (m, (2,)) at a non-entrance edge."""
    hull, entrance = hull_and_entrance(arr)
    k = len(hull)
    start = np.array([arr.robot.x, arr.robot.y])
    clear = disc_d / 2 + obstacle_d / 2
    centres = np.array([(o.x, o.y) for o in arr.obstacles], dtype=float).reshape(-1, 2)

    # grid with a cell centre exactly on the start, covering the hull plus one cell
    lo = np.floor((hull.min(axis=0) - start) / cell) - 1
    hi = np.ceil((hull.max(axis=0) - start) / cell) + 1
    gx = start[0] + cell * np.arange(lo[0], hi[0] + 1)
    gy = start[1] + cell * np.arange(lo[1], hi[1] + 1)
    px, py = np.meshgrid(gx, gy)                        # (rows = y, cols = x)
    j0, i0 = int(-lo[0]), int(-lo[1])                    # the start's column and row

    sd = _signed_dist_to_lines(hull, px, py)             # (k, rows, cols)
    inside = np.min(sd, axis=0) >= -cell / 2
    free = inside
    for cx, cy in centres:                               # configuration-space obstacles
        free &= (px - cx) ** 2 + (py - cy) ** 2 >= clear * clear
    if not free[i0, j0]:
        return False, None
    mask = free.astype(np.uint8)
    _, labels = cv2.connectedComponents(mask, connectivity=4)
    reach = labels == labels[i0, j0]

    # candidate cells: reachable and within one cell of the hull boundary
    near = reach & (np.min(sd, axis=0) <= cell)
    ys, xs = np.nonzero(near)
    if len(ys) == 0:
        return False, None
    qx, qy = px[ys, xs], py[ys, xs]
    for e in range(k):
        if e in entrance:
            continue
        dist = _seg_dist(hull[e], hull[(e + 1) % k], qx, qy)
        hit = np.flatnonzero(dist <= cell)
        if len(hit):
            return True, np.array([qx[hit[0]], qy[hit[0]]])
    return False, None


def gap_widths(arr: Arrangement, obstacle_d: float = 0.40) -> np.ndarray:
    """Free space between obstacle surfaces, (n, n) in m: centre distance minus the diameter.

    The diagonal is +inf.  For a chain of obstacles in order, ``np.diag(g, 1)`` are its gaps.
    """
    c = np.array([(o.x, o.y) for o in arr.obstacles], dtype=float).reshape(-1, 2)
    g = np.hypot(c[:, None, 0] - c[None, :, 0], c[:, None, 1] - c[None, :, 1]) - obstacle_d
    np.fill_diagonal(g, math.inf)
    return g
