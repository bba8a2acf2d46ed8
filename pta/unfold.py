"""Unfolding of the raw omnidirectional frame to the panorama (paper Sect. 2.2.1).

The raw frame shows the mirror as an annulus around (cx, cy); the panorama is its polar
mapping, ``pan_w`` x ``pan_h`` px (paper: 1571 x 214).  The map is computed once from the
calibration (docs/simulated-world.md Sect. 4) and applied per frame with ``cv2.remap``.

Coordinates: raw pixels are continuous coordinates, pixel k spanning [k, k+1).  Panorama
row i samples the raw radius ``r = r_out - (i + 0.5) (r_out - r_in) / pan_h`` (outer rim at
the top, row 0).  Column ``pan_w // 2`` (785) looks straight ahead; azimuth
``alpha = -2 pi (j - 785) / pan_w`` is positive to the robot's LEFT, so panorama x is
positive to the robot's right (docs/design.md).

A camera that leans off vertical (``camera.calibration.tilt_deg``, as ``robot calibrate`` measures it)
is unfolded as if it stood upright: each panorama pixel is the ray an upright camera would see at
that row and column, turned by the tilt into the leaning camera's frame and projected with the
unified projection (xi, f_px) into the raw frame (docs/simulated-world.md Sect. 3).  Without that an
obstacle's bottom row, and so its distance, is off by up to tilt x the projection's slope (about
1.1 px at 2 m for 0.44 deg) in the direction the camera leans and the other way opposite.
"""
from __future__ import annotations

import cv2
import numpy as np


def unfold_maps(cx: float, cy: float, r_in: float, r_out: float, forward_deg: float,
                left_on_right: bool, pan_w: int = 1571, pan_h: int = 214,
                nearest: bool = False, tilt: tuple[float, float, float, float] | None = None
                ) -> tuple[np.ndarray, np.ndarray]:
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
        sampling point (``raw[floor(v), floor(u)]``, docs/simulated-world.md Sect. 4); False gives
        the continuous point for bilinear sampling (``(u - 0.5, v - 0.5)`` in remap's
        pixel-centre convention).
    tilt : (tilt_deg, toward_deg, xi, f_px) or None: the camera leans tilt_deg off vertical towards
        image direction toward_deg (clockwise from up, as :func:`pta.mirror.chassis_tilt` reports it),
        and the mirror's unified projection is (xi, f_px); the maps then sample what an upright
        camera would see.  None or a tilt of 0 gives the upright maps exactly.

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
    if tilt is not None and tilt[0] > 0:
        du, dv = _tilted(r, theta, *tilt)
    else:
        du, dv = r[:, None] * np.sin(theta)[None, :], -r[:, None] * np.cos(theta)[None, :]
    u, v = cx + du, cy + dv
    if nearest:
        return np.floor(u).astype(np.float32), np.floor(v).astype(np.float32)
    return (u - 0.5).astype(np.float32), (v - 0.5).astype(np.float32)


def _tilted(r: np.ndarray, theta: np.ndarray, tilt_deg: float, toward_deg: float, xi: float,
            f_px: float) -> tuple[np.ndarray, np.ndarray]:
    """(du, dv) from the mirror centre of the raw pixel a camera leaning tilt_deg towards image direction
    toward_deg shows for the ray an upright one shows at radius r (pan_h,) and image direction theta
    (pan_w,).  Rays in image axes (u right, v down, up): the upright ray at radius r has horizontal part
    hz = lam m and vertical part dz = xi - lam (m = r / f_px; the renderer's equations); the lean turns it
    about the horizontal axis across toward_deg so that rays towards toward_deg come out higher, and it
    is projected back through r' = f_px hz' / (xi - dz')."""
    m = r / f_px
    lam = (xi + np.sqrt(1.0 + (1.0 - xi ** 2) * m ** 2)) / (1.0 + m ** 2)
    hz, dz = (lam * m)[:, None], (xi - lam)[:, None]
    ray = (hz * np.sin(theta)[None, :], -hz * np.cos(theta)[None, :], np.broadcast_to(dz, (len(r), len(theta))))
    phi = np.radians(toward_deg)
    rot, _ = cv2.Rodrigues(np.array([-np.cos(phi), -np.sin(phi), 0.0]) * np.radians(tilt_deg))
    x, y, z = (rot[i, 0] * ray[0] + rot[i, 1] * ray[1] + rot[i, 2] * ray[2] for i in range(3))
    scale = f_px / (xi - z)                   # r' / hz': the projected radius per unit of horizontal part
    return x * scale, y * scale


