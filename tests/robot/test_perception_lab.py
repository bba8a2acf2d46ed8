"""Perception that survives the lab profile's light, paint and distractors (issue 23, item 4, mends 3 and 4).

Frames are rendered with one lab effect (or a few) switched on, at a strength the lab profile reaches or
somewhat beyond it, and the segments are judged against the obstacles placed (tools.perception.matching:
colour and bearing) or, where there are none, against what the renderer says each pixel shows.  Every
test also runs with its mend switched off (the perception key that holds it) and sees it fail there;
pta/shape.py's rules are also checked on numbers worked out by hand from the calibrations.
"""
import dataclasses
import math

import cv2
import numpy as np
import pytest

from pta.shape import ObstacleShape, merge_pieces
from pta.split import SplitParams
from robot.config import with_overrides
from robot.perception import Perception
from robot.sim.arrangement import Obstacle, Pose
from robot.sim.room import LABEL_FLOOR, LABEL_WALL, WALL_PPM
from robot.sim.omnicam import OmniCamera
from pta.unfold import unfold
from tools.perception.matching import match, truth_of
from tests.helpers.clean import clean_config

BASE = clean_config()       # the clean camera's models; each test sets the effects it renders
COLORS = ("red", "green", "yellow")


def rig(effects, perception=None):
    cfg = with_overrides(BASE, {"camera": {"sim": {"profile": "clean", "effects": effects}},
                                "perception": perception or {}})
    return OmniCamera.from_config(cfg), Perception(cfg)


def singles(distances, per_distance=12, seed=1):
    """(pose, [one obstacle]) scenes: each distance at per_distance random headings and bearings."""
    rng = np.random.default_rng(seed)
    out = []
    for i, d in enumerate(distances):
        for j in range(per_distance):
            pose = Pose(0.0, 1.5, float(rng.uniform(-180, 180)))
            b = math.radians(pose.theta_deg + rng.uniform(-180, 180))
            out.append((pose, [Obstacle(pose.x + d * math.cos(b), pose.y + d * math.sin(b), COLORS[(i + j) % 3])]))
    return out


SCENES = singles([0.8, 1.0, 1.3, 1.7, 2.2, 3.0])


def judged(effects, perception=None, scenes=SCENES, seed=0):
    """(obstacles missed, segments matching none or a piece of one) over the scenes."""
    cam, per = rig(effects, perception)
    rng = np.random.default_rng(seed)
    missed = extra = 0
    for pose, obs in scenes:
        segs = per.segments(cam.render(obs, pose, rng))
        truth = [truth_of(o.x - pose.x, o.y - pose.y, pose.theta_deg, o.color, 0.2, 1571) for o in obs]
        _, miss, ext = match(segs, truth, 1571)
        missed, extra = missed + len(miss), extra + len(ext)
    return missed, extra


# ----------------------------------------------------------------------------- mend 3: light and paint
def test_paint_off_the_nominal_hue_is_still_its_colour_with_the_hue_margin():
    """Paint spread 10 deg (s.d., 2.5 times the lab's): with the ranges widened by perception.hue_margin every
    obstacle is found and nothing else; with the paper-narrow ranges (margin 0) some are lost or broken."""
    assert judged({"hue_sd_deg": 10.0}) == (0, 0)
    missed, extra = judged({"hue_sd_deg": 10.0}, {"hue_margin": 0})
    assert missed + extra >= 4


def test_a_highlight_that_washes_the_paint_out_leaves_one_segment():
    """A strong highlight (0.4 of white, the lab's 0.25) on contrasty cylinders: where it washes the paint out
    below saturation_min the mask has a stripe missing; the washed pixels fill it for the split
    (saturation_gap_min) and the pieces a full gap leaves are joined (merge_pieces_gap).  Without both,
    single obstacles come out in pieces."""
    eff = {"highlight": 0.4, "shading": 0.3}
    missed, extra = judged(eff)
    assert missed == 0 and extra <= 3
    _, extra_off = judged(eff, {"saturation_gap_min": 0, "merge_pieces_gap": 0})
    assert extra_off >= 8
    _, extra_no_fill = judged(eff, {"saturation_gap_min": 0})
    _, extra_no_merge = judged(eff, {"merge_pieces_gap": 0})
    assert extra_no_fill >= extra + 5 and extra_no_merge >= extra + 5


