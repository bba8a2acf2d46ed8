"""Each first move's least cost (short_term_search(..., first_costs=True)): equal to the
enumeration of all 3^7 sequences (tests/pta/test_search.py's reference, written from the
paper's rules), the label and best sequence unchanged by asking, and ties visible."""
import math

import numpy as np
import pytest

from pta.moves import Move
from pta.search import SearchCosts, label_many, short_term_search
from tests.pta.test_search import (FMS, F, L, R, T, _ahead_growth, best_starting_with, enumerate_all,
                                   perceived_scene)


def _reference(s0, fm, w_max, costs=SearchCosts()):
    free = enumerate_all(s0, fm, w_max, costs.depth, forward=costs.forward, rotation=costs.rotation,
                         switch=costs.switch, reversal=costs.reversal)
    return tuple(best_starting_with(free, m) for m in (F, L, R))


@pytest.mark.parametrize("name", ["paper", "geometric", "geometric+corr"])
def test_first_costs_equal_enumeration_on_random_scenes(name):
    fm = FMS[name]
    rng = np.random.default_rng(99)
    seen_tie = False
    for _ in range(40):
        s0 = perceived_scene(rng, fm)
        w_max = rng.uniform(205.0, 225.0)
        res = short_term_search(s0, fm, w_max, first_costs=True)
        ref = _reference(s0, fm, w_max)
        assert res.first_costs == ref
        plain = short_term_search(s0, fm, w_max)          # asking changes nothing else
        assert (plain.first_move, plain.sequence, plain.cost) == (res.first_move, res.sequence, res.cost)
        assert plain.first_costs is None and plain.optimal_moves is None
        assert res.n_predictions >= plain.n_predictions
        best = min(ref)
        assert res.optimal_moves == tuple(Move(m) for m in (F, L, R) if best < math.inf and ref[m] == best)
        if res.feasible:
            assert res.first_move == res.optimal_moves[0]   # the label is the smallest optimal move
        seen_tie |= len(res.optimal_moves) > 1
    assert seen_tie                                      # the scenes exercise ties


@pytest.mark.parametrize("name", ["paper", "geometric"])
def test_a_blocked_first_move_costs_inf_and_mirror_turns_tie(name):
    # Nearly touching straight ahead (test_search's mirror scene): every sequence starting
    # with F collides, L and R cost the same; the label is L, both are optimal.
    fm = FMS[name]
    s0 = np.array([[T - 1.0, 0.0, 0.265 * (T - 1.0) + 87.0]])
    res = short_term_search(s0, fm, T, first_costs=True)
    assert res.first_costs == _reference(s0, fm, T)
    assert res.first_costs[F] == math.inf and res.first_costs[L] == res.first_costs[R] < math.inf
    assert res.optimal_moves == (Move.LEFT, Move.RIGHT) and res.first_move == Move.LEFT


def test_first_costs_with_other_costs():
    costs = SearchCosts(forward=5, rotation=3, switch=7, reversal=4, depth=4)
    rng = np.random.default_rng(3)
    for _ in range(15):
        s0 = perceived_scene(rng, FMS["geometric"])
        assert short_term_search(s0, FMS["geometric"], T, costs, first_costs=True).first_costs == \
            _reference(s0, FMS["geometric"], T, costs)


def test_the_one_turn_tie_is_reported():
    # test_search's scene: FFFFFFL, LFFFFFF and RFFFFFF all cost 30; the label stays F.
    fm = FMS["paper"]
    y = 130.0
    s0 = np.array([[T - (_ahead_growth(fm, (0.0, 0.0, y), 6) + _ahead_growth(fm, (0.0, 0.0, y), 7)) / 2, 0.0, y]])
    res = short_term_search(s0, fm, T, first_costs=True)
    assert res.first_costs == (30.0, 30.0, 30.0)
    assert res.optimal_moves == (Move.FORWARD, Move.LEFT, Move.RIGHT) and res.first_move == Move.FORWARD


def test_nothing_feasible_and_label_many():
    s0 = np.array([[235.0, 0.0, 149.3], [235.0, -785.0, 149.3]])
    res = short_term_search(s0, FMS["paper"], T, first_costs=True)
    assert res.first_costs == (math.inf,) * 3 and res.optimal_moves == ()
    free = np.zeros((0, 3))
    out = label_many([free, s0], FMS["paper"], T, first_costs=True)
    assert [r.first_costs for r in out] == [(0.0, 30.0, 30.0), (math.inf,) * 3]
