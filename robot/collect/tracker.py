"""The segment tracker of the FM collection: one id per obstacle across a sequence's perceptions."""
from __future__ import annotations

import numpy as np

from pta.associate import associate


class Tracker:
    """Track ids across the perceptions of one sequence (association t -> t+1, pta.associate)."""

    def __init__(self):
        self._prev = np.empty((0, 3))
        self._prev_color = np.empty(0, int)
        self._prev_ids = np.empty(0, int)
        self._next_id = 0

    def update(self, states: np.ndarray, colors: np.ndarray, move: int | None) -> tuple[np.ndarray, int]:
        """Ids of this perception's segments and the ambiguous associations dropped.

        states : (k, 3) (w, x, y) px; colors : (k,) colour indices; move : the move since the
        previous perception (None for the first).  A segment not associated gets a new id.
        """
        states = np.asarray(states, float).reshape(-1, 3)
        colors = np.asarray(colors, int).reshape(-1)
        ids = np.full(len(states), -1, int)
        dropped = 0
        if move is not None:
            match, dropped = associate(self._prev, self._prev_color, states, colors, int(move))
            for i, j in enumerate(match):
                if j >= 0:
                    ids[j] = self._prev_ids[i]
        for j in np.flatnonzero(ids < 0):
            ids[j] = self._next_id
            self._next_id += 1
        self._prev, self._prev_color, self._prev_ids = states, colors, ids
        return ids, int(dropped)
