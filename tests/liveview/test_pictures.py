"""robot/liveview/pictures.py: the dead-reckoned paths, the boxes and the bird's-eye placement."""
import math

import numpy as np
import pytest

from pta.geometry import width_at, x_of_bearing
from robot.liveview import pictures
from robot.snapshot import CycleSnapshot


def test_dead_reckon_by_hand():
    p = pictures.dead_reckon("FFLFRRF", 0.1, 90.0)
    # ahead, left: 2 steps ahead, a quarter turn left, 1 step to the left, back to heading
    # -90 deg (right) after two right turns, 1 step to the right
    expect = [[0, 0], [0.1, 0], [0.2, 0], [0.2, 0], [0.2, 0.1], [0.2, 0.1], [0.2, 0.1], [0.2, 0.0]]
    np.testing.assert_allclose(p, expect, atol=1e-12)
    q = pictures.dead_reckon("LF", 0.077, 13.7)
    np.testing.assert_allclose(q[-1], [0.077 * math.cos(math.radians(13.7)), 0.077 * math.sin(math.radians(13.7))])
    with pytest.raises(ValueError, match="'X' is not F, L or R"):
        pictures.dead_reckon("FX", 0.1, 15)


def test_boxes_sit_on_the_segment_and_cross_the_seam():
    pan = np.zeros((214, 1571, 3), np.uint8)
    # a segment 20 px wide centred on column 785 + 100 = 885, rows 120..139
    out = pictures.panorama_boxes(pan, [{"w": 20, "h": 20, "x": 100, "y": 120, "color": "red"}])
    assert out.shape == pan.shape and not pan.any()          # a copy, the input untouched
    cols = np.flatnonzero(out[130].any(axis=1))              # the box's left and right edges on row 130
    assert cols.min() >= 875 - 2 and cols.max() <= 894 + 2 and cols.min() <= 876 and cols.max() >= 893
    rows = np.flatnonzero(out[:, 885].any(axis=1))
    assert rows.min() <= 121 and rows.max() >= 138 and rows.min() >= 118 and rows.max() <= 141
    # centred right behind (x = -785): half of it on each side of the seam
    seam = pictures.panorama_boxes(pan, [{"w": 40, "h": 10, "x": -785, "y": 50, "color": "green"}])
    edges = np.flatnonzero(seam[55].any(axis=1))             # x0 = -20 -> column 1551, x1 = 19
    assert set(edges) &  {18, 19, 20} and set(edges) & {1550, 1551, 1552} and not seam[55, 100:1400].any()


def test_the_parts_of_a_split_segment_are_outlined_in_magenta_the_others_in_white():
    pan = np.zeros((214, 1571, 3), np.uint8)
    segs = [{"w": 20, "h": 20, "x": -300, "y": 120, "color": "red", "merged": -1},
            {"w": 20, "h": 20, "x": 100, "y": 120, "color": "red", "merged": 0},
            {"w": 30, "h": 26, "x": 120, "y": 116, "color": "red", "merged": 0}]
    out = pictures.panorama_boxes(pan, segs)
    # the outer ring of the 3 px outline, one column left of each box's left edge (centre - w / 2)
    whole, part = out[130, 785 - 300 - 10 - 1], out[130, 785 + 100 - 10 - 1]
    assert tuple(whole) == (255, 255, 255)
    assert tuple(part) == pictures.PART_BGR == (255, 0, 255)
    assert tuple(out[130, 785 - 300 - 10]) == pictures.BGR["red"]      # the colour line inside it


def test_birdseye_puts_an_obstacle_where_its_width_and_column_say():
    side_px, side_m = 400, 4.0
    scale = side_px / side_m
    cx, cy = side_px / 2, side_px * 0.75
    # one obstacle 1.5 m away, 30 deg to the left: w from the cylinder's true angular width
    w = float(width_at(1.5, 0.2))
    x = float(x_of_bearing(math.radians(30)))
    snap = CycleSnapshot(state="ACTING", obstacles=np.array([[w, x, 90.0]]),
                         segments=({"w": w, "h": 20, "x": x, "y": 90, "color": "red"},))
    img = pictures.birdseye(snap, 0.2, 1571, side_px=side_px, side_m=side_m)
    assert img.shape == (side_px, side_px, 3) and img.dtype == np.uint8
    u = cx - 1.5 * math.sin(math.radians(30)) * scale         # left of the robot is left in the picture
    v = cy - 1.5 * math.cos(math.radians(30)) * scale         # ahead is up
    red = (img[..., 2] > 180) & (img[..., 1] < 80) & (img[..., 0] < 80)
    ys, xs = np.nonzero(red)
    assert abs(xs.mean() - u) < 2 and abs(ys.mean() - v) < 2
    assert abs((xs.max() - xs.min()) / 2 - 0.2 * scale) < 2   # radius 0.2 m


def test_birdseye_draws_the_paths_of_the_trials():
    snap = CycleSnapshot(state="ACTING", sequences=("F" * 10,), success=True, step_m=0.1, turn_deg=15)
    img = pictures.birdseye(snap, 0.2, 1571, side_px=400, side_m=4.0)
    green = (img[..., 1] > 140) & (img[..., 0] < 100) & (img[..., 2] < 100)
    ys, xs = np.nonzero(green)
    assert abs(xs.mean() - 200) < 2                           # straight ahead
    assert ys.min() == pytest.approx(300 - 1.0 * 100, abs=3)  # 10 steps of 0.1 m = 1 m = 100 px up


def test_render_all_sizes_and_missing_parts():
    snap = CycleSnapshot(state="WAITING", raw=np.full((576, 720, 3), 90, np.uint8),
                         blob=np.eye(42, 197, dtype=bool))
    pics = pictures.render_all(snap, 0.2, 1571, side_px=300)
    assert set(pics) == set(pictures.available(snap)) == {"birdseye.png", "raw.jpg", "blob.png"}
    assert pics["raw.jpg"].size == (720, 576) and pics["raw.jpg"].data[:2] == b"\xff\xd8"
    assert pics["blob.png"].size == (197, 42) and pics["blob.png"].data[:4] == b"\x89PNG"
    assert pics["birdseye.png"].size == (300, 300)
    assert pictures.blob_image(np.eye(3, dtype=bool)).tolist() == [[255, 0, 0], [0, 255, 0], [0, 0, 255]]
