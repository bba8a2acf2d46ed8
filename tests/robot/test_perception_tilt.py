"""A leaning camera unfolded as an upright one (camera.calibration.tilt_deg / tilt_toward_deg, pta/unfold.py).

The frames are rendered by the simulated camera, which turns every ray by the tilt (robot/sim/omnicam.py);
the tilt the panorama is corrected by is either what ``robot calibrate`` prints for the tilted frame, pasted
into the config as a user would (``perception.tilt_find: off``), or what perception measures in its first
frame (``tilt_find: start``, the default).  The judge is the upright camera's own frame of the same scene: every
obstacle's sub-pixel bottom row (top + height of :meth:`Perception.edges`, the row that gives its
distance) must come out where the upright camera shows it.
"""
import math
import re

import numpy as np
import pytest

import robot.__main__ as cli
from pta.unfold import unfold_maps
from robot.config import with_overrides
from robot.perception import Perception
from robot.sim.arrangement import Obstacle, Pose
from robot.sim.omnicam import OmniCamera
from tests.helpers.clean import clean_config

BASE = clean_config()       # upright, the mirror where the calibration says, no noise below
OFF = {"perception": {"tilt_find": "off"}}
POSE = Pose(0.0, 1.0, 90.0)
BEARINGS = range(0, 360, 45)


def camera(tilt, seed):
    """The clean camera with only the lab's tilt on (its direction from ``seed``), noiseless."""
    return OmniCamera.from_config(with_overrides(BASE, {"camera": {"sim": {
        "noise_sd": 0.0, "light_jitter": 0.0, "effects": {"tilt_deg": tilt, "seed": seed}}}}))


def scene(dist=2.0):
    cols = ("red", "green", "yellow")
    return [Obstacle(POSE.x + dist * math.cos(math.radians(POSE.theta_deg + b)),
                     POSE.y + dist * math.sin(math.radians(POSE.theta_deg + b)), cols[k % 3])
            for k, b in enumerate(BEARINGS)]


def bottoms(per, raw):
    """{bearing deg: sub-pixel bottom row} of the obstacles of one frame, matched by bearing."""
    segs = per.segments(raw)
    top_h = per.edges(raw, segs)
    out = {}
    for s, (top, h) in zip(segs, top_h):
        b = (-float(s["x"]) * 360.0 / 1571) % 360.0
        k = int(round(b / 45.0)) % 8
        if abs((b - 45.0 * k + 180) % 360 - 180) < 5:
            out[45 * k] = float(top + h)
    return out


def calibrated_tilt(tmp_path, capsys, raw):
    import cv2

    path = tmp_path / "tilted.png"
    cv2.imwrite(str(path), raw)
    assert cli.main(["calibrate", "--image", str(path)]) == 0
    out = capsys.readouterr().out
    return {k: float(re.search(rf"^\s+{k}: (-?[\d.]+)", out, re.M).group(1)) for k in ("tilt_deg", "tilt_toward_deg")}


@pytest.mark.parametrize("tilt, seed", [(1.5, 0), (0.8, 3)])
def test_with_calibrates_tilt_the_bottoms_of_a_leaning_camera_are_the_upright_cameras(tmp_path, capsys, tilt, seed):
    obs = scene()
    upright = bottoms(Perception(BASE), camera(0.0, seed).render(obs, POSE, np.random.default_rng(0)))
    raw = camera(tilt, seed).render(obs, POSE, np.random.default_rng(0))
    found = calibrated_tilt(tmp_path, capsys, raw)
    assert found["tilt_deg"] == pytest.approx(tilt, abs=0.15)
    leaning = bottoms(Perception(with_overrides(BASE, OFF)), raw)
    pasted = bottoms(Perception(with_overrides(BASE, {**OFF, "camera": {"calibration": found}})), raw)
    measured = bottoms(Perception(BASE), raw)          # tilt_find start, the calibration upright
    off = np.array([leaning[b] - upright[b] for b in BEARINGS if b in leaning])
    # uncorrected the bottoms swing by about tilt x the projection's slope there (~150 px/rad at 2 m)
    assert np.ptp(off) > 2 * 0.7 * math.radians(tilt) * 150
    for mended in (pasted, measured):
        assert sorted(upright) == sorted(mended) == list(BEARINGS)
        err = np.array([mended[b] - upright[b] for b in BEARINGS])
        assert np.max(np.abs(err)) < 0.3, err


def test_an_upright_camera_is_unfolded_upright_whatever_the_calibration_says():
    """tilt_find start on an upright camera's frame: the tilt it measures (a few hundredths of a degree of
    noise) is under the deadband, so the panorama is the upright one even with a calibration that says
    the camera leans; with tilt_find off that calibration is what it corrects for."""
    raw = camera(0.0, 0).render(scene(), POSE, np.random.default_rng(0))
    leaning_cal = {"camera": {"calibration": {"tilt_deg": 1.0, "tilt_toward_deg": 90.0}}}
    per = Perception(with_overrides(BASE, leaning_cal))
    per.segments(raw)
    assert per.tilt == (0.0, 0.0)
    assert all(np.array_equal(a, b) for a, b in zip(per.maps, Perception(with_overrides(BASE, OFF)).maps))
    per = Perception(with_overrides(BASE, {**leaning_cal, **OFF}))
    per.segments(raw)
    assert per.tilt == (1.0, 90.0)


def test_a_vanishing_tilt_unfolds_through_the_projection_onto_the_upright_maps():
    """The tilted maps go through the unified projection and back (pta.unfold._tilted): with a tilt of
    1e-6 deg they must be the upright maps, whose radius is linear in the row, to well under a pixel."""
    sim = BASE.camera.sim
    upright = unfold_maps(360.0, 288.0, 36.0, 250.0, 0.0, True, nearest=False)
    for toward in (0.0, 137.0, -60.0):
        tilted = unfold_maps(360.0, 288.0, 36.0, 250.0, 0.0, True, nearest=False,
                             tilt=(1e-6, toward, sim.xi, sim.f_px))
        for a, b in zip(upright, tilted):
            assert np.max(np.abs(a - b)) < 1e-3