def denoise(raw: np.ndarray, ksize: int) -> np.ndarray:
    """Slight denoising of a raw frame (paper Sect. 2.2.1): a ksize x ksize median; 1 = off."""
    if ksize <= 1:
        return raw
    return cv2.medianBlur(raw, ksize | 1)


def unfold(raw: np.ndarray, maps: tuple[np.ndarray, np.ndarray], denoise_ksize: int = 3,
           nearest: bool = False) -> np.ndarray:
    """Denoise a raw frame slightly and unfold it to the panorama (paper Sect. 2.2.1).

    Parameters
    ----------
    raw : (H, W, 3) uint8 BGR raw camera frame (or (H, W) grey, or a crop of the frame
        with maps from :func:`crop_maps`).
    maps : the pair returned by :func:`unfold_maps` (or by :func:`crop_maps`).
    denoise_ksize : median filter size applied to the raw frame first (1 = off).
    nearest : sample the nearest raw pixel instead of bilinear interpolation.

    Returns
    -------
    (rows, pan_w, 3) uint8 panorama; samples outside the raw frame are black.
    """
    src = denoise(raw, denoise_ksize)
    interp = cv2.INTER_NEAREST if nearest else cv2.INTER_LINEAR
    return cv2.remap(src, maps[0], maps[1], interp, borderMode=cv2.BORDER_CONSTANT, borderValue=0)


def crop_maps(maps: tuple[np.ndarray, np.ndarray], row0: int, frame_shape: tuple[int, int],
              margin: int = 3) -> tuple[tuple[np.ndarray, np.ndarray], tuple[int, int, int, int]]:
    """Maps of panorama rows row0.. re-based onto the raw frame's box that they sample.

    Only that box of the raw frame (plus ``margin`` px for the denoising filter) needs
    denoising and colour conversion: for the default camera and horizon it is 350 x 350 px,
    a third of the frame.  frame_shape = (H, W) of the raw frame; the box is clipped to it.

    Returns ((map_x, map_y) float32 in box coordinates, (x0, y0, x1, y1)): use
    ``raw[y0:y1, x0:x1]`` with these maps.
    """
    mx, my = maps[0][row0:], maps[1][row0:]
    h, w = frame_shape
    x0 = int(np.clip(np.floor(mx.min()) - margin, 0, w))
    y0 = int(np.clip(np.floor(my.min()) - margin, 0, h))
    x1 = int(np.clip(np.ceil(mx.max()) + margin + 1, x0, w))
    y1 = int(np.clip(np.ceil(my.max()) + margin + 1, y0, h))
    return (mx - np.float32(x0), my - np.float32(y0)), (x0, y0, x1, y1)


def unfold_labels(raw: np.ndarray, maps: tuple[np.ndarray, np.ndarray], denoise_ksize: int, lut: np.ndarray,
                  saturation_min: int, value_min: int) -> np.ndarray:
    """Colour-index panorama: denoise and classify the raw pixels, then unfold the labels.

    With nearest-pixel maps (``unfold_maps(..., nearest=True)``) this equals
    ``pta.segment.color_labels(unfold(raw, maps, denoise_ksize, nearest=True), ...)`` exactly
    (nearest sampling commutes with a per-pixel classification) and costs a third: the raw
    box has fewer pixels than the panorama and the remap moves one channel instead of three.

    Returns (rows, pan_w) uint8: 0 background, k = k-th colour of the LUT.
    """
    from pta.segment import color_labels

    lab = color_labels(denoise(raw, denoise_ksize), lut, saturation_min, value_min)
    return cv2.remap(lab, maps[0], maps[1], cv2.INTER_NEAREST, borderMode=cv2.BORDER_CONSTANT, borderValue=0)
