"""The world's truth over a run (robot/supervisor/referee.py): through and collided, by hand."""
import numpy as np

from robot.config import load_config
from robot.sim.arrangement import load_arrangement
from robot.supervisor.referee import RefereeWorld, left_through
from tests.helpers.supervisor_rig import CORRIDOR, DEAD_END


def _arr(path):
    return load_arrangement(path, load_config().world)


def test_through_the_far_end_of_the_corridor_counts_back_out_does_not():
    arr = _arr(CORRIDOR)                                   # rows at x +-0.6, y 0.5..1.7, robot at (0, 0)
    ahead = [(0, y, 90) for y in np.arange(0, 2.01, 0.08)]
    assert left_through(arr, ahead) is True
    assert left_through(arr, ahead[:20]) is False          # stopped at y 1.52: still inside
    back = [(0, y, -90) for y in np.arange(0, -1.01, -0.08)]
    assert left_through(arr, back) is False                # out through the entrance


def test_out_through_the_side_of_a_dead_end_counts_as_through():
    arr = _arr(DEAD_END)
    # between the wall's obstacles at (-0.6, 1.1) and (-0.6, 1.7): across a non-entrance hull edge
    side = [(-x, 1.4, 180) for x in np.arange(0, 1.01, 0.08)]
    assert left_through(arr, side) is True


def test_contact_is_remembered():
    cfg = load_config()
    w = RefereeWorld(_arr(DEAD_END), cfg.world, cfg.sim, np.random.default_rng(0))
    for _ in range(40):                                    # 40 x 0.1 m of odometry straight at the back wall
        w.apply(0.1, 0.0)
    assert w.collided and w.blocked
    assert abs(w.min_clearance_m) < 1e-6
    w2 = RefereeWorld(_arr(DEAD_END), cfg.world, cfg.sim, np.random.default_rng(0))
    w2.apply(0.1, 0.0)
    assert not w2.collided and w2.min_clearance_m > 0.1
