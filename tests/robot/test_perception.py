"""Perception (paper Sect. 2.2): unfolding, segmentation, correction, mirror calibration.

Expected values are computed by hand from the geometry (panorama conventions in docs/design.md,
docs/simulated-world.md Sect. 4) and the paper's equations, never taken from the code's output.
"""
from __future__ import annotations

import dataclasses
import json

import cv2
import numpy as np
import pytest

from pta.correct import correct, corrected_state
from pta.mirror import find_mirror
from pta.segment import SEGMENT_DTYPE, SegmentParams, components, segment
from pta.unfold import unfold, unfold_maps
from robot.config import DEFAULT_CONFIG, load_config
from tests.helpers.clean import CLEAN_YAML, clean_config

PAN_W, PAN_H = 1571, 214
COLORS = {"red": ((0, 8), (172, 180)), "yellow": ((20, 35),), "green": ((45, 85),)}
PARAMS = SegmentParams(colors=COLORS, saturation_min=110, value_min=50, morph_ksize=3,
                       horizon_row=85, min_fill=0.4, min_area=150)
RED, GREEN, BLUE = (30, 30, 210), (40, 170, 40), (210, 40, 30)      # BGR


def blank():
    return np.full((PAN_H, PAN_W, 3), 128, np.uint8)                # neutral grey panorama


def fill(pan, rows, cols, bgr):
    """Paint inclusive row / column ranges (cols may be a list of ranges)."""
    for c0, c1 in cols:
        pan[rows[0]:rows[1] + 1, c0:c1 + 1] = bgr
    return pan


# ----------------------------------------------------------------------- segmentation
def test_segment_across_the_seam_is_found_once_with_right_x_and_w():
    # columns 1560..1570 (11) and 0..19 (20) across the seam, rows 120..150 (31)
    pan = fill(blank(), (120, 150), [(1560, 1570), (0, 19)], RED)
    segs = segment(pan, PARAMS)
    assert len(segs) == 1
    s = segs[0]
    # unwrapped bbox 1560..1590: w = 31; centre column (1560 + 1590) / 2 = 1575;
    # x = 1575 - 785 = 790, wrapped into [-785.5, 785.5): 790 - 1571 = -781
    assert s["w"] == 31 and s["h"] == 31 and s["y"] == 120
    assert s["x"] == -781.0
    assert s["area"] == 31 * 31
    assert s["color"] == "red"


def test_segment_centred_on_the_seam_is_straight_behind():
    # 1566..1570 (5) and 0..5 (6): unwrapped 1566..1576, centre 1571 -> x = 786 -> -785
    pan = fill(blank(), (130, 160), [(1566, 1570), (0, 5)], GREEN)
    segs = segment(pan, PARAMS)
    assert len(segs) == 1
    assert segs[0]["w"] == 11 and segs[0]["x"] == -785.0


def test_seam_join_only_where_the_rows_touch():
    # the two halves are on different rows: two segments, not one
    pan = fill(blank(), (100, 120), [(1550, 1570)], RED)
    pan = fill(pan, (140, 160), [(0, 20)], RED)
    assert len(segment(pan, PARAMS)) == 2


def test_components_join_borders_with_8_connectivity():
    mask = np.zeros((10, 20), np.uint8)
    mask[2:4, 17:20] = 1                  # touches the right border on rows 2-3
    mask[4:6, 0:3] = 1                    # touches the left border on rows 4-5: diagonal neighbours
    comps = components(mask)
    assert len(comps) == 1
    left, top, width, height, area = comps[0]
    assert (left, top, width, height, area) == (17, 2, 6, 4, 12)


def test_blue_is_not_an_obstacle_colour():
    pan = fill(blank(), (120, 160), [(300, 360)], BLUE)
    pan = fill(pan, (120, 160), [(500, 560)], (150, 92, 40))       # the lab's blue door, hue ~106
    assert len(segment(pan, PARAMS)) == 0


def test_unsaturated_colour_is_not_an_obstacle():
    # brownish red with saturation (120 - 80) / 120 * 255 = 85 < 110
    pan = fill(blank(), (120, 160), [(300, 360)], (80, 85, 120))
    assert len(segment(pan, PARAMS)) == 0


