"""Blob images (paper Sect. 3.3.1): drawing against a per-pixel loop written here, the seam, the
per-row runs against the drawing, and the mapping against segments of the rendered camera."""
import math

import numpy as np
import pytest

from pta.blob import BlobMapping, draw, row_prefix, row_spans, span_dot

H_OF_W = (-2.239, 0.6501, -0.001803)
MAP = BlobMapping(H_OF_W)


def loop_image(state, h_of_w=H_OF_W, scale=1.0):
    """The blob image of one state by the documented rule, pixel by pixel in plain Python.

    Circle: centre column (x + 785.5) * 197/1571, radius scale * w * 197/1571 / 2, centre row
    (y + h(w)/2) * 42/214; pixel (i, j) white if its centre (j + .5, i + .5) is within r,
    the horizontal distance taken the short way round the 197-px closed row.
    """
    a, b, c = h_of_w
    img = np.zeros((42, 197), bool)
    for w, x, y in state:
        if math.isnan(w) or math.isnan(x) or math.isnan(y):
            continue
        u = (x + 785.5) * 197 / 1571
        r = scale * w * 197 / 1571 / 2
        v = (y + max(a + b * w + c * w * w, 0.0) / 2) * 42 / 214
        for i in range(42):
            for j in range(197):
                d = abs(j + 0.5 - u) % 197
                d = min(d, 197 - d)
                if d * d + (i + 0.5 - v) ** 2 <= r * r:
                    img[i, j] = True
    return img


def random_states(rng, n_states, n_obs, seam=False, nan_frac=0.15):
    w = rng.uniform(15, 240, (n_states, n_obs))
    x = rng.uniform(-785.5, 785.5, (n_states, n_obs))
    if seam:  # crowd the obstacles around the seam behind the robot and let them overlap
        x = np.where(rng.random((n_states, n_obs)) < 0.6, rng.uniform(-785.5, -700, x.shape), rng.uniform(700, 785.4, x.shape))
    y = 84.6 + 0.328 * w + rng.normal(0, 4, w.shape)
    s = np.stack([w, x, y], -1)
    s[rng.random((n_states, n_obs)) < nan_frac] = np.nan
    return s


def paint(start, end, shape):
    img = np.zeros(shape + (42, 197), bool)
    cnt = np.zeros(shape + (42, 197), int)
    for idx in np.ndindex(*shape):
        for i in range(42):
            for a, e in zip(start[idx + (i,)], end[idx + (i,)]):
                img[idx + (i, slice(a, e + 1))] = True
                cnt[idx + (i, slice(a, e + 1))] += 1
    return img, cnt


def test_draw_equals_the_per_pixel_loop():
    rng = np.random.default_rng(1)
    states = np.concatenate([random_states(rng, 6, 5), random_states(rng, 4, 5, seam=True)])
    imgs = draw(states, MAP)
    assert imgs.shape == (10, 42, 197) and imgs.dtype == bool
    for s, img in zip(states, imgs):
        np.testing.assert_array_equal(img, loop_image(s))
    assert imgs.any(axis=(1, 2)).all()


def test_straight_ahead_circle_by_hand():
    # w = 100: r = 100 * 197/1571 / 2 = 6.27 px around column 98.5; h-hat = 44.74, v = (110 + 22.37) * 42/214 = 25.98
    s = np.array([[100.0, 0.0, 110.0]])
    img = draw(s, MAP)
    cols = np.nonzero(img.any(axis=0))[0]
    rows = np.nonzero(img.any(axis=1))[0]
    assert cols[0] == 92 and cols[-1] == 104        # 98.5 -+ 6.27: centres 92.5 .. 104.5
    assert rows[0] == 20 and rows[-1] == 31         # 25.98 -+ 6.27: centres 20.5 .. 31.5
    np.testing.assert_array_equal(img, img[:, ::-1])  # symmetric about the middle column


def test_seam_circle_is_split_across_both_borders():
    # x = -785 is the panorama's leftmost column: the circle straddles the seam
    img = draw(np.array([[120.0, -785.0, 120.0]]), MAP)
    assert img[:, 0].any() and img[:, -1].any()
    assert not img[:, 20:177].any()
    # mirrored about the seam: x = -785 is column 0.5 px right of the border, so the circle's
    # centre is u = 0.5 * 197/1571 = 0.063 px; columns 0..k on the left and 197-k'.. on the right
    left = np.count_nonzero(img[:, :20])
    right = np.count_nonzero(img[:, 177:])
    assert abs(left - right) <= 42
    # the same obstacle moved by one turn of the panorama draws the same image
    np.testing.assert_array_equal(img, draw(np.array([[120.0, -785.0 + 1571, 120.0]]), MAP))


def test_absent_obstacles_and_shapes():
    s = np.full((3, 4, 3), np.nan)
    assert not draw(s, MAP).any()
    s[1, 2] = (80.0, 30.0, 112.0)
    one = draw(s[1], MAP)
    np.testing.assert_array_equal(draw(s, MAP)[1], one)
    np.testing.assert_array_equal(one, draw(s[1, 2:3], MAP))
    with pytest.raises(ValueError):
        draw(np.zeros((4, 2)), MAP)


