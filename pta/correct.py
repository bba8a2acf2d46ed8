"""Correction of the initial sensory state (paper Sect. 2.2.2).

A partly hidden rear obstacle can lose its upper rows in segmentation and look far too
slim, i.e. too far away (paper Fig. 3).  Since w, y and h all encode the distance, the
width is re-estimated from y and h by two linear models (split at y = 135), averaged with
the measured width, and y is then moved onto the combined w-y line (paper Eq. 1).

The paper applies this only to the initial state of a long-term simulation, neither to
forward-model training data nor to the inverse model's short-term searches: callers
decide; these functions are pure.
"""
from __future__ import annotations

import numpy as np


def w_hat(y: np.ndarray, h: np.ndarray, far: tuple[float, float, float],
          near: tuple[float, float, float], split_y: float = 135.0) -> np.ndarray:
    """Width estimated from the vertical offset and the height (paper Sect. 2.2.2).

    w_hat = a y + b h + c with (a, b, c) = ``far`` for y <= split_y and ``near`` above
    (paper: 2.12 y + 1.35 h - 197.6 and 3.53 y - 0.039 h - 291.4).

    y, h : (...) arrays, px.  Returns (...) float array, px.
    """
    y = np.asarray(y, np.float64)
    h = np.asarray(h, np.float64)
    fa, fb, fc = far
    na, nb, nc = near
    return np.where(y <= split_y, fa * y + fb * h + fc, na * y + nb * h + nc)


def correct(w: np.ndarray, h: np.ndarray, y: np.ndarray, far: tuple[float, float, float],
            near: tuple[float, float, float], y_from_w: tuple[float, float],
            split_y: float = 135.0) -> tuple[np.ndarray, np.ndarray]:
    """Corrected width and vertical offset (paper Sect. 2.2.2).

    w_tilde = (w + w_hat(y, h)) / 2;  y_tilde = a w_tilde + b  (paper Eq. 1: a = 0.265, b = 87.0).

    w, h, y : (...) arrays, px (segment width, height, top row).
    Returns (w_tilde, y_tilde), each (...) float array, px.
    """
    w_t = (np.asarray(w, np.float64) + w_hat(y, h, far, near, split_y)) / 2.0
    a, b = y_from_w
    return w_t, a * w_t + b


def corrected_state(segments: np.ndarray, far: tuple[float, float, float],
                    near: tuple[float, float, float], y_from_w: tuple[float, float],
                    split_y: float = 135.0) -> np.ndarray:
    """The corrected initial sensory state s~_0 = (w~, x, y~) of each segment.

    segments : (n,) structured array with fields w, h, x, y (pta.segment.SEGMENT_DTYPE).
    Returns (n, 3) float array (w_tilde, x, y_tilde), px.
    """
    w_t, y_t = correct(segments["w"], segments["h"], segments["y"], far, near, y_from_w, split_y)
    return np.stack([w_t, np.asarray(segments["x"], np.float64), y_t], axis=-1).reshape(-1, 3)
