"""What one obstacle standing on the floor looks like in the panorama, and the segments that cannot be one
(issue 23, item 4: false segments rejected by shape and place).

Two calibrations of the camera say how an obstacle's box grows with its width w (panorama px, fitted on
rendered single obstacles): its top row ``y~(w) = a w + b`` (the correction model's ``y_from_w``, paper
Eq. 1) and its height ``h~(w) = a + b w + c w^2`` (``im.blob_h_of_w``).  Their sum is the row of its floor
contact, ``B~(w) = y~(w) + h~(w)`` (the box's bottom, y + h), which grows with w up to the width where the
chassis starts hiding near obstacles' feet (its largest value, :attr:`ObstacleShape.w_peak`).  The bottom
is the better witness of where an obstacle stands: it does not move with the obstacle's height (the
lab's paint and size spread moves the top by 3-7 rows, the bottom by 2), so the width its bottom implies,
:meth:`ObstacleShape.w_of_bottom` (B~ inverted), is within 6-9 % (5th-95th percentile) of the true width
on lab frames against 20-30 % for w-hat from the top row.

Rules, each its own switch (robot/perception.py builds them from ``perception``):

* **place**: a segment's bottom must reach the floor contact of an obstacle at ``max_range_m``
  (``min_bottom`` rows): a patch higher up (a poster on a wall, whose lower edge is above the floor) or
  an obstacle beyond the range the robot works in is not kept.  Where an obstacle's colour lies right
  below it (a far obstacle's top showing above a nearer one), its bottom is that nearer one's top: then
  its top must be no higher than an obstacle's top at the range (a poster above an obstacle reaches the
  horizon);
* **flat**: a segment must be at least ``flat_ratio`` as high as an obstacle whose top row is its own
  (``B~(w) - y`` with w the width y~ gives that top) or whose bottom row is its own (``B - y~(w)`` with
  w the width B~ gives that bottom), the larger: a rug on the floor is a few rows high where an obstacle
  with its top or its bottom would be tens (near the robot the chassis hides an obstacle's feet, so
  its top says less and its bottom more).  Not applied where another obstacle colour lies right below
  the segment (its feet hidden by a nearer obstacle, which also makes it short).  Applied to a
  segment and to each part the split makes of it;
* **tall** (:meth:`ObstacleShape.too_tall`): a segment, as the split leaves it, must not be more than
  ``tall_ratio`` times as high as an obstacle whose foot is its bottom row: a poster's lower edge is
  above the floor, so its foot looks far and its top is too high for that;
* **near** (:meth:`ObstacleShape.rejects`): an obstacle standing so near the robot that no other can stand
  in front of it (its top row at or below ``near_top``) shows its whole width, so a segment with that top
  must be at least ``near_ratio`` times as wide as one obstacle whose top row is its own (y~ inverted, past
  w_peak too: the chassis hides an obstacle's feet, not its top): a rug near the robot, whose far edge is
  its top, is far narrower;
* the split of merged segments (pta/split.py) takes one obstacle's width as the larger of w-hat and
  :meth:`ObstacleShape.w_of_bottom` (``bottom_w``), so that a tall obstacle, whose top row makes w-hat
  too small, is not cut in two by the width sign.

Pure numpy; no IO.
"""
from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field

import numpy as np


TOP_SLACK = 2.5      # rows: how far above y~ an obstacle's top may lie at the range's end (lab: 5th percentile -2.3)
TABLE_ROWS = 1024     # whole panorama rows tabulated (taller panoramas fall back on the interpolation)


def _max(a: float, b: float) -> float:
    """The larger of two numbers, a NaN counting as missing (NaN when both are)."""
    return b if math.isnan(a) else a if math.isnan(b) else max(a, b)


