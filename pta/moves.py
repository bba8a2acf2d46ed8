"""The three motor commands (paper Sect. 2.1) and their letters F, L, R.

``Move.FORWARD`` (about 10 cm ahead), ``Move.LEFT`` and ``Move.RIGHT`` (about 15 degrees on
the spot).  Arrays of moves are small integers (``MOVE_DTYPE``); sequences are written as
strings of letters in logs and JSON (``"FFLFR"``).
"""
from __future__ import annotations

import math
from enum import IntEnum

import numpy as np

MOVE_DTYPE = np.uint8


class Move(IntEnum):
    """A motor command m_t.  The integer values index tables (rotation deltas, IM outputs)."""

    FORWARD = 0
    LEFT = 1
    RIGHT = 2

    @property
    def letter(self) -> str:
        """'F', 'L' or 'R'."""
        return _LETTERS[self]

    @classmethod
    def from_letter(cls, letter: str) -> "Move":
        """'F'/'L'/'R' (case-insensitive) -> Move; anything else raises ValueError."""
        try:
            return _BY_LETTER[letter.upper()]
        except (KeyError, AttributeError) as err:
            raise ValueError(f"not a move letter: {letter!r} (expected F, L or R)") from err


_LETTERS = {Move.FORWARD: "F", Move.LEFT: "L", Move.RIGHT: "R"}
_BY_LETTER = {v: k for k, v in _LETTERS.items()}


def parse_moves(text: str) -> np.ndarray:
    """'FFLR' -> array([0, 0, 1, 2], dtype=uint8).  Whitespace is ignored; a bad letter
    raises ValueError naming it and its position."""
    letters = [c for c in text if not c.isspace()]
    out = np.empty(len(letters), MOVE_DTYPE)
    for i, c in enumerate(letters):
        try:
            out[i] = Move.from_letter(c)
        except ValueError as err:
            raise ValueError(f"not a move letter at position {i}: {c!r} (expected F, L or R)") from err
    return out


def format_moves(moves) -> str:
    """An iterable of moves (ints or Move) -> 'FFLR'.  Values other than 0, 1, 2 raise ValueError."""
    try:
        return "".join(_LETTERS[Move(int(m))] for m in np.asarray(moves).ravel())
    except ValueError as err:
        bad = [int(m) for m in np.asarray(moves).ravel() if int(m) not in (0, 1, 2)]
        raise ValueError(f"not a move value: {bad[0]} (expected 0, 1 or 2)") from err


def dead_reckon(moves, step_m: float, turn_deg: float) -> np.ndarray:
    """The dead-reckoned path of a move sequence, from the moves alone.

    moves : a string of letters ('FFLF') or an iterable of Move values.
    step_m : executed forward step, m; turn_deg : executed rotation, deg (L +, R -).
    Returns (len(moves) + 1, 2) float: the position after each prefix in the start's robot
    frame, m, [0] ahead and [1] to the left (pta.geometry.robot_frame_xy's frame); row 0 is the
    start.  The heading after k net left turns is k * turn_deg exactly (no summed rounding).
    """
    seq = parse_moves(moves) if isinstance(moves, str) else np.asarray(list(moves), np.intp)
    out = np.zeros((len(seq) + 1, 2))
    ahead = left = 0.0
    k = 0                                              # net left turns so far
    for i, m in enumerate(seq):
        m = int(m)
        if m == Move.FORWARD:
            h = math.radians(k * turn_deg)
            ahead += step_m * math.cos(h)
            left += step_m * math.sin(h)
        elif m == Move.LEFT:
            k += 1
        elif m == Move.RIGHT:
            k -= 1
        else:
            raise ValueError(f"not a move value: {m} (expected 0, 1 or 2)")
        out[i + 1] = ahead, left
    return out
