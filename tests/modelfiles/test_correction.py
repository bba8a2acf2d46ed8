"""Calibrations of our camera and robot as model files (issue 10, items 9 and 10): the correction
model of paper Sect. 2.2.2 (robot/modelfiles/correction.py, models/correction*.yaml) and the tactile
threshold of Sect. 3.2.3 derived from the clearance and the camera geometry (tools/fm/tactile.py,
the FM files' ``tactile`` block, robot.modelfiles.fm.tactile_w_from_config)."""
import dataclasses
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from pta.segment import SEGMENT_DTYPE
from robot.config import DEFAULT_CONFIG, load_config, project_path
from robot.modelfiles.correction import (CorrectionModel, correction_from_config, load_correction,
                                   save_correction)
from robot.modelfiles.fm import ModelFileError, load_model, tactile_w_from_config
from robot.perception import Perception
from tools.fm.tactile import tactile_record
from tools.perception.correction_fit import color_scale, fitted_model
from tools.perception.matching import Collected, fit_all

ROOT = DEFAULT_CONFIG.parent
GOOD = {"split_y": 135.0, "far": [1.0, 2.0, 3.0], "near": [4.0, -0.5, -300.0], "y_from_w": [0.5, 10.0]}


def _with(cfg, **sections):
    return dataclasses.replace(cfg, **{k: dataclasses.replace(getattr(cfg, k), **v) for k, v in sections.items()})


def _segments(rows):
    """(n,) SEGMENT_DTYPE from (w, h, x, y) rows (their boxes where x and w put them: apart, none hides another)."""
    segs = np.zeros(len(rows), SEGMENT_DTYPE)
    for s, (w, h, x, y) in zip(segs, rows):
        s["w"], s["h"], s["x"], s["y"], s["left"] = w, h, x, y, round(x + 785 - (w - 1) / 2)
    return segs


# --------------------------------------------------------------------------- the correction file
def test_correction_file_round_trips(tmp_path):
    m = CorrectionModel(far=(2.5, 1.25, -190.125), near=(3.0, -0.0625, -280.5), y_from_w=(0.3, 85.0), split_y=140.0)
    p = save_correction(tmp_path / "c.yaml", m, {"far": {"r2": 0.99, "n": 10}}, {"seed": 3}, header="hello")
    got, meta = load_correction(p)
    assert got == m and meta["fit"]["far"] == {"r2": 0.99, "n": 10} and meta["provenance"] == {"seed": 3}
    assert p.read_text().startswith("# hello\n")
    assert not (tmp_path / "c.yaml.tmp").exists()
    e = dataclasses.replace(m, features="edges")
    assert load_correction(save_correction(tmp_path / "e.yaml", e))[0] == e
    (tmp_path / "old.yaml").write_text(yaml.safe_dump(GOOD))   # a file without the key: the paper's bbox
    assert load_correction(tmp_path / "old.yaml")[0].features == "bbox"
    assert load_correction(tmp_path / "old.yaml")[0].color_scale == ()   # ... and no colour's factor
    k = dataclasses.replace(m, color_scale=(("green", 1.0223), ("red", 0.9932)))
    assert load_correction(save_correction(tmp_path / "k.yaml", k))[0] == k


def test_both_committed_correction_files_load_and_the_paper_one_is_the_papers():
    paper, pmeta = load_correction(ROOT / "models/correction-paper.yaml")
    assert paper == CorrectionModel((2.12, 1.35, -197.6), (3.53, -0.039, -291.4), (0.265, 87.0), 135.0)
    for name in ("models/correction.yaml", "models/clean/correction.yaml"):     # the lab camera's, the clean one's
        fitted, fmeta = load_correction(ROOT / name)
        assert fitted != paper and fmeta["provenance"]["seed"] == 0 and fmeta["provenance"]["n"] == 13000
        assert all(0.8 < fmeta["fit"][k]["r2"] <= 1.0 for k in ("far", "near", "y_from_w")), name
    ours, meta = load_correction(ROOT / "models/correction.yaml")
    from dataclasses import replace

    cfg = load_config()
    assert correction_from_config(cfg) == replace(ours, touch_px=3.0, merged_ratio=1.25)   # the default: the
    assert cfg.correction.occlusion_touch_px == 3.0        # fitted one, with the rules for partly hidden ones
    assert cfg.correction.merged_ratio == 1.25             # and for merged ones


