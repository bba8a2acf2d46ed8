"""The lab profile's effects (robot/sim/profiles.py, applied by robot/sim/omnicam.py and robot/sim/world.py).

Each effect switched off gives the clean frame (or motion) bit for bit, and each effect, switched on
alone, shows its statistic, measured here from the frames by other means than the renderer's code:
the unfolding of docs/simulated-world.md Sect. 4, OpenCV's HSV/YCrCb, FFTs, phase correlation,
the mirror finder, connected components.
"""
import dataclasses
import math
from types import SimpleNamespace as NS

import cv2
import numpy as np
import pytest

from pta.mirror import find_mirror
from robot.config import with_overrides
from robot.sim.arrangement import Arrangement, Pose
from robot.sim.omnicam import OmniCamera
from robot.sim.profiles import LAB_CAMERA, LAB_MOTION, camera_effects
from robot.sim.room import LABEL_CAP, LABEL_CHASSIS, LABEL_FLOOR, LABEL_SIDE
from robot.sim.world import World
from tests.helpers.clean import clean_config

CFG = clean_config()
CAL, SIM = CFG.camera.calibration, CFG.camera.sim
QUIET = {"noise_sd": 0.0, "blur_sigma": 0.0, "light_jitter": 0.0}
POSE = NS(x=0.0, y=1.5, theta_deg=0.0)
CAMERA_EFFECTS = [f.name for f in dataclasses.fields(LAB_CAMERA) if f.name not in ("day_frames", "seed")]
OFF = {name: ("none" if name == "chroma" else 0) for name in CAMERA_EFFECTS}
K = 1571 / (2 * math.pi)


def cam_of(profile="clean", quiet=True, **effects):
    sim = {"profile": profile, "effects": effects, **(QUIET if quiet else {})}
    return OmniCamera.from_config(with_overrides(CFG, {"camera": {"sim": sim}}))


def at(pose, d, bearing_deg, color="red"):
    a = math.radians(pose.theta_deg + bearing_deg)
    return NS(x=pose.x + d * math.cos(a), y=pose.y + d * math.sin(a), color=color)


SCENE = [at(POSE, 1.0, 20, "red"), at(POSE, 2.2, 130, "green"), at(POSE, 0.6, -90, "yellow")]


def unfold(img, cx=CAL.cx, cy=CAL.cy):
    """docs/simulated-world.md Sect. 4, nearest sampling, around (cx, cy)."""
    i = np.arange(214)[:, None] + 0.5
    j = np.arange(1571)[None, :]
    r, a = 250 - i, -2 * np.pi * (j - 785) / 1571
    u = np.floor(cx + r * np.sin(a)).astype(int)
    v = np.floor(cy - r * np.cos(a)).astype(int)
    return img[v, u]


def value(img):
    return cv2.cvtColor(img, cv2.COLOR_BGR2HSV)[..., 2].astype(float)


# ----------------------------------------------------------------------------- off = clean, bit for bit
@pytest.fixture(scope="module")
def clean_frames():
    cam = cam_of("clean", quiet=False)
    return [cam.render(SCENE, POSE, np.random.default_rng(s)) for s in (0, 1)]


# sha256 of the two clean frames as the renderer before the lab profile (commit 400c076) rendered them
# (computed with that commit's robot/sim/omnicam.py and the same OpenCV): the clean path is unchanged
BEFORE_LAB = ("68ea8710aaf4e71d5b0d9810f62d2355ce7202d5671e8e20fc7f5af88391fdf7",
              "807f94c7df833cfe62a63b51279b8c3e62e4a03e3d7fb81fa6930dd9dc5a5745")


def test_the_clean_frame_is_the_one_rendered_before_the_lab_profile(clean_frames):
    import hashlib
    if cv2.__version__ != "4.14.0":
        pytest.skip(f"the pinned hashes are of OpenCV 4.14.0, this is {cv2.__version__}")
    assert tuple(hashlib.sha256(f.tobytes()).hexdigest() for f in clean_frames) == BEFORE_LAB


def test_lab_with_every_effect_off_renders_the_clean_frame_bit_for_bit(clean_frames):
    cam = cam_of("lab", quiet=False, **OFF)
    for s, want in zip((0, 1), clean_frames):
        assert np.array_equal(cam.render(SCENE, POSE, np.random.default_rng(s)), want)


