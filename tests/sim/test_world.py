"""The simulated world: executed motion vs odometry, contact (arrangement files: test_arrangement.py)."""
import math
from dataclasses import replace

import numpy as np
import pytest

from robot.sim.body import Body, FreeBody
from robot.sim.arrangement import Arrangement, Obstacle, Pose
from robot.sim.world import World
from tests.helpers.clean import clean_config

CFG = clean_config()


def empty(robot=(0.0, 0.0, 90.0)):
    return Arrangement("empty", None, Pose(*robot), ())


def world(arr, rng, **sim):
    return World(arr, CFG.world, replace(CFG.sim, **sim), rng)


def drive(w, odo_m, ticks=10):
    """One motion command of odo_m metres odometry, in ``ticks`` equal kinematics ticks."""
    w.begin_motion()
    blocked = False
    for _ in range(ticks):
        blocked |= w.apply(odo_m / ticks, 0.0)
    return blocked


def turn(w, odo_deg, ticks=10):
    w.begin_motion()
    for _ in range(ticks):
        w.apply(0.0, odo_deg / ticks)


def test_world_and_free_body_follow_the_body_protocol(rng):
    for b in (world(empty(), rng), FreeBody()):
        b.begin_motion()
        assert b.apply(0.1, 0.0) is False
    assert isinstance(Body, type)


def test_forward_executes_077_of_odometry_within_noise(rng):
    w = world(empty(), rng)
    n = 400
    ys = []
    for _ in range(n):
        y0 = w.true_pose.y
        drive(w, 0.10)
        ys.append(w.true_pose.y - y0)
    steps = np.array(ys)
    # heading 90 deg: the whole step goes along +y; mean 0.077 m, s.d. 0.03 x 0.077 (config noise)
    assert abs(w.true_pose.x) < 1e-9
    assert np.mean(steps) == pytest.approx(0.077, abs=4 * 0.0023 / math.sqrt(n))
    assert np.std(steps) == pytest.approx(0.03 * 0.077, rel=0.2)


def test_noise_is_drawn_once_per_motion(rng):
    w = world(empty(), rng)
    w.begin_motion()
    y = []
    for _ in range(5):
        y0 = w.true_pose.y
        w.apply(0.02, 0.0)
        y.append(w.true_pose.y - y0)
    assert np.allclose(y, y[0])          # same executed fraction for every tick of one motion


def test_turn_15_executes_137(rng):
    w = world(empty(), rng, turn_noise=0.0)
    turn(w, 15.0)
    assert w.true_pose.theta_deg == pytest.approx(90 + 13.7, abs=0.01)
    turn(w, -15.0)
    assert w.true_pose.theta_deg == pytest.approx(90.0, abs=1e-9)
    assert w.true_pose[:2] == pytest.approx((0.0, 0.0))   # rotation about the centre


def test_turn_noise_mean(rng):
    w = world(empty(), rng)
    total = 0.0
    for _ in range(200):
        th0 = w.true_pose.theta_deg
        turn(w, 15.0)
        total += (w.true_pose.theta_deg - th0) % 360.0
    assert total / 200 == pytest.approx(13.7, abs=0.05)


def test_forward_follows_heading(rng):
    w = world(empty((1.0, 2.0, 0.0)), rng, forward_noise=0.0)
    drive(w, 1.0)
    assert w.true_pose[:2] == pytest.approx((1.77, 2.0))
    w.reset(Pose(0.0, 0.0, 225.0))
    drive(w, -1.0)      # backwards at heading 225: towards +x, +y
    assert w.true_pose[:2] == pytest.approx((0.77 / math.sqrt(2), 0.77 / math.sqrt(2)))


def test_blocked_at_contact_without_penetration(rng):
    # obstacle centre 1.0 m ahead: contact when the centres are 0.25 + 0.20 = 0.45 m apart,
    # i.e. after 0.55 m of true travel
    arr = Arrangement("one", None, Pose(0, 0, 90), (Obstacle(0.0, 1.0, "red"),))
    w = world(arr, rng, forward_noise=0.0)
    blocked = [drive(w, 0.1) for _ in range(12)]
    first = blocked.index(True)
    assert not any(blocked[:first])
    assert first == int(0.55 // 0.077)          # 7 full steps fit (0.539 m), the 8th hits
    assert w.true_pose.y == pytest.approx(0.55, abs=1e-6)
    assert w.true_pose.y <= 0.55
    assert all(blocked[first:])                  # pushing on stays blocked, never passes
    # turning in contact is free; driving away again is free
    turn(w, 180.0 / 0.9133)
    assert not drive(w, 0.1)
    assert w.true_pose.y < 0.55


def test_grazing_obstacle_is_not_contact(rng):
    # an obstacle 0.46 m to the side of the path never touches the 0.45 m contact distance
    arr = Arrangement("side", None, Pose(0, 0, 90), (Obstacle(0.46, 1.0, "red"),))
    w = world(arr, rng)
    assert not any(drive(w, 0.1) for _ in range(30))
    arr = Arrangement("side", None, Pose(0, 0, 90), (Obstacle(0.44, 1.0, "red"),))
    w = world(arr, rng)
    assert any(drive(w, 0.1) for _ in range(30))
    d = math.hypot(w.true_pose.x - 0.44, w.true_pose.y - 1.0)
    assert d >= 0.45 - 1e-9 and d == pytest.approx(0.45, abs=1e-6)


def test_reset_and_set_arrangement(rng):
    arr = Arrangement("one", None, Pose(0.5, 0.5, 0.0), (Obstacle(0.0, 1.0, "red"),))
    w = world(empty(), rng)
    w.set_arrangement(arr)
    assert w.true_pose == Pose(0.5, 0.5, 0.0) and w.obstacles == arr.obstacles
    w.reset(Pose(2.0, 2.0, 45.0))
    assert w.true_pose == Pose(2.0, 2.0, 45.0)
    with pytest.raises(ValueError):
        w.reset(Pose(0.0, 0.7, 90.0))


def test_same_seed_same_motion():
    poses = []
    for _ in range(2):
        w = world(empty(), np.random.default_rng(7))
        for _ in range(20):
            drive(w, 0.1)
            turn(w, 15)
        poses.append(w.true_pose)
    assert poses[0] == poses[1]


def test_reseed_makes_the_execution_noise_that_of_the_new_generator():
    """After reseed(Generator(7)) a world executes as one built with Generator(7), whatever it drew before."""
    arr = empty()
    a = world(arr, np.random.default_rng(1))
    drive(a, 0.1)                                  # draws from the first generator
    a.reset()
    a.reseed(np.random.default_rng(7))
    b = world(arr, np.random.default_rng(7))
    for w in (a, b):
        drive(w, 0.1)
        drive(w, 0.1)
    assert a.true_pose == b.true_pose
    c = world(arr, np.random.default_rng(8))
    drive(c, 0.1)
    drive(c, 0.1)
    assert c.true_pose != b.true_pose
