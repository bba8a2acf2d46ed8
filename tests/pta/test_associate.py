"""Association between perceptions: right pairs kept, ambiguous ones dropped and counted."""
import numpy as np

from pta.associate import associate

RED, GREEN = 0, 1


def test_left_turn_matches_across_the_seam():
    # an obstacle just left of the seam (x = +770) moves +60 on a left turn -> wraps to -741
    prev = np.array([[40.0, 770.0, 110.0]])
    curr = np.array([[40.0, -741.0, 110.0], [40.0, 770.0, 110.0]])
    match, dropped = associate(prev, [RED], curr, [RED, RED], move=1)
    assert match.tolist() == [0] and dropped == 0


def test_colour_separates_neighbours():
    prev = np.array([[50.0, 0.0, 120.0], [50.0, 30.0, 120.0]])
    curr = np.array([[52.0, 31.0, 121.0], [52.0, 1.0, 121.0]])
    match, dropped = associate(prev, [RED, GREEN], curr, [GREEN, RED], move=0)
    assert match.tolist() == [1, 0] and dropped == 0


def test_two_equally_good_candidates_are_dropped():
    prev = np.array([[50.0, 0.0, 120.0]])
    curr = np.array([[50.0, -10.0, 120.0], [50.0, 10.0, 120.0]])
    match, dropped = associate(prev, [RED], curr, [RED, RED], move=0)
    assert match.tolist() == [-1] and dropped == 1


def test_one_segment_claimed_twice_drops_both():
    prev = np.array([[50.0, -8.0, 120.0], [50.0, 8.0, 120.0]])
    curr = np.array([[50.0, 0.0, 120.0]])
    match, dropped = associate(prev, [RED, RED], curr, [RED], move=0)
    assert match.tolist() == [-1, -1] and dropped == 2


def test_far_jump_is_not_associated_and_not_counted_as_ambiguous():
    prev = np.array([[50.0, 0.0, 120.0]])
    curr = np.array([[50.0, 200.0, 120.0]])
    match, dropped = associate(prev, [RED], curr, [RED], move=0)
    assert match.tolist() == [-1] and dropped == 0


def test_right_turn_expects_minus_sixty():
    prev = np.array([[30.0, 100.0, 100.0]])
    # candidate at +40 (the -60 shift) and one unshifted at 100: the shifted one wins
    curr = np.array([[30.0, 100.0, 100.0], [30.0, 41.0, 100.0]])
    match, _ = associate(prev, [GREEN], curr, [GREEN, GREEN], move=2)
    assert match.tolist() == [1]
