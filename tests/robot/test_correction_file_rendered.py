"""The configured correction on rendered frames, against the simulated world's true distances."""
import glob

import numpy as np

from pta.correct import corrected_state

PAN_W = 1571


def test_on_rendered_frames_partly_hidden_obstacles_are_placed_nearer_the_truth():
    """Against the simulated world's truth: the p90 distance error of partly hidden obstacles
    falls, that of fully visible ones stays (the experiment arrangements' start frames)."""
    from pta import geometry
    from robot.config import load_config
    from robot.perception import Perception
    from robot.sim.arrangement import load_arrangement
    from robot.sim.omnicam import OmniCamera
    from tools.perception.matching import match, truth_of

    cfg = load_config()
    assert cfg.correction.occlusion_touch_px == 3.0
    cam, per = OmniCamera.from_config(cfg), Perception(cfg)
    model = per.correction
    radius = cfg.world.obstacle_diameter_m / 2
    rng = np.random.default_rng(5)
    rows = []
    for f in sorted(glob.glob("data/arrangements/experiment/*.yaml"))[::2]:
        arr = load_arrangement(f, cfg.world)
        pose = arr.robot
        s = per.segments(cam.render(arr.obstacles, pose, rng), f)
        dx = np.array([o.x - pose.x for o in arr.obstacles])
        dy = np.array([o.y - pose.y for o in arr.obstacles])
        d = np.hypot(dx, dy)
        vis = geometry.unoccluded_fraction(d, np.arctan2(dy, dx), radius)
        truth = [truth_of(float(a), float(b), pose.theta_deg, o.color, radius, PAN_W)
                 for o, a, b in zip(arr.obstacles, dx, dy)]
        on = per.correct(s)                                  # as configured: occlusion_touch_px 3
        off = corrected_state(s, model.far, model.near, model.y_from_w, model.split_y)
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
