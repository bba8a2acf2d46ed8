"""The move letters (pta/moves.py): round trip and bad letters."""
import math

import numpy as np
import pytest

from pta.moves import Move, format_moves, parse_moves


# --------------------------------------------------------------------------- moves
def test_move_letters_round_trip_and_bad_letter():
    assert parse_moves("FLR rf").tolist() == [0, 1, 2, 2, 0]
    assert format_moves([0, 1, 2, Move.LEFT]) == "FLRL"
    assert Move.from_letter("r") is Move.RIGHT and Move.LEFT.letter == "L"
    with pytest.raises(ValueError, match="position 2: 'X'"):
        parse_moves("FLX")
    with pytest.raises(ValueError, match="3"):
        format_moves([0, 3])


def test_dead_reckon_by_hand_letters_and_values_alike():
    from pta.moves import dead_reckon, parse_moves

    # 2 steps ahead, a quarter turn left, 1 step to the left, two right turns, 1 step to the right
    want = [[0, 0], [0.1, 0], [0.2, 0], [0.2, 0], [0.2, 0.1], [0.2, 0.1], [0.2, 0.1], [0.2, 0.0]]
    np.testing.assert_allclose(dead_reckon("FFLFRRF", 0.1, 90.0), want, atol=1e-12)
    np.testing.assert_allclose(dead_reckon(parse_moves("FFLFRRF"), 0.1, 90.0), want, atol=1e-12)
    # the heading after 3 left turns is exactly 3 x 13.7 deg
    p = dead_reckon("LLLF", 0.077, 13.7)
    assert p[-1, 0] == 0.077 * math.cos(math.radians(3 * 13.7))
    assert p[-1, 1] == 0.077 * math.sin(math.radians(3 * 13.7))
    assert dead_reckon("", 0.1, 15.0).shape == (1, 2)
    with pytest.raises(ValueError):
        dead_reckon([0, 3], 0.1, 15.0)
