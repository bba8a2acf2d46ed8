"""The random-walk policy of the collection modes: draw a motor sequence, keep each step collision-free.

Motor sequence (paper Sect. 3.2.1): its length is drawn uniformly from steps_min..steps_max
(paper: 55 steps on average for the FM), each move F with p_forward, L and R with
(1 - p_forward) / 2 each (paper: ca. 6300 F, 3100 L, 3600 R examples).  Collisions are
avoided: a drawn F becomes a turn away from the obstacle when an obstacle within ahead_deg of
straight ahead is wider than collect_fm.near_w_px (one more step could touch
it; measured on the rendered camera, w is 187 px at 0.55 m, 205 at 0.50, 229 at contact,
0.45 m centre to centre, whatever the bearing).  This guard is the real body's during the
FM collection, not the tactile threshold: that one is derived from the FM this collection
trains (make models), so it cannot steer the collection.  "Ahead" is the whole front half by default:
the robot's body (0.25 m radius) grazes an obstacle passing 0.45 m or closer, so a close
obstacle 70 deg aside is still in the way.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pta.moves import Move
from robot.config import Config
from robot.errors import ConfigError


@dataclass(frozen=True)
class WalkParams:
    """How the random motor sequences are drawn and kept collision-free (config collect_fm)."""

    steps_min: int = 45
    steps_max: int = 65
    p_forward: float = 0.5
    near_w: float = 185.0          # px: an obstacle ahead wider than this blocks F
    ahead_px: float = 392.75       # px: |x| within this is "ahead" (90 deg: the front half)
    empty_steps: int = 3

    @classmethod
    def from_config(cls, cfg: Config) -> "WalkParams":
        c = cfg.collect_fm
        if c.steps_min > c.steps_max:
            raise ConfigError(f"collect_fm.steps_min: {c.steps_min} is above steps_max {c.steps_max}")
        return cls(steps_min=c.steps_min, steps_max=c.steps_max, p_forward=c.p_forward,
                   near_w=c.near_w_px,
                   ahead_px=c.ahead_deg * cfg.perception.pan_w / 360.0, empty_steps=c.empty_steps)


def draw_plan(rng: np.random.Generator, params: WalkParams) -> np.ndarray:
    """A random motor sequence: (T,) uint8 Move values, T uniform in steps_min..steps_max,
    P(F) = p_forward, P(L) = P(R) = (1 - p_forward) / 2."""
    n = int(rng.integers(params.steps_min, params.steps_max + 1))
    p_turn = (1.0 - params.p_forward) / 2.0
    return rng.choice(np.array([Move.FORWARD, Move.LEFT, Move.RIGHT], np.uint8), size=n,
                      p=[params.p_forward, p_turn, p_turn])


def safe_move(proposed: int, states: np.ndarray, params: WalkParams) -> int:
    """The move to execute: ``proposed``, unless it is F and an obstacle ahead is too close.

    states : (n, 3) (w, x, y) px of the current perception (x positive to the right).
    Then the robot turns away from the widest such obstacle: LEFT when it is on the right
    (x >= 0), else RIGHT.
    """
    if proposed != Move.FORWARD or len(states) == 0:
        return int(proposed)
    w, x = states[:, 0], states[:, 1]
    near = (w > params.near_w) & (np.abs(x) <= params.ahead_px)
    if not near.any():
        return int(proposed)
    k = int(np.argmax(np.where(near, w, -np.inf)))
    return int(Move.LEFT if x[k] >= 0 else Move.RIGHT)


def execute(robot, move: int, cfg: Config) -> None:
    """Drive one motor command on the driver ``robot``: F = robot.step_mm ahead, L/R = robot.turn_deg."""
    if move == Move.FORWARD:
        robot.move(cfg.robot.step_mm)
    else:
        robot.turn(cfg.robot.turn_deg if move == Move.LEFT else -cfg.robot.turn_deg)
