"""Unfolding of the raw omnidirectional frame to the panorama (paper Sect. 2.2.1).

The raw frame shows the mirror as an annulus around (cx, cy); the panorama is its polar
mapping, ``pan_w`` x ``pan_h`` px (paper: 1571 x 214).  The map is computed once from the
calibration (sim-camera.md Sect. 4) and applied per frame with ``cv2.remap``.

Coordinates: raw pixels are continuous coordinates, pixel k spanning [k, k+1).  Panorama
row i samples the raw radius ``r = r_out - (i + 0.5) (r_out - r_in) / pan_h`` (outer rim at
the top, row 0).  Column ``pan_w // 2`` (785) looks straight ahead; azimuth
``alpha = -2 pi (j - 785) / pan_w`` is positive to the robot's LEFT, so panorama x is
positive to the robot's right (DESIGN.md).
"""
from __future__ import annotations

import cv2
import numpy as np


def unfold_maps(cx: float, cy: float, r_in: float, r_out: float, forward_deg: float,
                left_on_right: bool, pan_w: int = 1571, pan_h: int = 214,
                nearest: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Raw sampling positions of every panorama pixel, in ``cv2.remap`` convention.

    Parameters
    ----------
    cx, cy : raw image centre of the mirror, px (continuous coordinates).
    r_in, r_out : inner and outer radius of the used annulus, px.
    forward_deg : direction in the raw image in which the robot's forward appears,
        degrees clockwise from "up" (0 = forward at the top of the raw frame).
    left_on_right : True when the robot's left appears on the raw image's right (an
        upward-looking camera under the mirror gives a mirror-reversed top view).
    pan_w, pan_h : panorama size, px.
    nearest : True gives integer-valued maps that pick the raw pixel containing the
        sampling point (``raw[floor(v), floor(u)]``, sim-camera.md Sect. 4); False gives
        the continuous point for bilinear sampling (``(u - 0.5, v - 0.5)`` in remap's
        pixel-centre convention).

    Returns
    -------
    map_x, map_y : (pan_h, pan_w) float32, raw column / row to sample.
    """
    i = np.arange(pan_h, dtype=np.float64)
    j = np.arange(pan_w, dtype=np.float64)
    r = r_out - (i + 0.5) * (r_out - r_in) / pan_h                    # (pan_h,)
    alpha = -2.0 * np.pi * (j - pan_w // 2) / pan_w                  # (pan_w,), + = robot's left
    # direction in the raw image, clockwise from up: the robot's left is clockwise of
    # forward when it appears on the raw image's right
    theta = np.radians(forward_deg) + (alpha if left_on_right else -alpha)
    u = cx + r[:, None] * np.sin(theta)[None, :]
    v = cy - r[:, None] * np.cos(theta)[None, :]
    if nearest:
        return np.floor(u).astype(np.float32), np.floor(v).astype(np.float32)
    return (u - 0.5).astype(np.float32), (v - 0.5).astype(np.float32)


def denoise(pan: np.ndarray, ksize: int) -> np.ndarray:
    """Slight denoising (paper Sect. 2.2.1): a ksize x ksize median, the panorama closed
    horizontally (the seam columns see their neighbours across it); 1 = off."""
    if ksize <= 1:
        return pan
    k = ksize | 1
    p = k // 2
    ext = cv2.copyMakeBorder(pan, 0, 0, p, p, cv2.BORDER_WRAP)
    return cv2.medianBlur(ext, k)[:, p:-p]


def unfold(raw: np.ndarray, maps: tuple[np.ndarray, np.ndarray], denoise_ksize: int = 3,
           nearest: bool = False) -> np.ndarray:
    """Unfold a raw frame to the panorama and denoise it slightly.

    The median runs on the panorama, not on the raw frame: measured on 1,500 rendered
    obstacles the segments are the same either way (w bias +0.7 vs +0.5 px, sd 0.58 vs
    0.65, bearing error 0.18 vs 0.20 px; also at 5x the camera noise), and the cropped
    panorama has half the raw frame's pixels.

    Parameters
    ----------
    raw : (H, W, 3) uint8 BGR raw camera frame (or (H, W) grey).
    maps : the pair returned by :func:`unfold_maps` (or its rows row0.. for a cropped panorama).
    denoise_ksize : median filter size (1 = off).
    nearest : sample the nearest raw pixel instead of bilinear interpolation.

    Returns
    -------
    (rows, pan_w, 3) uint8 panorama; samples outside the raw frame are black.
    """
    interp = cv2.INTER_NEAREST if nearest else cv2.INTER_LINEAR
    pan = cv2.remap(raw, maps[0], maps[1], interp, borderMode=cv2.BORDER_CONSTANT, borderValue=0)
    return denoise(pan, denoise_ksize)
