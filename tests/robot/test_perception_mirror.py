"""The mirror centre found in the frames and followed (perception.mirror_find; issue 23, item 4, mend 2).

Frames are rendered with the mirror where camera.sim.mirror and the lab's mirror_offset_px put it,
while camera.calibration (the robot's belief) stays at the default; the perceived bearings are
judged against the obstacles placed (their true bearing, tools.perception.matching).  Every test
of a mend also runs with the mend switched off (mirror_find: off, or start where tracking is the
point) and sees it fail there.
"""
import logging
import math
import re

import numpy as np
import pytest

from robot.config import with_overrides
from robot.perception import Perception
from robot.sim.arrangement import Obstacle, Pose
from robot.sim.omnicam import OmniCamera
from tools.perception.matching import match, truth_of
from tests.helpers.clean import clean_config

BASE = clean_config()       # the clean camera's models; each test sets the effects it renders
POSE = Pose(0.0, 1.5, 90.0)
SCENE = [(1.2, 30, "red"), (2.0, 100, "green"), (1.6, -60, "yellow"), (2.6, 170, "red"), (0.9, -140, "green"),
         (3.0, -100, "yellow")]


def config(mode="track", every=10, sim=None, **lab):
    effects = {"mirror_offset_px": 0.0} | lab
    return with_overrides(BASE, {"camera": {"sim": {"profile": "lab", "effects": effects, **(sim or {})}},
                                 "perception": {"mirror_find": mode, "mirror_track_frames": every}})


def obstacles(pose=POSE):
    out = []
    for d, b, c in SCENE:
        a = math.radians(pose.theta_deg + b)
        out.append(Obstacle(pose.x + d * math.cos(a), pose.y + d * math.sin(a), c))
    return out


def bearing_errors(per, cam, rng, pose=POSE):
    """|x - x_true| px of the obstacles of one rendered frame (NaN for a missed one)."""
    obs = obstacles(pose)
    segs = per.segments(cam.render(obs, pose, rng))
    truth = [truth_of(o.x - pose.x, o.y - pose.y, pose.theta_deg, o.color, 0.2, 1571) for o in obs]
    pairs, _, _ = match(segs, truth, 1571)
    err = np.full(len(obs), np.nan)
    for t, s in pairs:
        err[t] = abs((segs[s]["x"] - truth[t][1] + 785.5) % 1571 - 785.5)
    return err


@pytest.mark.parametrize("offset", [3.0, 6.0])
def test_the_first_frame_gives_the_mirror_centre_and_the_bearings_come_right(offset):
    """A mirror `offset` px off the calibration: found in the first frame, the bearings of the obstacles are
    within a pixel (median); unfolded about the calibration (off) they are several px off."""
    cfg = config("start", mirror_offset_px=offset)
    cam = OmniCamera.from_config(cfg)
    per = Perception(cfg)
    err = bearing_errors(per, cam, np.random.default_rng(1))
    assert math.hypot(per.centre[0] - cam.mirror_cx, per.centre[1] - cam.mirror_cy) < 0.8
    assert np.all(np.isfinite(err)) and np.median(err) < 1.0
    off = bearing_errors(Perception(config("off", mirror_offset_px=offset)), cam, np.random.default_rng(1))
    assert np.nanmedian(off) > 2.5
    assert per.centre != (BASE.camera.calibration.cx, BASE.camera.calibration.cy)


def test_tracking_follows_a_mirror_that_drifts_after_the_start():
    """The first frame shows the mirror where the calibration says; then it is 3.6 px away (a knock).  With
    tracking the centre follows within 0.35 px (the deadband, 0.25, and the smoothing's rest) and the
    bearings come right; found once at the start (start) it stays behind and they stay off."""
    before = OmniCamera.from_config(config())
    after = OmniCamera.from_config(config(sim={"mirror": {"cx": 363.0, "cy": 286.0}}))
    rng = np.random.default_rng(2)
    track, start = Perception(config("track", every=2)), Perception(config("start"))
    first = before.render(obstacles(), POSE, rng)
    for per in (track, start):
        per.segments(first)
    for k in range(50):
        frame = after.render([], Pose(0.0, 1.5, 7.0 * k), rng)
        track.segments(frame)
        start.segments(frame)
    assert math.hypot(track.centre[0] - after.mirror_cx, track.centre[1] - after.mirror_cy) < 0.35
    assert math.hypot(start.centre[0] - before.mirror_cx, start.centre[1] - before.mirror_cy) < 0.5
    assert np.median(bearing_errors(track, after, rng)) < 1.0
    assert np.nanmedian(bearing_errors(start, after, rng)) > 2.5


def test_a_centre_far_from_the_calibration_is_said_in_one_line_and_one_too_far_is_not_used(caplog):
    caplog.set_level(logging.WARNING, logger="robot.perception")
    cam = OmniCamera.from_config(config(mirror_offset_px=4.0))
    per = Perception(config("track"))
    for _ in range(12):
        per.segments(cam.render(obstacles(), POSE, np.random.default_rng(0)))
    lines = [r.getMessage() for r in caplog.records]
    assert len(lines) == 1 and "\n" not in lines[0]
    said = re.search(r"([0-9.]+) px from camera.calibration", lines[0])
    assert said and float(said.group(1)) == pytest.approx(4.0, abs=0.5)
    caplog.clear()
    far = OmniCamera.from_config(config(sim={"mirror": {"cx": 380.0}}))
    per = Perception(config("track"))
    per.segments(far.render(obstacles(), POSE, np.random.default_rng(0)))
    assert per.centre == (BASE.camera.calibration.cx, BASE.camera.calibration.cy)
    (line,) = [r.getMessage() for r in caplog.records]
    said = re.search(r"([0-9.]+) px from camera.calibration", line)
    assert said and float(said.group(1)) == pytest.approx(20.0, abs=0.5) and "not used" in line


def test_no_mirror_in_the_frame_keeps_the_calibration_and_says_so(caplog):
    caplog.set_level(logging.WARNING, logger="robot.perception")
    per = Perception(config("track"))
    per.segments(np.zeros((576, 720, 3), np.uint8))
    assert per.centre == (BASE.camera.calibration.cx, BASE.camera.calibration.cy)
    assert "no mirror found" in caplog.records[0].getMessage()


def test_on_clean_frames_the_tracker_leaves_the_unfolding_where_the_calibration_puts_it():
    """The clean camera's mirror is where camera.calibration says: tracking (every frame) must give the
    segments of mirror_find off bit for bit, frame after frame."""
    cfg = with_overrides(BASE, {"perception": {"mirror_find": "track", "mirror_track_frames": 1}})
    cam = OmniCamera.from_config(BASE)
    on, off = Perception(cfg), Perception(with_overrides(BASE, {"perception": {"mirror_find": "off"}}))
    rng = np.random.default_rng(4)
    for k in range(12):
        pose = Pose(0.1 * k, 1.5, 30.0 * k)
        raw = cam.render(obstacles(pose), pose, rng)
        a, b = on.segments(raw), off.segments(raw)
        assert a.tobytes() == b.tobytes()
    assert on.centre == off.centre == (BASE.camera.calibration.cx, BASE.camera.calibration.cy)
