"""The rendered omnidirectional camera against the equations of docs/simulated-world.md (set A).

Expected radii come from Sect. 3, r(delta) = f cos(delta) / (xi + sin(delta)), evaluated
here, and expected angles from the bearing; the segment boxes are pinned to a pixel-exact
model (Sect. 6), checked here by a ray cast of every panorama pixel centre written from the
document; where the team's external reference script (outside the project: ``REFERENCE`` below)
is present the pins are also checked against it (an extra: it is not part of the project).
"""
import dataclasses
import math
from pathlib import Path
from types import SimpleNamespace as NS

import cv2
import numpy as np
import pytest

from robot.camera import SimCameraSource
from robot.sim.omnicam import OmniCamera
from robot.sim.room import LABEL_CUPBOARD, LABEL_DOOR
from tests.helpers.clean import CLEAN_YAML, clean_config

CFG = clean_config()
SIM, CAL, PER = CFG.camera.sim, CFG.camera.calibration, CFG.perception
XI, F, H = SIM.xi, SIM.f_px, SIM.viewpoint_m
R_OB, H_OB = 0.20, 0.30
START = NS(x=0.0, y=0.0, theta_deg=90.0)


def r_of_dep(dep):
    """docs/simulated-world.md Sect. 3: depression [rad] -> raw radius [px]."""
    return F * math.cos(dep) / (XI + math.sin(dep))


def world_xy(pose, d, bearing_deg):
    """World position of a point at distance d [m] and bearing [deg, + = robot's left] from the robot."""
    th, b = math.radians(pose.theta_deg), math.radians(bearing_deg)
    X, Y = d * math.cos(b), d * math.sin(b)                   # robot frame: X forward, Y left
    return pose.x + X * math.cos(th) - Y * math.sin(th), pose.y + X * math.sin(th) + Y * math.cos(th)


def ob(pose, d, bearing_deg, color="red"):
    x, y = world_xy(pose, d, bearing_deg)
    return NS(x=x, y=y, color=color)


def colour_mask(img, name):
    """Pixels the perception config would call obstacle colour ``name`` (HSV hue ranges, S, V)."""
    hsv = cv2.cvtColor(img, cv2.COLOR_BGR2HSV)
    hue, sat, val = hsv[..., 0], hsv[..., 1], hsv[..., 2]
    ok = (sat >= PER.saturation_min) & (val >= PER.value_min)
    m = np.zeros(hue.shape, bool)
    for lo, hi in PER.colors[name]:
        m |= (hue >= lo) & (hue <= hi)
    return m & ok


def any_obstacle_colour(img):
    return colour_mask(img, "red") | colour_mask(img, "green") | colour_mask(img, "yellow")


def clean_camera(**calib):
    sim = dataclasses.replace(SIM, noise_sd=0.0, blur_sigma=0.0, light_jitter=0.0)
    return OmniCamera(sim, dataclasses.replace(CAL, **calib))


@pytest.fixture(scope="module")
def cam():
    return clean_camera()


@pytest.fixture(scope="module")
def noisy_cam():
    return OmniCamera(SIM, CAL)


def run_along(mask, phi_deg, cx=CAL.cx, cy=CAL.cy):
    """Radii [px] on the image ray at phi (clockwise from up) where mask is set, 0.25 px steps."""
    r = np.arange(CAL.r_in, CAL.r_out, 0.25)
    phi = math.radians(phi_deg)
    u = np.floor(cx + r * math.sin(phi)).astype(int)
    v = np.floor(cy - r * math.cos(phi)).astype(int)
    return r[mask[v, u]]


def mean_angle_deg(mask, cx=CAL.cx, cy=CAL.cy):
    """Circular mean of the image direction (clockwise from up) of the set pixels, and their mean radius."""
    v, u = np.nonzero(mask)
    du, dv = u + 0.5 - cx, v + 0.5 - cy
    a = np.arctan2(du, -dv)
    return math.degrees(math.atan2(np.sin(a).mean(), np.cos(a).mean())), float(np.hypot(du, dv).mean())


def ang_diff(a, b):
    return (a - b + 180.0) % 360.0 - 180.0