def test_speck_under_150_px_yields_none_and_just_above_yields_one():
    pan = fill(blank(), (120, 129), [(300, 309)], RED)            # 10 x 10 = 100 px
    assert len(segment(pan, PARAMS)) == 0
    pan = fill(blank(), (120, 131), [(300, 312)], RED)            # 12 x 13 = 156 px
    segs = segment(pan, PARAMS)
    assert len(segs) == 1 and segs[0]["area"] == 156


def test_obstacle_above_the_horizon_row_is_ignored():
    pan = fill(blank(), (80, 120), [(300, 340)], RED)             # top row 80 < 85
    assert len(segment(pan, PARAMS)) == 0
    pan = fill(blank(), (85, 120), [(300, 340)], RED)             # top row 85: below the horizon
    segs = segment(pan, PARAMS)
    assert len(segs) == 1 and segs[0]["y"] == 85


def test_fill_ratio_filter():
    def ring(th):
        pan = blank()
        pan[120:160, 300:340] = RED                               # 40 x 40 box
        pan[120 + th:160 - th, 300 + th:340 - th] = 128           # hollow inside
        return pan
    # thickness 4: area 1600 - 32^2 = 576, fill 0.36 <= 0.4 -> rejected
    assert len(segment(ring(4), PARAMS)) == 0
    # thickness 6: area 1600 - 28^2 = 816, fill 0.51 -> kept
    segs = segment(ring(6), PARAMS)
    assert len(segs) == 1 and segs[0]["area"] == 816


def test_same_colour_stacked_in_the_same_columns_are_two_segments():
    pan = fill(blank(), (90, 100), [(300, 340)], RED)             # 11 x 41, far
    pan = fill(pan, (130, 150), [(310, 330)], RED)                # 21 x 21, below it
    segs = np.sort(segment(pan, PARAMS), order="y")
    assert len(segs) == 2
    assert (segs[0]["y"], segs[0]["w"], segs[0]["h"], segs[0]["area"]) == (90, 41, 11, 451)
    assert (segs[1]["y"], segs[1]["w"], segs[1]["h"], segs[1]["area"]) == (130, 21, 21, 441)
    # both centred on column 320: x = 320 - 785 = -465
    assert segs[0]["x"] == segs[1]["x"] == -465.0


def test_two_colours_side_by_side_are_two_segments():
    pan = fill(blank(), (120, 160), [(300, 339)], RED)
    pan = fill(pan, (120, 160), [(340, 379)], GREEN)
    segs = segment(pan, PARAMS)
    assert sorted(segs["color"].tolist()) == ["green", "red"]
    # red: columns 300..339, centre 319.5, x = 319.5 - 785 = -465.5
    assert segs[segs["color"] == "red"][0]["x"] == -465.5


def test_cropped_panorama_gives_the_same_segments():
    pan = fill(blank(), (100, 150), [(700, 760)], RED)
    pan = fill(pan, (70, 120), [(900, 960)], GREEN)              # above the horizon: rejected either way
    full = segment(pan, PARAMS)
    row0 = 77
    crop = segment(pan[row0:], PARAMS, row0)
    assert len(full) == 1 and np.array_equal(full, crop)


# ------------------------------------------------------------------------- unfolding
def test_unfold_map_follows_sim_camera_section_4():
    mx, my = unfold_maps(360.0, 288.0, 36.0, 250.0, 0.0, True, nearest=False)
    # row 0 samples r = 250 - 0.5 = 249.5; column 785 looks forward (raw up): u = 360, v = 288 - 249.5
    assert mx[0, 785] == pytest.approx(360.0 - 0.5, abs=1e-4)
    assert my[0, 785] == pytest.approx(288.0 - 249.5 - 0.5, abs=1e-4)
    # column 392 (785 - 393) is a quarter turn to the robot's LEFT (alpha = 2 pi 393 / 1571 =
    # +90.06 deg): with left_on_right it lies on the raw image's right, u > 360
    j = 392
    a = -2 * np.pi * (j - 785) / 1571
    r = 250 - 100.5                                                # row 100
    assert mx[100, j] == pytest.approx(360 + r * np.sin(a) - 0.5, abs=1e-3)
    assert my[100, j] == pytest.approx(288 - r * np.cos(a) - 0.5, abs=1e-3)
    assert mx[100, j] > 500
    # mirrored camera: the same column maps to the raw left
    mx2, _ = unfold_maps(360.0, 288.0, 36.0, 250.0, 0.0, False, nearest=False)
    assert mx2[100, j] == pytest.approx(360 - r * np.sin(a) - 0.5, abs=1e-3)


