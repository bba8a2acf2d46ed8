"""Simulated time for the in-process Pioneer: a clock that runs ``time_scale`` times faster than the wall.

The simulated Pioneer (robot/sim/pioneer.py) takes its time from a ``clock`` callable; its
kinematics, SIP cycle and watchdog all run in that time.  Handing it a :class:`ScaledClock`
with ``time_scale`` 10 makes one simulated second pass in 0.1 wall-clock second: a MOVE of
100 mm that takes ~1.5 s on the robot is done in ~0.15 s, with the same odometry, the same
SIPs and the same stopped-cycle count (everything the robot does is counted in simulated
seconds; nothing it computes depends on the wall clock).

The client, though, measures its timeouts on the wall clock: a driver talking to a scaled
robot must send its keep-alive ``time_scale`` times more often (else the robot's watchdog,
2 simulated seconds, would expire between pulses) and may expect SIPs and motions that much
sooner.  :func:`client_robot_config` scales the driver's section of the config accordingly.
"""
from __future__ import annotations

import dataclasses
import time

LINK_TIMEOUT_FLOOR_S = 0.5     # wall-clock s: never declare the link lost sooner (thread scheduling jitter)
MOTION_TIMEOUT_FLOOR_S = 1.0   # wall-clock s: never give up on a motion sooner


class ScaledClock:
    """``clock()`` -> simulated seconds: ``time.monotonic()`` x ``time_scale`` (monotonic, arbitrary origin).

    ``time_scale`` : simulated seconds per wall-clock second (> 0; 1 = real time).
    Transports read ``time_scale`` to turn a simulated wait into a wall-clock sleep.
    """

    def __init__(self, time_scale: float = 1.0, wall=time.monotonic):
        if not time_scale > 0:
            raise ValueError(f"time_scale must be > 0, got {time_scale!r}")
        self.time_scale = float(time_scale)
        self._wall = wall

    def __call__(self) -> float:
        return self._wall() * self.time_scale


def client_robot_config(robot_cfg, time_scale: float):
    """The driver config (robot.config.RobotConfig) for a robot whose clock runs ``time_scale`` x faster.

    keepalive_s, link_timeout_s, motion_timeout_s and the reconnection back-offs are divided
    by ``time_scale`` (the link and motion timeouts not below LINK_TIMEOUT_FLOOR_S and
    MOTION_TIMEOUT_FLOOR_S wall-clock seconds, so that a busy process is not mistaken for a
    dead robot); the SYNC wait stays (the robot answers a SYNC at once, whatever its clock).
    ``time_scale`` 1 returns ``robot_cfg`` itself.
    The result is built with dataclasses.replace and is not re-validated: the scaled values
    may lie below the config file's minimums, which are meant for real time.
    """
    k = float(time_scale)
    if k == 1.0:
        return robot_cfg
    return dataclasses.replace(
        robot_cfg,
        keepalive_s=robot_cfg.keepalive_s / k,
        link_timeout_s=max(robot_cfg.link_timeout_s / k, min(LINK_TIMEOUT_FLOOR_S, robot_cfg.link_timeout_s)),
        motion_timeout_s=max(robot_cfg.motion_timeout_s / k,
                             min(MOTION_TIMEOUT_FLOOR_S, robot_cfg.motion_timeout_s)),
        reconnect_initial_s=robot_cfg.reconnect_initial_s / k,
        reconnect_max_s=robot_cfg.reconnect_max_s / k,
    )
