"""Segmentation details (paper Sect. 2.2.1) that the panorama-level tests in
test_perception.py do not pin: hue ranges inclusive at both ends, the saturation and value
minimums reached exactly, the opening, the seam in the opening and in the run finder,
8-connectivity when a run holds several components, the ``left`` field, sorting by x.
Every expected value is worked out by hand in the comments."""
from __future__ import annotations

import numpy as np

from pta.segment import SegmentParams, color_labels, column_runs, components, crop_row, hue_lut, segment

PAN_W, PAN_H = 1571, 214
COLORS = {"red": ((0, 8), (172, 180)), "yellow": ((20, 35),), "green": ((45, 85),)}
PARAMS = SegmentParams(colors=COLORS, saturation_min=110, value_min=50, morph_ksize=3,
                       horizon_row=85, min_fill=0.4, min_area=150)
RED = (30, 30, 210)


def blank():
    return np.full((PAN_H, PAN_W, 3), 128, np.uint8)


def test_hue_ranges_are_inclusive_at_both_ends():
    lut, names = hue_lut(COLORS)
    assert names == ["red", "yellow", "green"]
    assert [lut[h] for h in (0, 8, 9, 171, 172, 180, 181)] == [1, 1, 0, 0, 1, 1, 0]
    assert [lut[h] for h in (19, 20, 35, 36)] == [0, 2, 2, 0]
    assert [lut[h] for h in (44, 45, 85, 86)] == [0, 3, 3, 0]
    # colours listed later win where ranges overlap
    lut2, _ = hue_lut({"a": ((10, 20),), "b": ((15, 25),)})
    assert [lut2[h] for h in (14, 15, 20, 21)] == [1, 2, 2, 2]


def test_saturation_and_value_minimums_are_reached_inclusively():
    lut, _ = hue_lut(COLORS)
    # BGR (145, 145, 255): V = 255, S = (255 - 145) / 255 * 255 = 110 exactly, hue 0 (red);
    # (146, 146, 255): S = 109.  (0, 0, 50): V = 50, S = 255; (0, 0, 49): V = 49.
    px = np.array([[[145, 145, 255], [146, 146, 255], [0, 0, 50], [0, 0, 49]]], np.uint8)
    assert color_labels(px, lut, 110, 50).tolist() == [[1, 0, 1, 0]]


def test_opening_removes_a_two_pixel_line_but_keeps_a_three_pixel_one():
    pan = blank()
    pan[120:122, 300:400] = RED        # 2 x 100 = 200 px, fill 1: passes the filters, but no 3 x 3 fits
    assert len(segment(pan, PARAMS)) == 0
    pan = blank()
    pan[120:123, 300:400] = RED        # 3 x 100 = 300 px survives the opening whole
    segs = segment(pan, PARAMS)
    assert len(segs) == 1 and (segs[0]["w"], segs[0]["h"], segs[0]["area"]) == (100, 3, 300)
    # without opening (ksize 1) the 2-px line is a segment
    pan = blank()
    pan[120:122, 300:400] = RED
    no_open = SegmentParams(**{**PARAMS.__dict__, "morph_ksize": 1})
    assert len(segment(pan, no_open)) == 1


def test_opening_is_closed_across_the_seam():
    # 2 columns left of the seam (1569, 1570) + 21 right of it (0..20), rows 120..150: on the
    # closed panorama the 2 columns are part of a 23 x 31 block and survive the opening
    pan = blank()
    pan[120:151, 1569:1571] = RED
    pan[120:151, 0:21] = RED
    segs = segment(pan, PARAMS)
    assert len(segs) == 1
    # unwrapped bbox 1569..1591, w = 23; centre 1580 -> x = 795 -> 795 - 1571 = -776
    assert (segs[0]["w"], segs[0]["x"], segs[0]["area"], segs[0]["left"]) == (23, -776.0, 23 * 31, 1569)


def test_column_runs_by_hand():
    occ = np.zeros(20, bool)
    occ[[0, 1, 5, 6, 7, 12, 18, 19]] = True
    # runs: 5..7, 12, and 18..19 + 0..1 across the seam (start 18, length 4)
    assert sorted(column_runs(occ)) == [(5, 3), (12, 1), (18, 4)]
    occ2 = np.zeros(20, bool)
    occ2[[2, 3, 9, 15, 16, 17]] = True
    assert sorted(column_runs(occ2)) == [(2, 2), (9, 1), (15, 3)]
    assert column_runs(np.ones(7, bool)) == [(0, 7)]
    assert column_runs(np.zeros(7, bool)) == []