def test_unfold_nearest_picks_the_raw_pixel_containing_the_sample():
    raw = np.zeros((576, 720, 3), np.uint8)
    # raw pixel (row 38, column 360) holds r in [249.5, 250) straight up: u in [360, 361), v = 288 - 249.5 = 38.5
    raw[38, 360] = (1, 2, 3)
    maps = unfold_maps(360.0, 288.0, 36.0, 250.0, 0.0, True, nearest=True)
    pan = unfold(raw, maps, 1, nearest=True)
    assert tuple(pan[0, 785]) == (1, 2, 3)


def test_x_sign_disc_on_the_robots_right_has_positive_x():
    # raw frame: forward up, robot's left on the raw right, so the robot's right is the raw LEFT
    raw = np.full((576, 720, 3), 128, np.uint8)
    cv2.circle(raw, (360 - 130, 288), 18, RED, -1)              # radius 130 -> rows 102..138
    maps = unfold_maps(360.0, 288.0, 36.0, 250.0, 0.0, True, nearest=True)
    segs = segment(unfold(raw, maps, 1, nearest=True), PARAMS)
    assert len(segs) == 1
    # 90 degrees to the right = a quarter of 1571 columns right of forward: x = 392.75
    assert segs[0]["x"] == pytest.approx(392.75, abs=1.5)


# ------------------------------------------------------------------------- correction
FAR, NEAR, YW = (2.12, 1.35, -197.6), (3.53, -0.039, -291.4), (0.265, 87.0)


def test_correction_far_model_by_hand():
    # y = 110 <= 135: w_hat = 2.12*110 + 1.35*30 - 197.6 = 233.2 + 40.5 - 197.6 = 76.1
    # w~ = (40 + 76.1) / 2 = 58.05; y~ = 0.265*58.05 + 87.0 = 15.38325 + 87.0 = 102.38325
    w_t, y_t = correct(np.array([40.0]), np.array([30.0]), np.array([110.0]), FAR, NEAR, YW)
    assert w_t[0] == pytest.approx(58.05, abs=1e-9)
    assert y_t[0] == pytest.approx(102.38325, abs=1e-9)


def test_correction_near_model_and_split_by_hand():
    # y = 150 > 135: w_hat = 3.53*150 - 0.039*50 - 291.4 = 529.5 - 1.95 - 291.4 = 236.15
    # w~ = (150 + 236.15) / 2 = 193.075; y~ = 0.265*193.075 + 87 = 51.164875 + 87 = 138.164875
    # y = 135 is still the far model: w_hat = 2.12*135 + 1.35*60 - 197.6 = 286.2 + 81 - 197.6 = 169.6
    # w~ = (160 + 169.6) / 2 = 164.8; y~ = 0.265*164.8 + 87 = 43.672 + 87 = 130.672
    w_t, y_t = correct(np.array([150.0, 160.0]), np.array([50.0, 60.0]), np.array([150.0, 135.0]),
                       FAR, NEAR, YW, split_y=135.0)
    np.testing.assert_allclose(w_t, [193.075, 164.8], atol=1e-9)
    np.testing.assert_allclose(y_t, [138.164875, 130.672], atol=1e-9)


def test_corrected_state_keeps_x():
    segs = np.array([(40, 30, -12.5, 110, 900, "red", 0, -1)], SEGMENT_DTYPE)
    s = corrected_state(segs, FAR, NEAR, YW)
    assert s.shape == (1, 3)
    np.testing.assert_allclose(s[0], [58.05, -12.5, 102.38325], atol=1e-9)


# ------------------------------------------------- rendered frames (simulated camera)
@pytest.fixture(scope="module")
def cfg():
    return clean_config()


def _render(cfg, obstacles, pose=(0.0, 1.5, 90.0), calibration=None, seed=3):
    from robot.sim.omnicam import OmniCamera
    from robot.sim.arrangement import Obstacle, Pose

    cam = OmniCamera(cfg.camera.sim, calibration or cfg.camera.calibration)
    return cam.render([Obstacle(*o) for o in obstacles], Pose(*pose), np.random.default_rng(seed))