@pytest.mark.parametrize("edit, needle", [
    (lambda d: d.pop("near"), r"near: missing$"),
    (lambda d: d.update(far=[1.0, 2.0]), r"far: expected a list of 3 numbers, got \[1.0, 2.0\]$"),
    (lambda d: d.update(y_from_w=[0.5, "x"]), r"y_from_w\[1\]: expected a finite number, got 'x'$"),
    (lambda d: d.update(split_y=float("nan")), r"split_y: expected a finite number, got nan$"),
    (lambda d: d.update(bogus=1),
     r"bogus: unknown key \(known: color_scale, far, features, fit, near, provenance, split_y, y_from_w\)$"),
    (lambda d: d.update(color_scale=[1.0]), r"color_scale: expected a mapping, got \[1.0\]$"),
    (lambda d: d.update(color_scale={"green": "wide"}), r"color_scale: green: expected a finite number, got 'wide'$"),
    (lambda d: d.update(color_scale={"green": 0.0}), r"color_scale: green: 0 is outside 0.5..2$"),
    (lambda d: d.update(fit=[1]), r"fit: expected a mapping, got \[1\]$"),
    (lambda d: d.update(features="sobel"), r"features: 'sobel' is not one of bbox, edges$"),
])
def test_bad_correction_files_are_refused_with_one_line_naming_file_and_key(tmp_path, edit, needle):
    data = yaml.safe_load(yaml.safe_dump(GOOD))
    edit(data)
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(data))
    with pytest.raises(ModelFileError) as err:
        load_correction(p)
    msg = str(err.value)
    assert "\n" not in msg and msg.startswith(str(p)) and re.search(needle, msg), msg


def test_missing_or_broken_correction_file_is_one_line(tmp_path):
    with pytest.raises(ModelFileError, match=r"none\.yaml: correction model file not found$"):
        load_correction(tmp_path / "none.yaml")
    (tmp_path / "b.yaml").write_text("far: [1, 2\n")
    with pytest.raises(ModelFileError, match=r"b\.yaml: not valid YAML at line"):
        load_correction(tmp_path / "b.yaml")
    (tmp_path / "l.yaml").write_text("- 1\n")
    with pytest.raises(ModelFileError, match=r"l\.yaml: the top level must be a mapping, got list$"):
        load_correction(tmp_path / "l.yaml")