def test_tall_obstacles_are_not_cut_by_the_width_sign():
    """Heights spread 12 % (twice the lab's): a tall obstacle's top row makes w-hat too small, and the split's
    width sign cuts it; the width its bottom row implies (split_bottom_width) does not move with the height.
    (The tall rule is off here: at twice the lab's spread a 3-sigma obstacle is 1.35 times as high as its foot
    says, and it would drop that one; at the lab's, never.)"""
    assert judged({"height_sd": 0.12}, {"shape_tall_ratio": 0}) == (0, 0)
    assert judged({"height_sd": 0.06}) == (0, 0)
    _, extra_off = judged({"height_sd": 0.12}, {"shape_tall_ratio": 0, "split_bottom_width": False})
    assert extra_off >= 8


# ----------------------------------------------------------------------------- mend 4: distractors
def distractor_segments(perception=None, n=24, rooms=4, frames=6):
    """Segments found in frames of rooms holding ``n`` distractors and no obstacle, by what the renderer says
    they show: {'floor': rugs, 'wall': posters}."""
    out = {"floor": 0, "wall": 0}
    for s in range(rooms):
        cam, per = rig({"distractors": n, "seed": s}, perception)
        rng = np.random.default_rng(s)
        for _ in range(frames):
            pose = Pose(float(rng.uniform(-1.5, 1.5)), float(rng.uniform(0.0, 3.0)), float(rng.uniform(-180, 180)))
            segs = per.segments(cam.render([], pose, rng))
            lab = unfold(cam.labels([], pose)[..., None].repeat(3, 2), per.maps, 1, True)[..., 0]
            for g in segs:
                cols = np.arange(int(g["left"]), int(g["left"] + g["w"])) % 1571
                v = np.bincount(lab[int(g["y"]):int(g["y"] + g["h"])][:, cols].ravel(), minlength=9)
                out["floor" if v[LABEL_FLOOR] >= v[LABEL_WALL] else "wall"] += 1
    return out


@pytest.fixture(scope="module")
def distractors_on():
    return distractor_segments()


def test_rugs_and_posters_in_the_obstacles_hues_are_mostly_rejected(distractors_on):
    """24 distractors a room (four times the lab's), 24 frames, no obstacle: every segment is false.  With the
    rules a few far posters that look like an obstacle within 5 m stay; without them some 45 segments."""
    off = distractor_segments({"shape_max_range_m": None, "shape_flat_ratio": 0, "shape_tall_ratio": 0,
                               "shape_near_ratio": 0})
    assert sum(distractors_on.values()) <= 10
    assert sum(off.values()) >= 35


def test_the_flat_and_near_rules_reject_the_rugs(distractors_on):
    """Every floor patch within some 1.8 m has its top as low as a near obstacle's, so the near rule and the flat
    rule overlap: each alone leaves a few rugs (the flat rule those within a metre, the near rule those wide
    for their top), both off many."""
    near_off = distractor_segments({"shape_near_ratio": 0})
    flat_off = distractor_segments({"shape_flat_ratio": 0})
    both_off = distractor_segments({"shape_flat_ratio": 0, "shape_near_ratio": 0})
    assert distractors_on["floor"] == 0
    assert near_off["floor"] > distractors_on["floor"] and flat_off["floor"] <= near_off["floor"]
    assert both_off["floor"] >= near_off["floor"] + 10


def test_the_place_rule_rejects_posters_above_the_floor_beyond_the_range(distractors_on):
    off = distractor_segments({"shape_max_range_m": None})
    assert off["wall"] >= distractors_on["wall"] + 3


