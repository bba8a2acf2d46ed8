"""Referee details (robot/sim/groundtruth.py): the distance to a hull edge is to the SEGMENT,
not to its line (the entrance is the nearest edge; an exit must be near a real edge)."""
import numpy as np

from robot.sim.groundtruth import _seg_dist


def test_distance_to_a_segment_by_hand():
    a, b = np.array([0.0, 0.0]), np.array([1.0, 0.0])
    px, py = np.array([0.5, 2.0, -3.0, 0.3]), np.array([0.4, 1.0, -4.0, 0.0])
    # above the middle: 0.4; beyond b: hypot(1, 1); before a: hypot(3, 4) = 5; on it: 0
    np.testing.assert_allclose(_seg_dist(a, b, px, py), [0.4, 2 ** 0.5, 5.0, 0.0])
