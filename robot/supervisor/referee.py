"""The world's truth over a run (simulated robot only): did the body touch, did it get through.

:class:`RefereeWorld` is the simulated world (robot/sim/world.py) that also remembers whether
the robot's body was ever blocked by contact (the world stops a translation AT contact, so
"blocked" is "touched"; turning a disc never touches) and its closest approach.
:func:`left_through` judges a true path by the ground truth of docs/design.md: the robot left the
arrangement through a non-entrance side when its centre crossed, from inside the convex hull
of the start and the obstacle centres to outside, a hull edge that is not the entrance
(robot/sim/groundtruth.py :func:`hull_and_entrance`).
"""
from __future__ import annotations

import math

import numpy as np

from robot.sim.groundtruth import hull_and_entrance
from robot.sim.world import World


class RefereeWorld(World):
    """A World that records contact: :attr:`collided`, :attr:`min_clearance_m` (body surface to obstacle surface)."""

    def __init__(self, *args, **kwargs):
        self.collided = False
        self.min_clearance_m = math.inf
        super().__init__(*args, **kwargs)

    def apply(self, d_forward_m: float, d_theta_deg: float) -> bool:
        blocked = super().apply(d_forward_m, d_theta_deg)
        if blocked:
            self.collided = True
        if len(self._centres):
            d = float(np.min(np.hypot(self._centres[:, 0] - self._x, self._centres[:, 1] - self._y)))
            self.min_clearance_m = min(self.min_clearance_m, d - self.contact_distance_m)
            if d - self.contact_distance_m <= 1e-6:
                self.collided = True
        return blocked


def _cross(o, a, b) -> float:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _segments_cross(p, q, a, b) -> bool:
    """Segments p-q and a-b intersect (touching counts)."""
    d1, d2 = _cross(a, b, p), _cross(a, b, q)
    d3, d4 = _cross(p, q, a), _cross(p, q, b)
    return (d1 * d2 <= 0) and (d3 * d4 <= 0) and not (d1 == d2 == 0)


def left_through(arr, path) -> bool | None:
    """True if the true path (sequence of (x, y[, theta]) m) leaves the hull across a non-entrance edge.

    None when the arrangement has no hull (fewer than two obstacles off the start's line).
    """
    try:
        hull, entrance = hull_and_entrance(arr)
    except ValueError:
        return None
    k = len(hull)
    pts = [(float(p[0]), float(p[1])) for p in path]
    for p, q in zip(pts, pts[1:]):
        if _inside(hull, q):
            continue
        for i in range(k):
            if i in entrance:
                continue
            if _segments_cross(p, q, hull[i], hull[(i + 1) % k]):
                return True
    return False


def _inside(hull: np.ndarray, p) -> bool:
    """p strictly inside the CCW hull."""
    k = len(hull)
    return all(_cross(hull[i], hull[(i + 1) % k], p) > 0 for i in range(k))