def paint_poster(cam, x0, x1, z0, z1, bgr=(35.0, 30.0, 205.0)):
    """Paint a poster on the south wall (y = y0) from x0 to x1 m, z0 to z1 m up (room.py's perimeter p = x - x0
    there, atlas rows from the wall's top)."""
    room = cam.room
    atlas = room.atlas.copy()
    c0, c1 = int((x0 - room.x0) * WALL_PPM), int((x1 - room.x0) * WALL_PPM)
    r0 = int(room.wall_row0 + (room.wall_h - z1) * WALL_PPM)
    r1 = int(room.wall_row0 + (room.wall_h - z0) * WALL_PPM)
    atlas[r0:r1, c0:c1] = bgr
    cam.room = dataclasses.replace(room, atlas=atlas)


def test_a_poster_near_the_robot_reaches_too_high_for_its_foot():
    """A red poster 0.4 m wide from 0.15 to 0.42 m up the wall 2.5 m behind the robot: its lower edge looks
    like the foot of an obstacle 3.7 m away (within the place rule's 5 m), its top 2.5 m away is 6 rows higher
    than such an obstacle's.  The tall rule rejects it; off, it is an obstacle."""
    pose = Pose(0.0, BASE.camera.sim.room_center_m[1] - BASE.camera.sim.room_size_m[1] / 2 + 2.5, 90.0)
    on_cam, on = rig({})
    off_cam, off = rig({}, {"shape_tall_ratio": 0})
    for cam in (on_cam, off_cam):
        paint_poster(cam, -0.2, 0.2, 0.15, 0.42)
    rng = np.random.default_rng(0)
    raw = on_cam.render([], pose, rng)
    assert np.array_equal(raw, off_cam.render([], pose, np.random.default_rng(0)))
    behind = [s for s in off.segments(raw) if abs(abs(s["x"]) - 785) < 30]
    assert behind and all(s["color"] == "red" for s in behind)     # (in parts: it is wider than its foot allows)
    assert not [s for s in on.segments(raw) if abs(abs(s["x"]) - 785) < 30]


# ----------------------------------------------------------------------------- the rules on hand-worked numbers
SHAPE = ObstacleShape((0.25, 90.0), (0.0, 0.5, 0.0), min_bottom=110.0, flat_ratio=0.4, tall_ratio=1.35,
                      merge_gap=0.15)
# B~(w) = 0.25 w + 90 + 0.5 w = 0.75 w + 90 (no peak within the grid: w_peak = 600, B~ = 540)


def test_the_shape_of_one_obstacle_from_the_two_calibrations():
    assert SHAPE.bottom(40.0) == pytest.approx(120.0)
    assert SHAPE.w_of_bottom(120.0) == pytest.approx(40.0, abs=1e-6)
    assert SHAPE.height_of_top(100.0) == pytest.approx(20.0)        # w = (100 - 90) / 0.25 = 40: B~ = 120
    assert SHAPE.height_of_bottom(120.0) == pytest.approx(20.0)     # w = 40: y~ = 100
    assert SHAPE.height_of_top(110.0) == pytest.approx(40.0)        # w = 80: B~ = 150
    assert SHAPE.one_width(100.0, 20.0) == pytest.approx(40.0)


@pytest.mark.parametrize("top, height, feet_hidden, why", [
    (100.0, 20.0, False, None),          # an obstacle: bottom 120 reaches 110
    (95.0, 10.0, False, "place"),        # bottom 105: above the range's foot
    (95.0, 10.0, True, None),            # ... but a nearer obstacle's top, its own feet hidden: kept,
    (94.0, 10.0, True, "place"),         # unless its top is above 0.25 x 26.67 + 90 - 2.5 = 94.17 (B~(w) = 110)
    (110.0, 10.0, False, "flat"),        # 10 < 0.4 max(40 from the top, 20 from the bottom 120) = 16
    (110.0, 17.0, False, None),          # 17 >= 16
    (110.0, 10.0, True, None),           # flat, but its feet hidden: kept
])
def test_the_place_and_flat_rules(top, height, feet_hidden, why):
    assert SHAPE.rejects(top, height, feet_hidden) == why


def test_the_tall_rule():
    # bottom 120: an obstacle there is 20 rows high; 27 is within 1.35 x 20, 28 is not
    assert not SHAPE.too_tall(93.0, 27.0) and SHAPE.too_tall(92.0, 28.0)


