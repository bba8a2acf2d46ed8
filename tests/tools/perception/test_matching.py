"""Matching perceived segments to the truth (tools/perception/matching.py), by hand."""
import math

import pytest


def test_truth_of_an_obstacle_by_hand():
    from tools.perception.matching import truth_of

    k = 1571 / (2 * math.pi)
    # heading 90 (looking along +y): an obstacle 1 m along +x is 90 deg to the right
    col, x, half = truth_of(1.0, 0.0, 90.0, "red", 0.2, 1571)
    assert col == "red" and x == pytest.approx(k * math.pi / 2) and half == pytest.approx(k * math.asin(0.2))
    # 2 m ahead-left at 45 deg, heading 0 (looking along +x): x = -K pi / 4
    _, x, half = truth_of(math.sqrt(2), math.sqrt(2), 0.0, "green", 0.2, 1571)
    assert x == pytest.approx(-k * math.pi / 4) and half == pytest.approx(k * math.asin(0.1))
    # another panorama width scales both
    _, x, half = truth_of(1.0, 0.0, 90.0, "red", 0.2, 628)
    assert x == pytest.approx(628 / 4) and half == pytest.approx(628 / (2 * math.pi) * math.asin(0.2))


def test_match_pairs_across_the_seam_and_by_colour():
    from tools.perception.matching import match

    segs = [{"color": "red", "x": 784.0}, {"color": "green", "x": 10.0}, {"color": "red", "x": 300.0}]
    truth = [("red", -784.0, 20.0), ("green", 40.0, 20.0), ("yellow", 300.0, 20.0)]
    pairs, miss, extra = match(segs, truth, 1571)
    # 784 and -784 are 3 px apart across the seam; green at 30 px > 20 + 4; nothing yellow
    assert pairs == [(0, 0)] and miss == [1, 2] and extra == [1, 2]
    pairs, _, _ = match(segs, [("green", 40.0, 27.0)], 1571)
    assert pairs == [(0, 1)]
