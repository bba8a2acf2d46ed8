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


# --------------------------------------------------------------------------- hand-placed starts (issue 22)
def _u(robot, back=(-0.55, 0.0, 0.55)):
    """The U of tests/sim/test_groundtruth.py: walls x = +-1.1 (y 0..2.4, gaps 0.2 m), back row y = 2.4,
    the mouth y = 0 (1.8 m open); back=(-0.65, 0.65) opens a 0.90 m far gap."""
    from robot.sim.arrangement import Arrangement, Obstacle, Pose

    wall = (0.0, 0.6, 1.2, 1.8, 2.4)
    pts = [(-1.1, y) for y in wall] + [(x, 2.4) for x in back] + [(1.1, y) for y in wall]
    return Arrangement("hand", None, Pose(*robot), tuple(Obstacle(x, y, "red") for x, y in pts))


def _line(a, b, step=0.05):
    """Points from a to b (x, y, theta toward b), about step m apart."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    n = max(int(np.ceil(np.hypot(*(b - a)) / step)), 1)
    th = np.degrees(np.arctan2(*(b - a)[::-1]))
    return [(*(a + (b - a) * k / n), th) for k in range(n + 1)]


def test_start_inside_the_mouth_off_axis_through_the_far_gap_counts_back_out_does_not():
    for theta in (75.0, 105.0):
        arr = _u((0.0, 0.5, theta), back=(-0.65, 0.65))
        assert left_through(arr, _line((0, 0.5), (0, 3.0))) is True             # out through the far gap
        assert left_through(arr, _line((0, 0.5), (0.3, -1.0))) is False        # back out of the mouth
        # in towards the back, turned about, out of the mouth: still the entrance
        assert left_through(arr, _line((0, 0.5), (0, 1.8)) + _line((0, 1.8), (-0.2, -0.8))) is False


def test_start_inside_near_a_side_wall_leaving_by_the_mouth_behind_is_not_through():
    # 0.65 m from the left wall's line, 1.2 m from the mouth: the mouth behind the robot is the entrance
    arr = _u((-0.45, 1.2, 90.0))
    assert left_through(arr, _line((-0.45, 1.2), (-0.3, -1.0))) is False


def test_start_well_before_the_mouth():
    for x, theta in ((0.0, 90.0), (0.1, 75.0), (-0.1, 105.0)):
        arr = _u((x, -1.0, theta), back=(-0.65, 0.65))
        assert left_through(arr, _line((x, -1.0), (0, 3.0))) is True             # in and through the far gap
        assert left_through(arr, _line((x, -1.0), (0, 1.0)) + _line((0, 1.0), (x, -1.5))) is False  # in, back out
        assert left_through(arr, _line((x, -1.0), (x, -2.0))) is False           # backed away at once
