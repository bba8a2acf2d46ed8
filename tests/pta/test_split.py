"""pta.split on masks drawn from boxes: every expected part follows from how the boxes were drawn.

An obstacle is a box (first column, last column, top row, bottom row); a segment's mask is the
union of its obstacles' boxes, as a same-coloured nearer obstacle covers a farther one.  The
width calibration is a box's own: ``expected_w`` below gives back the width each box was drawn
with from its rows.
"""
import numpy as np
import pytest

from pta.split import OCCLUDER_EDGE, SplitParams, bottom_cuts, column_profile, split_columns

P = SplitParams()


def mask_of(boxes, width):
    """(rows, width) bool: the union of boxes (c0, c1, t, b), columns and rows inclusive."""
    rows = max(b for *_, b in boxes) + 1
    m = np.zeros((rows, width), bool)
    for c0, c1, t, b in boxes:
        m[t:b + 1, c0:c1 + 1] = True
    return m


def calibration(boxes):
    """expected_w(top, height) that gives each drawn box its width (and a width 10 % off between)."""
    table = {(t, b - t + 1): c1 - c0 + 1 for c0, c1, t, b in boxes}

    def expected_w(top, height):
        return table.get((top, height), 0.5 * (top + height))
    return expected_w


def parts(boxes, width):
    t, b = column_profile(mask_of(boxes, width))
    return split_columns(t, b, calibration(boxes), P)


def test_the_profile_is_each_columns_top_and_bottom_row():
    m = mask_of([(0, 3, 2, 5), (4, 7, 1, 9)], 8)
    t, b = column_profile(m)
    np.testing.assert_array_equal(t, [2, 2, 2, 2, 1, 1, 1, 1])
    np.testing.assert_array_equal(b, [5, 5, 5, 5, 9, 9, 9, 9])


def test_a_column_with_another_colour_below_it_and_its_neighbours_have_no_bottom():
    m = mask_of([(0, 29, 2, 20)], 30)
    other = np.zeros((m.shape[0] + 6, 30), bool)
    other[24:26, 12:15] = True                               # another obstacle below columns 12-14
    t, b = column_profile(m, other)
    hidden = np.isnan(b)
    expect = np.zeros(30, bool)
    expect[12 - OCCLUDER_EDGE:15 + OCCLUDER_EDGE] = True
    np.testing.assert_array_equal(hidden, expect)
    np.testing.assert_array_equal(b[~hidden], 20)
    other[:, :] = False
    other[1, 12] = True                                      # beside the top: not below the bottom
    assert not np.isnan(column_profile(m, other)[1]).any()


@pytest.mark.parametrize("far_left", [True, False])
def test_a_nearer_obstacle_in_front_of_a_farther_one_is_cut_where_the_bottom_steps(far_left):
    far, near = (0, 29, 10, 29), (20, 69, 15, 49)            # far: cols 0-29; near: 20-69, lower and taller
    if not far_left:                                         # mirrored: far on the right
        far, near = (40, 69, 10, 29), (0, 49, 15, 49)
    got = parts([far, near], 70)
    if far_left:
        assert got == [(0, 20, 10.0, 20.0), (20, 70, 15.0, 35.0)]
    else:
        assert got == [(0, 50, 15.0, 35.0), (50, 70, 10.0, 20.0)]


def test_three_obstacles_in_one_segment_make_three_parts_far_near_far():
    boxes = [(0, 24, 10, 30), (18, 57, 16, 50), (50, 79, 12, 34)]
    got = parts(boxes, 80)
    assert [(c0, c1) for c0, c1, *_ in got] == [(0, 18), (18, 58), (58, 80)]
    assert got[1][2:] == (16.0, 35.0)                         # the near one's own top, not a rear one's


def test_a_staircase_of_three_distances_makes_three_parts():
    boxes = [(0, 29, 10, 25), (20, 49, 13, 34), (40, 89, 16, 55)]
    assert [(c0, c1) for c0, c1, *_ in parts(boxes, 90)] == [(0, 20), (20, 40), (40, 90)]


def test_two_obstacles_side_by_side_at_one_distance_are_split_by_their_width():
    boxes = [(0, 29, 10, 29), (30, 59, 10, 29)]              # one box 60 wide, rows for 30
    t, b = column_profile(mask_of(boxes, 60))
    assert bottom_cuts(b, 20, P) == []                       # no step: the width finds them
    got = split_columns(t, b, lambda top, h: 30.0, P)
    assert [(c0, c1) for c0, c1, *_ in got] == [(0, 30), (30, 60)]