# ----------------------------------------------------------------------------- projection
@pytest.mark.parametrize("d, bearing, pose", [
    (1.0, 0.0, START), (1.5, 35.0, START), (1.2, -70.0, START), (0.9, 120.0, START), (1.3, 180.0, START),
    (1.1, 20.0, NS(x=0.7, y=-0.4, theta_deg=30.0)), (1.4, -100.0, NS(x=-1.2, y=2.0, theta_deg=-135.0)),
])
def test_obstacle_appears_at_the_radius_and_angle_of_the_equations(cam, d, bearing, pose):
    img = cam.render([ob(pose, d, bearing)], pose, np.random.default_rng(0))
    red = colour_mask(img, "red")
    # forward is up and the robot's left is the image's right: image angle (clockwise from up) = bearing
    phi, r_mean = mean_angle_deg(red)
    assert abs(ang_diff(phi, bearing)) <= math.degrees(2.0 / r_mean)
    # along that image ray: the side wall runs from the near generator line's floor contact
    # (depression atan(H / (d - R))) out to the near rim (atan((H - 0.3) / (d - R)))
    radii = run_along(red, bearing)
    assert radii.min() == pytest.approx(r_of_dep(math.atan(H / (d - R_OB))), abs=2.0)
    assert radii.max() == pytest.approx(r_of_dep(math.atan((H - H_OB) / (d - R_OB))), abs=2.0)


def test_forward_is_up_and_left_is_right(cam):
    ahead = colour_mask(cam.render([ob(START, 1.0, 0.0)], START, np.random.default_rng(0)), "red")
    left = colour_mask(cam.render([ob(START, 1.0, 90.0)], START, np.random.default_rng(0)), "red")
    assert np.nonzero(ahead)[0].mean() < CAL.cy - 50          # rows above the centre
    assert np.nonzero(left)[1].mean() > CAL.cx + 50           # columns right of the centre


@pytest.mark.parametrize("forward_deg, left_on_right", [(90.0, True), (-30.0, False)])
def test_calibration_orientation_is_honoured(forward_deg, left_on_right):
    c = clean_camera(forward_deg=forward_deg, left_on_right=left_on_right)
    for bearing in (0.0, 60.0):
        red = colour_mask(c.render([ob(START, 1.2, bearing)], START, np.random.default_rng(0)), "red")
        phi, r_mean = mean_angle_deg(red)
        want = forward_deg + (bearing if left_on_right else -bearing)
        assert abs(ang_diff(phi, want)) <= math.degrees(2.0 / r_mean)


# ----------------------------------------------------------------------------- occlusion
def test_chassis_hides_the_near_obstacles_lower_part(cam):
    r_edge = r_of_dep(math.atan((H - SIM.chassis_z_m) / SIM.chassis_r_m))   # 51.7 deg, ~53.5 px
    obs = [ob(START, 0.46, 0.0, "red"), ob(START, 0.46, 90.0, "green"), ob(START, 0.46, -135.0, "yellow")]
    img = cam.render(obs, START, np.random.default_rng(0))
    empty = cam.render([], START, np.random.default_rng(0))
    v, u = np.mgrid[0:img.shape[0], 0:img.shape[1]] + 0.5
    r = np.hypot(u - CAL.cx, v - CAL.cy)
    ring = (r > CAL.r_in + 1) & (r < r_edge - 1)
    assert ring.sum() > 4000                                       # pi (52.5^2 - 37^2) ~ 4360 px
    assert np.array_equal(img[ring], empty[ring])                 # only chassis there
    assert not any_obstacle_colour(img)[ring].any()
    # the floor contact (atan(H / 0.26) = 60.8 deg, r ~ 40) is hidden: the wall stops at the edge
    for (name, bearing) in (("red", 0.0), ("green", 90.0), ("yellow", -135.0)):
        radii = run_along(colour_mask(img, name), bearing)
        assert radii.min() == pytest.approx(r_edge, abs=2.0)
    assert r_of_dep(math.atan(H / (0.46 - R_OB))) < r_edge - 10


def test_obstacle_behind_another_is_hidden(cam):
    near, far = ob(START, 1.0, 0.0, "red"), ob(START, 2.0, 0.0, "green")
    alone = colour_mask(cam.render([far], START, np.random.default_rng(0)), "green")
    both_img = cam.render([far, near], START, np.random.default_rng(0))
    both = colour_mask(both_img, "green")
    # alone, the far one's centre line reaches down to its floor contact
    assert run_along(alone, 0.0).min() == pytest.approx(r_of_dep(math.atan(H / 1.8)), abs=2.0)
    # behind the near one, only what is above the near cap's far rim (atan(0.165 / 1.2)) shows,
    # up to its own near rim (atan(0.165 / 1.8))
    seen = run_along(both, 0.0)
    assert seen.min() == pytest.approx(r_of_dep(math.atan((H - H_OB) / 1.2)), abs=2.0)
    assert seen.max() == pytest.approx(r_of_dep(math.atan((H - H_OB) / 1.8)), abs=2.0)
    assert both.sum() < 0.6 * alone.sum()
    # depth decides, not the order of the list
    assert np.array_equal(both_img, cam.render([near, far], START, np.random.default_rng(0)))


