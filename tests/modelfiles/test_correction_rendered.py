"""The configured correction on rendered frames, against the simulated world's true distances."""
import glob

import numpy as np

from pta.correct import corrected_state
from tests.helpers.clean import clean_config

PAN_W = 1571


def test_on_rendered_frames_partly_hidden_obstacles_are_placed_nearer_the_truth():
    """Against the simulated world's truth: the p90 distance error of partly hidden obstacles
    falls, that of fully visible ones stays (the experiment arrangements' start frames)."""
    from pta import geometry
    from robot.perception import Perception
    from robot.sim.arrangement import load_arrangement
    from robot.sim.omnicam import OmniCamera
    from tools.perception.matching import match, truth_of

    cfg = clean_config()
    assert cfg.correction.occlusion_touch_px == 3.0
    cam, per = OmniCamera.from_config(cfg), Perception(cfg)
    model = per.correction
    radius = cfg.world.obstacle_diameter_m / 2
    rng = np.random.default_rng(5)
    rows = []
    for f in sorted(glob.glob("data/arrangements/experiment/*.yaml"))[::2]:
        arr = load_arrangement(f, cfg.world)
        pose = arr.robot
        raw = cam.render(arr.obstacles, pose, rng)
        s, edges = per.segments(raw, f), None
        if model.needs_edges:
            edges = per.edges(raw, s)
        dx = np.array([o.x - pose.x for o in arr.obstacles])
        dy = np.array([o.y - pose.y for o in arr.obstacles])
        d = np.hypot(dx, dy)
        vis = geometry.unoccluded_fraction(d, np.arctan2(dy, dx), radius)
        truth = [truth_of(float(a), float(b), pose.theta_deg, o.color, radius, PAN_W)
                 for o, a, b in zip(arr.obstacles, dx, dy)]
        on = per.correct(s, edges)                           # as configured: occlusion_touch_px 3
        off = corrected_state(s, model.far, model.near, model.y_from_w, model.split_y, edges=edges)
        for t, i in match(s, truth, PAN_W)[0]:
            if d[t] <= 3.0:
                rows += [(vis[t], d[t], on[i, 0], off[i, 0])]
    vis, d, w_on, w_off = np.array(rows).T
    err = lambda w: np.abs(geometry.distance_at(w, radius, PAN_W) - d) / d
    part, full = vis < 0.98, vis >= 0.98
    assert part.sum() >= 30 and full.sum() >= 100
    assert np.percentile(err(w_on)[part], 90) < 0.6 * np.percentile(err(w_off)[part], 90)
    # the false gaps of dead ends: no partly hidden obstacle placed 10 % too far (a nearer one
    # reaching into its box hides it as much as one ending just beside it; 2 of 46 when that was missed)
    too_far = (geometry.distance_at(w_on, radius, PAN_W) - d) / d
    assert too_far[part].max() < 0.10
    assert np.median(err(w_on)[full]) <= np.median(err(w_off)[full]) + 0.005


def test_sub_pixel_edges_estimate_the_width_at_range_better_than_the_box():
    """The far model of w-hat fitted as make models fits it (fully visible obstacles over the
    paper's whole range, 0.42-4 m) on one half of rendered obstacles, judged on the other half's
    obstacles 1.5-4 m away against the true width K * 2 asin(R / d): from the sub-pixel edges its
    rms error is well under that from the bbox's whole rows (0.6 against 1.5 px when measured);
    whole rows are too coarse for one line to hold over the range."""
    from pta import geometry
    from tools.perception.matching import collect, linfit

    cfg = clean_config()
    c = collect(cfg, 1200, np.random.default_rng(8))
    true_w = geometry.width_at(c.d, cfg.world.obstacle_diameter_m / 2, PAN_W)
    half = np.arange(len(c.d)) % 2 == 0
    rms = {}
    for kind in ("bbox", "edges"):
        y, h = c.features(kind)
        fit, judge = half & (y <= 135), ~half & (y <= 135) & (c.d >= 1.5)
        coef, _ = linfit([y[fit], h[fit]], c.w[fit])
        pred = coef[0] * y + coef[1] * h + coef[2]
        rms[kind] = float(np.sqrt(np.mean((pred - true_w)[judge] ** 2)))
    assert rms["edges"] < 0.6 * rms["bbox"], rms
    assert rms["edges"] < 1.0, rms


