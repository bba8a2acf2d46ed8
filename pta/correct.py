"""Correction of the initial sensory state (paper Sect. 2.2.2).

A partly hidden rear obstacle can lose its upper rows in segmentation and look far too
slim, i.e. too far away (paper Fig. 3).  Since w, y and h all encode the distance, the
width is re-estimated from y and h by two linear models (split at y = 135), averaged with
the measured width, and y is then moved onto the combined w-y line (paper Eq. 1).  The y and
h that w-hat reads are the bounding box's (the paper) or, with models fitted on them, the
sub-pixel edges of :func:`pta.segment.edge_rows` (``edges``), whose whole-row steps do not
cost w-hat 1.5-2 px at range.

The paper applies this only to the initial state of a long-term simulation, neither to
forward-model training data nor to the inverse model's short-term searches: callers
decide; these functions are pure.
"""
from __future__ import annotations

import numpy as np

from pta.geometry import wrap_x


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


def occluded_sides(segments: np.ndarray, pan_w: int, touch_px: float,
                   nearness: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Which side of each segment a nearer segment may hide: (left side, right side), (n,) bool each.

    A side is taken as hidden when the bounding box of a nearer segment lying on that side (its
    centre column beyond the segment's) ends at most ``touch_px`` columns short of it or reaches
    into it, across the seam too.  segments : (n,) with fields w, y, left (columns left .. left +
    w - 1, pta.segment.SEGMENT_DTYPE).
    nearness : (n,), larger for a nearer segment: w-hat of its rows (:func:`w_hat`, what
        :func:`corrected_state` passes), which its width, the part a neighbour hides, does not
        enter.  None: the top row y (nearer obstacles reach lower in the panorama).  Beyond some
        3 m the top rows of obstacles 0.6 m apart differ by a row or less and the paint's height
        varies by as much, so the top alone takes the farther one for the nearer there; w-hat
        also reads the bottom, which moves three times as fast with distance.
    """
    w = np.asarray(segments["w"], np.float64)
    left = np.asarray(segments["left"], np.float64)
    right = left + w - 1.0
    y = np.asarray(segments["y"] if nearness is None else nearness, np.float64).reshape(-1)
    nearer = y[None, :] > y[:, None]                        # [i, j]: j is nearer than i
    centre = left + (w - 1.0) / 2.0
    side = wrap_x(centre[None, :] - centre[:, None], pan_w)  # [i, j] > 0: j's centre right of i's
    gap_l = wrap_x(left[:, None] - right[None, :], pan_w) - 1.0   # free columns between j's right end and i's left
    gap_r = wrap_x(left[None, :] - right[:, None], pan_w) - 1.0   # ... between i's right end and j's left end
    hid_left = (nearer & (side < 0) & (gap_l <= touch_px)).any(axis=1)
    hid_right = (nearer & (side > 0) & (gap_r <= touch_px)).any(axis=1)
    return hid_left, hid_right


def corrected_state(segments: np.ndarray, far: tuple[float, float, float],
                    near: tuple[float, float, float], y_from_w: tuple[float, float],
                    split_y: float = 135.0, touch_px: float | None = None,
                    pan_w: int = 1571, edges: np.ndarray | None = None,
                    merged_ratio: float | None = None, scale: np.ndarray | None = None) -> np.ndarray:
    """The corrected initial sensory state s~_0 = (w~, x, y~) of each segment.

    segments : (n,) structured array with fields w, h, x, y, left (pta.segment.SEGMENT_DTYPE).
    touch_px : None for the paper's correction of every segment.  Else a segment that one
        side of a nearer segment touches (:func:`occluded_sides`) and that is narrower than
        w_hat(y, h) is taken as cut by it: its width is w_hat alone (its top row and height
        are whole, its width is not), and when one side only is hidden its centre moves so
        that the free side stays where it was seen; every other segment keeps the paper's.
    merged_ratio : None for the paper's average.  Else a segment wider than ``merged_ratio``
        times w-hat is taken as two obstacles of one colour that overlap in view, one segment:
        its width is no obstacle's, and its w~ is w-hat alone (the average with the merged
        width would place it far too near).
    edges : None for w-hat from the bounding box's y and h (the paper).  Else (n, 2) (top,
        height) of each segment's sub-pixel edges (:func:`pta.segment.edge_rows`), which w-hat
        reads instead (with models fitted on them); y-tilde stays on the bbox's scale.
    scale : None for none.  Else (n,) factors w~ is multiplied by before y~ is taken from it:
        its colour's apparent size on this camera against the others' (a paint of lower
        saturation loses more of its blurred rim to the threshold and looks narrower, so
        farther), which :meth:`robot.modelfiles.correction.CorrectionModel.corrected_state`
        looks up by each segment's colour.
    Returns (n, 3) float array (w_tilde, x, y_tilde), px.
    """
    w = np.asarray(segments["w"], np.float64)
    x = np.asarray(segments["x"], np.float64)
    if edges is None:
        y_m, h_m = segments["y"], segments["h"]
    else:
        edges = np.asarray(edges, np.float64).reshape(-1, 2)
        if len(edges) != len(w):
            raise ValueError(f"edges: {len(edges)} rows for {len(w)} segments")
        y_m, h_m = edges[:, 0], edges[:, 1]
    w_t, y_t = correct(w, h_m, y_m, far, near, y_from_w, split_y)
    if (touch_px is not None or merged_ratio is not None) and w.size:
        wh = w_hat(y_m, h_m, far, near, split_y)
        if touch_px is not None:
            hid_l, hid_r = occluded_sides(segments, pan_w, touch_px, wh)
            cut = (hid_l | hid_r) & (wh > w)
            w_t = np.where(cut, wh, w_t)
            grow = (wh - w) / 2.0                           # the hidden part's half width
            x = np.where(cut & hid_l & ~hid_r, x - grow, np.where(cut & hid_r & ~hid_l, x + grow, x))
            x = wrap_x(x, pan_w)
        if merged_ratio is not None:                        # two obstacles of one colour: no obstacle's width
            w_t = np.where(w > merged_ratio * wh, wh, w_t)
    if scale is not None and w.size:
        w_t = w_t * np.asarray(scale, np.float64).reshape(-1)
    a, b = y_from_w
    y_t = a * w_t + b
    return np.stack([w_t, x, y_t], axis=-1).reshape(-1, 3)