# ----------------------------------------------------------------------------- noise and motion
def test_same_seed_same_frame_other_seed_other_noise(noisy_cam):
    obs = [ob(START, 1.0, 10.0), ob(START, 1.6, -40.0, "yellow")]
    a = noisy_cam.render(obs, START, np.random.default_rng(7))
    b = noisy_cam.render(obs, START, np.random.default_rng(7))
    c = noisy_cam.render(obs, START, np.random.default_rng(8))
    assert a.shape == (CFG.camera.height, CFG.camera.width, 3) and a.dtype == np.uint8
    assert np.array_equal(a, b)
    diff = np.abs(a.astype(int) - c.astype(int))
    assert (diff > 0).mean() > 0.5                             # the noise differs almost everywhere
    assert diff.mean() < 12                                    # ... but it is the same scene
    rng = np.random.default_rng(9)                             # and consecutive frames differ too
    assert not np.array_equal(noisy_cam.render(obs, START, rng), noisy_cam.render(obs, START, rng))


def test_noise_and_blur_are_there_and_small(noisy_cam, cam):
    obs = [ob(START, 1.0, 0.0)]
    clean = cam.render(obs, START, np.random.default_rng(0)).astype(float)
    noisy = noisy_cam.render(obs, START, np.random.default_rng(0)).astype(float)
    v, u = np.mgrid[0:clean.shape[0], 0:clean.shape[1]] + 0.5
    flat_floor = np.abs(np.hypot(u - CAL.cx, v - CAL.cy) - 75) < 3    # floor ring behind the robot
    flat_floor &= v > CAL.cy + 40
    res = (noisy - clean)[flat_floor]
    assert 1.0 < res.std() < 4 * SIM.noise_sd + 20 * SIM.light_jitter * 255 / 10


def test_driving_forward_makes_the_obstacle_ahead_grow(noisy_cam):
    from robot.sim.arrangement import Arrangement, Obstacle, Pose
    from robot.sim.world import World

    arr = Arrangement("ahead", None, Pose(0.0, 0.0, 90.0), (Obstacle(0.05, 1.3, "red"),))
    world = World(arr, CFG.world, CFG.sim, np.random.default_rng(0))
    src = SimCameraSource(world, noisy_cam, np.random.default_rng(1))
    counts = []
    for _ in range(4):
        frame, _ = src.read()
        counts.append(int(colour_mask(frame, "red").sum()))
        world.begin_motion()
        world.apply(0.10, 0.0)
    assert world.true_pose.y > 0.2
    assert all(b > a for a, b in zip(counts, counts[1:])), counts


# ----------------------------------------------------------------------------- the room
@pytest.mark.parametrize("pose", [START, NS(x=0.3, y=1.0, theta_deg=120.0), NS(x=-1.0, y=-0.5, theta_deg=45.0)])
def test_room_has_no_obstacle_colours(noisy_cam, pose):
    lab = noisy_cam.labels([], pose)
    door = cv2.erode((lab == LABEL_DOOR).astype(np.uint8), np.ones((5, 5), np.uint8)).astype(bool)
    cupboard = cv2.erode((lab == LABEL_CUPBOARD).astype(np.uint8), np.ones((5, 5), np.uint8)).astype(bool)
    assert door.sum() > 300 and cupboard.sum() > 300               # both in view, so the test means something
    for seed in (0, 1, 2):
        img = noisy_cam.render([], pose, np.random.default_rng(seed))
        hsv = cv2.cvtColor(img, cv2.COLOR_BGR2HSV)
        assert not any_obstacle_colour(img).any()                  # nowhere in the room
        # the door is clearly blue (hue ~100-125), the cupboard brown: hue between red and yellow
        # or too little saturation
        assert np.median(hsv[..., 0][door]) > 95 and np.median(hsv[..., 1][door]) > 110
        hc, sc = hsv[..., 0][cupboard], hsv[..., 1][cupboard]
        assert (((hc > 8) & (hc < 20)) | (sc < PER.saturation_min)).all()


# ----------------------------------------------------------------------------- vs the reference model
# (d [m], azimuth [deg, + = left]) -> w, h, x, y of the pixel-exact model, set A (docs/simulated-world.md
# Sect. 6; checked below by an independent ray cast, and against the camera check script the team keeps
# outside the project when they were pinned)
MEASURED = [
    (0.45, 0, 231, 52, 0.0, 145),
    (0.6, 30, 170, 62, -130.5, 131),
    (0.8, -60, 127, 54, 262.0, 120),
    (1.0, 180, 100, 46, -785.5, 114),
    (1.5, 100, 67, 33, -436.0, 105),
    (2.5, -150, 40, 21, 654.5, 97),
    (4.0, 10, 25, 13, -44.0, 93),
]
PAN_W, PAN_H, COL_FWD = 1571, 214, 785