@dataclass(frozen=True)
class ObstacleShape:
    """One obstacle's box from its width (module docstring) and the rules that read it.

    y_from_w : (a, b) of the top row y~ = a w + b.  h_of_w : (a, b, c) of the height h~ = a + b w + c w^2.
    min_bottom : the place rule's row (a segment's y + h must reach it), None = no place rule.
    flat_ratio : the flat rule's fraction, 0 = no flat rule.
    split_bottom : whether the split's width sign also reads :meth:`w_of_bottom`.
    merge_gap : pieces of one colour at most this fraction of one obstacle's width apart are joined when
        they make one obstacle (:func:`merge_pieces`); 0 = never.
    width_ratio : what "one obstacle" allows over its width.
    tall_ratio : the tall rule's fraction (:meth:`too_tall`), 0 = no tall rule.
    near_top, near_ratio : the near rule (:meth:`rejects`): a segment whose top row is at or below
        ``near_top`` (the top of an obstacle too near the robot for another to stand in front of it) must be
        at least ``near_ratio`` times as wide as one obstacle whose top is its own; 0 = no near rule.
    """

    y_from_w: tuple[float, float]
    h_of_w: tuple[float, float, float]
    min_bottom: float | None = None
    flat_ratio: float = 0.0
    split_bottom: bool = False
    merge_gap: float = 0.0
    width_ratio: float = 1.2
    tall_ratio: float = 0.0
    near_top: float = math.inf
    near_ratio: float = 0.0
    _grid: tuple = field(init=False, repr=False, compare=False)
    _wb: list = field(init=False, repr=False, compare=False)
    _hb: list = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        w = np.linspace(1.0, 600.0, 5991)                      # 0.1 px steps
        b = self.bottom(w)
        k = int(np.argmax(b))
        # B~ grows up to its peak (where the chassis starts hiding the feet); the inverse is taken there
        # (lists: the rules ask for single values, a few per segment, where numpy's call costs more)
        object.__setattr__(self, "_grid", (w[:k + 1].tolist(), np.maximum.accumulate(b[:k + 1]).tolist()))
        # the same at whole rows (a box's rows are whole): w_of_bottom and height_of_bottom by lookup
        rows = np.arange(TABLE_ROWS, dtype=np.float64)
        object.__setattr__(self, "_wb", [self._w_of_bottom(r) for r in rows.tolist()])
        object.__setattr__(self, "_hb", [self._height_of_bottom(r) for r in rows.tolist()])

    @property
    def min_top(self) -> float:
        """The place rule for a segment whose feet are hidden: its top must be no higher than the top of an
        obstacle whose foot is at ``min_bottom``, less :data:`TOP_SLACK` rows (the lab's spread of a top row
        at that range: paint, height, tilt); a poster above a nearer obstacle reaches the horizon."""
        a, b = self.y_from_w
        return a * self.w_of_bottom(self.min_bottom) + b - TOP_SLACK if self.min_bottom is not None else -math.inf

    @property
    def w_peak(self) -> float:
        """The width whose bottom row is the lowest B~ reaches (beyond, the chassis hides the feet)."""
        return self._grid[0][-1]

    def bottom(self, w):
        """B~(w): the row of the floor contact (box bottom y + h) of one obstacle w px wide."""
        a, b = self.y_from_w
        ha, hb, hc = self.h_of_w
        return a * w + b + ha + w * (hb + hc * w)

    def _w_at(self, bottom: float) -> float:
        """B~ inverted on its rising part (bs[0] <= bottom <= bs[-1]), linear between grid points."""
        ws, bs = self._grid
        i = min(max(bisect.bisect_right(bs, bottom), 1), len(bs) - 1)
        b0, b1 = bs[i - 1], bs[i]
        return ws[i - 1] + (ws[i] - ws[i - 1]) * ((bottom - b0) / (b1 - b0) if b1 > b0 else 0.0)

    def w_of_bottom(self, bottom: float) -> float:
        """The width of one obstacle whose box bottom (y + h) is ``bottom``; NaN beyond B~'s peak (a foot
        at the chassis edge may be hidden) or above its first value."""
        i = int(bottom)
        if i == bottom and 0 <= i < TABLE_ROWS:
            return self._wb[i]
        return self._w_of_bottom(bottom)

    def _w_of_bottom(self, bottom: float) -> float:
        bs = self._grid[1]
        if not (bs[0] <= bottom < bs[-1]):
            return math.nan
        return self._w_at(bottom)

    def _w_of_top(self, top: float, cap: bool = True) -> float:
        """y~ inverted, within [1, w_peak] (``cap``: for the height below that top, which the chassis cuts
        at w_peak), or from 1 up (the width itself: the chassis hides feet, not tops)."""
        a, b = self.y_from_w
        if a <= 0:
            return self.w_peak
        w = max((top - b) / a, 1.0)
        return min(w, self.w_peak) if cap else w

    def height_of_top(self, top: float) -> float:
        """h of one obstacle whose top row is ``top``: B~(w) - top, w = (top - b) / a within [1, w_peak]."""
        return float(self.bottom(self._w_of_top(top))) - float(top)

    def height_of_bottom(self, bottom: float) -> float:
        """h of one obstacle whose box bottom (y + h) is ``bottom``: bottom - y~(w_of_bottom), with w_peak's
        top at and beyond B~'s peak (feet at the chassis edge) and NaN above B~'s first value."""
        i = int(bottom)
        if i == bottom and 0 <= i < TABLE_ROWS:
            return self._hb[i]
        return self._height_of_bottom(bottom)

    def _height_of_bottom(self, bottom: float) -> float:
        bs = self._grid[1]
        if bottom < bs[0]:
            return math.nan
        w = self.w_peak if bottom >= bs[-1] else self._w_at(bottom)
        a, b = self.y_from_w
        return float(bottom) - (a * w + b)

    def expected_height(self, top: float, height: float) -> float:
        """How high one obstacle is whose box has this top or this bottom: the larger of the two (a rug's top
        says "near", its bottom too; an obstacle partly hidden at one end keeps the other)."""
        return _max(self.height_of_top(top), self.height_of_bottom(top + height))

    def one_width(self, top: float, height: float) -> float:
        """The widest one obstacle of these rows can be: the larger of the widths its bottom (when not at the
        chassis) and its top (y~ inverted, up to w_peak) imply."""
        return _max(self.w_of_bottom(top + height), self._w_of_top(top) if self.y_from_w[0] > 0 else math.nan)

    def too_tall(self, top: float, height: float) -> bool:
        """The tall rule: a segment more than ``tall_ratio`` times as high as an obstacle whose foot is its
        bottom row (not at the chassis edge, where feet hide) reaches higher than an obstacle standing
        there can: a poster on a wall, whose lower edge lies above the floor (so it looks farther away
        than it is) and whose top is above an obstacle's.  Only for a segment as the split leaves it, and
        one obstacle wide (not at all with the split off): a segment holding a near obstacle and the top of
        a farther one is tall until it is split, and stays so where the split keeps it whole."""
        if self.tall_ratio <= 0 or top + height >= self._grid[1][-1]:
            return False
        return height > self.tall_ratio * self.height_of_bottom(top + height)

    def rejects(self, top: float, height: float, feet_hidden: bool, width: float | None = None) -> str | None:
        """Why a segment of rows top..top + height cannot be an obstacle ("place", "flat", "near"), or None.
        With its feet hidden (a nearer obstacle right below it) its bottom row is the nearer one's top, not its
        foot: the flat rule does not apply, and the place rule reads its top instead (:attr:`min_top`).  The
        near rule reads ``width`` (a component's, not the split's parts': a rear part is narrow by right):
        an obstacle whose top is at or below ``near_top`` stands too near the robot for any other to hide a
        part of it (one in front would stand inside the robot), so it shows its whole width; a rug near the
        robot, whose far edge is its top, is far narrower than an obstacle with that top."""
        if (self.near_ratio > 0 and width is not None and top >= self.near_top
                and width < self.near_ratio * self._w_of_top(top, cap=False)):
            return "near"
        if self.min_bottom is not None and not feet_hidden and top + height < self.min_bottom:
            return "place"
        if self.min_bottom is not None and feet_hidden and top < self.min_top:
            return "place"                                    # feet hidden: the top must be within the range
        if self.flat_ratio > 0 and not feet_hidden and height < self.flat_ratio * self.expected_height(top, height):
            return "flat"
        return None


