"""Colour segmentation of the panorama into obstacle segments (paper Sect. 2.2.1).

Steps: HSV conversion; a pixel belongs to colour k when its hue lies in one of k's hue
ranges and its saturation and value reach the minimums; a light morphological opening per
colour; connected components of each colour with the panorama closed horizontally (the
left and right borders are neighbours, so a segment straddling the seam behind the robot
is ONE segment); the paper's filters: below the horizon (top row >= horizon_row), fill
ratio > min_fill, area >= min_area; a smaller component of at least min_area_hidden px is kept when it
stands beside a nearer obstacle (:func:`_beside_nearer`): the sliver of a far obstacle the nearer one
hides (off, 0, in the paper).

A segment (one row of the structured array :data:`SEGMENT_DTYPE`), in docs/design.md's
conventions, all in panorama px:

* ``w`` bounding-box width in columns (seam-aware), ``h`` height in rows,
* ``x`` = bbox centre column - pan_w // 2, wrapped to [-pan_w/2, pan_w/2), positive to
  the robot's right,
* ``y`` = top row of the segment (row 0 = upper border),
* ``area`` coloured pixels, ``color`` the colour's name, ``left`` the bbox's first column
  (0..pan_w-1; the box may continue across the seam), for drawing,
* ``merged`` -1 for a segment as found; k >= 0 for the parts :mod:`pta.split` separated from
  one segment that held several obstacles of one colour (all parts of one segment share k).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import cv2
import numpy as np

from pta.shape import merge_pieces
from pta.split import SplitParams, column_profile, split_columns

SEGMENT_DTYPE = np.dtype([("w", "f8"), ("h", "f8"), ("x", "f8"), ("y", "f8"), ("area", "i8"),
                          ("color", "U16"), ("left", "i8"), ("merged", "i8")])


@dataclass(frozen=True)
class SegmentParams:
    """What :func:`segment` needs (built from config's ``perception`` section by the caller).

    colors : name -> tuple of (lo, hi) OpenCV hue ranges, inclusive, 0..180.
    saturation_min, value_min : HSV minimums, 0..255.
    morph_ksize : opening kernel size (1 = no clean-up).
    horizon_row : a segment's top row must be >= this row.
    min_fill : fill ratio (area / bbox) must exceed this.
    min_area : area must reach this, px.
    min_area_hidden : a component of at least this many px, under min_area, is kept when a nearer obstacle
        of another colour hides its one side (:func:`_beside_nearer`); 0 = off (the paper's filter).
    gap_cols : washed-out pixels (``washed`` of :func:`segment_labels`) fill gaps of fewer than this many
        columns in a row of colour k's mask; 0 = off.
    """

    colors: dict
    saturation_min: int = 110
    value_min: int = 50
    morph_ksize: int = 3
    horizon_row: int = 85
    min_fill: float = 0.4
    min_area: int = 150
    gap_cols: int = 0
    min_area_hidden: int = 0


def hue_lut(colors: dict, margin: int = 0) -> tuple[np.ndarray, list[str]]:
    """A 256-entry table hue -> colour index (1..n, 0 = no obstacle colour), and the names.

    Colours listed later win where ranges overlap.  ``margin`` widens every range by that many hue
    units at both ends (within 0..180): paint that varies from obstacle to obstacle (issue 23).
    """
    names = list(colors)
    lut = np.zeros(256, np.uint8)
    for k, name in enumerate(names, start=1):
        for lo, hi in colors[name]:
            lut[max(int(lo) - margin, 0):min(int(hi) + margin, 180) + 1] = k
    return lut, names


def color_labels(pan: np.ndarray, lut: np.ndarray, saturation_min: int, value_min: int) -> np.ndarray:
    """(rows, pan_w) uint8 colour index per pixel (0 = background) of a BGR panorama.

    A pixel has colour k when lut[hue] == k, saturation >= saturation_min and value >= value_min.
    """
    return hsv_labels(cv2.cvtColor(pan, cv2.COLOR_BGR2HSV), lut, saturation_min, value_min)


def hsv_labels(hsv: np.ndarray, lut: np.ndarray, saturation_min: int, value_min: int) -> np.ndarray:
    """:func:`color_labels` of an image already converted to HSV (OpenCV's 8-bit HSV)."""
    sv = cv2.inRange(hsv, (0, int(saturation_min), int(value_min)), (255, 255, 255))
    return cv2.bitwise_and(cv2.LUT(cv2.extractChannel(hsv, 0), lut), sv)


def washed_mask(hsv: np.ndarray, lut: np.ndarray, k: int, saturation_gap: int, saturation_min: int,
                value_min: int) -> np.ndarray:
    """uint8 mask (255) of the pixels of an HSV image that have colour k's hue and a saturation from
    ``saturation_gap`` up to, not reaching, ``saturation_min`` (value >= value_min): paint a highlight
    or the light has washed out.  :func:`segment_labels` lets them fill a gap in a row between colour
    k's own, nowhere else."""
    sv = cv2.inRange(hsv, (0, int(saturation_gap), int(value_min)), (255, int(saturation_min) - 1, 255))
    return cv2.bitwise_and(cv2.compare(cv2.LUT(np.ascontiguousarray(hsv[..., 0]), lut), k, cv2.CMP_EQ), sv)


GAP_ROWS = 5          # a row gap is filled only where the filling runs this many rows down (a highlight's stripe)


def _fill_row_gaps(mask: np.ndarray, washed: np.ndarray, cols: int) -> np.ndarray:
    """A segment's box ``mask`` (uint8) with the ``washed`` pixels that lie in a gap of fewer than ``cols``
    columns (``cols`` odd, or one more) between two of its own pixels in the same row (a horizontal
    closing, kept to ``washed``), in pieces of the filling at least :data:`GAP_ROWS` rows high: a
    highlight's stripe fills, down to its ends; the blurred rim along the box's top and bottom, a row or
    two of washed pixels between its own, does not.  Only the split reads the filled box (its column
    profile), and only for a segment it would cut: a stripe's shorter columns are no step of the bottom
    edge."""
    if cv2.countNonZero(washed) == 0:
        return mask
    k = 2 * (cols // 2) + 1                                   # odd: a centred kernel closes symmetrically
    ext = cv2.copyMakeBorder(mask, 0, 0, k, k, cv2.BORDER_CONSTANT, value=0)
    closed = cv2.morphologyEx(ext, cv2.MORPH_CLOSE, cv2.getStructuringElement(cv2.MORPH_RECT, (k, 1)))
    fill = cv2.bitwise_and(closed[:, k:-k], washed)
    if cv2.countNonZero(fill) == 0:
        return mask
    n, lab, stats, _ = cv2.connectedComponentsWithStats(fill, connectivity=8, ltype=cv2.CV_32S)
    tall = np.flatnonzero(stats[1:, cv2.CC_STAT_HEIGHT] >= GAP_ROWS) + 1
    if tall.size == 0:
        return mask
    keep = np.zeros(n, np.uint8)
    keep[tall] = 255
    return cv2.bitwise_or(mask, keep[lab])


def _open_wrapped(mask: np.ndarray, ksize: int) -> np.ndarray:
    """Morphological opening (ksize x ksize square) with the panorama closed horizontally."""
    if ksize <= 1:
        return mask
    p = ksize
    ext = cv2.copyMakeBorder(mask, 0, 0, p, p, cv2.BORDER_WRAP)
    kernel = cv2.getStructuringElement(cv2.MORPH_RECT, (ksize, ksize))
    return cv2.morphologyEx(ext, cv2.MORPH_OPEN, kernel)[:, p:-p]


def column_runs(occupied: np.ndarray) -> list[tuple[int, int]]:
    """Maximal runs of occupied columns on the closed panorama.

    occupied : (pan_w,) bool.  Returns [(start, length), ...]; a run crossing the seam
    starts near the right border and start + length exceeds pan_w.  A fully occupied
    panorama is one run (0, pan_w).
    """
    n = len(occupied)
    if not occupied.any():
        return []
    if occupied.all():
        return [(0, n)]
    d = np.diff(occupied.astype(np.int8), prepend=np.int8(occupied[-1]))  # +1 at starts, -1 after ends
    starts = np.flatnonzero(d == 1)
    ends = np.flatnonzero(d == -1)                                    # first empty column after a run
    if ends[0] < starts[0]:                                           # the first run crosses the seam
        ends = np.roll(ends, -1)
    return [(int(a), int((b - a) % n)) for a, b in zip(starts, ends)]


def components(mask: np.ndarray) -> np.ndarray:
    """Connected components (8-connected) of a binary mask closed horizontally.

    Runs of occupied columns are independent (an empty column separates them), so each
    run is labelled on its own; a run across the seam is labelled on the stitched strip
    (right part, then left part), which joins the borders.  When every column is occupied
    there is no empty column to cut at: see :func:`_components_all_columns`.

    mask : (rows, pan_w) uint8, nonzero = set.
    Returns (n, 5) int64 array of (left, top, width, height, area); ``left`` is in
    0..pan_w-1 and left + width may exceed pan_w for a component crossing the seam.
    """
    pan_w = mask.shape[1]
    out = []
    runs = column_runs(mask.max(axis=0) > 0)
    if runs == [(0, pan_w)]:                                          # no empty column to cut at
        return _components_all_columns(mask)
    for start, length in runs:
        if start + length <= pan_w:
            strip = mask[:, start:start + length]
        else:
            strip = np.hstack([mask[:, start:], mask[:, :start + length - pan_w]])
        # label only the strip's tight box; a box holding one component needs no stats pass
        # (connectedComponentsWithStats costs three times the labelling alone)
        bx, by, bw, bh = cv2.boundingRect(strip)
        box = strip[by:by + bh, bx:bx + bw]
        n, _ = cv2.connectedComponents(box, connectivity=8, ltype=cv2.CV_32S)
        if n == 2:
            st = np.array([[0, 0, bw, bh, cv2.countNonZero(box)]], np.int64)
        else:
            n, _, stats, _ = cv2.connectedComponentsWithStats(box, connectivity=8, ltype=cv2.CV_32S)
            st = stats[1:n].astype(np.int64)
        st[:, 0] = (st[:, 0] + bx + start) % pan_w
        st[:, 1] += by
        out.append(st)
    return np.concatenate(out) if out else np.zeros((0, 5), np.int64)


def _components_all_columns(mask: np.ndarray) -> np.ndarray:
    """:func:`components` when every column holds a set pixel: label the plain mask, then
    join the components that touch across the seam (8-connected: rows r-1..r+1 of column 0
    beside row r of the last column) and give each joined one its bounding box on the
    closed panorama (the run of columns its members cover)."""
    pan_w = mask.shape[1]
    n, lab, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8, ltype=cv2.CV_32S)
    parent = list(range(n))

    def root(a):
        while parent[a] != a:
            a = parent[a]
        return a

    right, left = lab[:, -1], lab[:, 0]
    for dr in (-1, 0, 1):
        a = right[max(0, -dr):len(right) - max(0, dr)]
        b = left[max(0, dr):len(left) - max(0, -dr)]
        for i, j in set(zip(a[(a > 0) & (b > 0)].tolist(), b[(a > 0) & (b > 0)].tolist())):
            parent[root(i)] = root(j)
    groups: dict[int, list[int]] = {}
    for k in range(1, n):
        groups.setdefault(root(k), []).append(k)
    out = []
    for members in groups.values():
        st = stats[members].astype(np.int64)
        top, bottom = int(st[:, 1].min()), int((st[:, 1] + st[:, 3]).max())
        occ = np.zeros(pan_w, bool)
        for lft, _, wd, _, _ in st:
            occ[lft:lft + wd] = True
        # every member of a joined group touches a border, so its columns form one run on the ring
        lft, wd = column_runs(occ)[0]
        out.append((lft, top, wd, bottom - top, int(st[:, 4].sum())))
    return np.array(out, np.int64).reshape(-1, 5)


def segment(pan: np.ndarray, params: SegmentParams, row0: int = 0, split: SplitParams | None = None,
            expected_w: Callable[[float, float], float] | None = None) -> np.ndarray:
    """Obstacle segments of a BGR panorama (or of its rows row0.. only).

    Parameters
    ----------
    pan : (rows, pan_w, 3) uint8 BGR panorama (:func:`pta.unfold.unfold`); its first row is
        panorama row ``row0`` (a caller may unfold only the rows a segment can start in
        plus a margin for the filters, see :func:`crop_row`).
    params : colours, thresholds and the paper's filters.
    split, expected_w : None for the paper's segments.  Else segments holding several obstacles
        of one colour are separated into parts (:func:`pta.split.split_columns`; ``expected_w(top,
        height)`` is one obstacle's width in columns for a box of those rows, full-panorama rows).

    Returns
    -------
    (n,) structured array of :data:`SEGMENT_DTYPE`, sorted by x; y in full-panorama rows.
    """
    lut, names = hue_lut(params.colors)
    lab = color_labels(pan, lut, params.saturation_min, params.value_min)
    return segment_labels(lab, names, params, row0, split, expected_w)


def crop_row(horizon_row: int, denoise_ksize: int, morph_ksize: int) -> int:
    """First panorama row the pipeline needs: segments must start at or below horizon_row;
    a component reaching above is rejected whatever happens there, so rows down to a
    margin of the filter sizes above the horizon suffice."""
    return max(0, int(horizon_row) - int(denoise_ksize) - int(morph_ksize) - 2)


def segment_labels(lab: np.ndarray, names: list[str], params: SegmentParams, row0: int = 0,
                   split: SplitParams | None = None,
                   expected_w: Callable[[float, float], float] | None = None,
                   top_of_w: Callable[[float], float] | None = None,
                   shape=None,
                   washed: Callable[[int, int, int, object], np.ndarray] | None = None) -> np.ndarray:
    """Segments of a colour-index image (0 = background, k = names[k - 1]); see :func:`segment`.

    shape : None, or a :class:`pta.shape.ObstacleShape` whose rules (place, flat, near) reject components that
        cannot be an obstacle, before the split, and whose width from the bottom row the split reads.
    washed : None, or ``washed(k, r0, r1, cols)``: the (r1 - r0, len(cols)) uint8 mask of colour k's
        washed-out pixels (:func:`washed_mask`) in rows r0..r1 - 1 of ``lab`` and those columns.  Asked
        only for a segment the split would cut, they fill its row gaps (params.gap_cols) before the split
        looks again: a highlight's stripe is no step of the bottom edge."""
    pan_w = lab.shape[1]
    fwd = pan_w // 2
    rows = []
    n_merged = 0

    def row(lft, wd, tp, ht, ar, name, merged):
        centre = lft + (wd - 1) / 2.0                                 # bbox centre column
        x = (centre - fwd + pan_w / 2.0) % pan_w - pan_w / 2.0        # wrap to [-pan_w/2, pan_w/2)
        rows.append((wd, ht, x, tp, ar, name, lft % pan_w, merged))

    for k, name in enumerate(names, start=1):
        mask = cv2.compare(lab, k, cv2.CMP_EQ)
        mask = _open_wrapped(mask, params.morph_ksize)
        comps = components(mask)
        if len(comps) == 0:
            continue
        if shape is not None and shape.merge_gap > 0:
            comps = merge_pieces(comps, mask, shape, row0)     # pieces of one obstacle a highlight cut apart
        comps[:, 1] += row0
        left, top, wid, hei, area = comps.T.astype(np.float64)
        keep = ((top >= params.horizon_row)                           # below the horizon
                & (area / (wid * hei) > params.min_fill))             # fill ratio
        small = keep & (area < params.min_area)                       # minimum area, unless a sliver beside
        for i in np.flatnonzero(small):                               # a nearer obstacle that hides the rest
            keep[i] = (0 < params.min_area_hidden <= area[i]
                       and _beside_nearer(lab, k, int(top[i]) - row0, int(hei[i]), int(left[i]), int(wid[i])))
        for c in comps[keep]:
            lft, tp, wd, ht, ar = (int(v) for v in c)
            # the segment's columns: a slice, or gathered across the seam
            cols = slice(lft, lft + wd) if lft + wd <= pan_w else np.arange(lft, lft + wd) % pan_w
            if shape is not None and shape.rejects(tp, ht, False, wd) is not None:
                if shape.rejects(tp, ht, _feet_hidden(lab, mask, k, tp - row0, ht, cols), wd) is not None:
                    continue
            parts = []
            if split is not None and wd >= 2 * split.min_cols:
                box = mask[tp - row0:tp - row0 + ht][:, cols] > 0
                near = lab[tp - row0:tp - row0 + ht + ht // 2 + 2][:, cols]     # and a cap's rows below
                other = (near != 0) & (near != k)
                bottom_w = (lambda r: shape.w_of_bottom(r + 1.0)) if shape is not None and shape.split_bottom else None
                t, b = column_profile(box, other)
                parts = split_columns(t + tp, b + tp, expected_w, split, top_of_w, bottom_w)
                if len(parts) >= 2 and washed is not None and params.gap_cols > 0:   # cut: a washed stripe?
                    filled = _fill_row_gaps(box.view(np.uint8) * np.uint8(255),
                                            washed(k, tp - row0, tp - row0 + ht, cols), params.gap_cols) > 0
                    if not np.array_equal(filled, box):
                        box = filled
                        t, b = column_profile(box, other)
                        parts = split_columns(t + tp, b + tp, expected_w, split, top_of_w, bottom_w)
            if len(parts) < 2:
                # the tall rule reads a segment as the split leaves it, one obstacle wide: merged obstacles the
                # split does not part (more than max_parts, or with it off) are tall
                if (shape is None or split is None or wd > shape.width_ratio * shape.one_width(tp, ht)
                        or not shape.too_tall(tp, ht)):
                    row(lft, wd, tp, ht, ar, name, -1)
                continue
            kept = 0
            for c0, c1, y, h in parts:
                if shape is not None and (shape.rejects(y, h, 2 * int(np.isnan(b[c0:c1]).sum()) >= c1 - c0)
                                          or shape.too_tall(y, h)):
                    continue                                  # a rug's or a poster's part
                sub = box[:, c0:c1]
                y, h = int(round(y)), int(round(h))
                row(lft + c0, c1 - c0, y, h, int(np.count_nonzero(sub[max(y - tp, 0):y - tp + h])), name, n_merged)
                kept += 1
            n_merged += int(kept > 0)
    out = np.array(rows, SEGMENT_DTYPE) if rows else np.zeros(0, SEGMENT_DTYPE)
    return np.sort(out, order="x")


BESIDE_COLS = 3       # a nearer obstacle within this many columns of a sliver's side stands beside it (the blurred
                      # boundary of two colours and the opening leave up to two columns unlabelled between them)
BELOW_ROWS = 3        # ... and shows its colour within this many rows under the sliver's bottom


def _beside_nearer(lab: np.ndarray, k: int, r0: int, ht: int, lft: int, wd: int) -> bool:
    """Whether a component of colour k (rows r0.. of ``lab``, ``ht`` high; columns lft.. , ``wd`` wide, seam-aware)
    has a nearer obstacle beside one of its sides: within :data:`BESIDE_COLS` columns, another colour in at least
    half the component's rows, which goes on below the component's bottom (within :data:`BELOW_ROWS` rows).  A
    nearer obstacle stands lower in the panorama; what it hides of a farther one leaves a narrow sliver beside it,
    under the paper's minimum area, whose bottom is the farther obstacle's foot (issue 23, item 4)."""
    pan_w = lab.shape[1]
    bottom = r0 + ht
    for side in (np.arange(lft - BESIDE_COLS, lft), np.arange(lft + wd, lft + wd + BESIDE_COLS)):
        block = lab[r0:bottom + BELOW_ROWS][:, side % pan_w]          # its rows and BELOW_ROWS more, there
        other = (block != 0) & (block != k)
        if 2 * int(other[:ht].any(axis=1).sum()) >= ht and other[ht:].any():
            return True
    return False


FEET_ROWS = 12        # rows below a segment where a nearer obstacle's side, past its grey cap, hides its feet


def _feet_hidden(lab: np.ndarray, mask: np.ndarray, k: int, r0: int, ht: int, cols) -> bool:
    """Whether an obstacle's colour lies below the bottom of at least half of a component's columns (rows of
    ``lab`` from its box's top r0, ``ht`` high; within half its height, or :data:`FEET_ROWS`, the cap of a
    nearer obstacle at 0.8 m and its side's first rows, below): a nearer obstacle hides its feet, so it may
    be short for its top, and its bottom row is the nearer one's top, not its foot.  Its own colour counts
    too: below the component's bottom in a column it is another component, a nearer obstacle of that colour
    whose grey cap lies between."""
    box = mask[r0:r0 + ht][:, cols] > 0
    last = ht - 1 - box[::-1].argmax(axis=0)                  # each column's bottom row in the box
    below = lab[r0:r0 + ht + max(ht // 2 + 2, FEET_ROWS)][:, cols]
    other = (below != 0) & (np.arange(below.shape[0])[:, None] > last[None, :])
    return 2 * int(np.count_nonzero(other.any(axis=0))) >= box.shape[1]


def edge_rows(sat: np.ndarray, segs: np.ndarray, saturation_min: float, row0: int = 0) -> np.ndarray:
    """Sub-pixel top and bottom edges of segments, from the panorama's saturation.

    A bounding box's top row ``y`` and height ``h`` are whole rows, and at range a row is a
    large part of an obstacle's height (a 0.4 m cylinder 3 m away spans some 25 rows).  The
    edge between background and obstacle is blurred over a row or two by the optics, so the
    mean saturation of the segment's columns rises through ``saturation_min`` (the
    segmentation's own threshold) between two rows; linear interpolation between them
    places the edge to a fraction of a row.  Only the central half of the segment's columns
    is averaged, where the cylinder's top and bottom are nearly level.

    sat : (rows, pan_w) saturation panorama (uint8 or float) whose first row is panorama
        row ``row0``; segs : (n,) :data:`SEGMENT_DTYPE` found in it.
    Returns (n, 2) float (top, height): the top edge as a (fractional) panorama row and the
    distance between the two edges, in the segments' own units.  Row r spans [r, r + 1) and
    its value is taken at its centre r + 0.5, so a sharp edge gives the bbox's y and h back to
    within half a row.  Where the mean profile does not reach the threshold inside the box
    (a segment of scattered pixels), the bbox's y and h are kept.
    """
    sat = np.asarray(sat)
    rows, pan_w = sat.shape
    out = np.zeros((len(segs), 2), np.float64)
    for i, s in enumerate(segs):
        left, w, y, h = int(s["left"]), int(s["w"]), int(s["y"]) - row0, int(s["h"])
        out[i] = s["y"], s["h"]
        if y < 0 or y + h > rows or h < 1:
            continue
        c0 = left + w // 4
        c1 = c0 + max(1, w // 2)
        cols = slice(c0, c1) if 0 <= c0 and c1 <= pan_w else np.arange(c0, c1) % pan_w   # a slice unless it wraps
        prof = sat[:, cols].astype(np.float64).mean(axis=1)
        inside = np.flatnonzero(prof[y:y + h] >= saturation_min)
        if inside.size == 0:
            continue
        t, b = y + inside[0], y + inside[-1]                   # first and last row reaching it
        top, bottom = float(t), float(b) + 1.0                 # whole-row edges ...
        if t > 0 and prof[t - 1] < saturation_min:             # ... unless the profile crosses in between
            top = t - 0.5 + (saturation_min - prof[t - 1]) / (prof[t] - prof[t - 1])
        if b + 1 < rows and prof[b + 1] < saturation_min:
            bottom = b + 0.5 + (prof[b] - saturation_min) / (prof[b] - prof[b + 1])
        out[i] = top + row0, bottom - top
    return out