@pytest.mark.parametrize("name", CAMERA_EFFECTS)
def test_each_effect_off_gives_the_clean_frame_and_on_changes_it(clean_frames, name):
    one_off = cam_of("lab", quiet=False, **{**OFF, name: OFF[name]})
    assert np.array_equal(one_off.render(SCENE, POSE, np.random.default_rng(0)), clean_frames[0])
    one_on = cam_of("clean", quiet=False, **{name: getattr(LAB_CAMERA, name)})
    assert not np.array_equal(one_on.render(SCENE, POSE, np.random.default_rng(0)), clean_frames[0])


def test_the_lab_profile_sets_every_effect_and_an_explicit_value_wins():
    lab = with_overrides(CFG, {"camera": {"sim": {"profile": "lab", "effects": {"tilt_deg": 0.0}}}}).camera.sim
    fx = camera_effects(lab)
    assert fx.tilt_deg == 0.0 and fx.vignette == LAB_CAMERA.vignette and fx.chroma == LAB_CAMERA.chroma
    assert all(getattr(LAB_CAMERA, n) not in (0, "none") for n in CAMERA_EFFECTS)
    assert not camera_effects(CFG.camera.sim).any


def test_same_seed_same_frames_other_seed_other_frames():
    a, b, c = cam_of("lab", quiet=False), cam_of("lab", quiet=False), cam_of("lab", quiet=False, seed=5)
    fa = [a.render(SCENE, POSE, np.random.default_rng(3)) for _ in range(2)]
    fb = [b.render(SCENE, POSE, np.random.default_rng(3)) for _ in range(2)]
    assert all(np.array_equal(x, y) for x, y in zip(fa, fb))
    assert not np.array_equal(c.render(SCENE, POSE, np.random.default_rng(3)), fa[0])


# ----------------------------------------------------------------------------- geometry: tilt, mirror offset
def chassis_edge_rows(cam):
    """Per panorama column, the first row (from the top) showing the chassis: (1571,) float."""
    lab = unfold(cam.labels([], POSE))
    ch = lab == LABEL_CHASSIS
    assert ch.any(axis=0).all()
    return np.argmax(ch, axis=0).astype(float)


@pytest.mark.parametrize("tilt", [2.0, 4.0])
def test_tilt_moves_the_chassis_edge_row_sinusoidally_with_bearing(tilt):
    """A camera leaning by tau towards bearing psi sees the robot-fixed chassis edge (51.7 deg down)
    at tau less depression towards psi and tau more opposite: its panorama row follows
    a - A cos(alpha - psi), A from the projection r(delta) of Sect. 3 (row = 250 - r)."""
    rows0, cam = chassis_edge_rows(cam_of()), cam_of(tilt_deg=tilt)
    rows = chassis_edge_rows(cam)
    alpha = -2 * np.pi * (np.arange(1571) + 0.5 - 785.5) / 1571
    A = np.column_stack([np.ones(1571), np.cos(alpha), np.sin(alpha)])
    coef, *_ = np.linalg.lstsq(A, rows, rcond=None)
    amp, psi = math.hypot(coef[1], coef[2]), math.atan2(-coef[2], -coef[1])
    xi, f = SIM.xi, SIM.f_px
    dc = math.atan2(SIM.viewpoint_m - SIM.chassis_z_m, SIM.chassis_r_m)
    r = lambda d: f * math.cos(d) / (xi + math.sin(d))  # noqa: E731
    want = (r(dc - math.radians(tilt)) - r(dc + math.radians(tilt))) / 2
    assert amp == pytest.approx(want, abs=0.35)
    assert abs((psi - cam.tilt_dir + math.pi) % (2 * math.pi) - math.pi) < math.radians(10)
    assert np.std(rows - A @ coef) < 0.7                     # a sinusoid, nothing else
    assert np.ptp(rows0) <= 1.0                              # untilted: a flat edge


def test_mirror_offset_moves_the_found_mirror_centre_by_the_set_px():
    base = find_mirror(cam_of().render([], POSE, np.random.default_rng(0)))
    cam = cam_of(mirror_offset_px=4.0)
    m = find_mirror(cam.render([], POSE, np.random.default_rng(0)))
    moved = math.hypot(m.cx - base.cx, m.cy - base.cy)
    assert moved == pytest.approx(4.0, abs=0.3)
    assert (m.cx - base.cx, m.cy - base.cy) == pytest.approx((cam.mirror_cx - CAL.cx, cam.mirror_cy - CAL.cy),
                                                             abs=0.3)
    assert m.r_out == pytest.approx(base.r_out, abs=0.3)