def unfold_nearest(raw):
    """docs/simulated-world.md Sect. 4, nearest neighbour: panorama (214, 1571) from the raw frame."""
    i, j = np.mgrid[0:PAN_H, 0:PAN_W]
    r = CAL.r_out - (i + 0.5)
    a = -2 * np.pi * (j - COL_FWD) / PAN_W
    u, v = CAL.cx + r * np.sin(a), CAL.cy - r * np.cos(a)
    return raw[np.floor(v).astype(int), np.floor(u).astype(int)]


def bbox(mask):
    """(w, h, x, y) of a panorama mask; x = centre column - 785 wrapped to [-785.5, 785.5)."""
    rows, cols = np.nonzero(mask)
    if cols.max() - cols.min() > PAN_W / 2:                    # across the seam behind the robot
        cols = np.where(cols < PAN_W / 2, cols + PAN_W, cols)
    x = (cols.min() + cols.max()) / 2 - COL_FWD
    x = (x + 785.5) % PAN_W - 785.5
    return cols.max() - cols.min() + 1, rows.max() - rows.min() + 1, x, rows.min()


@pytest.mark.parametrize("d, az, w, h, x, y", MEASURED)
def test_segment_box_matches_the_pixel_exact_model(cam, d, az, w, h, x, y):
    pan = unfold_nearest(cam.render([ob(START, d, az, "yellow")], START, np.random.default_rng(0)))
    bw, bh, bx, by = bbox(colour_mask(pan, "yellow"))
    # nearest-neighbour sampling widens w by 1-4 px (docs/simulated-world.md Sect. 4)
    assert 0 <= bw - w <= 4 and abs(bh - h) <= 2 and abs(by - y) <= 2
    assert abs(((bx - x) + 785.5) % PAN_W - 785.5) <= 1.0


def pixel_exact_segment(d, az_deg):
    """(w, h, x, y) of a set-A obstacle at centre distance d [m], azimuth az_deg [+ = left], by
    ray-casting the centre of every panorama pixel (docs/simulated-world.md Sect. 3, 4, 5, 6).

    Each pixel centre (row i, column j) looks along depression delta(r = 250 - (i + 0.5)) (the
    exact inverse of Sect. 3) and azimuth -2 pi (j - 785) / 1571; it sees the side wall when its
    ray meets the cylinder, first, between floor and rim height, and the chassis does not hide
    it.  w and x count the columns whose centre lies within +-asin(R / d) of the axis (Sect. 6).
    """
    xi, f, h_view, r_ch, z_ch = 0.86, 142.0, 0.465, 0.18, 0.237        # set A
    i = np.arange(PAN_H, dtype=float)[:, None]
    j = np.arange(PAN_W, dtype=float)[None, :]
    m = (250.0 - (i + 0.5)) / f
    lam = (xi + np.sqrt(1 + (1 - xi ** 2) * m ** 2)) / (1 + m ** 2)
    dep = np.arctan2(lam - xi, lam * m)                                  # (214, 1), + = down
    alpha = -2 * np.pi * (j - COL_FWD) / PAN_W                           # (1, 1571), + = left
    a = math.radians(az_deg)
    along = d * math.cos(a) * np.cos(alpha) + d * math.sin(a) * np.sin(alpha)
    disc = R_OB ** 2 - (d * d - along ** 2)
    t = np.where((disc >= 0) & (along > 0), along - np.sqrt(np.maximum(disc, 0.0)), np.inf)
    z = h_view - t * np.tan(dep)                                         # height where it meets the wall
    hit = np.isfinite(t) & (dep > 0) & (dep <= math.atan((h_view - z_ch) / r_ch)) & (z >= 0) & (z <= H_OB)
    rows = np.flatnonzero(hit.any(axis=1))
    k = PAN_W / (2 * math.pi)
    axis, half = COL_FWD + 0.5 - a * k, math.asin(R_OB / d) * k          # continuous column of the axis
    jmin, jmax = math.ceil(axis - 0.5 - half), math.floor(axis - 0.5 + half)
    x = ((jmin + jmax) / 2 - COL_FWD + 785.5) % PAN_W - 785.5
    return jmax - jmin + 1, int(rows.max() - rows.min() + 1), x, int(rows.min())


