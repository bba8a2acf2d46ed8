"""Frame-source details (robot/camera.py): the simulated camera draws each frame from the
generator it was given, so a seeded run renders the same frames; a video file that opens
but holds no frame is bad input (exit 2), not an ended replay."""
from types import SimpleNamespace as NS

import cv2
import numpy as np
import pytest

from robot.camera import SimCameraSource, VideoSource
from robot.config import Config
from robot.errors import BadInputError, CameraError
from robot.sim.omnicam import OmniCamera


def test_sim_source_draws_from_its_generator():
    cfg = Config()           # the lab camera: its light drifts frame by frame, so each source has its own
    world = NS(obstacles=(NS(x=0.3, y=1.2, color="red"),), true_pose=NS(x=0.0, y=0.0, theta_deg=90.0))
    a = SimCameraSource(world, OmniCamera.from_config(cfg), np.random.default_rng(11))
    b = SimCameraSource(world, OmniCamera.from_config(cfg), np.random.default_rng(11))
    fa = [a.read()[0] for _ in range(2)]
    fb = [b.read()[0] for _ in range(2)]
    assert all(np.array_equal(x, y) for x, y in zip(fa, fb))      # same seed, same frames
    assert not np.array_equal(fa[0], fa[1])                      # fresh noise every frame
    c = SimCameraSource(world, OmniCamera.from_config(cfg), np.random.default_rng(12))
    assert not np.array_equal(c.read()[0], fa[0])


def test_a_video_without_frames_is_bad_input_not_an_ended_replay(tmp_path):
    path = tmp_path / "empty.avi"
    cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), 25, (64, 48)).release()   # opens, no frame
    with VideoSource(path) as cam:
        with pytest.raises(BadInputError, match="empty.avi: no decodable frame") as e:
            cam.read()
        assert not isinstance(e.value, CameraError)
