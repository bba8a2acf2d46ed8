"""The random walk of the IM collection: random moves kept among the obstacles, backing off at the ring.

A walk that wanders in open space sees almost only states whose label is F (an independent
try: 3721 F / 235 L / 164 R, plus 680 infeasible steps from entering the bumper ring); the
paper's ca. 1300 F / 2400 L / 1100 R say its walks kept close to obstacles without entering
the ring.  Each step's move is decided from the perceived state s (n, 3) (w, x, y) px:

1. **random** (the default): F with p_forward, L and R with (1 - p_forward) / 2 each;
2. **seek** (bias towards obstacles): when no obstacle is wider than seek_w (default 200 px,
   about 0.52 m away), with probability p_seek the move heads for the widest obstacle: F when
   it is within aim_px of straight ahead (half a turn's shift, so one more turn would not
   bring it nearer the centre), else the turn that brings it towards the centre (L when it is
   on the left, x < 0: a left turn adds about +60 px to x);
3. **back off** (at the ring): the move from 1 or 2 is F while an obstacle within ahead_px
   of straight ahead is wider than the tactile threshold - ring_margin_px: it becomes a turn away
   from the widest such obstacle (robot.collect.walk.safe_move, the FM walk's rule), so no F
   is ever executed inside that margin.

Since seek_w (200 px) is above the back-off width (tactile threshold - 35 px), a robot that
has come near an obstacle keeps turning towards it and away from it at the ring: it faces
obstacles often, where the search says "turn".  The defaults were tuned on im-01, im-03 and
im-05 (4 directions, 1200 steps) with the paper's threshold, 215 px: a far-seeking walk (seek below 150 px, p_seek 0.8, margin 25 px)
gave 50 % F and 8 % infeasible steps; seek below 200 px with p_seek 0.6, 13 % F; the
defaults, 29 % F / 39 % L / 32 % R, 1.5 % infeasible, no stall (paper: 27 / 50 / 23 %).

Two draws per step (seek or not, the random move) whatever is used, so one Generator gives
the same draws for the same steps.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pta.moves import Move
from robot.collect.walk import safe_move
from robot.config import Config
from robot.modelfiles.fm import tactile_w_from_config

WHY = ("random", "seek", "backoff")


@dataclass(frozen=True)
class ImWalkParams:
    """How the IM walk draws its moves (config collect_im; px are panorama px)."""

    p_forward: float = 0.5
    near_w: float = 190.0          # px: no F while an obstacle ahead is wider (tactile_w - ring_margin_px)
    ahead_px: float = 392.75       # px: |x| within this is "ahead"
    seek_w: float = 150.0          # px: below this for every obstacle, seek the widest
    p_seek: float = 0.8
    aim_px: float = 32.7           # px: the widest obstacle counts as straight ahead within this

    @classmethod
    def from_config(cls, cfg: Config) -> "ImWalkParams":
        c, pan_w = cfg.collect_im, cfg.perception.pan_w
        return cls(p_forward=c.p_forward, near_w=tactile_w_from_config(cfg) - c.ring_margin_px,
                   ahead_px=c.ahead_deg * pan_w / 360.0, seek_w=c.seek_w_px, p_seek=c.p_seek,
                   aim_px=cfg.robot.turn_deg * pan_w / 720.0)


def next_move(rng: np.random.Generator, states: np.ndarray, params: ImWalkParams) -> tuple[int, str]:
    """The real move after perceiving ``states`` (n, 3) (w, x, y) px, and why ('random', 'seek', 'backoff')."""
    u_seek, u_move = rng.random(2)
    p_turn = (1.0 - params.p_forward) / 2.0
    move = int(Move.FORWARD if u_move < params.p_forward else Move.LEFT if u_move < params.p_forward + p_turn
               else Move.RIGHT)
    why = "random"
    states = np.asarray(states, float).reshape(-1, 3)
    if len(states) and states[:, 0].max() < params.seek_w and u_seek < params.p_seek:
        k = int(np.argmax(states[:, 0]))
        x = states[k, 1]
        move = int(Move.FORWARD if abs(x) <= params.aim_px else Move.LEFT if x < 0 else Move.RIGHT)
        why = "seek"
    safe = safe_move(move, states, params)
    return safe, ("backoff" if safe != move else why)
