"""The Body seam: how the simulated Pioneer's kinematics moves something in a world.

The simulated Pioneer (robot/sim/pioneer.py) integrates its odometry tick by tick and hands
each tick's increments to a :class:`Body`.  The world (robot/sim/world.py) implements it:
it moves the TRUE pose by the executed motion (which differs from odometry, paper
Sect. 3.2.1) and reports contact with an obstacle, which the simulator turns into stall bits.
:class:`FreeBody` is the body of a robot in no world: it executes nothing and is never blocked.
"""
from __future__ import annotations

from typing import Protocol


class Body(Protocol):
    def begin_motion(self) -> None: ...   # a new motion command started: draw this motion's execution noise

    def apply(self, d_forward_m: float, d_theta_deg: float) -> bool: ...
    # odometry increments of one kinematics tick (robot frame: forward distance in m, + = ahead;
    # CCW turn in degrees); moves the true pose by the EXECUTED motion; returns True when the
    # robot is blocked by contact (then the true pose does not penetrate the obstacle and the
    # simulator reports a stall)


class FreeBody:
    """No world: executes nothing, never blocked."""

    def begin_motion(self) -> None:
        """Nothing to draw."""

    def apply(self, d_forward_m: float, d_theta_deg: float) -> bool:
        """Ignore the increments; never blocked."""
        return False