def test_perceive_with_a_bad_correction_file_exits_2_with_one_line(tmp_path):
    bad = tmp_path / "corr.yaml"
    bad.write_text(yaml.safe_dump({**GOOD, "near": [1.0]}))
    cfg = tmp_path / "config.yaml"
    cfg.write_text(yaml.safe_dump({"correction": {"model": str(bad)}}))
    world = ROOT / "data/arrangements/experiment/corridor-01.yaml"
    r = subprocess.run([sys.executable, "-m", "robot", "perceive", "--config", str(cfg), "--world", str(world)],
                       capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and str(bad) in lines[0] and "near: expected a list of 3 numbers" in lines[0]


# --------------------------------------------------------------------------- perception uses the file
def test_perception_corrects_with_the_files_coefficients(tmp_path):
    p = tmp_path / "corr.yaml"
    p.write_text(yaml.safe_dump(GOOD))
    cfg = _with(load_config(), correction={"model": str(p)})
    segs = _segments([(100, 20, 5.0, 120), (180, 30, -400.0, 150)])
    got = Perception(cfg).correct(segs)
    # far (y = 120 <= 135): w^ = 1*120 + 2*20 + 3 = 163, w~ = (100 + 163)/2 = 131.5, y~ = 0.5*131.5 + 10 = 75.75
    # near (y = 150): w^ = 4*150 - 0.5*30 - 300 = 285, w~ = (180 + 285)/2 = 232.5, y~ = 126.25
    np.testing.assert_allclose(got, [[131.5, 5.0, 75.75], [232.5, -400.0, 126.25]])
    # change the file: the corrected state follows (split moved above y = 150: both far now)
    p.write_text(yaml.safe_dump({**GOOD, "split_y": 160.0, "y_from_w": [0.25, 80.0]}))
    got = Perception(cfg).correct(segs)
    # second: w^ = 150 + 60 + 3 = 213, w~ = 196.5, y~ = 0.25*196.5 + 80 = 129.125
    np.testing.assert_allclose(got, [[131.5, 5.0, 0.25 * 131.5 + 80.0], [196.5, -400.0, 129.125]])


def test_an_edges_model_reads_the_sub_pixel_edges_and_refuses_to_go_without():
    segs = _segments([(100, 20, 5.0, 120), (180, 30, -400.0, 150)])
    edges = np.array([[119.25, 21.5], [150.5, 28.0]])
    bbox = CorrectionModel(far=tuple(GOOD["far"]), near=tuple(GOOD["near"]), y_from_w=tuple(GOOD["y_from_w"]))
    sub = dataclasses.replace(bbox, features="edges")
    # far: w^ = 119.25 + 2 * 21.5 + 3 = 165.25, w~ = (100 + 165.25) / 2; y~ from w~ as always
    # near: w^ = 4 * 150.5 - 0.5 * 28 - 300 = 288, w~ = 234
    np.testing.assert_allclose(sub.corrected_state(segs, edges),
                               [[132.625, 5.0, 0.5 * 132.625 + 10], [234.0, -400.0, 127.0]])
    np.testing.assert_allclose(bbox.corrected_state(segs, edges), bbox.corrected_state(segs))
    with pytest.raises(ValueError, match="sub-pixel edges"):
        sub.corrected_state(segs)
    with pytest.raises(ValueError, match="1 rows for 2 segments"):
        sub.corrected_state(segs, edges[:1])
    # a rear segment cut on its right by a nearer one (1 free column between): w~ is w-hat of its
    # edges alone, 99.5 + 2 * 21 + 3 = 144.5, and its centre moves right by (144.5 - 20) / 2
    cut = _segments([(20, 20, 0.0, 100), (60, 40, 41.5, 120)])
    assert cut["left"].tolist() == [776, 797]
    got = dataclasses.replace(sub, touch_px=3.0).corrected_state(cut, np.array([[99.5, 21.0], [120.0, 40.0]]))
    np.testing.assert_allclose(got[0], [144.5, 62.25, 0.5 * 144.5 + 10])


def test_a_colours_factor_scales_its_w_tilde_and_y_tilde_follows():
    m = CorrectionModel(far=(2.12, 1.35, -197.6), near=(3.53, -0.039, -291.4), y_from_w=(0.265, 87.0),
                        color_scale=(("green", 1.05), ("red", 0.98)))
    segs = _segments([(30, 20, -100.0, 100), (30, 20, 0.0, 100), (30, 20, 100.0, 100)])
    segs["color"] = ["green", "red", "yellow"]
    w_t = (30 + 2.12 * 100 + 1.35 * 20 - 197.6) / 2            # the paper's average: 35.7 px
    got = m.corrected_state(segs)
    np.testing.assert_allclose(got[:, 0], [1.05 * w_t, 0.98 * w_t, w_t])    # yellow named by none: 1
    np.testing.assert_allclose(got[:, 2], 0.265 * got[:, 0] + 87.0)
    np.testing.assert_allclose(got[:, 1], segs["x"])
    plain = dataclasses.replace(m, color_scale=()).corrected_state(segs)
    np.testing.assert_allclose(plain[:, 0], w_t)


def test_the_colour_factors_are_each_colours_width_against_the_others():
    # w-hat gives the true width (y holds it, a bbox model a = 1); every segment is 5 % too narrow and
    # green's 6 % more: w~ = (0.95 + 1) / 2 of the truth for red and yellow, which the pooled median is,
    # (0.89 + 1) / 2 for green, whose factor is the one against the others: 0.975 / 0.945
    n = 600
    rng = np.random.default_rng(7)
    w_true = rng.uniform(20, 80, n)
    color = np.array(["red", "green", "yellow"] * (n // 3))
    w = np.where(color == "green", 0.89 * w_true, 0.95 * w_true)
    c = Collected(d=np.ones(n), x_true=np.zeros(n), w=w, h=np.ones(n), x=np.zeros(n), y=w_true, n_placed=n,
                  n_missed=0, n_extra=0, color=color, w_true=w_true)
    m = CorrectionModel(far=(1.0, 0.0, 0.0), near=(1.0, 0.0, 0.0), y_from_w=(0.3, 86.0), split_y=1000.0)
    k = dict(color_scale(c, m))
    assert k["green"] == pytest.approx(0.975 / 0.945, abs=1e-4)
    assert k["red"] == pytest.approx(1.0) and k["yellow"] == pytest.approx(1.0)
    few = Collected(d=c.d[:120], x_true=c.x_true[:120], w=w[:120], h=c.h[:120], x=c.x[:120], y=c.y[:120],
                    n_placed=120, n_missed=0, n_extra=0, color=color[:120], w_true=w_true[:120])
    assert color_scale(few, m) == ()                          # 40 a colour: too few to calibrate a paint


# --------------------------------------------------------------------------- the fit
def test_the_fit_recovers_known_coefficients_on_synthetic_segments():
    rng = np.random.default_rng(4)
    n = 4000
    y = rng.uniform(90, 180, n)
    h = rng.uniform(5, 60, n)
    far = y <= 135
    w = np.where(far, 2.5 * y + 1.2 * h - 200.0, 3.2 * y - 0.1 * h - 280.0) + rng.normal(0, 0.5, n)
    c = Collected(d=np.ones(n), x_true=np.zeros(n), w=w, h=h, x=np.zeros(n), y=y, n_placed=n, n_missed=0, n_extra=0)
    # y = a w + b on the same segments: a least-squares line checked against numpy's own polyfit
    m = fitted_model(fit_all(c, 135.0), 135.0)
    assert np.all(np.abs(np.subtract(m.far, (2.5, 1.2, -200.0))) <= (0.01, 0.01, 1.0)), m.far
    assert np.all(np.abs(np.subtract(m.near, (3.2, -0.1, -280.0))) <= (0.01, 0.01, 1.5)), m.near
    np.testing.assert_allclose(m.y_from_w, np.polyfit(w, y, 1), rtol=1e-5)
    # too few segments on one side is refused, not fitted from nothing
    few = Collected(d=np.ones(50), x_true=np.zeros(50), w=w[:50], h=h[:50], x=np.zeros(50),
                    y=np.full(50, 100.0), n_placed=50, n_missed=0, n_extra=0)
    with pytest.raises(ValueError, match="near: only 0 segments"):
        fitted_model(fit_all(few, 135.0), 135.0)


def test_the_relative_weighting_minimises_the_distances_error_and_px_the_pixels():
    # far segments whose width falls as 1 / distance, which no line in (y, h) follows exactly: the px fit
    # leaves the narrow (far) ones relatively worse, the relative one the wide ones in px
    rng = np.random.default_rng(8)
    n = 3000
    d = rng.uniform(1.0, 4.0, n)
    y = 86.0 + 30.0 / d
    h = 5.0 + 60.0 / d ** 1.2 + rng.normal(0, 0.5, n)
    w = 1571 / math.pi * np.arcsin(0.2 / d)
    c = Collected(d=d, x_true=np.zeros(n), w=w, h=h, x=np.zeros(n), y=y, n_placed=n, n_missed=0, n_extra=0)
    errs = {}
    for kind in ("px", "relative"):
        a, b, k = fit_all(c, 135.0, "bbox", kind)["far"][0]
        r = w - (a * y + b * h + k)
        errs[kind] = (float(np.sum(r ** 2)), float(np.sum((r / w) ** 2)))
    assert errs["relative"][1] < 0.9 * errs["px"][1]          # the distance's error: the relative fit's smaller
    assert errs["px"][0] < errs["relative"][0]                 # the px error: the px fit's smaller
    A = np.column_stack([y, h, np.ones(n)])                    # the weighted normal equations, W = 1 / w^2
    W = 1.0 / w ** 2
    np.testing.assert_allclose(fit_all(c, 135.0, "bbox", "relative")["far"][0],
                               np.linalg.solve(A.T @ (W[:, None] * A), A.T @ (W * w)), rtol=1e-6)
    exact = Collected(d=d, x_true=c.x_true, w=2.0 * y + 0.5 * h - 150.0, h=h, x=c.x, y=y, n_placed=n, n_missed=0,
                      n_extra=0)
    far = fit_all(exact, 135.0, "bbox", "relative")["far"]
    np.testing.assert_allclose(far[0], (2.0, 0.5, -150.0), atol=1e-6)   # a relation it can follow: found either way
    assert far[1] == pytest.approx(1.0)
    with pytest.raises(ValueError, match="weighting: 'squared' is not one of px, relative"):
        fit_all(c, 135.0, "bbox", "squared")


def test_the_fit_on_edges_reads_the_edges_and_splits_by_them():
    rng = np.random.default_rng(5)
    n = 4000
    ye = rng.uniform(90, 180, n)
    he = rng.uniform(5, 60, n)
    w = np.where(ye <= 135, 2.5 * ye + 1.2 * he - 200.0, 3.2 * ye - 0.1 * he - 280.0)
    y, h = np.floor(ye), np.ceil(he)                         # the boxes' whole rows
    c = Collected(d=np.ones(n), x_true=np.zeros(n), w=w, h=h, x=np.zeros(n), y=y, n_placed=n, n_missed=0,
                  n_extra=0, y_edge=ye, h_edge=he)
    m = fitted_model(fit_all(c, 135.0, "edges"), 135.0, "edges")
    np.testing.assert_allclose(m.far, (2.5, 1.2, -200.0), atol=1e-4)
    np.testing.assert_allclose(m.near, (3.2, -0.1, -280.0), atol=1e-4)
    assert m.features == "edges"
    bbox = fitted_model(fit_all(c, 135.0), 135.0)
    assert bbox.features == "bbox" and not np.allclose(bbox.far, m.far, atol=1e-3)
    with pytest.raises(ValueError, match="edges"):          # a collection without edges cannot fit them
        fit_all(Collected(d=c.d, x_true=c.x_true, w=w, h=h, x=c.x, y=y, n_placed=n, n_missed=0, n_extra=0),
                135.0, "edges")


# --------------------------------------------------------------------------- the tactile threshold
def test_tactile_threshold_from_the_geometry_by_hand():
    cfg = _with(load_config(), forward={"tactile_clearance_m": 0.35}, world={"obstacle_diameter_m": 0.4})
    k = 1571 / (2 * math.pi)
    by_hand = 2 * k * math.asin(0.2 / 0.55)                 # = 186.12 px at d = 0.35 + 0.2 m
    assert by_hand == pytest.approx(186.1, abs=0.05)
    rec = tactile_record(cfg, w_offset=0.5, pan_w=1571)
    assert rec["w"] == pytest.approx(by_hand + 0.5, abs=1e-4) and rec["distance_m"] == pytest.approx(0.55)
    # the paper's own case: a 0.30 m ring gives d = 0.5 m, 2K asin(0.4) = 205.9 px on an ideal camera
    rec = tactile_record(_with(cfg, forward={"tactile_clearance_m": 0.3}), w_offset=0.0, pan_w=1571)
    assert rec["w"] == pytest.approx(2 * k * math.asin(0.4), abs=1e-4)


def test_committed_fm_files_carry_the_derived_threshold_and_the_paper_file_215():
    cfg = load_config()
    params, meta = load_model(ROOT / "models/fm.yaml")
    assert meta["tactile"]["w"] == pytest.approx(
        2 * 1571 / (2 * math.pi) * math.asin(0.2 / 0.55) + params.w_offset, abs=1e-3)
    assert tactile_w_from_config(cfg) == meta["tactile"]["w"]                   # null: from the file
    assert load_model(ROOT / "models/fm-paper.yaml")[1]["tactile"]["w"] == 215.0
    paper_cfg = _with(cfg, forward={"model": "models/fm-paper.yaml"})
    assert tactile_w_from_config(paper_cfg) == 215.0
    assert tactile_w_from_config(_with(cfg, forward={"tactile_w": 215.0})) == 215.0    # explicit overrides


def _fm_with_tactile(tmp_path, w):
    text = (ROOT / "models/fm.yaml").read_text()
    data = yaml.safe_load(text)
    data["tactile"] = {"w": w}
    p = tmp_path / "fm.yaml"
    p.write_text(yaml.safe_dump(data))
    return p


def test_an_fm_file_without_or_with_a_bad_tactile_block(tmp_path):
    data = yaml.safe_load((ROOT / "models/fm.yaml").read_text())
    del data["tactile"]
    p = tmp_path / "fm.yaml"
    p.write_text(yaml.safe_dump(data))
    cfg = _with(load_config(), forward={"model": str(p)})
    with pytest.raises(ModelFileError, match=r"fm\.yaml: tactile: missing .*set forward\.tactile_w"):
        tactile_w_from_config(cfg)
    assert tactile_w_from_config(_with(cfg, forward={"tactile_w": 200.0})) == 200.0
    for bad, needle in ((-3.0, "tactile.w: expected a positive width"), ("wide", "tactile.w: expected a finite")):
        p2 = _fm_with_tactile(tmp_path, bad)
        with pytest.raises(ModelFileError, match=needle):
            load_model(p2)


def test_no_reader_bypasses_tactile_w_from_config():
    """Every reader of the threshold goes through robot.modelfiles.fm.tactile_w_from_config: nothing else
    reads the config value itself (a new reader that did would see null, or a stale number)."""
    offenders = []
    for py in list((ROOT / "robot").rglob("*.py")) + list((ROOT / "tools").rglob("*.py")) + \
            list((ROOT / "pta").rglob("*.py")):
        for i, line in enumerate(py.read_text().splitlines(), 1):
            # attribute access (cfg.forward.tactile_w, self.cfg.forward.tactile_w), not prose
            if re.search(r"[\w)\]]\.forward\.tactile_w\b", line) and py != ROOT / "robot" / "modelfiles" / "fm.py":
                offenders.append(f"{py.relative_to(ROOT)}:{i}: {line.strip()}")
    assert offenders == []


def test_search_im_check_and_training_use_the_same_threshold(tmp_path, monkeypatch):
    from pta.inverse import InverseModel
    from pta.blob import BlobMapping
    from robot.modelfiles.im import IMFileError, inverse_model_from_config, load_im, save_im
    from tests.helpers.im_synth import make_dataset
    from tools.bench import bench_search
    from tools.im import train_im

    fm = _fm_with_tactile(tmp_path, 190.5)
    cfg = _with(load_config(), forward={"model": str(fm)}, im={"strict_tactile": True})
    cfg_file = tmp_path / "config.yaml"
    cfg_file.write_text(yaml.safe_dump({"forward": {"model": str(fm)},       # the dataset below is a rule's
                                        "im": {"strict_tactile": True, "augment_mirror": False, "augment_turns": 0}}))
    # the search (make bench's IM short-term search)
    seen = []
    monkeypatch.setattr(bench_search, "short_term_search", lambda s, f, tw, *a, **k: seen.append(tw))
    benches = bench_search.benchmarks(cfg)          # the search, and the search with each first move's cost
    for b in benches:
        b.fn()
    assert len(benches) == 2 and seen == [190.5, 190.5]
    # the IM file check: an IM searched at 190.5 loads under strict, one at 215 is refused naming both
    blob = BlobMapping(cfg.im.blob_h_of_w)
    z = np.zeros((3, 197 * 42))
    for tw in (190.5, 215.0):
        save_im(tmp_path / f"im{tw}.npz", InverseModel(z, z, blob, tw, (1, 1, 1)), {"fm_model": str(fm)})
    assert inverse_model_from_config(cfg, tmp_path / "im190.5.npz")[0].tactile_w == 190.5
    with pytest.raises(IMFileError, match=r"searched with a tactile threshold of 215 px, the config says 190.5"):
        inverse_model_from_config(cfg, tmp_path / "im215.0.npz")
    # the training: a dataset that does not say its threshold gets the configured one
    ds = make_dataset(tmp_path / "ds", np.random.default_rng(2), n_arrangements=12, starts=2, steps=10)
    man = yaml.safe_load((ds / "manifest.yaml").read_text())
    del man["meta"]["tactile_w"]
    (ds / "manifest.yaml").write_text(yaml.safe_dump(man))
    out = tmp_path / "trained.npz"
    assert train_im.main([str(ds), "--out", str(out), "--config", str(cfg_file), "--max-components", "3"]) == 0
    assert load_im(out)[0].tactile_w == 190.5
