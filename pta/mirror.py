"""Finding the mirror in a raw omnidirectional frame (camera calibration help).

The mirror shows as a bright annulus on a dark background: black outside the mirror's
rim and a dark hole in the middle (the camera's own reflection, or nothing).  We

1. threshold the frame just above its dark level (estimated from the darkest pixels),
2. fit a circle to the outer boundary of the largest bright region (algebraic least
   squares, refit without outliers): centre (cx, cy) and r_out,
3. read the inner radius r_in off the radial profile of the bright fraction around
   that centre: the first radius, from the centre outwards, where most of a ring is bright;
4. refine both radii to the half-level crossing of the mean brightness profile (a blurred
   rim lies where its brightness is halfway between the two sides).

Coordinates are continuous (pixel k spans [k, k+1)), as in camera.calibration.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np


@dataclass(frozen=True)
class Mirror:
    """Mirror annulus in a raw frame, px (continuous coordinates)."""

    cx: float
    cy: float
    r_in: float
    r_out: float
    fit_rms: float      # rms distance of the rim points from the fitted circle, px
    n_points: int       # rim points used in the fit


def bright_mask(raw: np.ndarray, min_step: float = 12.0) -> tuple[np.ndarray, float]:
    """Pixels clearly above the frame's dark level.

    raw : (H, W, 3) or (H, W) uint8.  The brightness of a pixel is its largest channel
    (saturated colours count as bright).  The dark level and its noise come from the
    darkest 20 % of the pixels; the threshold is dark + max(min_step, 6 noise sd).
    Returns ((H, W) uint8 mask 0/255, threshold).
    """
    grey = raw.max(axis=2) if raw.ndim == 3 else raw
    flat = grey.ravel()
    darkest = np.partition(flat, len(flat) // 5)[:len(flat) // 5].astype(np.float64)
    dark = float(np.median(darkest))
    sd = 1.4826 * float(np.median(np.abs(darkest - dark)))
    thr = dark + max(min_step, 6.0 * sd)
    return np.where(grey > thr, 255, 0).astype(np.uint8), thr


def fit_circle(px: np.ndarray, py: np.ndarray) -> tuple[float, float, float]:
    """Algebraic (Kasa) least-squares circle through points: (cx, cy, r)."""
    A = np.column_stack([px, py, np.ones_like(px)])
    b = px * px + py * py
    (a0, a1, a2), *_ = np.linalg.lstsq(A, b, rcond=None)
    cx, cy = a0 / 2.0, a1 / 2.0
    return float(cx), float(cy), float(np.sqrt(max(a2 + cx * cx + cy * cy, 0.0)))


def find_mirror(raw: np.ndarray, outlier_px: float = 2.0) -> Mirror | None:
    """Centre and radii of the mirror annulus in a raw frame, or None if there is none.

    raw : (H, W, 3) uint8 BGR (or (H, W) grey) raw camera frame.
    outlier_px : rim points farther than this from a first fit are dropped before the refit.
    """
    mask, _ = bright_mask(raw)
    mask = cv2.morphologyEx(mask, cv2.MORPH_CLOSE, cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (7, 7)))
    contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    if not contours:
        return None
    rim = max(contours, key=cv2.contourArea).reshape(-1, 2).astype(np.float64)
    if len(rim) < 20:
        return None
    # the contour runs through the outermost bright pixels; their outer edge is half a
    # pixel further out, which the radius absorbs (+0.5 below) and the centre does not feel
    px, py = rim[:, 0] + 0.5, rim[:, 1] + 0.5
    h, w = mask.shape
    inside = (rim[:, 0] > 0) & (rim[:, 0] < w - 1) & (rim[:, 1] > 0) & (rim[:, 1] < h - 1)
    px, py = px[inside], py[inside]                                   # the frame border is not the rim
    if len(px) < 20:
        return None
    cx, cy, r = fit_circle(px, py)
    for _ in range(3):
        res = np.hypot(px - cx, py - cy) - r
        keep = np.abs(res) <= outlier_px
        if keep.sum() < 20 or keep.all():
            break
        px, py = px[keep], py[keep]
        cx, cy, r = fit_circle(px, py)
    rms = float(np.sqrt(np.mean((np.hypot(px - cx, py - cy) - r) ** 2)))
    grey = raw.max(axis=2) if raw.ndim == 3 else raw
    r_out = edge_radius(grey, cx, cy, r + 0.5)
    r_in0 = inner_radius(mask, cx, cy, r_out)
    r_in = edge_radius(grey, cx, cy, r_in0) if r_in0 > 6 else r_in0
    return Mirror(cx, cy, r_in, r_out, rms, int(len(px)))


def edge_radius(grey: np.ndarray, cx: float, cy: float, r0: float, half_width: float = 5.0,
                n_angles: int = 720) -> float:
    """Refine a circular edge near radius r0 to the half-level crossing of the mean radial profile.

    The profile (mean brightness over n_angles directions, every 0.25 px) runs from
    r0 - half_width to r0 + half_width; the levels on either side are the means of its
    outer fifths.  A blurred edge is located at its middle, where a low threshold would
    place it a pixel or so into the dark side.
    """
    radii = np.arange(r0 - half_width, r0 + half_width + 1e-9, 0.25)
    radii = radii[radii > 0]
    ang = np.linspace(0.0, 2 * np.pi, n_angles, endpoint=False)
    u = (cx + radii[:, None] * np.cos(ang)[None, :] - 0.5).astype(np.float32)
    v = (cy + radii[:, None] * np.sin(ang)[None, :] - 0.5).astype(np.float32)
    prof = cv2.remap(grey.astype(np.float32), u, v, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE).mean(axis=1)
    k = max(1, len(prof) // 5)
    lo_side, hi_side = float(prof[:k].mean()), float(prof[-k:].mean())
    mid = 0.5 * (lo_side + hi_side)
    s = np.sign(prof - mid)
    cross = np.flatnonzero(s[:-1] != s[1:])
    if abs(hi_side - lo_side) < 4.0 or len(cross) == 0:
        return float(r0)
    i = int(cross[np.argmin(np.abs(radii[cross] - r0))])         # the crossing nearest the first guess
    f0, f1 = prof[i] - mid, prof[i + 1] - mid
    return float(radii[i] + f0 / (f0 - f1) * (radii[i + 1] - radii[i]))


def inner_radius(mask: np.ndarray, cx: float, cy: float, r_out: float, n_angles: int = 720) -> float:
    """First radius (px) from the centre outwards at which most of the ring is bright.

    The ring at radius r is sampled at n_angles points; the crossing of a 50 % bright
    fraction is interpolated between integer radii.
    """
    radii = np.arange(0.0, r_out, 0.5)
    ang = np.linspace(0.0, 2 * np.pi, n_angles, endpoint=False)
    u = cx + radii[:, None] * np.cos(ang)[None, :] - 0.5
    v = cy + radii[:, None] * np.sin(ang)[None, :] - 0.5
    ring = cv2.remap(mask, u.astype(np.float32), v.astype(np.float32), cv2.INTER_NEAREST,
                     borderMode=cv2.BORDER_CONSTANT, borderValue=0)
    frac = (ring > 0).mean(axis=1)
    above = np.flatnonzero(frac >= 0.5)
    if len(above) == 0:
        return 0.0
    k = int(above[0])
    if k == 0:
        return 0.0
    f0, f1 = frac[k - 1], frac[k]
    return float(radii[k - 1] + (0.5 - f0) / (f1 - f0) * (radii[k] - radii[k - 1]))


@dataclass(frozen=True)
class Tilt:
    """The camera's tilt off vertical, read off the chassis edge (a circle fixed to the robot)."""

    tilt_deg: float         # angle between the camera axis and the vertical
    toward_phi_deg: float   # image direction (clockwise from up) the camera leans to
    shift_px: float         # displacement of the chassis edge's centre from the mirror centre, px
    r_edge: float           # the chassis edge's mean radius, px
    fit_rms: float          # rms of the edge radii about the fitted circle, px
    n_dirs: int             # directions the edge was found in


