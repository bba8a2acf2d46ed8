"""The rendered omnidirectional camera: raw 720 x 576 BGR frames of the simulated lab.

Geometry: docs/simulated-world.md, set A.  Unified (sphere) projection, Sect. 3:
a raw pixel at radius r from the mirror centre sees depression delta with
``r(delta) = f cos(delta) / (xi + sin(delta))``; its ray, from the single viewpoint (0, 0, H)
of the robot frame (X forward, Y left, Z up), is ``(lam m cos a, lam m sin a, xi - lam)``
with ``m = r / f`` and ``lam = (xi + sqrt(1 + (1 - xi^2) m^2)) / (1 + m^2)``.  Forward is at
the top of the raw image and the robot's left on its right (``camera.calibration``:
forward_deg, left_on_right), the mirror annulus is r_in..r_out about (cx, cy) of
``camera.sim.mirror`` (black outside; the camera's own truth, which ``camera.calibration``, the
robot's belief, need not match), and the chassis, a disc of radius R_c at height z_c, hides every ray steeper than
atan((H - z_c) / R_c) (Sect. 5).

Speed: the camera is fixed in the robot frame, so every pixel's ray is computed once and the
annulus pixels are kept sorted by azimuth.  Per frame, the floor and walls are found by a
few vector operations and one ``cv2.remap`` into the room's texture atlas, and each
obstacle is intersected only with the contiguous slice of pixels whose azimuth falls within
its silhouette, +-asin(R / d).  Depth is the horizontal distance along the ray; the nearest
surface wins.  Then lighting, blur and sensor noise.

The ``lab`` profile's effects (robot/sim/profiles.py, docs/simulated-world.md Sect. 12) are
applied only when switched on, so a camera with every effect off renders the clean frame bit
for bit: tilt and mirror offset change the rays (once, at construction); per-obstacle paint and
size, shading and highlights change the obstacles; the room's light field, its drift through
the day (frame counter ``frame_index`` / ``day_frames``) and floor shadows are a gain on the
scene; vignetting a gain on the frame; then, after the sensor noise, the PAL capture:
interlacing (odd field offset) and chroma subsampling.  Static draws (directions, phases,
distractors) come from ``effects.seed``, per-obstacle ones from the seed and the obstacle's
place and colour, per-frame ones from the seed and ``frame_index``: the same seed and the same
sequence of renders give the same frames.
"""
from __future__ import annotations

import math

import cv2
import numpy as np

from robot.sim.profiles import CLEAN_CAMERA, camera_effects
from robot.sim.room import (LABEL_CAP, LABEL_CHASSIS, LABEL_OUTSIDE, LABEL_SIDE, FLOOR_PPM, WALL_PPM,
                            build_room)

# side walls (saturated) and top caps (neutral) of the obstacles, BGR
SIDE_BGR = {"red": (35.0, 30.0, 205.0), "green": (50.0, 165.0, 45.0), "yellow": (35.0, 200.0, 225.0)}
CAP_BGR = (200.0, 201.0, 204.0)
CHASSIS_BGR = (52.0, 52.0, 56.0)
LIGHT_AZ_DEG = 40.0          # direction the room light comes from (world frame, CCW from +x)
SIDE_AMBIENT, SIDE_DIFFUSE = 0.72, 0.28
FAR = np.float32(1e6)        # "no hit" distance [m]
MAP_COLS = 512               # cv2.remap maps must stay below 32767 in each dimension
AZ_BINS = 8192               # azimuth bins of the wall table (0.044 deg; a pixel spans >= 0.23 deg)


def _inverse_normal_cdf(p: float) -> float:
    """Phi^-1(p) by bisection on math.erf (no scipy)."""
    lo, hi = -10.0, 10.0
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if 0.5 * (1.0 + math.erf(mid / math.sqrt(2.0))) < p:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def _noise_luts(sd: float) -> tuple[np.ndarray, np.ndarray]:
    """Two uint8 LUTs turning a uniform random byte into Gaussian noise N(0, sd), rounded.

    Byte k maps to the normal quantile at (k + 0.5) / 256 (equiprobable levels, tails cut at
    +-2.9 sd).  Split into the positive and the negative part, so that a saturating add then a
    saturating subtract gives clip(pixel + noise) exactly (each byte has one sign only).
    """
    q = np.array([_inverse_normal_cdf((k + 0.5) / 256.0) for k in range(256)])
    n = np.round(sd * q)
    return (np.clip(n, 0, 255).astype(np.uint8).reshape(256, 1),
            np.clip(-n, 0, 255).astype(np.uint8).reshape(256, 1))