def test_pieces_join_when_the_foot_runs_on_and_one_obstacle_is_that_wide():
    """Two pieces of rows 100..119 (full panorama, row0 0): 20 + gap 3 + 15 = 38 columns <= 1.2 x 40 joins,
    the gap filled; 20 + 3 + 30 = 53 does not (two obstacles); a foot 5 rows higher on one side does not."""
    def two(w_b, foot_b=19, gap=3):
        mask = np.zeros((130, 1571), np.uint8)
        mask[100:120, 500:520] = 255
        mask[100:100 + foot_b + 1, 520 + gap:520 + gap + w_b] = 255
        comps = np.array([[500, 100, 20, 20, 400], [520 + gap, 100, w_b, foot_b + 1, w_b * (foot_b + 1)]], np.int64)
        return merge_pieces(comps, mask, SHAPE), mask
    got, mask = two(15)
    assert got.tolist() == [[500, 100, 38, 20, 400 + 300 + 60]] and mask[100:120, 520:523].all()
    assert len(two(30)[0]) == 2                                   # 53 columns: two obstacles
    assert len(two(15, foot_b=14)[0]) == 2                        # the foot steps by 5 rows
    assert len(two(12, gap=7)[0]) == 2                            # 7 > 0.15 x 40: no highlight is that wide
    assert len(two(12, gap=6)[0]) == 1
    strip = np.zeros((130, 1571), np.uint8)                       # two pieces of a flat strip, rows 116..119:
    strip[116:120, 500:520] = strip[116:120, 523:538] = 255       # a far one's top above a near one's cap
    comps = np.array([[500, 116, 20, 4, 80], [523, 116, 15, 4, 60]], np.int64)
    assert len(merge_pieces(comps, strip, SHAPE)) == 2


def test_feet_hidden_when_another_colour_lies_below_half_the_columns():
    from pta.segment import _feet_hidden

    lab = np.zeros((60, 100), np.uint8)
    lab[10:30, 20:40] = 1                                          # the segment, colour 1, rows 10..29
    mask = (lab == 1).astype(np.uint8) * 255
    lab[32:40, 20:29] = 2                                          # another colour below 9 of its 20 columns
    assert not _feet_hidden(lab, mask, 1, 10, 20, slice(20, 40))
    lab[32:40, 29] = 2                                             # ... and below 10 of them
    assert _feet_hidden(lab, mask, 1, 10, 20, slice(20, 40))
    lab[:, :] = np.where(lab == 2, 0, lab)
    lab[5:9, 20:40] = 2                                            # above it: not its feet
    assert not _feet_hidden(lab, mask, 1, 10, 20, slice(20, 40))
    lab[36:44, 20:40] = 1                                          # its own colour 6 rows below (a nearer one's
    assert _feet_hidden(lab, mask, 1, 10, 20, slice(20, 40))       # cap between): hidden too


def test_on_clean_frames_the_washed_fill_and_the_shape_rules_change_nothing():
    """The clean camera has no highlight, rug or poster: filling washed stripes and the place, flat, tall, near
    and edge rules must leave its segments as they were, bit for bit (hue_margin, merge_pieces_gap and
    split_bottom_width do change a few clean segments by a column; docs/results.md measures them)."""
    import glob

    from robot.config import project_path
    from robot.sim.arrangement import load_arrangement

    cam = OmniCamera.from_config(BASE)
    on = Perception(BASE)
    off = Perception(with_overrides(BASE, {"perception": {"saturation_gap_min": 0, "shape_max_range_m": None,
                                                          "shape_flat_ratio": 0, "shape_tall_ratio": 0,
                                                          "shape_near_ratio": 0, "split_rear_top_rows": None}}))
    rng = np.random.default_rng(5)
    n = 0
    for p in sorted(glob.glob(str(project_path("data/arrangements/experiment") / "*.yaml")))[::4]:
        arr = load_arrangement(p, BASE.world)
        raw = cam.render(arr.obstacles, arr.robot, rng)
        a, b = on.segments(raw), off.segments(raw)
        assert a.tobytes() == b.tobytes(), p
        n += len(a)
    assert n > 100