def chassis_edge(xi: float, f_px: float, viewpoint_m: float, chassis_r_m: float, chassis_z_m: float
                 ) -> tuple[float, float]:
    """(radius px, |dr/d delta| px per rad) of the chassis edge in the raw frame of an upright camera with the
    unified projection (xi, f_px) at viewpoint_m, over a chassis disc of radius chassis_r_m at height
    chassis_z_m: the edge's depression delta gives r = f cos(delta) / (xi + sin(delta))."""
    dep = math.atan2(viewpoint_m - chassis_z_m, chassis_r_m)
    r = f_px * math.cos(dep) / (xi + math.sin(dep))
    slope = f_px * (1 + xi * math.sin(dep)) / (xi + math.sin(dep)) ** 2
    return r, slope


def chassis_tilt(raw: np.ndarray, cx: float, cy: float, r_expect: float, px_per_rad: float,
                 search_px: float = 12.0, n_angles: int = 360) -> Tilt | None:
    """The camera's tilt from the edge between the dark chassis and the floor around it.

    The chassis edge lies at a fixed depression in the robot's frame.  An upright camera sees it
    as a circle about the mirror centre (cx, cy); a camera leaning by tau towards image direction
    phi0 sees it tau less steep towards phi0 and tau steeper opposite, so its radius follows
    r0 + A cos(phi - phi0) with A = tau |dr/d delta| (``px_per_rad``, the projection's slope at the
    edge).  Per direction the edge is the half-level crossing of the radial profile within
    ``search_px`` of ``r_expect``; a robust fit of r0 + b cos + c sin gives A and phi0 (directions
    where an obstacle or shadow hides the floor are dropped as outliers).  None when the edge is
    not found in at least a third of the directions.
    """
    grey = (raw.max(axis=2) if raw.ndim == 3 else raw).astype(np.float32)
    radii = np.arange(r_expect - search_px, r_expect + search_px + 1e-9, 0.25)
    ang = np.linspace(0.0, 2 * np.pi, n_angles, endpoint=False)          # image direction, clockwise from up
    u = (cx + radii[:, None] * np.sin(ang)[None, :] - 0.5).astype(np.float32)
    v = (cy - radii[:, None] * np.cos(ang)[None, :] - 0.5).astype(np.float32)
    prof = cv2.remap(grey, u, v, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)   # (radii, angles)
    k = max(2, len(radii) // 6)
    inner, outer = np.median(prof[:k], axis=0), np.median(prof[-k:], axis=0)
    mid = 0.5 * (inner + outer)
    found_r, found_a = [], []
    for j in np.flatnonzero(outer - inner > 15.0):                       # the floor clearly brighter
        s = prof[:, j] > mid[j]
        up = np.flatnonzero(~s[:-1] & s[1:])
        if len(up) == 0:
            continue
        i = int(up[0])
        f0, f1 = prof[i, j] - mid[j], prof[i + 1, j] - mid[j]
        found_r.append(radii[i] + f0 / (f0 - f1) * (radii[i + 1] - radii[i]))
        found_a.append(ang[j])
    if len(found_r) < n_angles // 3:
        return None
    r, a = np.array(found_r), np.array(found_a)
    keep = np.ones(len(r), bool)
    for _ in range(4):
        A = np.column_stack([np.ones(keep.sum()), np.cos(a[keep]), np.sin(a[keep])])
        coef, *_ = np.linalg.lstsq(A, r[keep], rcond=None)
        res = r - (coef[0] + coef[1] * np.cos(a) + coef[2] * np.sin(a))
        sd = 1.4826 * float(np.median(np.abs(res[keep])))
        new = np.abs(res) <= max(3.0 * sd, 0.3)
        if new.sum() < n_angles // 3 or np.array_equal(new, keep):
            break
        keep = new
    amp = math.hypot(coef[1], coef[2])
    rms = float(np.sqrt(np.mean(res[keep] ** 2)))
    return Tilt(math.degrees(amp / px_per_rad), math.degrees(math.atan2(coef[2], coef[1])) % 360.0, amp,
                float(coef[0]), rms, int(keep.sum()))


@dataclass(frozen=True)
class Rim:
    """The mirror's outer rim fitted as a circle (:func:`rim_circle`), px."""

    cx: float
    cy: float
    r: float
    fit_rms: float      # rms distance of the edge points from the circle, px
    n_dirs: int         # directions whose edge was found and kept


def rim_circle(raw: np.ndarray, cx: float, cy: float, r_guess: float, search_px: float = 8.0,
               n_angles: int = 72, min_step: float = 20.0, passes: int = 2) -> Rim | None:
    """The mirror's outer rim near a known circle, cheaply: a few radial profiles, one circle fit.

    Along ``n_angles`` rays from (cx, cy), the brightness (largest channel, bilinear) is sampled every
    0.5 px within ``search_px`` of ``r_guess``; the rim is where the profile falls through the level
    halfway between its brightest and its darkest sample (the annulus inside, the black outside),
    interpolated between samples, at the last such fall outwards (a dark object inside the rim falls
    too, and rises again).  Rays whose two levels differ by less than ``min_step`` grey levels are
    skipped.  A circle (Kasa) is fitted to the edge points and refitted without points more than 1 px
    (and 3 robust s.d.) off; a second pass repeats it about the first fit, within half the window,
    so that a guess some px off does not bias the levels.  About 0.3 ms on a 720 x 576 frame, against
    40 ms for :func:`find_mirror`: cheap enough to follow a drifting mirror every few frames.  None when
    fewer than a third of the rays show the rim.
    """
    rim = None
    for k in range(max(int(passes), 1)):
        rim = _rim_pass(raw, cx, cy, r_guess, search_px / (1 + k), n_angles, min_step)
        if rim is None:
            return None
        cx, cy, r_guess = rim.cx, rim.cy, rim.r
    return rim


def _rim_pass(raw, cx, cy, r_guess, search_px, n_angles, min_step) -> Rim | None:
    radii = np.arange(r_guess - search_px, r_guess + search_px + 1e-9, 0.5)
    radii = radii[radii > 0]
    ang = np.linspace(0.0, 2 * np.pi, n_angles, endpoint=False)
    ca, sa = np.cos(ang), np.sin(ang)
    u = (cx + radii[:, None] * ca[None, :] - 0.5).astype(np.float32)
    v = (cy + radii[:, None] * sa[None, :] - 0.5).astype(np.float32)
    prof = cv2.remap(raw, u, v, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=0)
    prof = (prof.max(axis=2) if prof.ndim == 3 else prof).astype(np.float64)          # (radii, angles)
    hi, lo = prof.max(axis=0), prof.min(axis=0)
    mid = 0.5 * (hi + lo)
    above = prof > mid[None, :]
    fall = above[:-1] & ~above[1:]                           # (radii - 1, angles): a fall between i and i + 1
    i = len(radii) - 2 - np.argmax(fall[::-1], axis=0)       # the last fall: the rim, not a dark object inside
    ok = np.flatnonzero(fall.any(axis=0) & (hi - lo >= min_step))
    if len(ok) < n_angles // 3:
        return None
    i = i[ok]
    f0, f1 = prof[i, ok] - mid[ok], prof[i + 1, ok] - mid[ok]
    rr = radii[i] + f0 / (f0 - f1) * (radii[i + 1] - radii[i])
    px, py = cx + rr * ca[ok], cy + rr * sa[ok]
    fx, fy, fr = fit_circle(px, py)
    keep = np.ones(len(px), bool)
    for _ in range(2):
        res = np.hypot(px - fx, py - fy) - fr
        sd = 1.4826 * float(np.median(np.abs(res[keep])))
        new = np.abs(res) <= max(min(1.0, 3.0 * sd), 0.25)
        if new.sum() < n_angles // 3 or np.array_equal(new, keep):
            break
        keep = new
        fx, fy, fr = fit_circle(px[keep], py[keep])
    res = np.hypot(px[keep] - fx, py[keep] - fy) - fr
    return Rim(fx, fy, fr, float(np.sqrt(np.mean(res ** 2))), int(keep.sum()))
