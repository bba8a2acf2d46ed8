"""Referee and frame-source details: the distance to a hull edge is to the SEGMENT, not its
line (robot/sim/groundtruth.py); the simulated camera draws each frame from the generator it
was given, so a seeded run renders the same frames (robot/camera.py)."""
from types import SimpleNamespace as NS

import numpy as np
import pytest

from robot.camera import SimCameraSource
from robot.config import Config
from robot.sim.groundtruth import _seg_dist
from robot.sim.omnicam import OmniCamera


def test_distance_to_a_segment_by_hand():
    a, b = np.array([0.0, 0.0]), np.array([1.0, 0.0])
    px, py = np.array([0.5, 2.0, -3.0, 0.3]), np.array([0.4, 1.0, -4.0, 0.0])
    # above the middle: 0.4; beyond b: hypot(1, 1); before a: hypot(3, 4) = 5; on it: 0
    np.testing.assert_allclose(_seg_dist(a, b, px, py), [0.4, 2 ** 0.5, 5.0, 0.0])


def test_sim_source_draws_from_its_generator():
    cfg = Config()
    cam = OmniCamera(cfg.camera.sim, cfg.camera.calibration)
    world = NS(obstacles=(NS(x=0.3, y=1.2, color="red"),), true_pose=NS(x=0.0, y=0.0, theta_deg=90.0))
    a = SimCameraSource(world, cam, np.random.default_rng(11))
    b = SimCameraSource(world, cam, np.random.default_rng(11))
    fa = [a.read()[0] for _ in range(2)]
    fb = [b.read()[0] for _ in range(2)]
    assert all(np.array_equal(x, y) for x, y in zip(fa, fb))      # same seed, same frames
    assert not np.array_equal(fa[0], fa[1])                      # fresh noise every frame
    c = SimCameraSource(world, cam, np.random.default_rng(12))
    assert not np.array_equal(c.read()[0], fa[0])
