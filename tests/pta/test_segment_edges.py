"""Sub-pixel top and bottom edges of segments from the saturation (pta.segment.edge_rows), checked
on hand-built panoramas whose crossings are worked out by hand."""
import numpy as np
import pytest

from pta.segment import SEGMENT_DTYPE, edge_rows

THR = 110.0


def _seg(left, w, y, h):
    s = np.zeros(1, SEGMENT_DTYPE)
    s["left"], s["w"], s["y"], s["h"] = left, w, y, h
    return s


def _pan(rows=60, width=200):
    return np.zeros((rows, width), np.float64)


def test_a_blurred_edge_is_placed_between_the_rows_where_the_saturation_crosses_the_threshold():
    sat = _pan()
    sat[20:31, 40:60] = 220.0
    sat[19, 40:60] = 55.0                 # top blurred: row 19 a quarter saturated
    sat[31, 40:60] = 165.0                # bottom: row 31 above the threshold, row 32 not
    sat[32, 40:60] = 22.0
    (top, h), = edge_rows(sat, _seg(40, 20, 19, 14), THR)
    # top: between row 19 (centre 19.5, 55) and row 20 (centre 20.5, 220): 19.5 + 55/165
    assert top == pytest.approx(19.5 + (110 - 55) / (220 - 55))
    # bottom: between row 31 (centre 31.5, 165) and row 32 (centre 32.5, 22): 31.5 + 55/143
    assert top + h == pytest.approx(31.5 + (165 - 110) / (165 - 22))


def test_a_sharp_edge_gives_the_box_back_within_half_a_row():
    sat = _pan()
    sat[25:40, 100:130] = 255.0
    (top, h), = edge_rows(sat, _seg(100, 30, 25, 15), THR)
    assert abs(top - 25) <= 0.5 and abs(h - 15) <= 0.5
    # row0: the array holds panorama rows 10.. only; the segment and the edges stay in panorama rows
    (top0, h0), = edge_rows(sat[10:], _seg(100, 30, 25, 15), THR, row0=10)
    assert (top0, h0) == pytest.approx((top, h))


def test_only_the_central_half_of_the_columns_is_averaged():
    sat = _pan()
    sat[20:30, 40:80] = 220.0
    sat[10:20, 40:50] = 220.0             # a taller part in the outer quarter (a neighbour's edge, noise)
    sat[10:20, 70:80] = 220.0
    (top, h), = edge_rows(sat, _seg(40, 40, 10, 20), THR)
    assert top == pytest.approx(20.0, abs=0.5) and h == pytest.approx(10.0, abs=0.5)
    sat[15, 55] = 220.0                   # one central column among 20: mean 11, below the threshold
    assert edge_rows(sat, _seg(40, 40, 10, 20), THR)[0] == pytest.approx((top, h))


def test_columns_wrap_across_the_seam():
    sat = _pan(width=100)
    sat[19:30, 90:] = 200.0
    sat[19:30, :10] = 200.0
    sat[19, 95:] = 100.0                   # the central half is columns 95..104 = 95..99 and 0..4
    sat[19, :5] = 150.0
    (top, _), = edge_rows(sat, _seg(90, 20, 19, 11), THR)
    # row 19's mean over both sides of the seam is 125: the edge lies between rows 18 (0) and 19
    assert top == pytest.approx(18.5 + 110 / 125)


def test_no_crossing_keeps_the_box():
    sat = _pan()
    sat[20:30, 40:60] = 90.0               # nowhere above the threshold in the mean
    got = edge_rows(sat, _seg(40, 20, 20, 10), THR)
    assert got.tolist() == [[20.0, 10.0]]
    assert edge_rows(sat, np.zeros(0, SEGMENT_DTYPE), THR).shape == (0, 2)
