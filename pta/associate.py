"""Association of obstacle segments between two perceptions (paper Sect. 3.2 training data).

The forward model learns from pairs (s_t, m_t) -> s_{t+1} - s_t of the *same* obstacle,
so the segments seen at t and t+1 must be matched.  Matching is by colour and nearest
position after the expected motion of the move (a turn shifts every x by about +-60 px,
paper Sect. 3.2.1; a forward step moves obstacles little).  A match is kept only when it
is unambiguous: the best candidate must be clearly better than the second best, and no
candidate may be claimed by two obstacles.  Everything else is dropped and counted.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pta.geometry import PAN_W, wrap_x


@dataclass(frozen=True)
class AssociationParams:
    """Gates of the association, in panorama px."""

    turn_dx: float = 60.0      # expected x shift of a left turn (right: -turn_dx)
    gate_x: float = 40.0       # largest |x - predicted x| accepted
    gate_y: float = 12.0       # largest |y - y_t|
    gate_w_rel: float = 0.5    # largest |w - w_t| / w_t
    ambiguity: float = 1.5     # second-best cost must exceed ambiguity * best cost + 0.05


def associate(prev: np.ndarray, prev_color: np.ndarray, curr: np.ndarray, curr_color: np.ndarray,
              move: int, params: AssociationParams = AssociationParams(),
              pan_w: int = PAN_W) -> tuple[np.ndarray, int]:
    """Match obstacles at t to segments at t+1.

    Parameters
    ----------
    prev, curr : (n, 3) and (k, 3) float -- (w, x, y) in panorama px (docs/design.md, Conventions)
    prev_color, curr_color : (n,) and (k,) int -- colour indices
    move : int -- the move between the two perceptions (0 forward, 1 left, 2 right)

    Returns
    -------
    match : (n,) int -- index into ``curr`` for each obstacle at t, -1 if not associated
    dropped : int -- obstacles at t that had a candidate but were dropped as ambiguous
    """
    prev = np.asarray(prev, float).reshape(-1, 3)
    curr = np.asarray(curr, float).reshape(-1, 3)
    n, k = len(prev), len(curr)
    match = np.full(n, -1, dtype=int)
    if n == 0 or k == 0:
        return match, 0
    shift = {0: 0.0, 1: params.turn_dx, 2: -params.turn_dx}[int(move)]
    dx = np.abs(wrap_x(curr[None, :, 1] - (prev[:, None, 1] + shift), pan_w))
    dy = np.abs(curr[None, :, 2] - prev[:, None, 2])
    dw = np.abs(curr[None, :, 0] - prev[:, None, 0]) / np.maximum(prev[:, None, 0], 1.0)
    same = np.asarray(prev_color)[:, None] == np.asarray(curr_color)[None, :]
    ok = same & (dx <= params.gate_x) & (dy <= params.gate_y) & (dw <= params.gate_w_rel)
    cost = np.where(ok, dx / params.gate_x + dy / params.gate_y + dw / params.gate_w_rel, np.inf)
    dropped = 0
    best = np.argmin(cost, axis=1)
    for i in range(n):
        c = np.sort(cost[i])
        if not np.isfinite(c[0]):
            continue
        if k > 1 and np.isfinite(c[1]) and c[1] <= params.ambiguity * c[0] + 0.05:
            dropped += 1
            continue
        match[i] = best[i]
    # a segment claimed by two obstacles is ambiguous for both
    taken, counts = np.unique(match[match >= 0], return_counts=True)
    for j in taken[counts > 1]:
        clash = match == j
        dropped += int(clash.sum())
        match[clash] = -1
    return match, dropped
