"""Obstacles of one colour merged into one segment, separated again (before the correction).

Two obstacles of the same colour that overlap in view make one connected segment.  Its mask is
the union of the obstacles' silhouettes, and a nearer obstacle reaches lower in the panorama
(larger top row, larger bottom row), so in every column:

* the segment's bottom row is the bottom of the NEAREST obstacle covering that column, and
* its top row is the top of the FARTHEST one (a rear obstacle's top shows above a nearer one).

Two signs mark a merged segment, and each finds what the other cannot:

1. **Steps of the bottom edge.**  Where a nearer obstacle begins, the bottom row jumps by the
   difference of the two obstacles' bottoms (14 rows for 1.5 m against 2.5 m, 4-5 rows for 3 m
   against 4 m), within a column or two.  A single cylinder's bottom edge curves gently: adjacent
   columns differ by at most 2-3 rows even at 0.45 m.  A jump of at least ``step_rows`` (and of
   ``step_frac`` of the segment's height, for the large near ones) cuts the segment there; the
   columns between two cuts are one obstacle's, the one nearest in them.
2. **Width.**  Beyond about 3 m the steps drown in the rows' quantisation (3.5 m against 4 m: one
   or two rows), and two obstacles at one distance side by side show no step at all.  But the
   rows of a part say how wide one obstacle there is (``expected_w(top, height)``, the camera's
   w-hat calibration).  A part wider than ``width_ratio`` times that by at least ``min_cols``
   columns holds more: the nearest obstacle is the window of its expected width that holds the
   most columns at its bottom level, and the columns left and right of it are parts of their own
   (tested again, so three in a row are found).

A step also shows where an obstacle of ANOTHER colour stands in front of the lower part of a
segment: its bottom rises to the occluder's top.  Such columns (another colour right below the
segment's bottom) are no obstacle's bottom: they are left out of both signs (``occluded``).

A step also shows where the lab's shading, a shadow or the chroma's blur took the lower rows of a few
columns at an obstacle's edge: their bottoms rise into a step, and a sliver of the obstacle is cut off.  A
rear obstacle's top is never hidden in its own columns (a nearer one stands lower), so a part whose bottom
steps up but whose top stays level with its neighbour's, below where its own foot puts a rear obstacle's
top, is that neighbour's edge and joins it again (``rear_top_rows``, :func:`join_edges`).

A part narrower than ``min_cols`` is never split off.  A part keeps its own columns (``left``,
``w``, ``x``) and takes its rows from them: its bottom is the lowest row of its columns away from
the cuts, its top the highest row of the columns that show its own top level (a rear obstacle's
top above it is skipped).  A rear part is then a partly hidden obstacle whose side touches a
nearer one, which the correction (pta.correct.corrected_state, ``touch_px``) re-estimates.

Pure numpy; no IO.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import math

import numpy as np

OCCLUDER_EDGE = 3     # columns beside an occluded one taken as occluded too (column_profile)

@dataclass(frozen=True)
class SplitParams:
    """The two signs' thresholds (module docstring); from config ``perception.split``.

    step_rows : a jump of the bottom edge between columns p - 2..p - 1 and p..p + 1 of at least
        this many rows cuts a segment at p ...
    step_frac : ... when it is also at least this fraction of the segment's height.
    min_cols : no part narrower than this is split off (nor cut off by a step).
    width_ratio : a part wider than this times the width its rows imply holds another obstacle.
    level_rows : a column is at a part's bottom level when its bottom row is within this many rows.
    max_parts : a segment that would make more parts than this is no row of obstacles (a poster, a
        painted wall in an obstacle's hue): it is kept whole.
    rear_top_rows : None, or the edge rule (:func:`join_edges`): a part whose bottom steps up from its
        neighbour's, whose top is level with the neighbour's and more than this many rows below the top its
        own bottom implies, is the neighbour's own edge and joins it.
    """

    step_rows: float = 3.0
    step_frac: float = 0.08
    min_cols: int = 5
    width_ratio: float = 1.2
    level_rows: float = 0.5
    max_parts: int = 4
    rear_top_rows: float | None = None


def _percentile(a: np.ndarray, q: float) -> float:
    """``np.percentile(a, q)`` of a 1-D float64 array, bit for bit (numpy's default 'linear' method: the
    virtual index (n - 1) q / 100 and numpy's two-sided lerp), without its general machinery, which
    cost more than the rest of the split (called a few times for every segment).  An empty array
    or one holding a NaN goes to numpy."""
    n = a.size
    if n == 0 or not np.isfinite(a).all():
        return float(np.percentile(a, q))
    s = np.sort(a)
    v = (n - 1) * (q / 100)
    if v >= n - 1:                                            # numpy: both neighbours the last value
        lo = hi = float(s[-1])
        g = v + 1.0
    else:
        i = math.floor(v)
        lo, hi = float(s[i]), float(s[i + 1])
        g = v - i
    d = hi - lo
    return hi - d * (1 - g) if g >= 0.5 else lo + d * g


def _median(a: np.ndarray) -> float:
    """``np.median(a)`` of a 1-D float64 array, bit for bit (the middle value, or the mean of the two
    middle values: their sum over 2); an empty array or one holding a NaN goes to numpy."""
    n = a.size
    if n == 0 or not np.isfinite(a).all():
        return float(np.median(a))
    s = np.sort(a)
    m = n // 2
    return float(s[m]) if n % 2 else (float(s[m - 1]) + float(s[m])) / 2.0


def column_profile(mask: np.ndarray, other: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Top and bottom row of each column of a segment's mask.

    mask : (h, w) bool, the segment's bounding box (every column holds a set pixel).
    other : None, or (h + r, w) bool: pixels of another obstacle colour in the same columns, the
        box's rows and r rows below it.  A column with such a pixel anywhere below its
        bottom is occluded (a nearer obstacle hides the segment's lower part there; its grey cap
        may lie between), and so are the :data:`OCCLUDER_EDGE` columns each side of one: their
        bottom is NaN.
    Returns (top, bottom), each (w,) float64, rows of the box (bottom inclusive).
    """
    mask = np.asarray(mask, bool)
    h, w = mask.shape
    top = mask.argmax(axis=0).astype(np.float64)
    last = h - 1 - mask[::-1].argmax(axis=0)
    bottom = last.astype(np.float64)
    if other is not None and other.any():
        rows = np.arange(other.shape[0])[:, None]
        below = (np.asarray(other, bool) & (rows > last[None, :])).any(axis=0)
        # and the columns beside them: at its silhouette's edge the occluder's cap still hides the
        # segment's bottom where its side no longer shows below
        near = np.convolve(below, np.ones(2 * OCCLUDER_EDGE + 1), mode="same") > 0
        bottom[near] = np.nan
    return top, bottom


def bottom_cuts(bottom: np.ndarray, height: float, params: SplitParams) -> list[int]:
    """Columns p where the bottom edge steps (sign 1): the first column of the part right of a cut.

    The jump at p is mean(bottom[p:p + 2]) - mean(bottom[p - 2:p]); the first and last two columns
    (where every silhouette curves) and jumps next to an occluded column (NaN) are not tested, and
    of cuts closer than ``min_cols`` the larger jump is kept.
    """
    n = len(bottom)
    if n < 2 * params.min_cols:
        return []
    b = np.asarray(bottom, np.float64)
    p = np.arange(4, n - 3)
    if p.size == 0:
        return []
    left = 0.5 * (b[p - 2] + b[p - 1])
    right = 0.5 * (b[p] + b[p + 1])
    jump = np.abs(right - left)                               # NaN where a column is occluded: no cut
    need = max(params.step_rows, params.step_frac * height)
    with np.errstate(invalid="ignore"):
        hit = jump >= need
    cand, strength = p[hit].tolist(), jump[hit].tolist()
    cuts: list[int] = []
    for i in sorted(range(len(cand)), key=lambda i: -strength[i]):   # strongest first (ties in column order),
        q = cand[i]                                           # then suppress neighbours
        if q < params.min_cols or n - q < params.min_cols:
            continue
        if all(abs(q - c) >= params.min_cols for c in cuts):
            cuts.append(q)
    return sorted(cuts)


def _rows(top: np.ndarray, bottom: np.ndarray, c0: int, c1: int, cut_left: bool, cut_right: bool,
          level_rows: float) -> tuple[float, float]:
    """(top row, height) of the part of columns c0..c1 - 1 (rows as in :func:`column_profile`).

    Columns next to a cut (one each side) are left out of the bottom (the step's blur); the top
    is the highest row among the columns within ``level_rows`` of the part's own top level (its
    75th percentile: a rear obstacle's top above part of it is skipped).
    """
    a = c0 + (1 if cut_left and c1 - c0 > 3 else 0)
    z = c1 - (1 if cut_right and c1 - a > 3 else 0)
    t, b = top[c0:c1], bottom[a:z]
    own = t[t >= _percentile(t, 75) - level_rows]
    y = float(own.min())
    b = b[np.isfinite(b)]
    return y, float(b.max() if b.size else np.nanmax(bottom[c0:c1], initial=y)) - y + 1.0


def top_from_bottom(bottom: float, expected_w: Callable[[float, float], float],
                    top_of_w: Callable[[float], float]) -> float:
    """The top row of one obstacle whose bottom row is ``bottom``, from the camera alone: the row y
    where the width its box implies, w = expected_w(y, bottom - y + 1), has y as its own top row,
    top_of_w(w) = y (bisection; top_of_w(expected_w(...)) - y falls as y grows for a camera whose
    rows grow with the width)."""
    lo, hi = bottom - 1000.0, bottom
    f = lambda y: top_of_w(expected_w(y, bottom - y + 1.0)) - y
    if f(lo) * f(hi) > 0:
        return float("nan")
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        if f(lo) * f(mid) <= 0:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


def split_columns(top: np.ndarray, bottom: np.ndarray, expected_w: Callable[[float, float], float],
                  params: SplitParams,
                  top_of_w: Callable[[float], float] | None = None,
                  bottom_w: Callable[[float], float] | None = None) -> list[tuple[int, int, float, float]]:
    """The parts of one segment from its column profile (module docstring).

    top, bottom : (w,) rows of each column (:func:`column_profile`), any common origin; bottom is
        NaN in an occluded column (another obstacle's colour right below).
    expected_w(top, height) : the width in columns of one obstacle whose box starts at row ``top``
        (same origin) and is ``height`` rows high.
    top_of_w(w) : None, or the top row of one obstacle w columns wide (the camera's y-tilde of w).
        A part whose top is level with a farther neighbour's (a rear obstacle shows above all of
        its columns, so its own top is never seen) then takes its top from its bottom alone
        (:func:`top_from_bottom`).
    bottom_w(b) : None, or the width of one obstacle whose bottom row is b (NaN where unknown,
        pta.shape.ObstacleShape.w_of_bottom).  The width sign then takes one obstacle's width as the
        larger of expected_w's and bottom_w's of the part's bottom (when its bottom is seen): the
        bottom does not move with an obstacle's height, the top row does, and a tall obstacle's
        w-hat is too small (issue 23).
    Returns [(c0, c1, top, height), ...] in column order, columns c0..c1 - 1 of the segment; a
    single part (0, w, ...) when nothing is split (its rows are then not used by callers).
    """
    n = len(top)
    top = np.asarray(top, np.float64)
    bottom = np.asarray(bottom, np.float64)
    if not np.isfinite(bottom).any():
        return [(0, n, float(top.min()), 1.0)]
    height = float(np.nanmax(bottom) - top.min() + 1.0)
    cuts = bottom_cuts(bottom, height, params)
    bounds = [0, *cuts, n]
    out: list[tuple[int, int, float, float]] = []
    work = [(bounds[i], bounds[i + 1], i > 0, i < len(bounds) - 2) for i in range(len(bounds) - 1)]
    while work:
        c0, c1, cl, cr = work.pop(0)
        y, h = _rows(top, bottom, c0, c1, cl, cr, params.level_rows)
        width = c1 - c0
        w_exp = float(expected_w(y, h))
        if bottom_w is not None and np.isfinite(bottom[c0:c1]).any():
            w_b = float(bottom_w(y + h - 1.0))
            if np.isfinite(w_b) and not w_b <= w_exp:
                w_exp = w_b
        extra = width - int(round(w_exp))
        if not (np.isfinite(w_exp) and w_exp > 0 and width > params.width_ratio * w_exp
                and extra >= params.min_cols):
            out.append((c0, c1, y, h))
            continue
        # the nearest obstacle: the window of its width holding the most columns at the bottom level
        wn = int(round(w_exp))
        b = bottom[c0:c1]
        fin = b[np.isfinite(b)]
        if fin.size == 0:
            out.append((c0, c1, y, h))
            continue
        level = _median(fin[fin >= _percentile(fin, 50)])
        with np.errstate(invalid="ignore"):
            at = np.concatenate([[0], np.cumsum(b >= level - params.level_rows)])
        counts = at[wn:] - at[:-wn]                           # window starting at each offset 0..extra
        best = np.flatnonzero(counts == counts.max())
        o = int(best[np.argmin(np.minimum(best, extra - best))])  # ties (one level throughout): at an end
        if o < params.min_cols:                               # a sliver is no obstacle: give it to the near one
            o = 0
        if extra - o < params.min_cols:
            o2 = width
        else:
            o2 = o + wn
        if o == 0 and o2 == width:
            out.append((c0, c1, y, h))
            continue
        pieces = []
        if o > 0:
            pieces.append((c0, c0 + o, cl, True))
        pieces.append((c0 + o, c0 + o2, o > 0 or cl, o2 < width or cr))
        if o2 < width:
            pieces.append((c0 + o2, c1, True, cr))
        near = pieces[1] if o > 0 else pieces[0]
        ny, nh = _rows(top, bottom, near[0], near[1], near[2], near[3], params.level_rows)
        for piece in pieces:
            if piece is near:
                out.append((piece[0], piece[1], ny, nh))
            else:
                work.append(piece)                            # the rest may hold more again
    if len(out) > params.max_parts:
        return [(0, n, *_rows(top, bottom, 0, n, False, False, params.level_rows))]
    out.sort()
    if params.rear_top_rows is not None and top_of_w is not None and bottom_w is not None and len(out) >= 2:
        out = join_edges(out, top, bottom, params, max(params.step_rows, params.step_frac * height), top_of_w,
                         bottom_w, expected_w)
        if len(out) < 2:
            return [(0, n, *_rows(top, bottom, 0, n, False, False, params.level_rows))]
    if top_of_w is None or len(out) < 2:
        return out
    need = max(params.step_rows, params.step_frac * height)
    fixed = []
    for i, (c0, c1, y, h) in enumerate(out):
        b = y + h - 1.0
        rear_top = any(abs(out[j][2] - y) <= 2 * params.level_rows and out[j][2] + out[j][3] - 1.0 <= b - need
                       for j in (i - 1, i + 1) if 0 <= j < len(out))
        if rear_top:
            y_b = top_from_bottom(b, expected_w, top_of_w)
            if np.isfinite(y_b) and y_b > y:
                y, h = y_b, b - y_b + 1.0
        fixed.append((c0, c1, y, h))
    return fixed


def join_edges(parts: list[tuple[int, int, float, float]], top: np.ndarray, bottom: np.ndarray, params: SplitParams,
               need: float, top_of_w: Callable[[float], float], bottom_w: Callable[[float], float],
               expected_w: Callable[[float, float], float] | None = None) -> list[tuple[int, int, float, float]]:
    """The edge rule: parts that are an obstacle's own edge, cut off by a step of its bottom, joined back.

    A rear obstacle beside a nearer one (a part whose bottom row lies at least ``need`` rows above its
    neighbour's) shows its top in its own columns: no nearer obstacle, lower in the panorama, can hide it.
    So its top row is where its bottom says, ``top_of_w(bottom_w(bottom))`` (the camera's y~ of the width of
    one obstacle with that foot), and above the nearer one's, which stands lower.  A part whose bottom steps
    up but whose top is level with the neighbour's (within one row, or lower) and more than
    ``params.rear_top_rows`` rows below the top its bottom implies is no rear obstacle: it is the
    neighbour's edge, where the lab's shading, a shadow or the chroma's blur took the lower rows (their
    bottoms rise over a few columns into a step).  It joins that neighbour, whose rows are taken anew, when
    the rise of the top the two feet imply is more than ``rear_top_rows`` (less drowns in the spread of a
    top row) and the two together are no wider than one obstacle at the neighbour's foot (``width_ratio``
    times the larger of bottom_w and expected_w of its rows, as the split's width sign reads it): a whole
    obstacle beside it whose lower rows the light took is as wide as an obstacle itself.

    parts : split_columns' parts in column order (c0, c1, top, height); top, bottom : the column profile.
    Returns the parts, joined ones as one.
    """
    out = list(parts)
    changed = True
    while changed and len(out) >= 2:
        changed = False
        for i, (c0, c1, y, h) in enumerate(out):
            b = y + h - 1.0
            w_b = bottom_w(b) if np.isfinite(bottom[c0:c1]).any() else math.nan
            if not math.isfinite(w_b):
                continue                                      # its foot unseen (occluded) or at the chassis
            own = top_of_w(w_b)
            for j in (i - 1, i + 1):
                if not 0 <= j < len(out):
                    continue
                d0, d1, yj, hj = out[j]
                if not (b <= yj + hj - 1.0 - need and y >= yj - 1.0 and y - own > params.rear_top_rows):
                    continue
                w_j = bottom_w(yj + hj - 1.0) if np.isfinite(bottom[d0:d1]).any() else math.nan
                rise = top_of_w(w_j) - own if math.isfinite(w_j) else math.inf
                one = max(w_j if math.isfinite(w_j) else 0.0, float(expected_w(yj, hj)) if expected_w else 0.0)
                if rise > params.rear_top_rows and max(c1, d1) - min(c0, d0) <= params.width_ratio * one:
                    a0, a1 = min(c0, d0), max(c1, d1)
                    k = min(i, j)
                    cl, cr = k > 0, k + 2 < len(out)
                    out[k:k + 2] = [(a0, a1, *_rows(top, bottom, a0, a1, cl, cr, params.level_rows))]
                    changed = True
                    break
            if changed:
                break
    return out


__all__ = ["SplitParams", "column_profile", "bottom_cuts", "split_columns", "join_edges"]