def test_merged_obstacles_the_split_keeps_whole_are_not_dropped_as_tall():
    """Seven red obstacles in a staircase, each showing some 25 columns beyond the one before: more parts than
    the split's max_parts (4), so it keeps the segment whole; its top is the rear one's and its foot the front
    one's, too tall for one obstacle, but it is wider than one: the tall rule leaves it (one obstacle found,
    as without the rule) instead of losing all seven."""
    from pta import geometry

    cam, per = rig({})
    _, off = rig({}, {"shape_tall_ratio": 0})
    pose = Pose(0.0, 1.5, 90.0)
    width = lambda d: float(geometry.width_at(d, 0.2, 1571))  # noqa: E731
    obs, b, prev = [], -20.0, None
    for d in (1.0, 1.4, 1.8, 2.2, 2.6, 3.0, 3.4):
        if prev is not None:
            b += (width(prev) / 2 + width(d) / 2 - width(d) + 25) * 360.0 / 1571
        a = math.radians(pose.theta_deg + b)
        obs.append(Obstacle(pose.x + d * math.cos(a), pose.y + d * math.sin(a), "red"))
        prev = d
    raw = cam.render(obs, pose, np.random.default_rng(0))
    want = off.segments(raw)
    assert len(want) == 1 and want[0]["w"] > 1.5 * width(1.0)          # kept whole by the split
    got = per.segments(raw)
    assert got.tobytes() == want.tobytes()


@pytest.mark.parametrize("near_color", ["red", "green"])
@pytest.mark.parametrize("d_near, d_far", [(1.0, 1.7), (1.2, 1.8)])
def test_a_far_obstacles_top_above_a_nearer_one_is_kept(near_color, d_near, d_far):
    """A red obstacle straight behind a nearer one shows only its top, a strip of 4-6 rows above the nearer
    one's cap, flat for its top and its foot hidden: kept (the flat and place rules read a hidden foot),
    whether the nearer one is of its colour (the cap between makes them two pieces) or another."""
    cam, per = rig({})
    pose = Pose(0.0, 1.5, 90.0)
    obs = [Obstacle(0.0, 1.5 + d_near, near_color), Obstacle(0.0, 1.5 + d_far, "red")]
    segs = per.segments(cam.render(obs, pose, np.random.default_rng(0)))
    truth = [truth_of(o.x - pose.x, o.y - pose.y, pose.theta_deg, o.color, 0.2, 1571) for o in obs]
    pairs, missed, extra = match(segs, truth, 1571)
    assert missed == [] and extra == [] and len(segs) == 2
    assert any(s["color"] == "red" and s["h"] <= 6 and s["w"] >= 50 for s in segs)     # the far one's strip


# ----------------------------------------------------------------------------- the near rule and the edge rule
def paint_rug(cam, x, y, ax, ay, angle=0.0, bgr=(35.0, 30.0, 205.0)):
    """Paint an elliptic rug (semi-axes ax, ay m) centred at (x, y) m on the floor (room.py: the floor atlas'
    column 0 at x0, row 0 at y1)."""
    from robot.sim.room import FLOOR_PPM

    room = cam.room
    atlas = room.atlas.copy()
    centre = (int((x - room.x0) * FLOOR_PPM), int(room.floor_row0 + (room.y1 - y) * FLOOR_PPM))
    cv2.ellipse(atlas, centre, (int(ax * FLOOR_PPM), int(ay * FLOOR_PPM)), angle, 0, 360, bgr, -1)
    cam.room = dataclasses.replace(room, atlas=atlas)