def test_calibration_recovers_a_shifted_centre(cfg):
    cal = dataclasses.replace(cfg.camera.calibration, cx=352.0, cy=295.0)
    raw = _render(cfg, [(1.0, 2.0, "red")], calibration=cal)
    m = find_mirror(raw)
    assert m is not None
    assert abs(m.cx - 352.0) <= 2.0 and abs(m.cy - 295.0) <= 2.0
    assert abs(m.r_out - 250.0) <= 1.0 and abs(m.r_in - 36.0) <= 1.0


def test_rendered_obstacle_on_the_right_has_positive_x(cfg):
    from robot.perception import Perception

    # robot at (0, 1.5) facing +y (90 deg); obstacles 1.2 m to its right (+x) and left (-x)
    raw = _render(cfg, [(1.2, 1.5, "red"), (-1.2, 1.5, "green")])
    segs, corrected = Perception(cfg).perceive(raw)
    assert len(segs) == 2 and corrected.shape == (2, 3)
    red, green = segs[segs["color"] == "red"][0], segs[segs["color"] == "green"][0]
    # a quarter turn: 1571 / 4 = 392.75 px; w = 2 asin(0.2 / 1.2) 1571 / (2 pi) = 83.7 px
    assert red["x"] == pytest.approx(392.75, abs=3) and green["x"] == pytest.approx(-392.75, abs=3)
    assert red["w"] == pytest.approx(83.7, abs=3)


