"""The paper's segment filters ON their limits (paper Sect. 2.2.1): "a minimum fill ratio
(number of colored pixels divided by area of bounding box larger than 0.4), and with a
minimum area (150 pixels)".  So a fill ratio of exactly 0.4 is rejected (larger than, strict)
and an area of exactly 150 px is kept (a minimum is reached).  The shapes are painted so
that their pixel counts are known by hand and survive the 3 x 3 opening (every part is at
least 3 px thick)."""
from __future__ import annotations

import numpy as np

from pta.segment import SegmentParams, segment

PAN_W, PAN_H = 1571, 214
COLORS = {"red": ((0, 8), (172, 180)), "yellow": ((20, 35),), "green": ((45, 85),)}
PARAMS = SegmentParams(colors=COLORS, saturation_min=110, value_min=50, morph_ksize=3,
                       horizon_row=85, min_fill=0.4, min_area=150)
RED = (30, 30, 210)                                               # BGR, hue 0


def blank():
    return np.full((PAN_H, PAN_W, 3), 128, np.uint8)


def ell(bar_cols: int, foot_rows: int, size: int = 20):
    """An L in a size x size box at rows 120.., columns 300..: a vertical bar bar_cols wide
    over the full height and a foot foot_rows high over the full width."""
    pan = blank()
    pan[120:120 + size, 300:300 + bar_cols] = RED
    pan[120 + size - foot_rows:120 + size, 300:300 + size] = RED
    return pan


def test_fill_ratio_exactly_0_4_is_rejected_and_just_above_is_kept():
    # bar 4 x 20 = 80 px, foot 5 x (20 - 4) = 80 px: 160 / (20 * 20) = 0.4 exactly (160 >= 150)
    assert len(segment(ell(4, 5), PARAMS)) == 0
    # foot 6 rows: 80 + 6 * 16 = 176 px, fill 0.44 > 0.4
    segs = segment(ell(4, 6), PARAMS)
    assert len(segs) == 1
    assert (segs[0]["w"], segs[0]["h"], segs[0]["area"]) == (20, 20, 176)


def test_area_exactly_150_is_kept_and_147_is_rejected():
    pan = blank()
    pan[120:135, 300:310] = RED                                   # 15 rows x 10 columns = 150 px
    segs = segment(pan, PARAMS)
    assert len(segs) == 1 and segs[0]["area"] == 150
    pan = blank()
    pan[120:141, 300:307] = RED                                   # 21 x 7 = 147 px
    assert len(segment(pan, PARAMS)) == 0


def test_top_row_exactly_on_the_horizon_is_kept_one_above_is_not():
    pan = blank()
    pan[85:115, 300:330] = RED
    assert segment(pan, PARAMS)["y"].tolist() == [85]
    pan = blank()
    pan[84:115, 300:330] = RED
    assert len(segment(pan, PARAMS)) == 0
