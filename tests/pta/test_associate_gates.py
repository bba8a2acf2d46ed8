"""Association gates ON their limits, the cost's weights and the colour rule (pta/associate.py).

Costs by hand: cost = |dx| / gate_x + |dy| / gate_y + |dw| / (gate_w_rel w_t) with the
default gates 40 px, 12 px and 0.5 (the width change relative to the width at t); a match
is kept when the second-best cost exceeds 1.5 * best + 0.05."""
import numpy as np
import pytest

from pta.associate import associate

RED, GREEN = 0, 1


def one(prev, curr, move=0):
    return associate(np.array([prev]), [RED], np.array([curr]), [RED], move=move)[0].tolist()


@pytest.mark.parametrize("curr, matched", [
    ((40.0, 40.0, 120.0), [0]),      # |dx| = 40 = gate_x: accepted
    ((40.0, 40.5, 120.0), [-1]),
    ((40.0, -40.0, 132.0), [0]),     # on the dx and the dy gate at once (cost 2.0): accepted
    ((40.0, 0.0, 132.0), [0]),       # |dy| = 12 = gate_y: accepted
    ((40.0, 0.0, 107.5), [-1]),      # |dy| = 12.5
    ((60.0, 0.0, 120.0), [0]),       # |dw| / w_t = 20 / 40 = 0.5: accepted
    ((20.0, 0.0, 120.0), [0]),       # 20 / 40 = 0.5 relative to w_t (relative to w_t+1 it would be 1.0)
    ((61.0, 0.0, 120.0), [-1]),      # 21 / 40 > 0.5
])
def test_gates_are_inclusive(curr, matched):
    assert one((40.0, 0.0, 120.0), curr) == matched


def test_gate_after_a_right_turn_is_around_minus_sixty():
    # right turn: predicted x = 100 - 60 = 40; 40 - 40 = 0 and 40 + 40 = 80 are on the gate
    assert one((30.0, 100.0, 100.0), (30.0, 0.0, 100.0), move=2) == [0]
    assert one((30.0, 100.0, 100.0), (30.0, 80.0, 100.0), move=2) == [0]
    assert one((30.0, 100.0, 100.0), (30.0, 81.0, 100.0), move=2) == [-1]


def test_second_best_exactly_on_the_ambiguity_limit_is_dropped():
    # dx 4 and 8 px: costs 0.1 and 0.2 = 1.5 * 0.1 + 0.05 exactly -> ambiguous, dropped
    prev = np.array([[50.0, 0.0, 120.0]])
    curr = np.array([[50.0, 4.0, 120.0], [50.0, -8.0, 120.0]])
    match, dropped = associate(prev, [RED], curr, [RED, RED], move=0)
    assert match.tolist() == [-1] and dropped == 1
    # 8.5 px: 0.2125 > 0.2 -> the 4-px candidate is kept
    curr = np.array([[50.0, 4.0, 120.0], [50.0, -8.5, 120.0]])
    match, dropped = associate(prev, [RED], curr, [RED, RED], move=0)
    assert match.tolist() == [0] and dropped == 0


def test_a_perfect_match_with_a_near_twin_is_still_ambiguous():
    # costs 0 and 1.5 / 40 = 0.0375 <= 1.5 * 0 + 0.05: two look-alikes, no safe choice
    prev = np.array([[50.0, 0.0, 120.0]])
    curr = np.array([[50.0, 0.0, 120.0], [50.0, 1.5, 120.0]])
    match, dropped = associate(prev, [RED], curr, [RED, RED], move=0)
    assert match.tolist() == [-1] and dropped == 1


def test_each_term_is_scaled_by_its_own_gate():
    prev = np.array([[40.0, 0.0, 120.0]])
    # A: dy = 6 -> 6 / 12 = 0.5; B: dx = 10 -> 10 / 40 = 0.25; 0.5 > 1.5 * 0.25 + 0.05 = 0.425: B
    curr = np.array([[40.0, 0.0, 126.0], [40.0, 10.0, 120.0]])
    assert associate(prev, [RED], curr, [RED, RED], move=0)[0].tolist() == [1]
    # A: dw = 10 -> 10 / 40 / 0.5 = 0.5; B as before: B
    curr = np.array([[50.0, 0.0, 120.0], [40.0, 10.0, 120.0]])
    assert associate(prev, [RED], curr, [RED, RED], move=0)[0].tolist() == [1]


def test_only_the_same_colour_is_a_candidate():
    # the green segment 1 px away would be the best match by position; the red one 20 px away is it
    prev = np.array([[50.0, 0.0, 120.0]])
    curr = np.array([[50.0, 1.0, 120.0], [50.0, 20.0, 120.0]])
    match, dropped = associate(prev, [RED], curr, [GREEN, RED], move=0)
    assert match.tolist() == [1] and dropped == 0
    match, dropped = associate(prev, [RED], curr[:1], [GREEN], move=0)
    assert match.tolist() == [-1] and dropped == 0


def test_empty_inputs():
    m, d = associate(np.zeros((0, 3)), [], np.array([[50.0, 0.0, 120.0]]), [RED], move=0)
    assert m.tolist() == [] and d == 0
    m, d = associate(np.array([[50.0, 0.0, 120.0]]), [RED], np.zeros((0, 3)), [], move=1)
    assert m.tolist() == [-1] and d == 0
