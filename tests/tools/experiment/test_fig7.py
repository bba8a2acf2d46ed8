"""Paper Fig. 7: the perceived obstacles sit at robot_frame_xy of the corrected state, in their
colours; the true ones faintly at the arrangement's places; the paths are dead-reckoned."""

import numpy as np
import pytest

from pta.geometry import robot_frame_xy



@pytest.fixture(scope="module")
def drawn(tmp_path_factory):
    from robot.config import load_config
    from tests.helpers.old_arrangements import old_experiment_file
    from tools.experiment.fig7 import picture

    cfg = load_config(None)
    # the old set's corridor-04: its 10 obstacles make 10 segments (no same-coloured pair in view)
    world = old_experiment_file("corridor-04", tmp_path_factory.mktemp("old"))
    for seed in range(40):                                  # the first seed whose run finds the corridor
        out = picture(cfg, str(world), "RANDOM/FORWARD/FULL", seed, frame_seed=0)
        if out[3].corridor:
            return cfg, out
    pytest.fail("no corridor in 40 RANDOM/FORWARD/FULL runs on corridor-04")


def px(view, ahead, left):
    # independent of View.to_px: ahead is up, left is left, `scale` px per m from the start pixel
    return int(round(view.cx - left * view.scale)), int(round(view.cy - ahead * view.scale))


def test_perceived_obstacles_are_at_robot_frame_xy_of_the_corrected_state(drawn):
    from tools.experiment.birdseye import COLORS

    cfg, (img, view, start, result, sim) = drawn
    s0 = start.s0
    assert len(s0) == 10
    xy = robot_frame_xy(s0[:, 0], s0[:, 1], cfg.world.obstacle_diameter_m / 2, cfg.perception.pan_w,
                        sim.fm.params.w_offset)
    for (ahead, left), color in zip(xy, start.segments["color"]):
        c, r = px(view, ahead, left)
        assert tuple(img[r, c]) == COLORS[str(color)], (ahead, left, color)
    # a perceived obstacle to the robot's left is drawn left of the start, one ahead above it
    k = int(np.argmax(xy[:, 1]))
    assert px(view, *xy[k])[0] < view.cx


def test_true_obstacles_are_drawn_faintly_where_the_arrangement_has_them(drawn):
    from tools.experiment.birdseye import COLORS, FAINT

    cfg, (img, view, start, result, sim) = drawn
    r = start.arrangement.robot
    assert (r.x, r.y, r.theta_deg) == (0.0, 0.0, 90.0)      # facing +y: ahead = y, left = -x
    for o in start.arrangement.obstacles:
        c, rr = px(view, o.y, -o.x)
        pix = tuple(img[rr, c])
        assert pix == FAINT or pix in COLORS.values()        # a perceived one may lie on top
    # the solid faint areas (3 x 3 blocks: not the anti-aliased grey of a path) are the true discs
    # the perceived ones leave uncovered: some, and none away from a true centre
    import cv2

    solid = cv2.erode(np.all(img == FAINT, axis=-1).astype(np.uint8), np.ones((3, 3), np.uint8))
    faint = np.argwhere(solid > 0)
    assert len(faint) >= 10
    centres = np.array([px(view, o.y, -o.x)[::-1] for o in start.arrangement.obstacles])
    near = np.hypot(*(faint[:, None, :] - centres[None]).transpose(2, 0, 1)).min(axis=1)
    assert near.max() <= cfg.world.obstacle_diameter_m / 2 * view.scale + 1.5
    # alone (no perceived obstacles, no paths) every true centre is faint
    from tools.experiment.birdseye import draw, true_xy
    alone, v = draw(np.zeros((0, 2)), [], true_xy(start.arrangement), [], None, 0.2, 0.25)
    for o in start.arrangement.obstacles:
        c, rr = px(v, o.y, -o.x)
        assert tuple(alone[rr, c]) == FAINT
    assert tuple(alone[0, 0]) == (255, 255, 255)


def test_the_successful_trial_is_drawn_along_its_dead_reckoned_moves(drawn):
    from tools.experiment.birdseye import SUCCESS

    cfg, (img, view, start, result, sim) = drawn
    assert result.corridor
    seq = result.sequence
    step, turn = sim.criterion.step_m, np.radians(sim.criterion.turn_deg)
    h, a, l = 0.0, 0.0, 0.0
    hits = total = 0
    for m in seq:
        if m == "F":
            a, l = a + step * np.cos(h), l + step * np.sin(h)
            c, r = px(view, a, l)
            total += 1
            hits += np.abs(img[r - 1:r + 2, c - 1:c + 2].astype(int) - SUCCESS).sum(axis=-1).min() < 60
        else:
            h += turn if m == "L" else -turn
    assert total > 20 and hits >= 0.9 * total


def test_a_title_wider_than_a_narrow_arrangement_widens_the_picture_not_the_view():
    import cv2

    from tools.experiment.birdseye import draw

    pts = np.array([[1.0, 0.3], [1.5, -0.3]])              # a narrow arrangement: a narrow picture
    narrow, view = draw(pts, ["red", "green"], pts, [], None, 0.2, 0.25)
    title = "corridor-05 (corridor): corridor\nDET/FORWARD-CONTINUE/PARTIAL, 11 trial(s), seed 2137811047"
    img, view2 = draw(pts, ["red", "green"], pts, [], None, 0.2, 0.25, title)
    text_w = cv2.getTextSize(title.splitlines()[1], cv2.FONT_HERSHEY_SIMPLEX, 0.45, 1)[0][0]
    assert narrow.shape[1] < 8 + text_w <= img.shape[1]
    assert view2 == view and img.shape[0] == narrow.shape[0]
    # the drawing itself is where it was; the title's last letters are on the added part (dark pixels)
    np.testing.assert_array_equal(img[60:, :narrow.shape[1]], narrow[60:])
    assert (img[:40, narrow.shape[1]:] < 128).any()