def test_a_band_round_the_whole_panorama_is_one_segment():
    pan = blank()
    pan[120:140, :] = RED
    segs = segment(pan, PARAMS)
    # bbox 0..1570, centre 785 -> x = 0; w = 1571
    assert len(segs) == 1 and (segs[0]["w"], segs[0]["x"], segs[0]["h"]) == (1571, 0.0, 20)


def test_three_runs_with_one_across_the_seam():
    pan = blank()
    pan[120:151, 1560:1571] = RED                   # 11 + 20 columns across the seam
    pan[120:151, 0:20] = RED
    pan[120:151, 300:330] = RED                     # 30 columns
    pan[120:151, 900:940] = RED                     # 40 columns
    segs = segment(pan, PARAMS)
    # sorted by x: the seam one at -781 (see test_perception), centre (300 + 329) / 2 = 314.5
    # -> -470.5, centre (900 + 939) / 2 = 919.5 -> 134.5
    assert segs["x"].tolist() == [-781.0, -470.5, 134.5]
    assert segs["w"].tolist() == [31, 30, 40]
    assert segs["left"].tolist() == [1560, 300, 900]


def test_component_left_is_a_column_of_the_panorama():
    # one column run across the seam holding two components on different rows: the one in
    # columns 0..20 lies right of the stitch point; its left is column 0, not 1571
    pan = blank()
    pan[100:121, 1550:1571] = RED
    pan[140:161, 0:21] = RED
    segs = np.sort(segment(pan, PARAMS), order="y")
    assert segs["left"].tolist() == [1550, 0]
    assert segs["y"].tolist() == [100, 140]


def test_several_components_in_one_run_use_8_connectivity():
    mask = np.zeros((30, 12), np.uint8)
    mask[2:5, 2:5] = 1          # A
    mask[5:8, 5:8] = 1          # B touches A only at a corner: (4, 4) and (5, 5)
    mask[15:20, 3:6] = 1        # C, same columns, apart from both
    comps = components(mask)
    got = sorted(tuple(int(v) for v in c) for c in comps)
    # A + B: left 2, top 2, 6 x 6 box, 9 + 9 px; C: left 3, top 15, 3 x 5, 15 px
    assert got == [(2, 2, 6, 6, 18), (3, 15, 3, 5, 15)]


def test_segments_are_sorted_by_x():
    pan = blank()
    for c0 in (1200, 100, 700, 400):
        pan[120:150, c0:c0 + 30] = RED
    segs = segment(pan, PARAMS)
    # centres c0 + 14.5, x = c0 + 14.5 - 785 = c0 - 770.5, in x order whatever the painting order
    assert segs["x"].tolist() == [100 - 770.5, 400 - 770.5, 700 - 770.5, 1200 - 770.5]


def test_cropping_at_crop_row_never_lets_a_segment_reaching_above_the_horizon_in():
    row0 = crop_row(85, 3, 3)
    assert 0 <= row0 <= 85
    for top in range(70, 90):
        pan = blank()
        pan[top:top + 40, 300:340] = RED
        full, crop = segment(pan, PARAMS), segment(pan[row0:], PARAMS, row0)
        assert np.array_equal(full, crop), top
        assert len(full) == (1 if top >= 85 else 0)


def test_seam_blob_is_one_segment_even_when_every_column_is_occupied():
    # a band round the whole panorama leaves no empty column to cut the ring at; the blob
    # across the seam must still be joined: 11 + 20 columns, rows 130..160
    pan = blank()
    pan[100:111, :] = RED
    pan[130:161, 1560:1571] = RED
    pan[130:161, 0:20] = RED
    segs = np.sort(segment(pan, PARAMS), order="y")
    assert len(segs) == 2
    assert (segs[0]["w"], segs[0]["h"], segs[0]["x"], segs[0]["area"]) == (1571, 11, 0.0, 1571 * 11)
    # as in test_perception's seam case: w = 31, centre 1575 -> x = -781, left 1560
    assert (segs[1]["w"], segs[1]["h"], segs[1]["x"], segs[1]["area"], segs[1]["left"]) == (31, 31, -781.0, 961, 1560)


def test_components_all_columns_join_diagonally_across_the_seam():
    m = np.zeros((40, 30), np.uint8)
    m[5:8, :] = 1                          # the band: every column occupied
    m[20:30, 25:30] = 1                    # a blob across the seam: 5 + 4 columns
    m[20:30, 0:4] = 1
    m[31, 29] = 1                          # and a pixel touching (32, 0) only diagonally
    m[32, 0] = 1
    got = sorted(tuple(int(v) for v in c) for c in components(m))
    assert got == [(0, 5, 30, 3, 90), (25, 20, 9, 10, 90), (29, 31, 2, 2, 2)]
