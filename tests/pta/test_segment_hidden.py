"""A far obstacle mostly hidden by a nearer one (perception.min_area_hidden, pta.segment._beside_nearer).

What a nearer obstacle leaves of a farther one is a sliver beside it, under the paper's minimum area of
150 px.  Painted by hand first (pixel counts known, every part at least 3 px thick for the 3 x 3
opening), then rendered: obstacles placed so that 7-13 columns of the far one show, judged against
where they stand (tools.perception.matching).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from pta.segment import SegmentParams, segment

PAN_W, PAN_H = 1571, 214
COLORS = {"red": ((0, 8), (172, 180)), "yellow": ((20, 35),), "green": ((45, 85),)}
RED, GREEN = (30, 30, 210), (30, 200, 30)                         # BGR


def params(hidden):
    return SegmentParams(colors=COLORS, saturation_min=110, value_min=50, morph_ksize=3, horizon_row=85,
                         min_fill=0.4, min_area=150, min_area_hidden=hidden)


def painted(sliver_cols=(300, 310), near_cols=(312, 340), near_rows=(98, 121), near=GREEN):
    """A red sliver 10 columns x 12 rows (120 px) at rows 100..111, and a nearer obstacle beside it."""
    pan = np.full((PAN_H, PAN_W, 3), 128, np.uint8)
    pan[100:112, np.arange(*sliver_cols) % PAN_W] = RED
    pan[near_rows[0]:near_rows[1], np.arange(*near_cols) % PAN_W] = near
    return pan


def reds(pan, hidden=60):
    return [(int(s["w"]), int(s["h"]), int(s["area"])) for s in segment(pan, params(hidden)) if s["color"] == "red"]


def test_a_sliver_beside_a_nearer_obstacle_is_kept_and_the_papers_filter_drops_it():
    assert reds(painted()) == [(10, 12, 120)]
    assert reds(painted(), hidden=0) == []                       # the paper's 150 px
    assert reds(painted(), hidden=121) == []                     # under min_area_hidden itself


def test_a_sliver_beside_an_obstacle_that_is_not_nearer_or_not_beside_is_dropped():
    assert reds(painted(near_rows=(98, 112))) == []              # its neighbour ends where it does: not nearer
    assert reds(painted(near_rows=(98, 113))) == [(10, 12, 120)]  # one row lower
    assert reds(painted(near_cols=(313, 340))) == []             # three free columns between: not beside
    assert reds(painted(near_rows=(107, 121))) == []             # beside it in 5 of its 12 rows only, ...
    assert reds(painted(near_rows=(106, 121))) == [(10, 12, 120)]  # ... in 6, half
    pan = painted(near_cols=(312, 340), near=RED)                # its own colour: one obstacle's pieces, not a
    assert (10, 12, 120) not in reds(pan)                        # nearer one (split and shape rules' business)


def test_the_nearer_obstacle_may_stand_on_either_side_and_across_the_seam():
    assert reds(painted(sliver_cols=(300, 310), near_cols=(270, 298))) == [(10, 12, 120)]
    assert reds(painted(sliver_cols=(2, 12), near_cols=(1550, 1571 + 0))) == [(10, 12, 120)]   # near at 1550..1570
    assert reds(painted(sliver_cols=(1561, 1571), near_cols=(1573, 1600))) == [(10, 12, 120)]  # near at 2..28


@pytest.mark.parametrize("profile", ["clean", "lab"])
def test_a_rendered_far_obstacle_behind_a_nearer_one_is_found_from_its_sliver(profile):
    """A green obstacle 3.5 m ahead and a red one 4.3 m away just beside its bearing, overlapping it by 11-15
    of its ~25 columns.  The nearer one's top stands only two rows below the farther one's, so it hides
    those columns of the red whole and 9-14 columns show, under 150 px: with the rule every red is found,
    its bearing off by at most half the hidden part (and 2 px); with the paper's filter all are lost.  No
    other segment appears either way."""
    from robot.config import with_overrides
    from robot.perception import Perception
    from robot.sim.arrangement import Obstacle, Pose
    from robot.sim.omnicam import OmniCamera
    from pta.geometry import width_at
    from tests.helpers.clean import clean_config

    base = clean_config()
    if profile == "lab":
        base = with_overrides(base, {"camera": {"sim": {"profile": "lab", "effects": {   # the lab's light and
            "distractors": 0, "size_sd": 0.0, "height_sd": 0.0}}}})                      # camera, true sizes
    pose = Pose(0.0, 0.0, 90.0)
    w_near, w_far = float(width_at(3.5, 0.2, PAN_W)), float(width_at(4.3, 0.2, PAN_W))
    cam = OmniCamera.from_config(base)
    for overlap in (11, 13, 15):
        off_cols = w_near / 2 + w_far / 2 - overlap             # the red's centre this many columns left
        b = math.radians(90.0 + off_cols * 360.0 / PAN_W)
        obs = [Obstacle(0.0, 3.5, "green"), Obstacle(4.3 * math.cos(b), 4.3 * math.sin(b), "red")]
        raw = cam.render(obs, pose, np.random.default_rng(overlap))
        got = {}
        for hidden in (60, 0):
            segs = Perception(with_overrides(base, {"perception": {"min_area_hidden": hidden}})).segments(raw)
            assert segs["color"].tolist().count("green") == 1 and set(segs["color"].tolist()) <= {"red", "green"}
            got[hidden] = segs[segs["color"] == "red"]
        red = got[60]
        assert len(red) == 1 and int(red["area"][0]) < 150, (overlap, red)
        assert abs(float(red["x"][0]) + off_cols) <= (w_far - float(red["w"][0])) / 2 + 2   # panorama x: + right
        assert len(got[0]) == 0
