"""The scaled clock (robot/sim/clock.py): simulated seconds = wall seconds x time_scale, and the
driver's timeouts divided by the scale, not below their floors; every figure worked out by hand."""
import dataclasses
import math
import time

import pytest

from robot.config import RobotConfig
from robot.sim.clock import ScaledClock, client_robot_config


class Wall:
    """A wall clock the test sets by hand."""

    def __init__(self, t: float):
        self.t = t

    def __call__(self) -> float:
        return self.t


def test_scaled_clock_is_wall_times_scale():
    wall = Wall(12.5)
    clock = ScaledClock(10, wall=wall)
    assert clock() == pytest.approx(125.0)
    wall.t += 0.1                                   # 0.1 wall s at 10x: one simulated second
    assert clock() == pytest.approx(126.0)
    half = ScaledClock(0.5, wall=wall)              # slower than the wall also works
    assert half() == pytest.approx(6.3)
    assert clock.time_scale == 10.0 and isinstance(clock.time_scale, float)


def test_real_time_scale_follows_the_monotonic_clock():
    clock = ScaledClock(3.0)
    before = time.monotonic()
    t = clock()
    after = time.monotonic()
    assert 3.0 * before <= t <= 3.0 * after


@pytest.mark.parametrize("bad", [0, -1.0, math.nan])
def test_time_scale_must_be_positive(bad):
    with pytest.raises(ValueError, match="time_scale must be > 0"):
        ScaledClock(bad)


def test_client_config_at_10x_by_hand():
    cfg = RobotConfig()          # keepalive 0.5, link 2.0, motion 10.0, reconnect 0.5 .. 8.0, sync 1.0 s
    c = client_robot_config(cfg, 10)
    assert c.keepalive_s == pytest.approx(0.05)             # 0.5 / 10
    assert c.link_timeout_s == pytest.approx(0.5)           # 2.0 / 10 = 0.2, held at the 0.5 s floor
    assert c.motion_timeout_s == pytest.approx(1.0)         # 10 / 10 = 1.0, exactly the floor
    assert c.reconnect_initial_s == pytest.approx(0.05)     # 0.5 / 10
    assert c.reconnect_max_s == pytest.approx(0.8)          # 8.0 / 10
    assert c.sync_timeout_s == cfg.sync_timeout_s           # a SYNC is answered at once: unscaled
    assert c.trans_speed_mm_s == cfg.trans_speed_mm_s       # not a time: untouched


def test_client_config_at_4x_above_the_floors():
    cfg = dataclasses.replace(RobotConfig(), link_timeout_s=6.0, motion_timeout_s=20.0)
    c = client_robot_config(cfg, 4)
    assert c.link_timeout_s == pytest.approx(1.5)           # 6 / 4, above the floor: divided
    assert c.motion_timeout_s == pytest.approx(5.0)         # 20 / 4
    assert c.keepalive_s == pytest.approx(0.125)            # 0.5 / 4


def test_the_floor_never_raises_a_timeout_above_its_configured_value():
    cfg = dataclasses.replace(RobotConfig(), link_timeout_s=0.3, motion_timeout_s=0.6)
    c = client_robot_config(cfg, 10)
    assert c.link_timeout_s == pytest.approx(0.3)           # floor min(0.5, 0.3) = 0.3 > 0.03
    assert c.motion_timeout_s == pytest.approx(0.6)         # floor min(1.0, 0.6) = 0.6 > 0.06


def test_real_time_returns_the_config_itself():
    cfg = RobotConfig()
    assert client_robot_config(cfg, 1) is cfg
    assert client_robot_config(cfg, 1.0) is cfg
