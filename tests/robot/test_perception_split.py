"""The split of merged segments on rendered frames, judged against the obstacles placed.

Obstacles of one colour are placed so that the far one shows a chosen number of columns beyond
the near one (from the true widths 2 K asin(R / d), pta.geometry); a far obstacle is found when a
segment other than the near one's has its centre inside the far one's true extent.  Every test
of a merged pair also checks that, with the split switched off, the far obstacle is lost: the
test fails when the split stops working.
"""
import math

import numpy as np
import pytest

from pta import geometry
from robot.perception import Perception
from robot.sim.arrangement import Obstacle, Pose
from robot.sim.omnicam import OmniCamera
from tests.helpers.clean import clean_config

R = 0.2


@pytest.fixture(scope="module")
def rig():
    cfg = clean_config()
    cam, per = OmniCamera.from_config(cfg), Perception(cfg)
    cx, cy = cfg.camera.sim.room_center_m
    return cfg, cam, per, Pose(cx, cy, 90.0)


def width(d, pan_w):
    return float(geometry.width_at(d, R, pan_w))


def place(pose, d, bearing_deg, color):
    a = math.radians(pose.theta_deg + bearing_deg)
    return Obstacle(pose.x + d * math.cos(a), pose.y + d * math.sin(a), color)


def x_of(bearing_deg, pan_w):
    """Panorama x of a bearing (+ = left), wrapped to [-pan_w / 2, pan_w / 2)."""
    return (-bearing_deg * pan_w / 360.0 + pan_w / 2) % pan_w - pan_w / 2


def dx(a, b, pan_w):
    return (a - b + pan_w / 2) % pan_w - pan_w / 2


def behind(d_near, d_far, bearing, side, beyond, pan_w):
    """The far obstacle's bearing so that it shows ``beyond`` columns past the near one, on ``side``
    (+1: to the near one's left in the world, i.e. lower x)."""
    wn, wf = width(d_near, pan_w), width(d_far, pan_w)
    return bearing + side * (wn / 2 + wf / 2 - wf + beyond) * 360.0 / pan_w


def perceive(rig, obstacles, seed=0, split=True):
    cfg, cam, per, pose = rig
    saved = per.split
    if not split:
        per.split = None
    try:
        return per.perceive(cam.render(obstacles, pose, np.random.default_rng(seed)))
    finally:
        per.split = saved


def found(segs, s0, near_x, far_x, far_w, pan_w):
    """Index of the segment standing for the far obstacle, or None."""
    if len(segs) == 0:
        return None
    k_near = int(np.argmin([abs(dx(s["x"], near_x, pan_w)) for s in segs]))
    hits = [k for k in range(len(segs)) if k != k_near and abs(dx(segs[k]["x"], far_x, pan_w)) <= far_w / 2 + 2]
    return hits[0] if hits else None


PAIRS = [(0.8, 1.5), (1.5, 2.5), (2.4, 3.2), (3.4, 4.0)]


@pytest.mark.parametrize("d_near,d_far", PAIRS)
@pytest.mark.parametrize("far_side", [1, -1], ids=["far-left", "far-right"])
@pytest.mark.parametrize("robot_side", [60.0, -60.0], ids=["robot-left", "robot-right"])
def test_the_far_obstacle_of_a_merged_pair_is_its_own_part_at_its_distance(rig, d_near, d_far, far_side, robot_side):
    cfg, cam, per, pose = rig
    pan_w = cfg.perception.pan_w
    b_far = behind(d_near, d_far, robot_side, far_side, 10, pan_w)
    obs = [place(pose, d_near, robot_side, "green"), place(pose, d_far, b_far, "green")]
    xn, xf, wf = x_of(robot_side, pan_w), x_of(b_far, pan_w), width(d_far, pan_w)
    segs, s0 = perceive(rig, obs)
    k = found(segs, s0, xn, xf, wf, pan_w)
    assert k is not None, segs
    assert segs[k]["merged"] >= 0
    d = float(geometry.distance_at(s0[k, 0], R, pan_w))
    assert abs(d - d_far) / d_far < 0.10, (d, d_far)
    k_near = int(np.argmin([abs(dx(s["x"], xn, pan_w)) for s in segs]))
    assert abs(float(geometry.distance_at(s0[k_near, 0], R, pan_w)) - d_near) / d_near < 0.06
    segs_off, s0_off = perceive(rig, obs, split=False)
    assert found(segs_off, s0_off, xn, xf, wf, pan_w) is None        # without the split: lost


