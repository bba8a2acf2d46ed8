"""robot/perception.py against things built independently of it: a raw frame painted
sector by sector from the unfolding geometry (docs/simulated-world.md Sect. 4: panorama row i samples
raw radius r_out - (i + 0.5)(r_out - r_in) / pan_h, column j looks at alpha = -2 pi (j - 785)
/ 1571, forward up, the robot's left on the raw right), the config's values reaching the
segmenter and the correction, and frames of the wrong size refused."""
from __future__ import annotations

import dataclasses

import numpy as np

from robot.modelfiles.correction import CorrectionModel, save_correction
import pytest

from robot.config import load_config
from robot.errors import BadInputError
from robot.perception import Perception
from pta.segment import hue_lut
from pta.unfold import unfold_labels

RED = (30, 30, 210)


@pytest.fixture(scope="module")
def cfg():
    return load_config()


def painted_frame(cfg, rows, cols):
    """A grey raw frame with red wherever the panorama pixel (row, col) in the given inclusive
    ranges samples: the raw pixel's centre is mapped to its panorama row and column by hand."""
    cal, p = cfg.camera.calibration, cfg.perception
    v, u = np.mgrid[0:cfg.camera.height, 0:cfg.camera.width] + 0.5
    du, dv = u - cal.cx, v - cal.cy
    r = np.hypot(du, dv)
    row = (cal.r_out - r) / (cal.r_out - cal.r_in) * p.pan_h - 0.5
    phi = np.arctan2(du, -dv)                                    # clockwise from up = the robot's left
    col = p.pan_w // 2 - phi * p.pan_w / (2 * np.pi)
    raw = np.full(r.shape + (3,), 128, np.uint8)
    raw[(row >= rows[0] - 0.5) & (row <= rows[1] + 0.5) & (col >= cols[0]) & (col <= cols[1])] = RED
    assert cal.forward_deg == 0.0 and cal.left_on_right                 # the geometry assumed above
    return raw


def test_an_obstacle_reaching_above_the_horizon_is_rejected_and_one_below_is_kept(cfg):
    # the block is 91 columns wide, two obstacles' width for its bottom row: without the split it is one
    p = Perception(dataclasses.replace(cfg, perception=dataclasses.replace(cfg.perception, split_merged=False)))
    hz = cfg.perception.horizon_row
    # top row 5 rows above the horizon: rejected, though Perception unfolds only rows row0..
    assert len(p.segments(painted_frame(cfg, (hz - 5, hz + 40), (740, 830)))) == 0
    segs = p.segments(painted_frame(cfg, (hz + 3, hz + 40), (740, 830)))
    assert len(segs) == 1
    assert abs(segs[0]["y"] - (hz + 3)) <= 1 and abs(segs[0]["x"] - 0.0) <= 1.5   # centred ahead


def test_the_raw_box_labels_exactly_what_the_whole_frame_does(cfg):
    rng = np.random.default_rng(2)
    raw = rng.integers(0, 256, (cfg.camera.height, cfg.camera.width, 3), dtype=np.uint8)
    p = Perception(cfg)
    x0, y0, x1, y1 = p.box
    lut, _ = hue_lut(dict(cfg.perception.colors))
    sat, val, k = cfg.perception.saturation_min, cfg.perception.value_min, cfg.perception.denoise_ksize
    whole = unfold_labels(raw, p.maps, k, lut, sat, val)[p.row0:]
    boxed = unfold_labels(raw[y0:y1, x0:x1], p._box_maps, k, lut, sat, val)
    assert whole.any() and np.array_equal(whole, boxed)


def test_config_values_reach_the_segmenter_and_the_correction(cfg, tmp_path):
    per = dataclasses.replace(cfg.perception, min_area=777, min_fill=0.55, horizon_row=90, saturation_min=99,
                              value_min=61, morph_ksize=5)
    cor = CorrectionModel(split_y=140.0, far=(2.0, 1.0, -190.0), near=(3.0, 0.0, -280.0), y_from_w=(0.3, 80.0))
    path = save_correction(tmp_path / "corr.yaml", cor)
    p = Perception(dataclasses.replace(cfg, perception=per,
                                       correction=dataclasses.replace(cfg.correction, model=str(path))))
    assert (p.params.min_area, p.params.min_fill, p.params.horizon_row, p.params.saturation_min,
            p.params.value_min, p.params.morph_ksize) == (777, 0.55, 90, 99, 61, 5)
    segs = np.array([(40.0, 30.0, -12.5, 110.0, 900, "red", 0), (40.0, 30.0, 7.0, 150.0, 900, "red", 0),
                     (40.0, 30.0, 1.0, 138.0, 900, "red", 0)],
                    dtype=[("w", "f8"), ("h", "f8"), ("x", "f8"), ("y", "f8"), ("area", "i8"), ("color", "U16"),
                           ("left", "i8")])
    # y = 110 <= 140, far: w^ = 2 * 110 + 30 - 190 = 60, w~ = 50, y~ = 0.3 * 50 + 80 = 95
    # y = 150 > 140, near: w^ = 3 * 150 - 280 = 170, w~ = 105, y~ = 0.3 * 105 + 80 = 111.5
    # y = 138 <= 140 (not 135): far: w^ = 276 + 30 - 190 = 116, w~ = 78, y~ = 0.3 * 78 + 80 = 103.4
    np.testing.assert_allclose(p.correct(segs), [[50.0, -12.5, 95.0], [105.0, 7.0, 111.5], [78.0, 1.0, 103.4]])


@pytest.mark.parametrize("shape", [(480, 640, 3), (576, 720), (576, 720, 4)])
def test_a_frame_of_the_wrong_shape_is_bad_input(cfg, shape):
    with pytest.raises(BadInputError, match="cam.png"):
        Perception(cfg).segments(np.zeros(shape, np.uint8), "cam.png")
