"""Where a collection happens: the simulated world (sim://) or a real robot an operator sets up.

:func:`open_stage` opens the robot through the edge (robot/connect.py :func:`open_robot`) and
the camera, and returns a stage that puts each set-up in front of the robot:

* :class:`SimStage` (robot.port ``sim://[NAME]``): places the set-up in the world itself
  (World.set_arrangement), lifts the robot off its last contact, and gives the world and the
  rendered camera the sequence's noise Generators; the in-process simulated Pioneer drives
  with its clock ``collect_fm.time_scale`` times faster than the wall (robot/sim/clock.py),
  and the rendered camera looks from the world's true pose;
* :class:`RealStage` (any other port): the operator is told where to put each obstacle
  (colour, distance, bearing from the set-up file) and presses Enter; the camera is
  ``camera.source`` and the true pose is unknown.
"""
from __future__ import annotations

import dataclasses
import math
import sys
from pathlib import Path
from typing import Callable

import numpy as np

from robot.config import Config, project_path
from robot.errors import BadInputError


def load_set_ups(folder: str | Path, cfg: Config, named: str) -> list:
    """The set-ups of a folder, sorted by file name: list of (path, Arrangement), checked with ``cfg.world``.

    named : where the folder came from, for the message (``--world-set`` or the config key).
    """
    from robot.sim.arrangement import load_arrangement

    folder = project_path(folder)
    if not folder.is_dir():
        raise BadInputError(f"{folder}: set-up folder not found ({named})")
    files = sorted(folder.glob("*.yaml"))
    if not files:
        raise BadInputError(f"{folder}: no set-up files (*.yaml) in this folder")
    return [(p, load_arrangement(p, cfg.world)) for p in files]


def operator_instructions(arr, index: int) -> str:
    """What the operator must do before sequence ``index``: each obstacle's colour, distance
    and bearing from the robot (the set-up's start pose), in the robot's own terms."""
    r = arr.robot
    lines = [f"sequence {index}: set-up {arr.name} -- place {len(arr.obstacles)} obstacle(s) around the robot:"]
    for k, o in enumerate(arr.obstacles, 1):
        dx, dy = o.x - r.x, o.y - r.y
        dist = math.hypot(dx, dy)
        bearing = (math.degrees(math.atan2(dy, dx)) - r.theta_deg + 180.0) % 360.0 - 180.0   # + = CCW = left
        side = "straight ahead" if abs(bearing) < 0.5 else \
            f"{abs(bearing):.0f} deg to the {'LEFT' if bearing > 0 else 'RIGHT'} of straight ahead"
        lines.append(f"  {k}. {o.color:6s} centre {dist:.2f} m from the robot's centre, {side}")
    return "\n".join(lines)


def ask_operator(text: str) -> None:
    """The default operator: print the instructions and wait for Enter on stdin."""
    print(text, file=sys.stderr, flush=True)
    input("press Enter when the obstacles are in place (Ctrl-C to stop) ")


class _Stage:
    """The robot (``robot``, a connected robot.p2os.driver.Pioneer) and the camera (``camera``); closes both."""

    real: bool

    def __init__(self, conn, camera):
        self.conn, self.camera = conn, camera

    @property
    def robot(self):
        return self.conn.robot

    def close(self) -> None:
        try:
            self.camera.close()
        finally:
            self.conn.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class SimStage(_Stage):
    """The simulated world behind an in-process robot: places set-ups, knows the true pose.

    reseed : give the world each sequence's execution-noise Generator (a world built by the
    collection; a world handed in by the caller keeps its own).
    """

    real = False

    def __init__(self, conn, camera, world, reseed: bool):
        super().__init__(conn, camera)
        self.world, self.reseed = world, reseed

    def place(self, arr, index: int, world_rng: np.random.Generator, camera_rng: np.random.Generator,
              first_frame: int = 0) -> None:
        """Put set-up ``arr`` in the world, the robot at its start; the sequence's noise from the Generators.

        first_frame : the rendered camera's frame number at the sequence's first frame.  The lab camera's light
        drifts and its capture jitters by frame number, so a sequence's frames depend on it; set from the
        sequence's index, a resumed collection renders what an uninterrupted one would.
        """
        server = self.conn.sim
        with server.lock:           # the robot thread must not move the body meanwhile
            self.world.set_arrangement(arr)
            server.clear_contact()                     # the robot was lifted off the last contact
            if self.reseed:
                self.world.reseed(world_rng)           # this sequence's execution noise
        self.camera.rng = camera_rng
        omnicam = getattr(self.camera, "omnicam", None)        # None: camera.source is not the rendered camera
        if omnicam is not None:
            omnicam.frame_index = int(first_frame)

    def true_pose(self) -> tuple[float, float, float]:
        """The world's true pose (x m, y m, theta deg)."""
        with self.conn.sim.lock:
            p = self.world.true_pose
        return (p.x, p.y, p.theta_deg)


class RealStage(_Stage):
    """A real robot: the operator places each set-up; the true pose is unknown."""

    real = True

    def __init__(self, conn, camera, operator: Callable[[str], None]):
        super().__init__(conn, camera)
        self.operator = operator

    def place(self, arr, index: int, world_rng, camera_rng, first_frame: int = 0) -> None:
        """Tell the operator where the obstacles of ``arr`` go; returns once they are in place."""
        self.operator(operator_instructions(arr, index))

    def true_pose(self):
        return None


def open_stage(cfg: Config, first_arr, world=None, operator: Callable[[str], None] | None = None,
               time_scale: float | None = None):
    """The stage of ``cfg.robot.port``, robot connected and camera open (a context manager).

    first_arr : the first set-up (the world built here starts in it).
    world : simulated port only: a robot.sim.world.World to drive in (default: one built here,
        whose execution noise is then reseeded per sequence by :meth:`SimStage.place`).
    operator : real robot only (default :func:`ask_operator`).
    time_scale : simulated port only: the clock speed-up (default ``collect_fm.time_scale``;
        the IM collection passes ``collect_im.time_scale``).
    """
    from robot.camera import open_camera
    from robot.connect import open_robot, sim_robot_name

    if sim_robot_name(cfg.robot.port) is None:
        conn = open_robot(cfg, world=world)        # a world with a real port: BadInputError
        try:
            camera = open_camera(cfg)
        except BaseException:
            conn.close()
            raise
        return RealStage(conn, camera, operator or ask_operator)
    from robot.sim.world import World

    reseed = world is None
    if world is None:
        world = World(first_arr, cfg.world, cfg.sim, np.random.default_rng(0))   # reseeded for every sequence
    conn = open_robot(cfg, world=world, time_scale=cfg.collect_fm.time_scale if time_scale is None else time_scale)
    try:
        camera = open_camera(dataclasses.replace(cfg, camera=dataclasses.replace(cfg.camera, source="sim")),
                             world=world, rng=np.random.default_rng(0))
    except BaseException:
        conn.close()
        raise
    return SimStage(conn, camera, world, reseed)