def test_a_far_obstacle_one_row_higher_is_found_by_the_excess_width_on_its_side():
    # at range a step is a row: the near one (cols 8-37) sits one row lower than the far one
    boxes = [(0, 9, 10, 24), (8, 37, 10, 25)]
    t, b = column_profile(mask_of(boxes, 38))
    got = split_columns(t, b, lambda top, h: 30.0, P)
    assert [(c0, c1) for c0, c1, *_ in got] == [(0, 8), (8, 38)]


@pytest.mark.parametrize("w", [10, 25, 40, 80, 160, 320])
def test_a_single_box_is_never_split(w):
    boxes = [(0, w - 1, 10, 10 + w // 2)]
    assert len(parts(boxes, w)) == 1


def test_a_slightly_wide_single_box_is_not_split():
    t, b = column_profile(mask_of([(0, 35, 10, 30)], 36))   # 36 columns where 31 are expected: 1.16x
    assert len(split_columns(t, b, lambda top, h: 31.0, P)) == 1


def test_a_segment_that_would_make_more_than_four_parts_is_kept_whole():
    t, b = column_profile(mask_of([(0, 199, 10, 29)], 200))  # a painted band 10 obstacles wide
    assert split_columns(t, b, lambda top, h: 20.0, P) == [(0, 200, 10.0, 20.0)]
    assert len(split_columns(t, b, lambda top, h: 20.0, SplitParams(max_parts=20))) == 10


def test_a_bottom_raised_by_an_occluder_of_another_colour_is_no_cut():
    m = mask_of([(0, 59, 10, 40)], 60)
    m[26:, 40:] = False                                      # columns 40-59: the lower part hidden ...
    other = np.zeros((m.shape[0] + 20, 60), bool)
    other[30:58, 38:60] = True                               # ... by a nearer obstacle of another colour
    other[26:30] = False                                     # (its grey cap between)
    t, b = column_profile(m)
    assert bottom_cuts(b, 31, P) == [40]                     # without knowing: a step
    t, b = column_profile(m, other)
    assert bottom_cuts(b, 31, P) == []
    assert len(split_columns(t, b, lambda top, h: 60.0, P)) == 1


def test_a_sliver_narrower_than_min_cols_is_not_split_off():
    boxes = [(0, 3, 10, 29), (2, 61, 15, 49)]                # the far one shows 2 columns
    got = parts(boxes, 62)
    assert len(got) == 1


def test_the_top_of_an_obstacle_from_its_bottom_alone_solves_the_camera_s_two_relations():
    # a camera where one obstacle's width is its height and its top row is 0.5 w + 10:
    # bottom 60 -> w = 61 - y and y = 0.5 w + 10 -> y = 27
    from pta.split import top_from_bottom

    assert top_from_bottom(60.0, lambda y, h: h, lambda w: 0.5 * w + 10.0) == pytest.approx(27.0, abs=1e-6)


def test_a_part_under_a_rear_obstacles_top_takes_its_top_from_its_bottom():
    # rear (cols 0-39, rows 10-30) shows above ALL of the middle one's visible columns 20-39;
    # the middle one (own top row 20, never seen) has its bottom at 45; the near one from col 40
    boxes = [(0, 39, 10, 30), (20, 59, 20, 45), (40, 99, 24, 70)]
    t, b = column_profile(mask_of(boxes, 100))
    cal = lambda y, h: {(24.0, 47.0): 60.0}.get((y, h), h)            # the near one's box: 60 wide
    plain = split_columns(t, b, cal, P)
    assert [(c0, c1) for c0, c1, *_ in plain] == [(0, 20), (20, 40), (40, 100)]
    assert plain[1][2] == 10.0                                        # the rear one's top
    fixed = split_columns(t, b, cal, P, top_of_w=lambda w: 0.5 * w + 10.0)
    # bottom 45: y = 0.5 (46 - y) + 10 -> y = 22
    assert fixed[1][2] == pytest.approx(22.0, abs=1e-6) and fixed[1][3] == pytest.approx(24.0, abs=1e-6)
    assert fixed[0] == plain[0] and fixed[2] == plain[2]


def test_the_width_sign_gives_a_sliver_beside_the_near_one_to_it_rather_than_making_a_part():
    # one row higher than the near one (cols 3-32): 3 columns on its left, 5 on its right
    boxes = [(0, 4, 10, 24), (3, 32, 10, 25), (30, 37, 10, 24)]
    t, b = column_profile(mask_of(boxes, 38))
    got = split_columns(t, b, lambda top, h: 30.0, P)
    assert [(c0, c1) for c0, c1, *_ in got] == [(0, 30), (30, 38)]