@pytest.mark.parametrize("d", [0.6, 0.75, 0.9])
def test_a_rug_near_the_robot_is_narrower_than_an_obstacle_with_its_top(d):
    """A red rug 0.3 m across and 0.4 m deep, its centre d m ahead of the robot: its far edge is its top, lower
    in the panorama than the top of an obstacle 0.6 m away (nearer than any obstacle another could stand in
    front of: it would stand inside the robot), and it is narrower than such an obstacle.  It is high enough
    for the flat rule (0.4): off (shape_near_ratio 0) it is an obstacle, on it is not."""
    from pta import geometry

    pose = Pose(0.0, 1.5, 90.0)
    on_cam, on = rig({})
    off_cam, off = rig({}, {"shape_near_ratio": 0})
    for cam in (on_cam, off_cam):
        paint_rug(cam, 0.0, 1.5 + d, 0.15, 0.2)
    raw = on_cam.render([], pose, np.random.default_rng(0))
    ahead = lambda segs: [s for s in segs if abs(s["x"]) < 60]   # noqa: E731
    found = ahead(off.segments(raw))
    w06 = float(geometry.width_at(0.6, 0.2, 1571))
    a, b = on.correction.y_from_w
    assert len(found) == 1 and found[0]["color"] == "red"
    assert found[0]["y"] > a * w06 + b and found[0]["w"] < 0.8 * w06
    assert ahead(on.segments(raw)) == []


@pytest.mark.parametrize("d", [0.5, 0.6, 0.75, 0.9])
def test_an_obstacle_near_the_robot_keeps_its_width_under_the_near_rule(d):
    """On the lab profile (its light, paint, size and tilt; no distractors), an obstacle 0.5-0.9 m away at eight
    bearings is found whole, as with the near rule off."""
    cfg = with_overrides(BASE, {"camera": {"sim": {"profile": "lab", "effects": {"distractors": 0}}}})
    cam, per = OmniCamera.from_config(cfg), Perception(cfg)
    rng = np.random.default_rng(int(d * 100))
    for k in range(8):
        pose = Pose(0.0, 1.5, 45.0 * k)
        b = math.radians(pose.theta_deg + rng.uniform(-180, 180))
        obs = [Obstacle(pose.x + d * math.cos(b), pose.y + d * math.sin(b), COLORS[k % 3])]
        segs = per.segments(cam.render(obs, pose, rng))
        truth = [truth_of(o.x - pose.x, o.y - pose.y, pose.theta_deg, o.color, 0.2, 1571) for o in obs]
        _, missed, extra = match(segs, truth, 1571)
        assert missed == [] and extra == [], (d, k)


def test_the_near_rule_on_hand_worked_numbers():
    """y~(w) = 0.25 w + 90: a top at row 130 is an obstacle 160 columns wide; near_top 120, ratio 0.6: 96."""
    shape = dataclasses.replace(SHAPE, near_top=120.0, near_ratio=0.6)
    assert shape.rejects(130.0, 60.0, False, 95.0) == "near"
    assert shape.rejects(130.0, 60.0, False, 97.0) is None
    assert shape.rejects(130.0, 60.0, False) is None               # a split's part: no width, no near rule
    assert shape.rejects(119.0, 60.0, False, 40.0) is None         # a top above near_top: another may hide it
    assert SHAPE.rejects(130.0, 60.0, False, 10.0) is None         # near_ratio 0: off


def test_the_near_rule_reads_the_top_past_the_width_where_the_chassis_hides_feet():
    """B~(w) = 0.75 w + 90 - 0.002 w^2 peaks at w 187.5 (top row 136.9): nearer, the chassis cuts an obstacle's
    foot but not its top, which goes on down as y~ = 0.25 w + 90.  A top at row 150 is an obstacle 240 columns
    wide (not 187.5): a rug 130 wide with that top (wide 653 corridor-03: a red rug 0.5 m ahead, 163 columns,
    top row 167) is no obstacle, one 150 wide may be."""
    shape = ObstacleShape((0.25, 90.0), (0.0, 0.5, -0.002), min_bottom=110.0, flat_ratio=0.4, tall_ratio=1.35,
                          merge_gap=0.15, near_top=120.0, near_ratio=0.6)
    assert shape.w_peak == pytest.approx(187.5, abs=1.0)
    assert shape.rejects(150.0, 40.0, False, 130.0) == "near"      # 130 < 0.6 x 240 (the peak's 112.5: kept)
    assert shape.rejects(150.0, 40.0, False, 150.0) is None
    assert shape.height_of_top(150.0) == pytest.approx(float(shape.bottom(shape.w_peak)) - 150.0)   # heights: cut