def test_perceive_json_contract(cfg, tmp_path, capsys):
    from robot.__main__ import main

    world = tmp_path / "w.yaml"
    world.write_text("name: t\nrobot: {x: 0.0, y: 0.0, theta_deg: 90.0}\n"
                     "obstacles:\n  - {x: 0.0, y: 1.5, color: yellow}\n", encoding="utf-8")
    png = tmp_path / "p.png"
    assert main(["perceive", "--config", str(CLEAN_YAML), "--world", str(world), "--json", "--png", str(png),
                 "--seed", "1"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == {"obstacles", "corrected"}
    assert len(out["obstacles"]) == 1 and set(out["obstacles"][0]) == {"w", "h", "x", "y", "color", "merged", "y_edge",
                                                                  "h_edge"}
    ob = out["obstacles"][0]
    assert ob["color"] == "yellow" and abs(ob["x"]) <= 1.0 and ob["merged"] is None
    assert len(out["corrected"]) == 1 and len(out["corrected"][0]) == 3
    # the corrected state is the Sect. 2.2.2 correction of the printed measurement, with the
    # coefficients of the configured correction-model file (read here as plain YAML)
    import yaml
    c = yaml.safe_load((DEFAULT_CONFIG.parent / cfg.correction.model).read_text())
    assert c["features"] == "edges"                      # the default model reads the sub-pixel edges
    w, h, y = ob["w"], ob["h_edge"], ob["y_edge"]
    assert abs(y - ob["y"]) <= 1.5 and abs(h - ob["h"]) <= 3 and (y, h) != (ob["y"], ob["h"])
    a, b, k = c["far"] if y <= c["split_y"] else c["near"]
    w_t = (w + a * y + b * h + k) / 2 * c.get("color_scale", {}).get(ob["color"], 1.0)   # times its colour's factor
    assert out["corrected"][0] == pytest.approx([w_t, ob["x"], c["y_from_w"][0] * w_t + c["y_from_w"][1]], abs=1e-3)
    assert cv2.imread(str(png)) is not None


def test_perceive_json_with_a_bbox_model_keeps_the_boxes_alone(tmp_path, capsys):
    """The paper's correction file reads the bbox: no edges are measured or printed."""
    from robot.__main__ import main

    world = tmp_path / "w.yaml"
    world.write_text("name: t\nrobot: {x: 0.0, y: 0.0, theta_deg: 90.0}\n"
                     "obstacles:\n  - {x: 0.0, y: 1.5, color: yellow}\n", encoding="utf-8")
    cfg = tmp_path / "c.yaml"
    cfg.write_text("correction: {model: models/correction-paper.yaml}\n", encoding="utf-8")
    assert main(["perceive", "--config", str(cfg), "--world", str(world), "--json", "--seed", "1"]) == 0
    ob = json.loads(capsys.readouterr().out)["obstacles"][0]
    assert set(ob) == {"w", "h", "x", "y", "color", "merged"}


def test_perceive_json_gives_the_parts_of_a_merged_segment_one_merged_id(tmp_path, capsys):
    """Two red obstacles, the far one (2.4 m) showing some 15 columns left of the near one (1.3 m):
    two obstacles, both with merged 0, their corrected widths those of their distances."""
    from pta import geometry
    from robot.__main__ import main

    world = tmp_path / "w.yaml"
    world.write_text("name: t\nrobot: {x: 0.0, y: 0.0, theta_deg: 90.0}\n"
                     "obstacles:\n  - {x: 0.0, y: 1.3, color: red}\n  - {x: -0.33, y: 2.38, color: red}\n",
                     encoding="utf-8")
    assert main(["perceive", "--world", str(world), "--json", "--seed", "1"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [o["merged"] for o in out["obstacles"]] == [0, 0]
    d = sorted(float(geometry.distance_at(c[0], 0.2, 1571)) for c in out["corrected"])
    assert d == pytest.approx([1.3, (0.33 ** 2 + 2.38 ** 2) ** 0.5], rel=0.06)


def test_perceive_bad_image_is_exit_2_naming_the_file(tmp_path, capsys):
    from robot.__main__ import main

    bad = tmp_path / "broken.png"
    bad.write_bytes(b"not an image")
    assert main(["perceive", "--image", str(bad)]) == 2
    assert "broken.png" in capsys.readouterr().err


def test_fast_label_path_equals_unfold_then_segment(cfg):
    """Perception's nearest path (classify the raw box, unfold labels) against the plain
    pipeline (denoise the whole frame, unfold to colour, segment), on a rendered frame."""
    from robot.perception import Perception

    raw = _render(cfg, [(0.6, 2.2, "red"), (-0.9, 2.6, "yellow"), (0.1, 0.9, "green"), (0.0, -0.2, "red")])
    p = Perception(cfg)
    assert p.nearest
    plain = segment(unfold(raw, p.maps, cfg.perception.denoise_ksize, nearest=True), p.params)
    fast = p.segments(raw)
    assert len(plain) == 4 and np.array_equal(plain, fast)


def test_linear_path_on_the_cropped_box_equals_unfold_then_segment(cfg):
    """Perception's linear path (unfold only the raw box it needs, classify, segment) against
    the plain pipeline on the whole frame."""
    from robot.perception import Perception

    lin = dataclasses.replace(cfg, perception=dataclasses.replace(cfg.perception, interpolation="linear"))
    raw = _render(lin, [(0.6, 2.2, "red"), (-0.9, 2.6, "yellow"), (0.1, 0.9, "green")])
    p = Perception(lin)
    assert not p.nearest
    plain = segment(unfold(raw, p.maps, lin.perception.denoise_ksize, nearest=False), p.params)
    assert len(plain) == 3 and np.array_equal(plain, p.segments(raw))


def test_edges_from_the_converted_box_equal_those_of_the_unfolded_colour_panorama(cfg):
    """Nearest unfolding converts only the raw box to HSV and unfolds its saturation: the same
    edges as converting the unfolded colour panorama (nearest sampling commutes with it)."""
    import cv2

    from pta.segment import edge_rows
    from pta.unfold import unfold
    from robot.perception import Perception

    per = Perception(cfg)
    assert per.nearest
    raw = _render(cfg, [(1.2, 1.5, "red"), (-0.9, 2.6, "green"), (0.3, 4.2, "yellow"), (0.8, 0.9, "green")])
    segs = per.segments(raw)
    x0, y0, x1, y1 = per.box
    pan = unfold(raw[y0:y1, x0:x1], per._box_maps, per.denoise_ksize, nearest=True)
    want = edge_rows(cv2.cvtColor(pan, cv2.COLOR_BGR2HSV)[:, :, 1], segs, per.params.saturation_min, per.row0)
    assert len(segs) == 4
    np.testing.assert_array_equal(per.edges(raw, segs), want)
