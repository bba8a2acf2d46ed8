"""robot/collect/walk.py: executing a move in a collection (the rest of walk.py is still tested in
tests/test_collect.py, which moves here after the current merges)."""
from types import SimpleNamespace

import pytest

from pta.moves import Move
from robot.collect.walk import execute_or_stall
from robot.config import load_config
from robot.errors import RobotMotionError


class Robot:
    """A driver stand-in: records the commands; raises like the driver when told to stall."""

    def __init__(self, stall=False, e_stop=False):
        self.calls, self.stall = [], stall
        self.state = SimpleNamespace(e_stop=e_stop)

    def move(self, mm):
        self.calls.append(("move", mm))
        if self.stall:
            raise RobotMotionError("move stalled")

    def turn(self, deg):
        self.calls.append(("turn", deg))
        if self.stall:
            raise RobotMotionError("turn stalled")


def test_a_done_move_is_true_and_drives_the_configured_step():
    cfg = load_config()
    r = Robot()
    assert execute_or_stall(r, Move.FORWARD, cfg) is True
    assert execute_or_stall(r, Move.RIGHT, cfg) is True
    assert r.calls == [("move", cfg.robot.step_mm), ("turn", -cfg.robot.turn_deg)]


def test_a_stall_is_false_but_a_motion_error_under_the_e_stop_is_raised():
    cfg = load_config()
    assert execute_or_stall(Robot(stall=True), Move.LEFT, cfg) is False
    with pytest.raises(RobotMotionError, match="stalled"):
        execute_or_stall(Robot(stall=True, e_stop=True), Move.FORWARD, cfg)