def test_the_rendered_mirror_is_camera_sim_mirror_plus_the_offset_whatever_the_calibration_says():
    """issue 23, item 4, mend 1: the simulated camera's mirror is its own (camera.sim.mirror, moved by
    mirror_offset_px); camera.calibration is the robot's belief, so writing calibrate's centre into it
    must not move the rendered mirror (else the offset would follow every correction)."""
    def frame(**over):
        cfg = with_overrides(CFG, {"camera": {"sim": {**QUIET, "profile": "lab", "effects": {"mirror_offset_px": 3.0}},
                                              **over}})
        cam = OmniCamera.from_config(cfg)
        return cam, cam.render(SCENE, POSE, np.random.default_rng(0))

    cam, base = frame()
    m = find_mirror(base)
    moved, moved_frame = frame(calibration={"cx": round(m.cx, 1), "cy": round(m.cy, 1), "r_out": 240.0})
    assert np.array_equal(moved_frame, base)                         # the belief does not move the camera
    assert (moved.mirror_cx, moved.mirror_cy) == (cam.mirror_cx, cam.mirror_cy)
    assert math.hypot(m.cx - SIM.mirror.cx, m.cy - SIM.mirror.cy) == pytest.approx(3.0, abs=0.3)
    shifted, f2 = frame(sim={**QUIET, "profile": "lab", "effects": {"mirror_offset_px": 3.0},
                             "mirror": {"cx": 350.0, "cy": 300.0, "r_out": 240.0}})
    m2 = find_mirror(f2)                                             # the truth does
    assert (m2.cx - m.cx, m2.cy - m.cy) == pytest.approx((-10.0, 12.0), abs=0.3)
    assert m2.r_out == pytest.approx(240.0, abs=0.5)


# ----------------------------------------------------------------------------- light
def test_vignetting_lowers_the_rim_by_the_set_factor():
    clean, vig = cam_of(), cam_of(vignette=0.3)
    a = value(clean.render(SCENE, POSE, np.random.default_rng(0)))
    b = value(vig.render(SCENE, POSE, np.random.default_rng(0)))
    v, u = np.mgrid[0:576, 0:720] + 0.5
    r = np.hypot(u - CAL.cx, v - CAL.cy)
    rim = (r > 244) & (r < 249) & (a > 60)
    assert np.median(b[rim] / a[rim]) == pytest.approx(1 - 0.3 * (246.5 / 250) ** 2, abs=0.015)
    inner = (r > 60) & (r < 70) & (a > 60)
    assert np.median(b[inner] / a[inner]) == pytest.approx(1 - 0.3 * (65 / 250) ** 2, abs=0.015)


def test_light_drift_changes_the_rooms_brightness_through_the_day_by_the_set_amplitude():
    clean = value(cam_of().render(SCENE, POSE, np.random.default_rng(0)))
    cam = cam_of(light_drift=0.2, day_frames=4)
    ok = clean > 60
    ratio = [np.median(value(cam.render(SCENE, POSE, np.random.default_rng(0)))[ok] / clean[ok]) - 1
             for _ in range(4)]                                 # a quarter day apart
    amp = math.hypot((ratio[0] - ratio[2]) / 2, (ratio[1] - ratio[3]) / 2)
    assert amp == pytest.approx(0.2, abs=0.015)
    assert ratio[0] + ratio[2] == pytest.approx(0, abs=0.02)


def test_light_field_is_smooth_uneven_bounded_and_moves_through_the_day():
    clean = value(cam_of().render([], POSE, np.random.default_rng(0)))
    cam = cam_of(light_field=0.3, day_frames=10)
    f0 = value(cam.render([], POSE, np.random.default_rng(0)))
    cam.frame_index = 5
    f5 = value(cam.render([], POSE, np.random.default_rng(0)))
    ok = clean > 80
    r0, r5 = f0[ok] / clean[ok], f5[ok] / clean[ok]
    assert np.percentile(np.abs(r0 - 1), 99) <= 0.3 + 0.02       # never more than the amplitude
    assert np.std(r0) >= 0.25 * 0.3 * 0.5                        # but uneven
    assert np.median(np.abs(r5 - r0)) > 0.02                     # and not the same half a day later