# lab scenes (tests/robot/test_perception_lab.py's edge_scene) where an obstacle's edge lost its lower rows:
# found by rendering scenes 0-599 and keeping those where the edge rule changed the segments
EDGE_SCENES = (73, 218, 435)


def edge_scene(i):
    """Four obstacles 0.9-2 m away, one in each quarter, on a lab camera of effects seed i (no distractors)."""
    rng = np.random.default_rng(i)
    pose = Pose(0.0, 1.5, float(rng.uniform(-180, 180)))
    obs = []
    for j in range(4):
        d, b = rng.uniform(0.9, 2.0), math.radians(pose.theta_deg + j * 90 + rng.uniform(-20, 20))
        obs.append(Obstacle(pose.x + d * math.cos(b), pose.y + d * math.sin(b), COLORS[(i + j) % 3]))
    return pose, obs


@pytest.mark.parametrize("i", EDGE_SCENES)
def test_an_obstacles_edge_cut_off_by_a_step_of_its_bottom_joins_it(i):
    """The lab's shading, shadows and chroma take the lower rows of a few edge columns of an obstacle, and the
    bottom edge steps up there: the split cuts a sliver of 5-10 columns off.  Its top is level with the
    obstacle's and far below where its own foot says a rear obstacle's top is: the edge rule joins it back
    (one segment per obstacle, as wide as the obstacle within 12 %); off (split_rear_top_rows null), a piece
    is left.  The scenes were found with the lab camera's tilt left uncorrected (tilt_find off, the clean
    calibration upright), which moves the bottom edges by a row or so; they are judged so."""
    from pta import geometry

    pose, obs = edge_scene(i)
    truth = [truth_of(o.x - pose.x, o.y - pose.y, pose.theta_deg, o.color, 0.2, 1571) for o in obs]
    got = {}
    for name, perc in (("on", {}), ("off", {"split_rear_top_rows": None})):
        cfg = with_overrides(BASE, {"camera": {"sim": {"profile": "lab", "effects": {"distractors": 0, "seed": i}}},
                                    "perception": {"tilt_find": "off", **perc}})
        cam, per = OmniCamera.from_config(cfg), Perception(cfg)
        segs = per.segments(cam.render(obs, pose, np.random.default_rng(i)))
        got[name] = (segs, *match(segs, truth, 1571))
    segs, pairs, missed, extra = got["on"]
    assert missed == [] and extra == []
    for t, s in pairs:
        d = math.hypot(obs[t].x - pose.x, obs[t].y - pose.y)
        assert abs(segs[s]["w"] - float(geometry.width_at(d, 0.2, 1571))) <= 0.12 * float(geometry.width_at(d, 0.2, 1571))
    assert len(got["off"][3]) == 1


