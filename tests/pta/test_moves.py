"""The move letters (pta/moves.py): round trip and bad letters."""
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