def test_three_obstacles_in_one_segment_far_near_far(rig):
    cfg, cam, per, pose = rig
    pan_w = cfg.perception.pan_w
    dn, dl, dr = 1.2, 2.2, 2.6
    bl, br = behind(dn, dl, 0.0, 1, 12, pan_w), behind(dn, dr, 0.0, -1, 12, pan_w)
    obs = [place(pose, dn, 0.0, "red"), place(pose, dl, bl, "red"), place(pose, dr, br, "red")]
    for split, n in ((True, 3), (False, 1)):
        segs, s0 = perceive(rig, obs, split=split)
        assert len(segs) == n
    segs, s0 = perceive(rig, obs)
    got = geometry.distance_at(s0[:, 0], R, pan_w)
    np.testing.assert_allclose(got, [dl, dn, dr], rtol=0.10)          # left to right: far, near, far


def test_three_obstacles_in_one_segment_as_a_staircase(rig):
    cfg, cam, per, pose = rig
    pan_w = cfg.perception.pan_w
    d1, d2, d3 = 1.0, 1.7, 2.6        # the middle one shows 30 columns, the rear one 25 beyond it
    b2 = behind(d1, d2, -30.0, 1, 30, pan_w)
    b3 = behind(d2, d3, b2, 1, 25, pan_w)
    obs = [place(pose, d1, -30.0, "yellow"), place(pose, d2, b2, "yellow"), place(pose, d3, b3, "yellow")]
    segs, s0 = perceive(rig, obs)
    assert len(segs) == 3 and len(set(segs["merged"])) == 1
    np.testing.assert_allclose(geometry.distance_at(s0[:, 0], R, pan_w), [d3, d2, d1], rtol=0.10)
    assert len(perceive(rig, obs, split=False)[0]) == 1


def test_four_obstacles_of_a_wall_seen_along_its_length_make_four_parts(rig):
    # a side wall of one colour from 1.0 to 3.1 m: each obstacle shows 16-22 columns beyond the one before it
    cfg, cam, per, pose = rig
    pan_w = cfg.perception.pan_w
    ds, beyond = (1.0, 1.6, 2.3, 3.1), (22, 18, 16)
    bs = [40.0]
    for i, extra in enumerate(beyond):
        bs.append(behind(ds[i], ds[i + 1], bs[-1], -1, extra, pan_w))
    obs = [place(pose, d, b, "red") for d, b in zip(ds, bs)]
    segs, s0 = perceive(rig, obs)
    assert len(segs) == 4 and len(set(segs["merged"])) == 1
    order = np.argsort([x_of(b, pan_w) for b in bs])
    np.testing.assert_allclose(geometry.distance_at(s0[:, 0], R, pan_w), np.asarray(ds)[order], rtol=0.10)
    assert len(perceive(rig, obs, split=False)[0]) == 1


@pytest.mark.parametrize("far_side", [1, -1], ids=["far-left", "far-right"])
def test_a_merged_pair_across_the_seam_behind_the_robot(rig, far_side):
    cfg, cam, per, pose = rig
    pan_w = cfg.perception.pan_w
    b_far = behind(1.4, 2.3, 180.0, far_side, 10, pan_w)
    obs = [place(pose, 1.4, 180.0, "red"), place(pose, 2.3, b_far, "red")]
    segs, s0 = perceive(rig, obs)
    assert len(segs) == 2
    assert any(s["left"] + s["w"] > pan_w for s in segs) or any(s["left"] == 0 for s in segs)   # at the seam
    np.testing.assert_allclose(sorted(geometry.distance_at(s0[:, 0], R, pan_w)), [1.4, 2.3], rtol=0.08)
    assert len(perceive(rig, obs, split=False)[0]) == 1


def test_a_single_obstacle_at_every_distance_is_never_split(rig):
    cfg, cam, per, pose = rig
    rng = np.random.default_rng(3)
    split = []
    for d in np.arange(0.45, 4.51, 0.05):
        for k, bearing in enumerate((0.0, 180.0, float(rng.uniform(-180, 180)))):
            color = ("red", "green", "yellow")[k]
            segs, _ = perceive(rig, [place(pose, float(d), bearing, color)], seed=int(rng.integers(1 << 30)))
            if len(segs) != 1:
                split.append((round(float(d), 2), bearing, segs["w"].tolist()))
    assert split == []


@pytest.mark.parametrize("side", [1, -1], ids=["occluder-left", "occluder-right"])
def test_an_obstacle_partly_hidden_by_a_nearer_one_of_another_colour_is_not_split(rig, side):
    """Its bottom rises to the occluder's top (over the occluder's grey cap) where that one stands
    in front: a step, but of no obstacle of its colour."""
    cfg, cam, per, pose = rig
    pan_w = cfg.perception.pan_w
    b_far = 20.0
    b_near = behind(1.7, 1.1, b_far, side, -25, pan_w)       # the near one reaches 25 columns into it
    obs = [place(pose, 1.7, b_far, "yellow"), place(pose, 1.1, b_near, "red")]
    segs, s0 = perceive(rig, obs)
    yellow = segs[segs["color"] == "yellow"]
    assert len(yellow) == 1 and yellow[0]["merged"] == -1
    assert len(segs[segs["color"] == "red"]) == 1
