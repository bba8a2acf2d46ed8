"""The correction of partly hidden segments (pta.correct, touch_px), by hand on built segments;
on rendered frames against the world's truth: tests/modelfiles/test_correction_rendered.py."""
import numpy as np
import pytest

from pta.correct import corrected_state, occluded_sides
from pta.segment import SEGMENT_DTYPE

FAR, NEAR, YW = (2.12, 1.35, -197.6), (3.53, -0.039, -291.4), (0.265, 87.0)   # the paper's
PAN_W = 1571


def segs(*rows):
    """rows of (w, h, y, left): x is the bounding box's centre column - pan_w // 2."""
    return np.array([(w, h, left + (w - 1) / 2 - PAN_W // 2, y, 100, "red", left, -1) for w, h, y, left in rows],
                    SEGMENT_DTYPE)


def test_a_slim_far_segment_beside_a_nearer_one_takes_w_hat_and_keeps_its_free_side():
    # far: y 100, h 20: w_hat = 2.12 * 100 + 1.35 * 20 - 197.6 = 41.4 > w 30; the nearer one ends
    # one column left of it (columns 440..499, far one 500..529)
    s = segs((30, 20, 100, 500), (60, 40, 120, 440))
    got = corrected_state(s, FAR, NEAR, YW, touch_px=3.0, pan_w=PAN_W)
    x_far = 500 + 29 / 2 - 785
    assert got[0, 0] == pytest.approx(41.4)
    assert got[0, 1] == pytest.approx(x_far - (41.4 - 30) / 2)          # grows to the left: right side stays
    assert got[0, 1] + got[0, 0] / 2 == pytest.approx(x_far + 30 / 2)
    assert got[0, 2] == pytest.approx(0.265 * 41.4 + 87.0)
    paper = corrected_state(s, FAR, NEAR, YW)
    np.testing.assert_allclose(got[1], paper[1])                        # the nearer one: the paper's
    assert paper[0, 0] == pytest.approx((30 + 41.4) / 2) and paper[0, 1] == pytest.approx(x_far)


def test_which_sides_count_as_hidden():
    far, near = (30, 20, 100), (60, 40, 120)
    cases = [
        (segs((*far, 500), (*near, 440)), (True, False)),              # nearer one ends just left
        (segs((*far, 500), (*near, 530)), (False, True)),              # nearer one starts just right
        (segs((*far, 500), (*near, 437)), (True, False)),              # 3-column gap: still touching
        (segs((*far, 500), (*near, 436)), (False, False)),             # 4 columns: not
        (segs((*far, 500), (*near, 443)), (True, False)),              # 3 columns overlap
        (segs((*far, 500), (*near, 448)), (True, False)),              # 8 columns overlap: in front of its left part
        (segs((*far, 500), (*near, 465)), (True, False)),              # 25 of its 30 columns behind the nearer one
        (segs((*far, 500), (*near, 522)), (False, True)),              # 8 columns overlap on the right
        (segs((*far, 500), (20, 40, 120, 514)), (False, True)),        # inside its right half, centre right of its
        (segs((*far, 500), (20, 40, 120, 496)), (True, False)),        # ... left half
        (segs((*far, 500), (30, 20, 90, 490)), (False, False)),        # overlapping, but farther
        (segs((*far, 5), (*near, PAN_W - 50)), (True, False)),         # overlap across the seam
        (segs((*far, 500), (30, 20, 90, 440)), (False, False)),        # the neighbour is farther
        (segs((*far, 0), (*near, PAN_W - 60)), (True, False)),         # across the seam
        (segs((*far, 500), (*near, 440), (*near, 530)), (True, True)),
    ]
    for s, want in cases:
        left, right = occluded_sides(s, PAN_W, 3.0)
        assert (bool(left[0]), bool(right[0])) == want, s


def test_the_nearer_neighbour_is_the_one_its_rows_place_nearer_not_the_one_with_the_lower_top():
    # at range the tops of obstacles some 0.6 m apart lie within a row: the farther one here (top 97,
    # bottom 111, w-hat 26.94) has its top a row *below* its nearer neighbour's (top 96, bottom 116,
    # w-hat 32.92), whose right end touches its left side
    s = segs((20, 14, 97, 613), (25, 20, 96, 587))
    wh = 2.12 * 97 + 1.35 * 14 - 197.6
    got = corrected_state(s, FAR, NEAR, YW, touch_px=3.0, pan_w=PAN_W)
    assert got[0, 0] == pytest.approx(wh)                               # cut on the left: w-hat alone
    assert got[0, 1] == pytest.approx(613 + 19 / 2 - 785 - (wh - 20) / 2)   # ... grown to the left
    w_hat_near = 2.12 * 96 + 1.35 * 20 - 197.6
    assert got[1, 0] == pytest.approx((25 + w_hat_near) / 2)             # the nearer one: the paper's average
    assert got[1, 1] == pytest.approx(s["x"][1])
    left, right = occluded_sides(s, PAN_W, 3.0, nearness=np.array([wh, w_hat_near]))
    assert left.tolist() == [True, False] and right.tolist() == [False, False]
    left, right = occluded_sides(s, PAN_W, 3.0)                          # by the top row alone: the other way
    assert left.tolist() == [False, False] and right.tolist() == [False, True]


def test_hidden_on_both_sides_keeps_x_and_a_wide_segment_keeps_the_papers_average():
    s = segs((30, 20, 100, 500), (60, 40, 120, 440), (60, 40, 120, 530))
    got = corrected_state(s, FAR, NEAR, YW, touch_px=3.0, pan_w=PAN_W)
    assert got[0, 0] == pytest.approx(41.4) and got[0, 1] == pytest.approx(500 + 29 / 2 - 785)
    wide = segs((50, 20, 100, 500), (60, 40, 120, 440))                  # w 50 > w_hat 41.4: not cut
    np.testing.assert_allclose(corrected_state(wide, FAR, NEAR, YW, touch_px=3.0, pan_w=PAN_W),
                               corrected_state(wide, FAR, NEAR, YW))
    assert corrected_state(segs()[:0], FAR, NEAR, YW, touch_px=3.0).shape == (0, 3)


def test_a_segment_much_wider_than_w_hat_is_two_merged_obstacles_and_takes_w_hat():
    # y 100, h 20: w_hat = 41.4; w 60 > 1.25 * 41.4 = 51.75: w~ = 41.4, not the average 50.7
    s = segs((60, 20, 100, 500), (50, 20, 100, 800))
    got = corrected_state(s, FAR, NEAR, YW, merged_ratio=1.25)
    assert got[0, 0] == pytest.approx(41.4) and got[0, 2] == pytest.approx(0.265 * 41.4 + 87.0)
    assert got[0, 1] == pytest.approx(s["x"][0])                         # its centre stays
    # w 50 <= 51.75: one obstacle, the paper's average; and without the rule both are averaged
    assert got[1, 0] == pytest.approx((50 + 41.4) / 2)
    np.testing.assert_allclose(corrected_state(s, FAR, NEAR, YW)[:, 0], [(60 + 41.4) / 2, (50 + 41.4) / 2])
    # with sub-pixel edges the rule compares with the edges' w-hat: (98, 20) gives 37.16, 50 > 46.45
    edges = np.array([[100.0, 20.0], [98.0, 20.0]])
    got = corrected_state(s, FAR, NEAR, YW, edges=edges, merged_ratio=1.25)
    assert got[1, 0] == pytest.approx(2.12 * 98 + 1.35 * 20 - 197.6)


def test_the_merged_rule_takes_only_segments_strictly_wider_than_the_ratio():
    # coefficients with exact sums: w_hat = 2 * 100 + 1 * 20 - 160 = 60, 1.25 * 60 = 75 exactly;
    # a segment of w 75 is one obstacle ("wider than"): the average (75 + 60) / 2; w 76 is two: w_hat
    far = (2.0, 1.0, -160.0)
    s = segs((75, 20, 100, 500), (76, 20, 100, 800))
    got = corrected_state(s, far, NEAR, YW, merged_ratio=1.25)
    assert got[0, 0] == 67.5 and got[1, 0] == 60.0
