"""The simulated Pioneer a ``run`` drives when ``robot.port`` is ``sim://``: its world, and the link to it.

``supervisor.sim_link: pty`` (default) serves the simulated Pioneer (robot/sim/pioneer.py) on a
real pseudo-terminal in a background thread of this process (robot/sim/transports.py
:func:`serve_pty`): the supervisor opens ``/dev/pts/N`` with pyserial through the real driver,
byte for byte as it would open ``/dev/ttyUSB0``, while the rendered camera can see the same
world (the true pose).  ``inprocess`` uses the ``sim://`` pyserial URL instead
(robot/connect.py).  Either way the robot's clock runs ``supervisor.sim_time_scale`` times
faster than the wall, and the driver's timeouts are scaled to match.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from robot.config import project_path
from robot.supervisor.referee import RefereeWorld


def simulated_world(cfg, world_path, seed: int) -> RefereeWorld:
    """The RefereeWorld of the arrangement file (checked with the config's world sizes), noise from ``seed``."""
    from robot.sim.arrangement import load_arrangement

    arr = load_arrangement(project_path(world_path), cfg.world)
    return RefereeWorld(arr, cfg.world, cfg.sim, np.random.default_rng(seed))


class SimLink:
    """Opens connections to the simulated robot in ``world``; ``close()`` stops its server.

    ``open()`` -> robot.connect.Connection (a new driver each call; the robot stays the same).
    :attr:`sim_robot` is the robot.sim.pioneer.SimPioneer (its ``motors``, ``session``), under
    :attr:`lock`.
    """

    def __init__(self, cfg, world, mode: str | None = None, time_scale: float | None = None):
        from robot.sim.clock import ScaledClock, client_robot_config
        from robot.sim.pioneer import SimPioneer
        from robot.sim.transports import serve_pty

        self.cfg, self.world = cfg, world
        self.mode = mode or cfg.supervisor.sim_link
        self.time_scale = float(time_scale if time_scale is not None else cfg.supervisor.sim_time_scale)
        self.sim_cfg = dataclasses.replace(cfg.sim, time_scale=self.time_scale)
        self.server = None
        if self.mode == "pty":
            robot = SimPioneer(self.sim_cfg, body=world, clock=ScaledClock(self.time_scale))
            self.server = serve_pty(self.sim_cfg, robot=robot)
            self.port = self.server.path
            self.robot_cfg = client_robot_config(cfg.robot, self.time_scale)
        else:
            self.port = cfg.robot.port

    @property
    def sim_robot(self):
        return self.server.robot if self.server is not None else self._inproc().robot

    @property
    def lock(self):
        return self.server.lock if self.server is not None else self._inproc().lock

    def _inproc(self):
        from robot.connect import sim_robot_name
        from robot.sim import transports

        return transports.lookup(sim_robot_name(self.port))

    def open(self):
        from robot.connect import Connection, open_robot
        from robot.p2os.driver import Pioneer

        if self.server is None:
            return open_robot(self.cfg, self.port, world=self.world, time_scale=self.time_scale)
        return Connection(Pioneer(self.robot_cfg, port=self.port), self.port, world=self.world)

    def true_pose(self):
        with self.lock:
            return self.world.true_pose

    def close(self) -> None:
        if self.server is not None:
            self.server.stop()
            self.server = None
