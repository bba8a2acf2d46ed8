"""The closed-form segment model of the simulated camera (no rendering): (w, h, x, y) of a
cylinder at a distance and bearing, for the synthetic datasets and the range test.

The camera and obstacles are those of docs/simulated-world.md (set A): a unified (sphere)
projection with mirror parameter xi and focal parameter f, the single viewpoint H above the
floor, the chassis disc that hides the floor near the robot, upright cylinders of radius R
and height h.  Widths and columns come from pta.geometry (w = 2K asin(R / d), x = -K alpha);
the top row is where the silhouette's "horn" is 0.5 px wide, the bottom row the floor contact
or the chassis edge, whichever is higher.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pta import geometry


@dataclass(frozen=True)
class Camera:
    """Camera and obstacle geometry; build it with :meth:`from_config` (the config's values).

    xi, f_px: the projection; viewpoint_m, chassis_r_m, chassis_z_m: m; radius_m, height_m:
    the obstacle cylinder, m; pan_w: panorama width, px; r_out: outer mirror radius, raw px
    (panorama row v = r_out - r: one raw px per row).
    """

    xi: float
    f_px: float
    viewpoint_m: float
    chassis_r_m: float
    chassis_z_m: float
    radius_m: float
    height_m: float
    pan_w: int
    r_out: float

    @classmethod
    def from_config(cls, cfg=None) -> "Camera":
        """The camera of ``cfg`` (a robot.config.Config; None: the built-in defaults)."""
        if cfg is None:
            from robot.config import Config

            cfg = Config()
        c = cfg.camera.sim
        return cls(xi=c.xi, f_px=c.f_px, viewpoint_m=c.viewpoint_m, chassis_r_m=c.chassis_r_m,
                   chassis_z_m=c.chassis_z_m, radius_m=cfg.world.obstacle_diameter_m / 2,
                   height_m=cfg.world.obstacle_height_m, pan_w=cfg.perception.pan_w,
                   r_out=cfg.camera.calibration.r_out)

    @property
    def px_per_rad(self) -> float:
        """K = pan_w / (2 pi), px per radian."""
        return geometry.px_per_rad(self.pan_w)

    def row(self, dep):
        """Depression (rad, + = below the horizon) -> continuous panorama row (docs/simulated-world.md)."""
        return self.r_out - self.f_px * np.cos(dep) / (self.xi + np.sin(dep))

    def segment(self, d, alpha):
        """Noise-free segment (w, h, x, y) px of an obstacle at centre distance d (m), bearing alpha
        (rad, + = left).  Arrays of one shape -> (..., 4)."""
        d = np.asarray(d, np.float64)
        k, r = self.px_per_rad, self.radius_m
        beta = geometry.half_width_rad(d, r)
        ph = np.maximum(beta - 0.5 / k, 0.0)                       # the horn, 0.5 px inside the tangent
        t_top = d * np.cos(ph) - np.sqrt(np.maximum(r * r - (d * np.sin(ph)) ** 2, 0.0))
        y = self.row(np.arctan2(self.viewpoint_m - self.height_m, t_top))  # top row (continuous)
        dep_c = math.atan2(self.viewpoint_m - self.chassis_z_m, self.chassis_r_m)
        dep_b = np.minimum(np.arctan2(self.viewpoint_m, np.maximum(d - r, 1e-6)), dep_c)
        h = self.row(dep_b) - y
        w = geometry.width_at(d, r, self.pan_w)
        x = geometry.x_of_bearing(alpha, self.pan_w)
        return np.stack(np.broadcast_arrays(w, h, x, y), axis=-1)

    def distance_at_width(self, w: float) -> float:
        """Centre distance (m) at which the segment is w px wide (w = 2K asin(R/d))."""
        return float(geometry.distance_at(w, self.radius_m, self.pan_w))
