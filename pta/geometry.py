"""The panorama's geometry: segment width and column <-> obstacle distance and bearing.

One home for the relations every part uses (the forward models, the lab tools, the
blob images of the inverse model, the bird's-eye views):

* K = iw / (2 pi) px per radian (250.03 for the paper's iw = 1571 px);
* an upright cylinder of radius R whose centre is d away spans 2 asin(R / d) of azimuth,
  so its segment is w = w0 + 2K asin(R / d) px wide (w0: the camera's width offset from
  pixel sampling and blur, 0 for the ideal camera) and, inversely, d = R / sin((w - w0) / 2K);
* a direction alpha rad counter-clockwise from straight ahead (+ = the robot's left) lies at
  panorama offset x = -K alpha px (docs/design.md: x positive to the robot's right), wrapped to
  [-iw/2, iw/2).

Pure functions on numpy arrays or floats; no IO.  Distances in metres, angles in radians
unless a name says ``_deg``, widths and offsets in panorama px.
"""
from __future__ import annotations

import math

import numpy as np

PAN_W = 1571  # panorama width iw (paper Sect. 2.2.1)
PAN_H = 214   # panorama height ih (paper Sect. 2.2.1)


def px_per_rad(pan_w: int = PAN_W) -> float:
    """K = iw / (2 pi), panorama px per radian of azimuth."""
    return pan_w / (2.0 * math.pi)


# --------------------------------------------------------------------------- x wrapping
def wrap_x(x, pan_w: int = PAN_W):
    """Horizontal offset wrapped into [-pan_w/2, pan_w/2) ([-785.5, 785.5) for 1571 px)."""
    half = pan_w / 2.0
    r = np.mod(np.asarray(x, np.float64) + half, pan_w) - half
    return np.where(r >= half, r - pan_w, r)  # np.mod may round a tiny negative up to pan_w


def wrap_x_one(x: float, pan_w: int = PAN_W) -> float:
    """Scalar twin of :func:`wrap_x`."""
    half = pan_w / 2.0
    r = math.fmod(math.fmod(x + half, pan_w) + pan_w, pan_w) - half
    return r - pan_w if r >= half else r


# --------------------------------------------------------------------------- width <-> distance
def width_at(d, radius_m: float, pan_w: int = PAN_W, w_offset: float = 0.0):
    """Segment width w = w0 + 2K asin(R / d), px, of a cylinder whose centre is d m away.

    A centre closer than R (inside the body) gives the half-turn width w0 + K pi.
    """
    ratio = np.clip(radius_m / np.maximum(np.asarray(d, np.float64), 1e-12), 0.0, 1.0)
    return w_offset + 2.0 * px_per_rad(pan_w) * np.arcsin(ratio)


def distance_at(w, radius_m: float, pan_w: int = PAN_W, w_offset: float = 0.0):
    """Centre distance d = R / sin((w - w0) / 2K), m, of a segment w px wide.

    Widths are clipped to (w0, w0 + K pi]: a vanishing width is very far (R / 1e-6), a width
    past the half turn is touching (d = R).
    """
    u = np.clip((np.asarray(w, np.float64) - w_offset) / (2.0 * px_per_rad(pan_w)), 1e-6, np.pi / 2)
    return radius_m / np.sin(u)


def half_width_rad(d, radius_m: float):
    """Half the azimuth a cylinder of radius R at centre distance d spans, asin(R / d), rad."""
    return np.arcsin(np.clip(radius_m / np.maximum(np.asarray(d, np.float64), 1e-12), 0.0, 1.0))


# --------------------------------------------------------------------------- bearing <-> x
def x_of_bearing(alpha, pan_w: int = PAN_W):
    """Panorama offset x = -K alpha, px, wrapped; alpha rad CCW from ahead (+ = left)."""
    return wrap_x(-px_per_rad(pan_w) * np.asarray(alpha, np.float64), pan_w)


def bearing_of_x(x, pan_w: int = PAN_W):
    """Bearing alpha = -x / K, rad CCW from ahead (+ = left), of panorama offset x px."""
    return -np.asarray(x, np.float64) / px_per_rad(pan_w)


def x_of_world(dx, dy, theta_deg, pan_w: int = PAN_W):
    """Panorama x, px (+ = right), of the world direction (dx, dy) m seen from heading theta_deg.

    World frame as docs/design.md: x to the right, y ahead, theta counter-clockwise from +x.
    """
    alpha = np.arctan2(dy, dx) - np.radians(theta_deg)
    return x_of_bearing(alpha, pan_w)


# --------------------------------------------------------------------------- robot frame
def robot_frame_xy(w, x, radius_m: float, pan_w: int = PAN_W, w_offset: float = 0.0):
    """Obstacle centres in the robot frame from (w, x): (..., 2) m, [0] ahead, [1] to the left.

    For bird's-eye views of what the robot perceives (paper Fig. 7): the distance from the
    width, the direction from the column.
    """
    d = distance_at(w, radius_m, pan_w, w_offset)
    a = bearing_of_x(x, pan_w)
    return np.stack([d * np.cos(a), d * np.sin(a)], axis=-1)


# --------------------------------------------------------------------------- angles and occlusion
def wrap_angle(a):
    """Angle a, rad, wrapped into [-pi, pi)."""
    return np.mod(np.asarray(a, np.float64) + np.pi, 2.0 * np.pi) - np.pi


def unoccluded_fraction(d, bearing, radius_m: float, samples: int = 400):
    """Fraction of each cylinder's angular extent, bearing +- asin(R / d), that no nearer one covers.

    d : (n,) centre distances, m; bearing : (n,) directions, rad (any common origin).
    Returns (n,) in [0, 1].  Occlusion is counted over the full height (a rear obstacle's top
    may still show above a nearer one's: this is conservative).  The extent is sampled at
    ``samples`` evenly spaced directions, so the fraction is exact to about 1 / samples.
    """
    d = np.asarray(d, np.float64)
    bearing = np.asarray(bearing, np.float64)
    half = half_width_rad(d, radius_m)
    out = np.ones(len(d))
    for i in range(len(d)):
        t = bearing[i] + np.linspace(-half[i], half[i], samples)
        hidden = np.zeros(samples, bool)
        for j in range(len(d)):
            if j == i or d[j] >= d[i]:
                continue
            hidden |= np.abs(wrap_angle(t - bearing[j])) <= half[j]
        out[i] = 1.0 - hidden.mean()
    return out
