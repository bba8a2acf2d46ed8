"""The tactile threshold derived from the robot's clearance and the camera geometry (paper Sect. 3.2.3).

The paper defines a virtual bumper ring of 60 cm diameter and takes as threshold the width at
which ITS camera saw an obstacle at that distance (215 px).  The same rule on our camera: the
imagined robot touches an obstacle when its centre is d = r_clear + R away (r_clear =
``forward.tactile_clearance_m``, R = half of ``world.obstacle_diameter_m``), and an obstacle
there is w = w0 + 2K asin(R / d) px wide (pta.geometry.width_at; w0 = the camera's width
offset, the geometric FM fit's ``w_offset``).  ``make models`` writes the result as the
``tactile`` block of the FM files (robot.modelfiles.fm.tactile_w_from_config reads it).
"""
from __future__ import annotations

from pta import geometry

RULE = "w = w_offset + 2K asin(R / d), d = clearance_m + radius_m, K = pan_w / 2 pi (pta.geometry.width_at)"


def tactile_record(cfg, w_offset: float, pan_w: int | None = None) -> dict:
    """The ``tactile`` block of an FM file: the threshold ``w`` (px) and its inputs."""
    pan_w = int(pan_w if pan_w is not None else cfg.perception.pan_w)
    r_clear = float(cfg.forward.tactile_clearance_m)
    radius = float(cfg.world.obstacle_diameter_m) / 2.0
    d = r_clear + radius
    w = float(geometry.width_at(d, radius, pan_w, float(w_offset)))
    return {"w": round(w, 4), "clearance_m": r_clear, "radius_m": radius, "distance_m": round(d, 6),
            "w_offset": float(w_offset), "pan_w": pan_w, "rule": RULE,
            "paper": "215 px: its camera at its 0.30 m bumper ring (Sect. 3.2.3); config forward.tactile_w: 215"}