def test_perceive_corrects_with_the_edges_the_model_asks_for():
    """The default model reads sub-pixel edges: perceive measures them on the frame it segments."""
    from robot.perception import Perception
    from robot.sim.arrangement import load_arrangement
    from robot.sim.omnicam import OmniCamera

    cfg = clean_config()
    cam, per = OmniCamera.from_config(cfg), Perception(cfg)
    assert per.correction.needs_edges
    arr = load_arrangement("data/arrangements/experiment/dead_end-03.yaml", cfg.world)
    raw = cam.render(arr.obstacles, arr.robot, np.random.default_rng(2))
    segs, s0 = per.perceive(raw)
    edges = per.edges(raw, segs)
    np.testing.assert_array_equal(s0, per.correct(segs, edges))
    assert np.abs(edges - np.column_stack([segs["y"], segs["h"]])).max() > 0.05   # not the box again
    assert not np.allclose(s0, per.correct(segs, np.column_stack([segs["y"], segs["h"]])))


def _corridor_05_inside(split: bool, folder):
    """The frame inside the old set's corridor-05 (tests/helpers/old_arrangements.py) where its two
    green obstacles on the right overlap in view (where the supervisor stood after 20 moves),
    perceived with the split on or off."""
    import math

    from robot.perception import Perception
    from robot.sim.arrangement import Pose, load_arrangement
    from robot.sim.omnicam import OmniCamera

    cfg = clean_config()
    cam, per = OmniCamera.from_config(cfg), Perception(cfg)
    if not split:
        per.split = None
    from tests.helpers.old_arrangements import old_experiment_file

    arr = load_arrangement(old_experiment_file("corridor-05", folder), cfg.world)
    pose = Pose(0.2123, 1.0573, 49.229)
    raw = cam.render(arr.obstacles, pose, np.random.default_rng(1))
    segs, s0 = per.perceive(raw)
    greens = sorted(math.hypot(o.x - pose.x, o.y - pose.y) for o in arr.obstacles if o.color == "green")
    return cfg, per, raw, segs, s0, greens


def test_a_merged_segment_is_placed_at_its_nearer_obstacle(tmp_path):
    """Without the split, the two green obstacles make one segment (247 px wide).  The paper's
    average with that width puts it 0.12 m nearer than the nearer of the two, inside the tactile
    distance; w-hat alone (correction.merged_ratio) puts it there."""
    import dataclasses

    from pta import geometry

    cfg, per, raw, segs, s0, greens = _corridor_05_inside(False, tmp_path)
    edges = per.edges(raw, segs)
    nearest = greens[0]
    k = int(np.argmax(segs["w"]))
    assert segs[k]["color"] == "green" and segs[k]["w"] > 200
    radius = cfg.world.obstacle_diameter_m / 2
    d_rule = float(geometry.distance_at(s0[k, 0], radius, PAN_W))
    average = dataclasses.replace(per.correction, merged_ratio=None).corrected_state(segs, edges)
    d_avg = float(geometry.distance_at(average[k, 0], radius, PAN_W))
    assert abs(d_rule - nearest) < 0.03, (d_rule, nearest)
    assert d_avg < nearest - 0.08, (d_avg, nearest)
    np.testing.assert_array_equal(np.delete(average, k, 0), np.delete(s0, k, 0))   # the others: as before


def test_the_split_finds_both_obstacles_of_that_merged_segment_each_at_its_distance(tmp_path):
    """With the split (perception.split_merged, the default) the same segment is two parts, one
    per green obstacle, and the correction places each within 6 % of its true distance: the far
    one is no longer lost behind the near one's w-hat."""
    from pta import geometry

    cfg, per, raw, segs, s0, greens = _corridor_05_inside(True, tmp_path)
    assert cfg.perception.split_merged
    parts = np.flatnonzero(segs["merged"] >= 0)
    assert len(parts) == 2 and set(segs[parts]["color"]) == {"green"}
    assert len(set(segs[parts]["merged"])) == 1
    d = np.sort(geometry.distance_at(s0[parts, 0], cfg.world.obstacle_diameter_m / 2, PAN_W))
    np.testing.assert_allclose(d, greens[:2], rtol=0.06)