def test_shading_spreads_the_side_walls_brightness_as_lambert_with_more_contrast():
    """Light from world azimuth 40 deg; an obstacle at 130 deg shows faces lit and unlit.  Clean shade
    0.72 + 0.28 cos, lab (0.72 - s/2) + (0.28 + s) cos: unlit faces (cos <= 0) at (0.72 - s/2) / 0.72."""
    obs = [at(POSE, 1.2, 130, "red")]
    s = 0.3
    side = unfold(cam_of().labels(obs, POSE)) == LABEL_SIDE
    a = value(unfold(cam_of().render(obs, POSE, np.random.default_rng(0))))[side]
    b = value(unfold(cam_of(shading=s).render(obs, POSE, np.random.default_rng(0))))[side]
    ratio = b / a
    assert np.percentile(ratio, 2) == pytest.approx((0.72 - s / 2) / 0.72, abs=0.02)
    assert np.percentile(ratio, 98) > 1.05
    h = cam_of(highlight=0.6).render(obs, POSE, np.random.default_rng(0))
    sat = cv2.cvtColor(unfold(h), cv2.COLOR_BGR2HSV)[..., 1][side].astype(float)
    sat0 = cv2.cvtColor(unfold(cam_of().render(obs, POSE, np.random.default_rng(0))),
                        cv2.COLOR_BGR2HSV)[..., 1][side].astype(float)
    assert np.percentile(sat, 1) < np.percentile(sat0, 1) - 60   # a whitish highlight on part of the wall
    assert np.median(sat) == pytest.approx(np.median(sat0), abs=3)


def test_floor_shadow_darkens_the_floor_at_the_obstacles_base_only():
    obs = [at(POSE, 1.0, 0, "red")]
    lab = cam_of().labels(obs, POSE)
    a = value(cam_of().render(obs, POSE, np.random.default_rng(0)))
    b = value(cam_of(floor_shadow=0.4).render(obs, POSE, np.random.default_rng(0)))
    floor = (lab == LABEL_FLOOR) & (a > 40)
    v, u = np.mgrid[0:576, 0:720] + 0.5
    ang = np.degrees(np.arctan2(u - CAL.cx, -(v - CAL.cy)))     # image direction = bearing (Sect. 1)
    near = floor & (np.abs(ang) < 8)                              # the floor in front of the obstacle
    far = floor & (np.abs(ang) > 60)
    ratio = b / np.maximum(a, 1)
    assert np.percentile(ratio[near], 1) < 1 - 0.4 * 0.5
    assert np.median(ratio[far]) == pytest.approx(1.0, abs=0.01)


# ----------------------------------------------------------------------------- paint and size per obstacle
def ring_of_obstacles(pose, n, d=1.0, color="green", turn=0.0):
    return [at(pose, d, turn + 360.0 * k / n, color) for k in range(n)]


def depression_of_row(top):
    """docs/simulated-world.md Sect. 3: the depression (rad) seen at the top edge of panorama row ``top``."""
    r = 250.0 - top
    m = r / SIM.f_px
    lam = (SIM.xi + math.sqrt(1 + (1 - SIM.xi ** 2) * m * m)) / (1 + m * m)
    return math.atan2(lam - SIM.xi, lam * m)