@pytest.mark.parametrize("d, az, w, h, x, y", MEASURED)
def test_pinned_values_are_the_pixel_exact_model(d, az, w, h, x, y):
    assert pixel_exact_segment(d, az) == (w, h, x, y)


def test_pixel_exact_model_by_hand():
    # 1 m ahead: asin(0.2) K = 50.35 columns either side of the axis, which is column 785's centre:
    # 1 + 2 x 50 = 101 column centres; behind (the axis on the seam between two columns) 2 x 50 = 100
    w, h, x, y = pixel_exact_segment(1.0, 0.0)
    assert (w, x) == (101, 0.0)
    assert pixel_exact_segment(1.0, 180.0)[0] == 100
    # top: the rim's horn at range ~sqrt(1 - 0.04) = 0.98 m, depression atan(0.165 / 0.98) = 9.56 deg
    # -> r = 142 cos / (0.86 + sin) = 136.5, row coordinate 250 - 136.5 = 113.5: the first row
    # centre below it is row 114's (114.5)
    assert y == 114
    # bottom: the floor contact at 0.8 m, atan(0.465 / 0.8) = 30.2 deg -> r = 90.1, row coordinate
    # 159.9: the last row centre above it is row 159's (159.5)
    assert y + h - 1 == 159


# ----------------------------------------------------------------------------- edges and the command
def test_pose_outside_the_lab_still_renders(cam):
    pose = NS(x=30.0, y=-20.0, theta_deg=10.0)
    img = cam.render([ob(pose, 1.0, 0.0)], pose, np.random.default_rng(0))
    radii = run_along(colour_mask(img, "red"), 0.0)
    assert radii.min() == pytest.approx(r_of_dep(math.atan(H / 0.8)), abs=2.0)


def test_render_command_writes_the_frame_of_the_pose_and_seed(tmp_path, capsys):
    from robot.__main__ import main

    world = tmp_path / "w.yaml"
    world.write_text("name: t\nrobot: {x: 0.0, y: 0.0, theta_deg: 90.0}\n"
                     "obstacles:\n  - {x: 0.3, y: 1.2, color: green}\n  - {x: -0.6, y: 0.9, color: red}\n")
    out = tmp_path / "f.png"
    assert main(["render", "--config", str(CLEAN_YAML), "--world", str(world), "--pose", "0.1,0.2,80", "--seed",
                 "3", "-o", str(out)]) == 0
    want = OmniCamera(SIM, CAL).render([NS(x=0.3, y=1.2, color="green"), NS(x=-0.6, y=0.9, color="red")],
                                       NS(x=0.1, y=0.2, theta_deg=80.0), np.random.default_rng(3))
    assert np.array_equal(cv2.imread(str(out)), want)
    assert main(["render", "--world", str(world), "--pose", "0.1,oops", "-o", str(out)]) == 2
    assert "--pose" in capsys.readouterr().err


def test_from_config_takes_each_of_the_six_fields_from_its_section():
    """Every field differs from its default, so a swapped or defaulted one changes the frame.  The mirror
    is rendered where camera.sim.mirror puts it (the camera's truth), with camera.calibration's orientation;
    the calibration's own centre and radii (the robot's belief) are set elsewhere and must not be used."""
    cfg = dataclasses.replace(
        CFG, world=dataclasses.replace(CFG.world, obstacle_diameter_m=0.5, obstacle_height_m=0.25),
        camera=dataclasses.replace(CFG.camera, width=640, height=480,
                                   sim=dataclasses.replace(SIM, f_px=130.0, noise_sd=0.0,
                                                           mirror=dataclasses.replace(SIM.mirror, cx=320.0, cy=240.0,
                                                                                      r_out=220.0)),
                                   calibration=dataclasses.replace(CAL, cx=310.0, cy=250.0, r_out=200.0,
                                                                   forward_deg=10.0)))
    got = OmniCamera.from_config(cfg)
    c = cfg.camera
    want = OmniCamera(c.sim, dataclasses.replace(CAL, cx=320.0, cy=240.0, r_out=220.0, forward_deg=10.0),
                      640, 480, 0.5, 0.25)
    assert (got.width, got.height, got.R, got.h) == (640, 480, 0.25, 0.25)
    obstacles = [NS(x=0.3, y=1.0, color="green")]
    pose = NS(x=0.0, y=0.0, theta_deg=90.0)
    a = got.render(obstacles, pose, np.random.default_rng(0))
    assert a.shape == (480, 640, 3)
    np.testing.assert_array_equal(a, want.render(obstacles, pose, np.random.default_rng(0)))