def _edge_rows(mask: np.ndarray, cols) -> tuple[int, int] | None:
    """(top, bottom) row of the set pixels in these columns of ``mask``, or None."""
    rows = np.flatnonzero(mask[:, cols].any(axis=1))
    return (int(rows[0]), int(rows[-1])) if rows.size else None


FACING_COLS = 3       # columns each side of a gap whose rows say whether the edges run on across it
MIN_GAP_COLS = 2      # a gap this narrow is allowed whatever the width


def merge_pieces(comps: np.ndarray, mask: np.ndarray, shape: ObstacleShape, row0: int = 0) -> np.ndarray:
    """Join pieces of one obstacle that a highlight, a shadow or a seam of the light cut apart.

    comps : (n, 5) (left, top, width, height, area) of one colour's components of ``mask`` (rows of
    ``mask`` from panorama row ``row0``; pta.segment.components), left + width may pass the seam.
    Two pieces whose columns lie at most ``shape.merge_gap`` times one obstacle's width (and at least
    :data:`MIN_GAP_COLS`) empty columns apart join when the bottom edge runs on across the gap (the
    lowest row of the :data:`FACING_COLS` columns each side within max(2, 15 % of the taller piece's
    height) rows of each other; a highlight may wash out a column's upper rows, seldom its foot), their
    top rows are as close, and the joined box is no wider than one obstacle
    (:meth:`ObstacleShape.one_width`, times ``width_ratio``): two obstacles of one colour side by side with
    a gap between them are twice as wide.  Nor do flat pieces join (the flat rule's ``flat_ratio``): pieces
    of a far obstacle's top strip above a nearer one's cap are its view, not a highlight's cut.  The gap's columns are filled in ``mask`` (in place) between
    the facing columns' rows, so that the joined piece is one connected mask for the split.
    Returns the components, joined pieces as one (their areas summed).
    """
    pan_w = mask.shape[1]
    if shape.merge_gap <= 0 or len(comps) < 2:
        return comps
    out = sorted(comps.tolist(), key=lambda c: c[0])          # plain lists: a few pieces, many frames
    reach = max(MIN_GAP_COLS, shape.merge_gap * shape.w_peak)
    if not any(1 <= (b[0] - a[0] - a[2]) % pan_w <= reach for a, b in zip(out, out[1:] + out[:1])):
        return comps                                          # no two pieces near enough: as they were
    changed, joined = True, False
    while changed and len(out) > 1:
        changed = False
        for i in range(len(out)):
            a, b = out[i], out[(i + 1) % len(out)]
            if a is b:
                break
            gap = (b[0] - (a[0] + a[2])) % pan_w
            if gap < 1 or gap > max(MIN_GAP_COLS, shape.merge_gap * shape.w_peak):
                continue                                      # (one obstacle is never wider than w_peak)
            top, bottom = min(a[1], b[1]), max(a[1] + a[3], b[1] + b[3])
            one = shape.one_width(top + row0, bottom - top)
            if not gap <= max(MIN_GAP_COLS, shape.merge_gap * one):
                continue
            width = a[2] + gap + b[2]
            tol = max(2.0, 0.15 * max(a[3], b[3]))
            if width > shape.width_ratio * one or abs(a[1] - b[1]) > tol:   # one obstacle wide; the tops match
                continue
            if shape.flat_ratio > 0 and bottom - top < shape.flat_ratio * shape.expected_height(top + row0,
                                                                                               bottom - top):
                continue                                      # a strip (a far one's top above a near one's cap)
            fa = (a[0] + a[2] - 1 - np.arange(min(FACING_COLS, a[2]))) % pan_w
            fb = (b[0] + np.arange(min(FACING_COLS, b[2]))) % pan_w
            ea, eb = _edge_rows(mask, fa), _edge_rows(mask, fb)
            if ea is None or eb is None or abs(ea[1] - eb[1]) > tol:      # the feet run on across the gap
                continue
            r0, r1 = max(a[1], b[1]), min(ea[1], eb[1])
            gc = (a[0] + a[2] + np.arange(gap)) % pan_w
            mask[r0:r1 + 1, gc] = 255
            left = a[0] % pan_w
            out[i] = [left, top, width, bottom - top, a[4] + b[4] + (r1 - r0 + 1) * gap]
            del out[(i + 1) % len(out)]
            changed = joined = True
            break
    return np.array(out, np.int64).reshape(-1, 5) if joined else comps


__all__ = ["ObstacleShape", "merge_pieces"]