@pytest.mark.parametrize("seam", [False, True])
def test_runs_paint_exactly_the_drawn_pixels_once(seam):
    rng = np.random.default_rng(7 + seam)
    states = random_states(rng, 40, 9, seam=seam)
    imgs = draw(states, MAP)
    start, end = row_spans(states, MAP)
    assert start.shape[:2] == (40, 42) and start.shape[2] <= 18
    img, cnt = paint(start, end, (40,))
    np.testing.assert_array_equal(img, imgs)
    assert cnt.max() == 1                              # overlaps merged: each pixel counted once
    assert (cnt.sum() == imgs.sum())


def test_runs_by_hand_two_circles_and_the_seam():
    # the straight-ahead circle of test_straight_ahead_circle_by_hand (row 25: columns 92..104)
    # and one centred on the seam (x = 785.5 -> u = 0), same size: row 25 holds 3 runs
    s = np.array([[100.0, 0.0, 110.0], [100.0, 785.5, 110.0]])
    start, end = row_spans(s, MAP)
    runs = sorted((int(a), int(e)) for a, e in zip(start[25], end[25]) if e >= a)
    # seam circle: columns whose centre is within 6.25 px of 0 (or of 197): 0..5 and 191..196
    assert runs == [(0, 5), (92, 104), (191, 196)]
    img, cnt = paint(start, end, ())
    np.testing.assert_array_equal(img, draw(s, MAP))
    assert not any(e >= a for a, e in zip(start[10], end[10]))


def test_huge_widths_fill_rows_around_the_panorama():
    # w beyond a half turn never comes from a real segment; circles wider than the image still wrap right
    s = np.array([[3000.0, 500.0, 120.0], [1700.0, -20.0, 90.0]])
    img = draw(s, MAP)
    np.testing.assert_array_equal(img, loop_image(s))
    np.testing.assert_array_equal(paint(*row_spans(s, MAP), ())[0], img)
    assert img.all(axis=1).sum() >= 1


def test_runs_on_integer_states_and_boundary_radii():
    # integer segment measurements, as perception gives them, where pixel centres can fall on a circle
    rng = np.random.default_rng(3)
    states = np.stack([rng.integers(10, 260, (300, 6)), rng.integers(-785, 786, (300, 6)),
                       rng.integers(85, 160, (300, 6))], -1).astype(float)
    img, _ = paint(*row_spans(states, MAP), (300,))
    np.testing.assert_array_equal(img, draw(states, MAP))


def test_span_dot_equals_image_dot_product():
    rng = np.random.default_rng(4)
    states = random_states(rng, 50, 8, seam=False)
    states[:25] = random_states(rng, 25, 8, seam=True)
    weights = rng.normal(size=(3, 42 * 197))
    start, end = row_spans(states, MAP)
    got = span_dot(start, end, row_prefix(weights, MAP))
    want = draw(states, MAP).reshape(50, -1).astype(float) @ weights.T
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-10)


def test_row_prefix_by_hand():
    w = np.zeros((1, 42, 197))
    w[0, 3, :4] = (1.0, 2.0, 3.0, 4.0)
    p = row_prefix(w, MAP)
    assert p.shape == (1, 42, 198)
    np.testing.assert_array_equal(p[0, 3, :6], (0, 1, 3, 6, 10, 10))
    assert not p[0, 2].any()


def test_mapping_array_round_trip_and_checks():
    m = BlobMapping((1.0, 0.5, -0.001), radius_scale=1.3)
    assert BlobMapping.from_array(m.to_array()) == m
    with pytest.raises(ValueError):
        BlobMapping.from_array(np.zeros(7))
    with pytest.raises(ValueError):
        BlobMapping((1.0, float("nan"), 0.0))
    with pytest.raises(ValueError):
        BlobMapping(H_OF_W, radius_scale=0.0)


def test_circles_sit_on_the_rendered_segments():
    """The camera calibration: a real segment's circle is as wide as the segment and centred on it."""
    from robot.config import load_config
    from robot.perception import Perception
    from robot.sim.omnicam import OmniCamera
    from robot.sim.world import Obstacle, Pose

    cfg = load_config()
    mapping = BlobMapping(cfg.im.blob_h_of_w, cfg.im.blob_radius_scale)
    cam = OmniCamera(cfg.camera.sim, cfg.camera.calibration, cfg.camera.width, cfg.camera.height,
                     cfg.world.obstacle_diameter_m, cfg.world.obstacle_height_m)
    perception = Perception(cfg)
    rng = np.random.default_rng(0)
    cx, cy = cfg.camera.sim.room_center_m
    seen = 0
    for d, bearing_deg in ((0.45, 0.0), (0.7, 40.0), (1.0, -100.0), (1.8, 170.0), (3.0, -30.0)):
        pose = Pose(cx, cy, 90.0)
        a = math.radians(90.0 + bearing_deg)
        segs = perception.segments(cam.render([Obstacle(cx + d * math.cos(a), cy + d * math.sin(a), "red")],
                                              pose, rng))
        assert len(segs) == 1
        g = segs[0]
        u, v, r = mapping.circles(np.array([[g["w"], g["x"], g["y"]]], float))
        sy = 42 / 214
        # centre row within 1 blob px of the segment's middle row, diameter = scaled width
        assert abs(v[0] - (g["y"] + g["h"] / 2) * sy) < 1.0, (d, g)
        assert 2 * r[0] == pytest.approx(g["w"] * 197 / 1571)
        seen += 1
    assert seen == 5