def per_obstacle(cam, n_frames=8, per=10, d=1.0):
    """Median hue (deg), saturation (0-255), drawn radius (m) and, for obstacles of the nominal radius,
    drawn height (m) of each of n_frames x per green obstacles at distance d."""
    hues, sats, radii, heights = [], [], [], []
    for f in range(n_frames):
        obs = ring_of_obstacles(POSE, per, d=d, turn=f * 7.3)
        img = unfold(cam.render(obs, POSE, np.random.default_rng(0)))
        lab = unfold(cam.labels(obs, POSE))
        hsv = cv2.cvtColor(img, cv2.COLOR_BGR2HSV)
        cols = -(np.arange(1571) + 0.5 - 785.5) * 2 * np.pi / 1571    # column azimuth, + = left
        for k in range(per):
            b = math.radians(f * 7.3 + 360.0 * k / per)
            near = np.abs((cols - b + np.pi) % (2 * np.pi) - np.pi) < 0.3
            side = (lab == LABEL_SIDE) & near[None, :]
            hues.append(2.0 * np.median(hsv[..., 0][side]))
            sats.append(np.median(hsv[..., 1][side]))
            w = side.any(axis=0).sum()
            radii.append(d * math.sin(w / (2 * K)))
            j = int(np.argmin(np.abs((cols - b + np.pi) % (2 * np.pi) - np.pi)))
            top = int(np.argmax((lab[:, j] == LABEL_SIDE) | (lab[:, j] == LABEL_CAP)))   # the cap's far rim
            heights.append(SIM.viewpoint_m - (d + 0.2) * math.tan(depression_of_row(top + 0.5)))
    return np.array(hues), np.array(sats), np.array(radii), np.array(heights)


def test_per_obstacle_hue_saturation_and_size_spread_have_the_set_sd():
    h0, s0, r0, z0 = per_obstacle(cam_of())
    assert np.std(h0) < 0.5 and np.std(s0) < 1.0
    assert np.std(r0 / 0.2) < 0.015 and np.std(z0 / 0.3) < 0.015   # the measurements' own scatter
    assert np.median(z0) == pytest.approx(0.30, abs=0.01)
    h, s, r, _ = per_obstacle(cam_of(hue_sd_deg=6.0, sat_sd=0.1, size_sd=0.08))
    assert np.std(h) == pytest.approx(6.0, rel=0.3)
    assert np.std(s / np.median(s0)) == pytest.approx(0.1, rel=0.3)
    assert np.std(r / 0.2) == pytest.approx(0.08, rel=0.3)
    _, _, r, z = per_obstacle(cam_of(height_sd=0.08))
    assert np.std(z / 0.3) == pytest.approx(0.08, rel=0.3)
    assert np.std(r / 0.2) < 0.015                               # the height alone


def test_an_obstacle_keeps_its_paint_from_frame_to_frame():
    cam = cam_of(hue_sd_deg=6.0)
    obs = ring_of_obstacles(POSE, 4)
    first = cam.render(obs, POSE, np.random.default_rng(0))
    assert np.array_equal(cam.render(obs, POSE, np.random.default_rng(0)), first)


def test_distractors_are_patches_in_the_obstacles_hues_on_floor_and_walls():
    hsv = cv2.cvtColor(cam_of(distractors=6).room.atlas, cv2.COLOR_BGR2HSV)
    hsv0 = cv2.cvtColor(cam_of().room.atlas, cv2.COLOR_BGR2HSV)
    per = CFG.perception

    def n_blobs(h):
        m = np.zeros(h.shape[:2], np.uint8)
        for ranges in per.colors.values():
            for lo, hi in ranges:
                m |= ((h[..., 0] >= lo) & (h[..., 0] <= hi) & (h[..., 1] >= per.saturation_min)
                      & (h[..., 2] >= per.value_min)).astype(np.uint8)
        return cv2.connectedComponents(m)[0] - 1
    assert n_blobs(hsv0) == 0
    assert 5 <= n_blobs(hsv) <= 6                               # two may overlap


# ----------------------------------------------------------------------------- PAL capture
def test_interlacing_offsets_the_odd_field_by_a_jitter_of_the_set_sd():
    clean = cam_of().render(SCENE, POSE, np.random.default_rng(0))
    cam = cam_of(interlace_px=1.5)
    shifts = []
    for _ in range(12):
        img = cam.render(SCENE, POSE, np.random.default_rng(0))
        assert np.array_equal(img[0::2], clean[0::2])            # the even field is untouched
        a = cv2.cvtColor(clean[1::2], cv2.COLOR_BGR2GRAY).astype(float)[60:230]
        b = cv2.cvtColor(img[1::2], cv2.COLOR_BGR2GRAY).astype(float)[60:230]
        xs = np.arange(a.shape[1], dtype=float)

        def best(cand):                                           # the shift that best explains the odd field
            cost = [np.sum((b - np.array([np.interp(xs - c, xs, row) for row in a]))[:, 10:-10] ** 2) for c in cand]
            return cand[int(np.argmin(cost))]
        dx = best(np.arange(-6, 6.001, 0.25))
        dx = best(np.arange(dx - 0.25, dx + 0.251, 0.02))
        assert dx == pytest.approx(cam.last_field_shift, abs=0.06)
        shifts.append(dx)
    assert np.std(shifts) == pytest.approx(1.5, rel=0.45)