def test_the_edge_rule_on_a_worked_profile():
    """A profile worked by hand (no w-hat: one obstacle's width is the foot's): columns 0-4 an edge whose bottom
    rose to row 118 (the obstacle's is 131) with
    the top level at 102; the camera y~(w) = 0.25 w + 90 and one obstacle's width from its bottom row
    b: w = (b - 90) / 0.75 (B~ = 0.75 w + 90).  The sliver's foot says a top at 0.25 x 37.3 + 90 = 99.3, its
    top is 2.7 rows lower, the rise from the obstacle's foot (w 54.7, top 103.7) 4.4 rows: joined (slack 2.5).
    A rear part whose top is where its foot says (99) is not, nor is the sliver with slack 3."""
    from pta.split import join_edges

    top = np.full(40, 102.0)
    bottom = np.r_[np.full(5, 118.0), np.full(35, 131.0)]
    parts = [(0, 5, 102.0, 17.0), (5, 40, 102.0, 30.0)]
    bw, tw = (lambda b: (b - 90.0) / 0.75), (lambda w: 0.25 * w + 90.0)
    P = SplitParams(rear_top_rows=2.5)
    joined = join_edges(parts, top, bottom, P, 3.0, tw, bw)
    assert joined == [(0, 40, 102.0, 30.0)]
    rear = top.copy()
    rear[:5] = 99.0
    assert join_edges([(0, 5, 99.0, 20.0), (5, 40, 102.0, 30.0)], rear, bottom, P, 3.0, tw, bw) == \
        [(0, 5, 99.0, 20.0), (5, 40, 102.0, 30.0)]
    assert len(join_edges(parts, top, bottom, SplitParams(rear_top_rows=3.0), 3.0, tw, bw)) == 2
    # a rear part whose top (100) is 3.3 rows below its foot's (row 110: w 26.7, top 96.7), the rise from the
    # obstacle's foot (row 130: top 103.3) 6.7 rows, but 2 rows above the obstacle's top: a rear one, kept
    above, above_b = top.copy(), np.r_[np.full(5, 110.0), np.full(35, 130.0)]
    above[:5] = 100.0
    assert len(join_edges([(0, 5, 100.0, 11.0), (5, 40, 102.0, 29.0)], above, above_b, P, 3.0, tw, bw)) == 2
    above[:5] = 101.0                                              # level within a row: joined
    assert len(join_edges([(0, 5, 101.0, 10.0), (5, 40, 102.0, 29.0)], above, above_b, P, 3.0, tw, bw)) == 1
    # far away: feet at rows 108 and 112 (widths 24 and 29.3, tops 96 and 97.3): the rear part's top, level at 99,
    # is 3 rows below its foot's, but the rise of 1.3 rows is less than the slack: no join
    # a whole obstacle beside it whose lower rows the light took (40 columns, bottom row 118): together 80
    # columns, wider than 1.2 x one obstacle at the foot of row 130 (w 53.3): no join
    whole_b = np.r_[np.full(40, 118.0), np.full(40, 131.0)]
    whole = [(0, 40, 102.0, 17.0), (40, 80, 102.0, 30.0)]
    assert join_edges(whole, np.full(80, 102.0), whole_b, P, 3.0, tw, bw) == whole
    far_b = np.r_[np.full(5, 108.0), np.full(35, 112.0)]
    far = [(0, 5, 99.0, 10.0), (5, 40, 99.0, 14.0)]
    assert join_edges(far, np.full(40, 99.0), far_b, P, 3.0, tw, bw) == far


def test_the_edge_rule_loses_no_obstacle_on_the_lab_starts():
    """The 60 experiment start frames on the lab profile (a camera of their own each, effects seed 7000 + k):
    with the edge rule no obstacle is missed that is found without it, and no more segments match none.  (A
    whole obstacle whose lower rows the light took beside one of its colour looks like an edge cut off, but
    together they are wider than one obstacle: without that condition dead_end-01 loses one.)"""
    import glob

    from robot.config import project_path
    from robot.sim.arrangement import load_arrangement

    paths = sorted(glob.glob(str(project_path("data/arrangements/experiment") / "*.yaml")))
    assert len(paths) == 60
    extra = {"on": 0, "off": 0}
    for k, p in enumerate(paths):
        arr = load_arrangement(p, BASE.world)
        truth = [truth_of(o.x - arr.robot.x, o.y - arr.robot.y, arr.robot.theta_deg, o.color, 0.2, 1571)
                 for o in arr.obstacles]
        missed = {}
        cfg = with_overrides(BASE, {"camera": {"sim": {"profile": "lab", "effects": {"seed": 7000 + k}}}})
        raw = OmniCamera.from_config(cfg).render(arr.obstacles, arr.robot, np.random.default_rng(k))
        for name, perc in (("on", {}), ("off", {"split_rear_top_rows": None})):
            segs = Perception(with_overrides(cfg, {"perception": perc})).segments(raw)
            _, miss, ext = match(segs, truth, 1571)
            missed[name] = set(miss)
            extra[name] += len(ext)
        assert missed["on"] <= missed["off"], arr.name
    assert extra["on"] <= extra["off"]