class OmniCamera:
    """Renders raw omnidirectional frames for a robot pose in the lab.

    Parameters
    ----------
    sim_cam_cfg : robot.config.SimCameraConfig (xi, f_px, viewpoint_m, chassis, noise, room).
    calib_cfg : the rendered mirror as it really is, a robot.config.CalibrationConfig (cx, cy, r_in,
        r_out, forward_deg, left_on_right); ``effects.mirror_offset_px`` moves its centre.
    width, height : raw frame size [px].
    obstacle_d, obstacle_h : obstacle cylinder diameter and height [m].
    """

    @classmethod
    def from_config(cls, cfg) -> "OmniCamera":
        """The camera a whole robot.config.Config describes: ``camera.sim``, its mirror where
        ``camera.sim.mirror`` puts it (centre and radii; the orientation, forward_deg and left_on_right,
        is ``camera.calibration``'s), ``camera.width`` x ``camera.height``, obstacles of
        ``world.obstacle_diameter_m`` x ``obstacle_height_m``.  ``camera.calibration`` is what the robot
        believes: changing it (calibrate) does not move the rendered mirror."""
        return cls(cfg.camera.sim, true_mirror(cfg), cfg.camera.width, cfg.camera.height,
                   cfg.world.obstacle_diameter_m, cfg.world.obstacle_height_m)

    def __init__(self, sim_cam_cfg, calib_cfg, width: int = 720, height: int = 576,
                 obstacle_d: float = 0.40, obstacle_h: float = 0.30):
        c, cal = sim_cam_cfg, calib_cfg
        fx = camera_effects(c) if hasattr(c, "profile") else CLEAN_CAMERA
        self.fx, self.frame_index = fx, 0
        srng = np.random.default_rng([fx.seed, 23])        # static draws, each drawn whatever is switched on
        self.tilt_dir = float(srng.uniform(-np.pi, np.pi))  # azimuth (robot frame, + = left) the camera leans to
        off_dir = float(srng.uniform(-np.pi, np.pi))
        self.mirror_cx = cal.cx + fx.mirror_offset_px * math.cos(off_dir)   # where the frame shows the mirror
        self.mirror_cy = cal.cy + fx.mirror_offset_px * math.sin(off_dir)
        self._waves = [(srng.uniform(4.0, 9.0), srng.uniform(-np.pi, np.pi), srng.uniform(-np.pi, np.pi),
                        srng.choice((-1.0, 1.0))) for _ in range(3)]   # light field: wavelength, dir, phase, drift
        self._day_phase = float(srng.uniform(-np.pi, np.pi))
        dist_seed = int(srng.integers(2 ** 31))
        self.width, self.height = int(width), int(height)
        self.H = float(c.viewpoint_m)
        self.R, self.h = float(obstacle_d) / 2, float(obstacle_h)
        self.blur_sigma, self.light_jitter = float(c.blur_sigma), float(c.light_jitter)
        self.noise_sd = float(c.noise_sd)
        self._lut_pos, self._lut_neg = _noise_luts(self.noise_sd)
        self.room = build_room(c.room_size_m, c.room_center_m, c.wall_height_m, c.texture_seed)
        if fx.distractors > 0:
            self.room = _paint_distractors(self.room, fx.distractors, np.random.default_rng(dist_seed))

        # --- every pixel's ray (Sect. 3, "raw pixel -> ray"), pixel centres at k + 0.5
        v = np.arange(self.height, dtype=np.float64)[:, None] + 0.5   # broadcast: no full-frame copies
        u = np.arange(self.width, dtype=np.float64)[None, :] + 0.5
        du, dv = u - self.mirror_cx, v - self.mirror_cy
        r = np.hypot(du, dv)
        phi = np.arctan2(du, -dv)                  # image direction, clockwise from up
        fwd = math.radians(cal.forward_deg)
        az = phi - fwd if cal.left_on_right else fwd - phi   # azimuth, + = robot's left
        az = (az + np.pi) % (2 * np.pi) - np.pi
        m = r / c.f_px
        lam = (c.xi + np.sqrt(1 + (1 - c.xi ** 2) * m ** 2)) / (1 + m ** 2)
        hz, dz = lam * m, c.xi - lam              # horizontal and vertical ray components
        if fx.tilt_deg > 0:                       # the camera leans tilt_deg towards tilt_dir: rotate every ray
            rot, _ = cv2.Rodrigues(np.array([-math.sin(self.tilt_dir), math.cos(self.tilt_dir), 0.0])
                                   * math.radians(fx.tilt_deg))
            rx, ry = hz * np.cos(az), hz * np.sin(az)
            rx, ry, dz = (rot[i, 0] * rx + rot[i, 1] * ry + rot[i, 2] * dz for i in range(3))
            hz, az = np.hypot(rx, ry), np.arctan2(ry, rx)
        annulus = (r >= cal.r_in) & (r <= cal.r_out) & (hz > 0)
        tan_dep = np.where(hz > 0, -dz / np.maximum(hz, 1e-12), 0.0)   # tan(depression), + = down
        if c.chassis_r_m > 0 and c.chassis_z_m < self.H:   # Sect. 5: blocked when steeper than the edge
            chassis = annulus & (tan_dep > (self.H - c.chassis_z_m) / c.chassis_r_m)
        else:
            chassis = np.zeros_like(annulus)
        self.chassis_dep_deg = (math.degrees(math.atan2(self.H - c.chassis_z_m, c.chassis_r_m))
                                if chassis.any() else 90.0)

        # --- the chassis: static colour (lit like the rest), a faint radial texture
        ch_flat = np.flatnonzero(chassis)
        rc = r.ravel()[ch_flat]
        ring = 1.0 + 0.06 * np.cos(rc * 0.9)
        self._chassis_bgr = (np.array(CHASSIS_BGR, np.float32)[None, :] * ring[:, None]).astype(np.float32)

        # --- the scene pixels: annulus minus chassis, sorted by azimuth, padded for cv2.remap
        flat = np.flatnonzero(annulus & ~chassis)
        flat = flat[np.argsort(az.ravel()[flat], kind="stable")]
        self.n = flat.size
        n_pad = -(-self.n // MAP_COLS) * MAP_COLS
        self._n_pad = n_pad
        pad = np.concatenate([np.arange(self.n), np.full(n_pad - self.n, self.n - 1)])
        sflat = flat[pad]
        self._az = az.ravel()[sflat]                               # float64, ascending
        self._cos = np.cos(self._az).astype(np.float32)
        self._sin = np.sin(self._az).astype(np.float32)
        tn = tan_dep.ravel()[sflat]
        self._tan = tn.astype(np.float32)
        self._tan_wall = (tn * WALL_PPM).astype(np.float32)
        self._down = tn > 0
        rho_f = np.where(tn > 1e-9, self.H / np.maximum(tn, 1e-9), FAR)   # horizontal range to the floor
        self._rho_floor = np.minimum(rho_f, FAR).astype(np.float32)
        self._fxp = (self._rho_floor * self._cos * FLOOR_PPM).astype(np.float32)   # floor hit, robot
        self._fyp = (self._rho_floor * self._sin * FLOOR_PPM).astype(np.float32)   # frame, in texels
        self._map_shape = (n_pad // MAP_COLS, MAP_COLS)
        # wall range and perimeter position are tabulated per azimuth bin (finer than a pixel)
        self._bin_az = (-np.pi + (np.arange(AZ_BINS) + 0.5) * 2 * np.pi / AZ_BINS)
        self._bin = np.clip(((self._az + np.pi) * AZ_BINS / (2 * np.pi)).astype(np.int64), 0, AZ_BINS - 1)

        # --- output: one strip holds scene then chassis pixels; a nearest remap places them
        n_out = n_pad + ch_flat.size
        out_rows = -(-n_out // MAP_COLS)
        self._strip_shape = (out_rows, MAP_COLS, 3)
        where = np.full(self.height * self.width, -1, np.int64)
        where[flat] = np.arange(self.n)
        where[ch_flat] = n_pad + np.arange(ch_flat.size)
        mx = np.where(where >= 0, where % MAP_COLS, -1).astype(np.float32).reshape(self.height, self.width)
        my = np.where(where >= 0, where // MAP_COLS, -1).astype(np.float32).reshape(self.height, self.width)
        self._out_maps = cv2.convertMaps(mx, my, cv2.CV_16SC2)
        self._n_chassis = ch_flat.size
        if fx.vignette > 0:                       # brightness falls as (r / r_out)^2 to 1 - vignette at the rim
            self._vignette = (1.0 - fx.vignette * np.minimum(r / cal.r_out, 1.0) ** 2).astype(np.float32)
        self._looks: dict = {}

    # ------------------------------------------------------------------ geometry per frame
    def _wall_table(self, pose):
        """Per azimuth bin: horizontal range to the wall [m] and atlas column of the hit."""
        room = self.room
        a = self._bin_az + math.radians(pose.theta_deg)      # world azimuth of each bin
        wx, wy = np.cos(a), np.sin(a)
        with np.errstate(divide="ignore"):
            dist_x = np.where(wx > 0, room.x1 - pose.x, room.x0 - pose.x) / wx
            dist_y = np.where(wy > 0, room.y1 - pose.y, room.y0 - pose.y) / wy
        rho = np.minimum(dist_x, dist_y)
        hx, hy = pose.x + rho * wx, pose.y + rho * wy
        W, D = room.width, room.depth
        p = np.where(dist_x < dist_y,                        # perimeter coordinate (room.py)
                     np.where(wx > 0, W + hy - room.y0, 2 * W + D + room.y1 - hy),
                     np.where(wy > 0, W + D + room.x1 - hx, hx - room.x0))
        return rho.astype(np.float32), (p * WALL_PPM).astype(np.float32)

    def _background(self, pose):
        """Floor, walls and ceiling for every scene pixel.

        Returns (mapx, mapy, depth): atlas coordinates (n_pad,) float32 and the horizontal
        distance [m] to the surface hit, (n_pad,) float32.
        """
        room = self.room
        th = math.radians(pose.theta_deg)
        c, s = math.cos(th), math.sin(th)
        # floor hit in the world frame, in floor texels (atlas column, atlas row)
        fu = cv2.addWeighted(self._fxp, c, self._fyp, -s, (pose.x - room.x0) * FLOOR_PPM).ravel()
        fv = cv2.addWeighted(self._fxp, -s, self._fyp, -c, (room.y1 - pose.y) * FLOOR_PPM).ravel()
        if room.contains(pose.x, pose.y):
            tab_rho, tab_u = self._wall_table(pose)
            rho_w = np.take(tab_rho, self._bin)
            wu = np.take(tab_u, self._bin)
            # atlas row of the wall hit at height z = H - rho tan(dep); above the wall: ceiling strip
            wv = rho_w * self._tan_wall
            wv += np.float32(room.wall_row0 + (room.wall_h - self.H) * WALL_PPM)
            np.maximum(wv, np.float32(2.0), out=wv)
            floor = self._rho_floor < rho_w
            fv += np.float32(room.floor_row0)
            mapx, mapy = np.where(floor, fu, wu), np.where(floor, fv, wv)
            depth = np.minimum(self._rho_floor, rho_w)
        else:
            # outside the lab (a long drive): no walls, the floor pattern repeats, the sky is ceiling
            fu = np.mod(fu, np.float32(room.width * FLOOR_PPM - 1))
            fv = np.mod(fv, np.float32(room.depth * FLOOR_PPM - 1)) + np.float32(room.floor_row0)
            mapx = np.where(self._down, fu, np.float32(2.0))
            mapy = np.where(self._down, fv, np.float32(2.0))
            depth = self._rho_floor.copy()
        return mapx.astype(np.float32, copy=False), mapy.astype(np.float32, copy=False), depth

    def _slices(self, lo: float, hi: float) -> list[tuple[int, int]]:
        """Index ranges of the sorted scene pixels with azimuth in [lo, hi] (radians, may wrap)."""
        if hi - lo >= 2 * np.pi:
            return [(0, self._az.size)]
        lo_w = (lo + np.pi) % (2 * np.pi) - np.pi
        hi_w = lo_w + (hi - lo)
        ss = np.searchsorted
        if hi_w <= np.pi:
            return [(int(ss(self._az, lo_w, "left")), int(ss(self._az, hi_w, "right")))]
        return [(int(ss(self._az, lo_w, "left")), self._az.size),
                (0, int(ss(self._az, hi_w - 2 * np.pi, "right")))]

    def _obstacles(self, obstacles, pose, depth, col=None, kind=None):
        """Ray-cast every obstacle cylinder into the scene pixels, nearest surface wins.

        depth : (n_pad,) float32, updated in place.  col : (n_pad, 3) uint8 BGR or None;
        kind : (n_pad,) uint8 labels or None -- written in place where an obstacle is nearest.
        """
        H = np.float32(self.H)
        fx = self.fx
        lab_shade = fx.shading > 0 or fx.highlight > 0
        th = math.radians(pose.theta_deg)
        c, s = math.cos(th), math.sin(th)
        la = math.radians(LIGHT_AZ_DEG) - th                 # light direction, robot frame
        lx, ly = np.float32(math.cos(la)), np.float32(math.sin(la))
        for ob in obstacles:
            side_bgr, R_o, h_o = self._look(ob)
            R, h = np.float32(R_o), np.float32(h_o)
            ex, ey = ob.x - pose.x, ob.y - pose.y
            X, Y = ex * c + ey * s, -ex * s + ey * c         # centre in the robot frame (X fwd, Y left)
            d = math.hypot(X, Y)
            if d <= R_o * 1.0001:
                continue                                      # the camera is inside it: not drawable
            beta, half = math.atan2(Y, X), math.asin(R_o / d)
            # every surface point lies between these tan(depression): the top far rim (or, for a
            # camera below the top, the near rim) and the floor contact of the near generator line
            tan_lo = (self.H - h_o) / (d + R_o if self.H >= h_o else d - R_o)
            tan_hi = self.H / (d - R_o)
            X32, Y32, cc = np.float32(X), np.float32(Y), np.float32(d * d - R_o * R_o)
            for i0, i1 in self._slices(beta - half, beta + half):
                if i1 <= i0:
                    continue
                tn = self._tan[i0:i1]
                idx = np.flatnonzero((tn >= tan_lo) & (tn <= tan_hi))
                if idx.size == 0:
                    continue
                idx += i0
                cu, su, tn, dep = self._cos[idx], self._sin[idx], self._tan[idx], depth[idx]
                b = cu * X32 + su * Y32                       # ray-circle: rho^2 - 2 b rho + cc = 0
                disc = b * b - cc
                hit = disc >= 0
                sq = np.sqrt(np.maximum(disc, 0))
                rn = b - sq                                   # near intersection with the side wall
                z = H - rn * tn
                side = hit & (rn > 0) & (z >= 0) & (z <= h) & (rn < dep)
                with np.errstate(divide="ignore", invalid="ignore"):
                    rc = (H - h) / tn                         # where the ray crosses the cap plane
                cap = hit & (tn > 0) & (z > h) & (rc > 0) & (rc <= b + sq) & (rc < dep)
                if side.any():
                    k, rs = idx[side], rn[side]
                    nx = (rs * cu[side] - X32) / R            # outward normal of the side wall
                    ny = (rs * su[side] - Y32) / R
                    lam = np.maximum(nx * lx + ny * ly, 0)
                    depth[k] = rs
                    if col is not None and not lab_shade:
                        col[k] = (SIDE_AMBIENT + SIDE_DIFFUSE * lam)[:, None] * side_bgr[None, :] + 0.5
                    elif col is not None:                     # Lambert with more contrast, Blinn highlight
                        shade = (SIDE_AMBIENT - 0.5 * fx.shading) + (SIDE_DIFFUSE + fx.shading) * lam
                        hx, hy = lx - cu[side], ly - su[side]  # light + view (towards the camera), halfway
                        hn = np.maximum(np.sqrt(hx * hx + hy * hy), 1e-6)
                        spec = fx.highlight * 255.0 * np.maximum((nx * hx + ny * hy) / hn, 0) ** 24 * (lam > 0)
                        col[k] = np.clip(shade[:, None] * side_bgr[None, :] + spec[:, None] + 0.5, 0, 255)
                    if kind is not None:
                        kind[k] = LABEL_SIDE
                if cap.any():
                    k = idx[cap]
                    depth[k] = rc[cap]
                    if col is not None:
                        col[k] = CAP_BGR
                    if kind is not None:
                        kind[k] = LABEL_CAP

    def _look(self, ob):
        """(side BGR float32 (3,), radius m, height m) of one obstacle: its colour's, spread per obstacle
        by hue_sd_deg, sat_sd, size_sd and height_sd with draws seeded by effects.seed, its place and colour."""
        if ob.color not in SIDE_BGR:
            raise ValueError(f"obstacle colour {ob.color!r} is not one of {', '.join(SIDE_BGR)}")
        fx = self.fx
        if fx.hue_sd_deg == 0 and fx.sat_sd == 0 and fx.size_sd == 0 and fx.height_sd == 0:
            return np.array(SIDE_BGR[ob.color], np.float32), self.R, self.h
        key = (round(float(ob.x), 4), round(float(ob.y), 4), ob.color)
        if key not in self._looks:
            if len(self._looks) > 20000:                      # bounded: a look is recomputed the same
                self._looks.clear()
            mm = [(int(round(v * 1e4)) + 2 ** 40) % 2 ** 63 for v in key[:2]]
            rng = np.random.default_rng([fx.seed, 5, *mm, list(SIDE_BGR).index(ob.color)])
            dh, ds, dr, dz = rng.standard_normal(4)
            bgr = np.array(SIDE_BGR[ob.color], np.float32)
            if fx.hue_sd_deg > 0 or fx.sat_sd > 0:
                hsv = cv2.cvtColor((bgr / 255.0).reshape(1, 1, 3), cv2.COLOR_BGR2HSV).reshape(3)
                hsv[0] = (hsv[0] + fx.hue_sd_deg * dh) % 360.0
                hsv[1] = np.clip(hsv[1] * (1.0 + fx.sat_sd * ds), 0.0, 1.0)
                bgr = cv2.cvtColor(hsv.reshape(1, 1, 3).astype(np.float32), cv2.COLOR_HSV2BGR).reshape(3) * 255.0
            grow = np.clip(1.0 + np.array([fx.size_sd * dr, fx.height_sd * dz]), 0.5, 1.5)
            self._looks[key] = (bgr.astype(np.float32), self.R * float(grow[0]), self.h * float(grow[1]))
        return self._looks[key]

    def _scene_gain(self, obstacles, pose, depth) -> np.ndarray:
        """Gain (n_pad,) float32 of the scene pixels: the room's light field and its drift through the
        day, at the world point each pixel sees, and the obstacles' soft floor shadows."""
        fx = self.fx
        th = math.radians(pose.theta_deg)
        c, s = np.float32(math.cos(th)), np.float32(math.sin(th))
        wc, ws = self._cos * c - self._sin * s, self._sin * c + self._cos * s      # world direction of each ray
        rho = np.minimum(depth, np.float32(15.0))
        px, py = np.float32(pose.x) + rho * wc, np.float32(pose.y) + rho * ws
        gain = np.ones(depth.shape, np.float32)
        t = 2 * math.pi * self.frame_index / fx.day_frames
        if fx.light_field > 0:
            field = np.zeros(depth.shape, np.float32)
            for lam, d, ph, drift in self._waves:
                kx, ky = 2 * math.pi * math.cos(d) / lam, 2 * math.pi * math.sin(d) / lam
                field += np.cos(np.float32(kx) * px + np.float32(ky) * py + np.float32(ph + drift * t))
            gain *= 1.0 + np.float32(fx.light_field / len(self._waves)) * field
        if fx.light_drift > 0:
            gain *= np.float32(1.0 + fx.light_drift * math.sin(t + self._day_phase))
        if fx.floor_shadow > 0:
            floor = (depth == self._rho_floor) & self._down
            fxw, fyw = px[floor], py[floor]
            g = np.ones(fxw.shape, np.float32)
            la = math.radians(LIGHT_AZ_DEG)
            for ob in obstacles:
                _, R_o, _ = self._look(ob)
                sx, sy = ob.x - 0.1 * math.cos(la), ob.y - 0.1 * math.sin(la)   # cast away from the light
                d2 = (fxw - np.float32(sx)) ** 2 + (fyw - np.float32(sy)) ** 2
                g *= 1.0 - np.float32(fx.floor_shadow) * np.exp(-d2 / np.float32(2 * R_o * R_o))
            gain[floor] *= g
        return np.clip(gain, 0.2, 2.0)

    def _capture(self, img: np.ndarray) -> np.ndarray:
        """PAL capture after the sensor: the odd field offset against the even one (interlacing) and
        chroma at a lower resolution (4:2:0 or 4:1:1 through YCrCb)."""
        fx = self.fx
        if fx.interlace_px > 0:
            frng = np.random.default_rng([fx.seed, 2, self.frame_index])
            shift = float(fx.interlace_px * frng.standard_normal())
            odd = np.ascontiguousarray(img[1::2])
            img = img.copy()
            img[1::2] = cv2.warpAffine(odd, np.float32([[1, 0, shift], [0, 1, 0]]), (odd.shape[1], odd.shape[0]),
                                       flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=(0, 0, 0))
            self.last_field_shift = shift
        if fx.chroma != "none":
            ycc = cv2.cvtColor(img, cv2.COLOR_BGR2YCrCb)
            h, w = img.shape[:2]
            small = (w // 2, h // 2) if fx.chroma == "420" else (w // 4, h)
            for ch in (1, 2):
                low = cv2.resize(ycc[..., ch], small, interpolation=cv2.INTER_AREA)
                ycc[..., ch] = cv2.resize(low, (w, h), interpolation=cv2.INTER_LINEAR)
            img = cv2.cvtColor(ycc, cv2.COLOR_YCrCb2BGR)
        return img

    # ------------------------------------------------------------------ public
    def render(self, obstacles, pose, rng: np.random.Generator) -> np.ndarray:
        """One raw frame.

        obstacles : iterable of objects with .x, .y [m, world frame] and .color
                    ('red' | 'green' | 'yellow').
        pose : object with .x, .y [m] and .theta_deg [deg CCW from +x] (the TRUE pose).
        rng : draws this frame's lighting and sensor noise (same state -> same frame).
        Returns (height, width, 3) uint8 BGR.
        """
        mapx, mapy, depth = self._background(pose)
        bg = cv2.remap(self.room.atlas, mapx.reshape(self._map_shape), mapy.reshape(self._map_shape),
                       cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
        col = bg.reshape(-1, 3)                               # uint8 BGR, obstacles written in
        self._obstacles(obstacles, pose, depth, col=col)
        fx = self.fx
        if fx.light_field > 0 or fx.light_drift > 0 or fx.floor_shadow > 0:
            g = self._scene_gain(obstacles, pose, depth)
            col[:] = np.clip(col.astype(np.float32) * g[:, None] + 0.5, 0, 255).astype(np.uint8)

        # lighting: global gain, a slight tint and a gentle brightness gradient, new every frame;
        # applied as a saturating uint8 multiply by (gain x 128) / 128
        j = self.light_jitter
        gain = (1.0 + j * rng.standard_normal()) * (1.0 + 0.25 * j * rng.standard_normal(3))
        gain = np.clip(gain, 0.5, 1.5)
        g_amp, g_dir = j * abs(rng.standard_normal()), rng.uniform(-np.pi, np.pi)
        grad = cv2.addWeighted(self._cos, 128.0 * g_amp * math.cos(g_dir), self._sin,
                               128.0 * g_amp * math.sin(g_dir), 128.0).reshape(self._map_shape)
        light = cv2.merge([cv2.convertScaleAbs(grad, alpha=float(g)) for g in gain])
        strip = np.empty(self._strip_shape, np.uint8)
        rows = self._map_shape[0]
        cv2.multiply(bg, light, dst=strip[:rows], scale=1.0 / 128.0)
        ch = np.clip(self._chassis_bgr * gain[None, :].astype(np.float32), 0, 255)
        strip.reshape(-1, 3)[self._n_pad:self._n_pad + self._n_chassis] = ch
        img = cv2.remap(strip, *self._out_maps, cv2.INTER_NEAREST, borderMode=cv2.BORDER_CONSTANT,
                        borderValue=(0, 0, 0))

        if fx.vignette > 0:
            img = np.clip(img.astype(np.float32) * self._vignette[..., None] + 0.5, 0, 255).astype(np.uint8)
        if self.blur_sigma > 0:                               # optics, then the sensor
            img = cv2.GaussianBlur(img, (0, 0), self.blur_sigma)
        if self.noise_sd > 0:
            u = np.frombuffer(rng.bytes(img.size), np.uint8).reshape(img.shape)
            img = cv2.subtract(cv2.add(img, cv2.LUT(u, self._lut_pos)), cv2.LUT(u, self._lut_neg))
        if fx.interlace_px > 0 or fx.chroma != "none":
            img = self._capture(img)
        self.frame_index += 1
        return img

    def labels(self, obstacles, pose) -> np.ndarray:
        """What each raw pixel shows, without lighting or noise: (height, width) uint8 of
        robot.sim.room.LABEL_* (outside, obstacle side, cap, chassis, floor, wall, ceiling,
        door, cupboard)."""
        mapx, mapy, depth = self._background(pose)
        lab = cv2.remap(self.room.labels, mapx.reshape(self._map_shape), mapy.reshape(self._map_shape),
                        cv2.INTER_NEAREST, borderMode=cv2.BORDER_REPLICATE).ravel().copy()
        self._obstacles(obstacles, pose, depth, kind=lab)
        strip = np.full(self._strip_shape[:2], LABEL_OUTSIDE, np.uint8)
        sflat = strip.ravel()
        sflat[:self._n_pad] = lab
        sflat[self._n_pad:self._n_pad + self._n_chassis] = LABEL_CHASSIS
        return cv2.remap(strip, *self._out_maps, cv2.INTER_NEAREST, borderMode=cv2.BORDER_CONSTANT,
                         borderValue=LABEL_OUTSIDE)


def true_mirror(cfg):
    """The rendered camera's mirror geometry of a robot.config.Config: camera.calibration with the centre and
    radii of camera.sim.mirror (before the lab's mirror_offset_px, which OmniCamera adds)."""
    import dataclasses

    m = cfg.camera.sim.mirror
    return dataclasses.replace(cfg.camera.calibration, cx=m.cx, cy=m.cy, r_in=m.r_in, r_out=m.r_out)


def _paint_distractors(room, n: int, rng: np.random.Generator):
    """The room with n patches in the obstacles' hues: rugs on the floor and low posters on the walls
    (about half each); the label atlas keeps them floor and wall."""
    import dataclasses

    atlas = room.atlas.copy()
    W, D = room.x1 - room.x0, room.y1 - room.y0
    colours = list(SIDE_BGR.values())
    for i in range(n):
        bgr = tuple(float(v) * rng.uniform(0.8, 1.0) for v in colours[int(rng.integers(len(colours)))])
        if i % 2 == 0:                                        # a rug: an ellipse 0.15-0.4 m on the floor
            x, y = rng.uniform(0.5, W - 0.5), rng.uniform(0.5, D - 0.5)
            ax = (int(rng.uniform(0.08, 0.2) * FLOOR_PPM), int(rng.uniform(0.05, 0.15) * FLOOR_PPM))
            cv2.ellipse(atlas, (int(x * FLOOR_PPM), int(room.floor_row0 + y * FLOOR_PPM)), ax,
                        float(rng.uniform(0, 180)), 0, 360, bgr, -1)
        else:                                                 # a poster 0.3-0.6 x 0.2-0.4 m, bottom 0.1-0.5 m up
            p, wd, ht = rng.uniform(0, 2 * (W + D) - 0.6), rng.uniform(0.3, 0.6), rng.uniform(0.2, 0.4)
            z0 = rng.uniform(0.1, 0.5)
            r1 = int(room.wall_row0 + (room.wall_h - z0) * WALL_PPM)
            r0 = int(room.wall_row0 + (room.wall_h - z0 - ht) * WALL_PPM)
            cv2.rectangle(atlas, (int(p * WALL_PPM), r0), (int((p + wd) * WALL_PPM), r1), bgr, -1)
    return dataclasses.replace(room, atlas=atlas)