@pytest.mark.parametrize("mode, band", [("420", (0.25, 0.25)), ("411", (0.125, 0.5))])
def test_chroma_subsampling_leaves_no_chroma_above_its_band(mode, band):
    """Cr and Cb keep (almost) no energy above the subsampled Nyquist (cycles/px, x and y); luma stays."""
    obs = ring_of_obstacles(POSE, 8, d=0.8, color="red") + ring_of_obstacles(POSE, 8, d=2.0, color="green",
                                                                             turn=22.5)
    clean = cam_of().render(obs, POSE, np.random.default_rng(0))
    img = cam_of(chroma=mode).render(obs, POSE, np.random.default_rng(0))

    def high_fraction(im):
        out = []
        for ch in (1, 2):
            c = cv2.cvtColor(im, cv2.COLOR_BGR2YCrCb)[..., ch].astype(float)
            p = np.abs(np.fft.fft2(c - c.mean())) ** 2
            fy, fx = np.meshgrid(np.fft.fftfreq(c.shape[0]), np.fft.fftfreq(c.shape[1]), indexing="ij")
            out.append(p[(np.abs(fx) > band[0]) | (np.abs(fy) > band[1])].sum() / p.sum())
        return max(out)
    assert high_fraction(clean) > 0.01
    assert high_fraction(img) < 0.08 * high_fraction(clean)   # the other mode's band keeps ~0.15
    y0 = cv2.cvtColor(clean, cv2.COLOR_BGR2YCrCb)[..., 0].astype(int)
    y1 = cv2.cvtColor(img, cv2.COLOR_BGR2YCrCb)[..., 0].astype(int)
    assert np.percentile(np.abs(y1 - y0), 99) <= 6


# ----------------------------------------------------------------------------- motion
def scales(profile, n=3000, **effects):
    cfg = with_overrides(CFG, {"sim": {"profile": profile, "effects": effects}})
    w = World(Arrangement("empty", None, Pose(0.0, 0.0, 0.0), ()), cfg.world, cfg.sim, np.random.default_rng(7))
    out = []
    for _ in range(n):
        w.begin_motion()
        out.append((w._fwd_scale / cfg.sim.forward_fraction - 1, w._turn_scale / cfg.sim.turn_fraction - 1))
    return np.array(out), w


def test_motion_effects_off_give_the_clean_motion_bit_for_bit():
    a, wa = scales("clean", 200)
    b, wb = scales("lab", 200, slip_prob=0.0, slip_sd=0.0, forward_bias=0.0, turn_bias=0.0)
    assert np.array_equal(a, b)
    assert wa._rng.random() == wb._rng.random()                  # and the same draws consumed
    rng = np.random.default_rng(7)                                # clean: fraction x (1 + 0.03 N), two draws a motion
    want = np.array([(0.03 * rng.standard_normal(), 0.03 * rng.standard_normal()) for _ in range(200)])
    assert np.allclose(a, want, rtol=0, atol=1e-12)
    rng.random()                                                  # the draw compared above
    assert wa._rng.random() == rng.random()


def test_wheel_slip_and_bias_change_the_executed_step_distribution():
    clean, _ = scales("clean")
    e, _ = scales("clean", slip_prob=0.1, slip_sd=0.5, forward_bias=-0.05, turn_bias=0.04)
    noise = 0.03                                                  # sim.forward_noise / turn_noise
    assert np.mean(np.abs(clean) > 5 * noise) == 0
    # a slip: |extra| > 5 noise s.d. with probability P(|N(0, 0.5)| > 0.15) = 0.764
    for col, bias in ((0, -0.05), (1, 0.04)):
        big = np.abs(e[:, col] - bias) > 5 * noise
        assert np.mean(big) == pytest.approx(0.1 * 0.764, abs=0.015)
        assert np.median(e[:, col]) == pytest.approx(bias, abs=0.005)
    lab, _ = scales("lab")
    assert np.median(lab[:, 0]) == pytest.approx(LAB_MOTION.forward_bias, abs=0.005)
