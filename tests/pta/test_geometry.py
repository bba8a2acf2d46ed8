"""pta.geometry: the width/bearing <-> distance/direction relations, checked by hand and
against the rendered camera."""
import math

import numpy as np
import pytest

from pta import geometry as g

K = 1571 / (2 * math.pi)  # 250.0324 px/rad, computed here, not taken from the module


def test_px_per_rad_is_pan_w_over_two_pi():
    assert g.px_per_rad(1571) == pytest.approx(250.0324, abs=1e-4)
    assert g.px_per_rad(628) == pytest.approx(628 / (2 * math.pi))


@pytest.mark.parametrize("d", [0.25, 0.45, 1.0, 2.0, 4.0])
def test_width_by_hand_and_back(d):
    # an obstacle of radius 0.2 m at d spans 2 asin(0.2 / d) rad
    want = 2 * K * math.asin(0.2 / d)
    assert g.width_at(d, 0.2) == pytest.approx(want, rel=1e-12)
    assert g.distance_at(want, 0.2) == pytest.approx(d, rel=1e-9)
    # the offset shifts the width, not the distance
    assert g.width_at(d, 0.2, w_offset=3.0) == pytest.approx(want + 3.0, rel=1e-12)
    assert g.distance_at(want + 3.0, 0.2, w_offset=3.0) == pytest.approx(d, rel=1e-9)


def test_width_saturates_inside_the_body_and_distance_clips():
    assert g.width_at(0.1, 0.2) == pytest.approx(K * math.pi)
    assert g.distance_at(2000.0, 0.2) == pytest.approx(0.2)            # past the half turn: touching
    assert g.distance_at(0.0, 0.2) == pytest.approx(0.2 / math.sin(1e-6))  # no width: very far


def test_bearing_sign_convention():
    # docs/design.md: x positive to the robot's right; alpha positive to its left
    assert g.x_of_bearing(math.pi / 2) == pytest.approx(-K * math.pi / 2)      # left
    assert g.x_of_bearing(-math.pi / 2) == pytest.approx(K * math.pi / 2)      # right
    assert g.bearing_of_x(100.0) == pytest.approx(-100.0 / K)
    # behind the robot the seam: both sides wrap into [-785.5, 785.5)
    assert -785.5 <= float(g.x_of_bearing(math.pi)) < 785.5
    assert float(g.x_of_bearing(math.pi - 1e-3)) == pytest.approx(-785.5 + 1e-3 * K, abs=1e-6)


def test_x_of_world_frame():
    # robot heading 90 deg (looking along +y): +x in the world is on its right
    assert g.x_of_world(1.0, 0.0, 90.0) == pytest.approx(K * math.pi / 2)
    assert g.x_of_world(0.0, 1.0, 90.0) == pytest.approx(0.0)
    assert g.x_of_world(-1.0, 0.0, 90.0) == pytest.approx(-K * math.pi / 2)
    # heading 0 (looking along +x): +y is on its left
    assert g.x_of_world(0.0, 1.0, 0.0) == pytest.approx(-K * math.pi / 2)


def test_robot_frame_round_trip():
    rng = np.random.default_rng(3)
    d = rng.uniform(0.3, 4.0, 50)
    a = rng.uniform(-math.pi, math.pi, 50)
    w, x = g.width_at(d, 0.2), g.x_of_bearing(a)
    p = g.robot_frame_xy(w, x, 0.2)
    np.testing.assert_allclose(p[:, 0], d * np.cos(a), atol=1e-9)
    np.testing.assert_allclose(p[:, 1], d * np.sin(a), atol=1e-9)


def test_wrap_x_range_and_scalar_twin():
    xs = np.array([-2000.0, -785.5, -785.49, 0.0, 785.49, 785.5, 786.0, 3000.0])
    got = g.wrap_x(xs)
    assert np.all(got >= -785.5) and np.all(got < 785.5)
    np.testing.assert_allclose(np.mod(got - xs, 1571), 0, atol=1e-9)
    for v, gv in zip(xs, got):
        assert g.wrap_x_one(float(v)) == pytest.approx(float(gv), abs=1e-9)


