"""The closed-form camera of the FM lab tools (tools/fm/camera.py) takes the panorama width
from the config; values by hand from w = 2K asin(R/d), K = pan_w / 2 pi."""
import dataclasses
import math

import pytest

from robot.config import Config


# --------------------------------------------------------------------------- the tools' geometry
def _cfg(pan_w: int) -> Config:
    cfg = Config()
    return dataclasses.replace(cfg, perception=dataclasses.replace(cfg.perception, pan_w=pan_w))


@pytest.mark.parametrize("pan_w", [1571, 628])
def test_closed_form_camera_takes_the_panorama_width_from_the_config(pan_w):
    from tools.fm.camera import Camera

    cam = Camera.from_config(_cfg(pan_w))
    k = pan_w / (2 * math.pi)
    w, h, x, y = cam.segment(1.0, 0.5)
    assert w == pytest.approx(2 * k * math.asin(0.2))           # 100.7 px at 1571
    assert x == pytest.approx(-0.5 * k)                          # 0.5 rad to the left: x < 0
    # the top row: below the rim's tangent at row 113.5 (docs/simulated-world.md Sect. 6), by at most 2
    assert 113.5 < y < 115.5
    assert cam.distance_at_width(2 * k * math.asin(0.2 / 1.7)) == pytest.approx(1.7)
    # behind the robot, x wraps into [-pan_w / 2, pan_w / 2)
    assert cam.segment(1.0, -math.pi)[2] == pytest.approx(-pan_w / 2)