def test_relations_match_the_rendered_camera():
    """The renderer ray-casts the mirror; perception measures its segments: the geometry
    module must predict the measured bearing, and the width within the blur's few px."""
    from robot.config import load_config
    from robot.perception import Perception
    from robot.sim.omnicam import OmniCamera
    from robot.sim.arrangement import Obstacle, Pose

    cfg = load_config()
    cam = OmniCamera.from_config(cfg)
    pose = Pose(0.0, 1.5, 90.0)
    spots = [(1.0, 0.3), (2.0, -1.2), (1.5, 2.5)]   # (distance m, bearing rad, + = left)
    obs = [Obstacle(pose.x + d * math.cos(math.pi / 2 + a), pose.y + d * math.sin(math.pi / 2 + a), col)
           for (d, a), col in zip(spots, ("red", "green", "yellow"))]
    segs = Perception(cfg).segments(cam.render(obs, pose, np.random.default_rng(0)))
    assert len(segs) == 3
    by_color = {s["color"]: s for s in segs}
    for (d, a), col in zip(spots, ("red", "green", "yellow")):
        s = by_color[col]
        assert abs(float(g.wrap_x(s["x"] - g.x_of_bearing(a)))) < 2.0
        assert s["w"] == pytest.approx(float(g.width_at(d, 0.2)), abs=4.0)
        assert float(g.distance_at(s["w"], 0.2)) == pytest.approx(d, rel=0.05)


def test_wrap_angle_by_hand():
    assert float(g.wrap_angle(3 * math.pi / 2)) == pytest.approx(-math.pi / 2)
    assert float(g.wrap_angle(-3 * math.pi / 2)) == pytest.approx(math.pi / 2)
    assert float(g.wrap_angle(math.pi)) == pytest.approx(-math.pi)          # [-pi, pi): pi goes to -pi
    assert float(g.wrap_angle(0.25 + 4 * math.pi)) == pytest.approx(0.25)


def test_unoccluded_fraction_by_hand():
    # near: d = 1 m, half extent asin(0.2) = 0.2014 rad; far: d = 2 m, half extent asin(0.1) = 0.1002
    near, far = math.asin(0.2), math.asin(0.1)
    # the far one straight behind the near one: hidden; the near one is never hidden by a farther one
    assert list(g.unoccluded_fraction([1.0, 2.0], [0.0, 0.0], 0.2)) == [1.0, 0.0]
    # far centre on the near one's edge: [edge - 0.1002, edge + 0.1002] half behind it
    v = g.unoccluded_fraction([1.0, 2.0], [0.0, near], 0.2)
    assert v[0] == 1.0 and v[1] == pytest.approx(0.5, abs=2 / 400)
    # clear of each other by 0.01 rad: both fully visible
    assert list(g.unoccluded_fraction([1.0, 2.0], [0.0, near + far + 0.01], 0.2)) == [1.0, 1.0]
    # across the seam behind the robot: bearings pi - 0.01 and -pi + 0.01 are 0.02 rad apart
    assert list(g.unoccluded_fraction([1.0, 2.0], [math.pi - 0.01, -math.pi + 0.01], 0.2)) == [1.0, 0.0]
    # at the same distance neither hides the other
    assert list(g.unoccluded_fraction([1.5, 1.5], [0.0, 0.05], 0.2)) == [1.0, 1.0]
    # three: the middle distance one is hidden on one side only, by the nearest (a quarter of it)
    v = g.unoccluded_fraction([1.0, 2.0, 3.0], [0.0, near + far / 2, -2.0], 0.2)
    assert v[1] == pytest.approx(0.75, abs=2 / 400) and v[2] == 1.0


def test_scalar_wrap_on_the_boundary():
    assert g.wrap_x_one(785.5) == -785.5 and g.wrap_x_one(-785.5) == -785.5
    assert g.wrap_x_one(785.4) == pytest.approx(785.4) and g.wrap_x_one(1571.0 + 10.0) == pytest.approx(10.0)
    assert g.wrap_x(np.array([785.5]))[0] == -785.5
