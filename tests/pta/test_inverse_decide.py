"""The IM's decision rules (paper Eqs. 4-5, Sect. 4.1.1) on fixed module outputs, by hand."""
import itertools

import numpy as np
import pytest

from pta import inverse as im
from pta.moves import Move

F, L, R = Move.FORWARD, Move.LEFT, Move.RIGHT


def hand_q(q):
    """q-hat(mi, mj) from the three module outputs, written out from the paper's rules."""
    q_fl, q_fr, q_lr = q
    return {(F, L): q_fl, (L, F): 1 - q_fl, (F, R): q_fr, (R, F): 1 - q_fr, (L, R): q_lr, (R, L): 1 - q_lr}


def test_q_matrix_is_antisymmetric_about_one_half():
    q = (0.9, 0.2, 0.65)
    Q = im.q_matrix(q)
    for (a, b), v in hand_q(q).items():
        assert Q[a, b] == pytest.approx(v)
    assert np.all(np.isnan(np.diag(Q)))


@pytest.mark.parametrize("q,want_g,want_m", [
    # F beats both: goodness of F = min(0.8, 0.7)
    ((0.8, 0.7, 0.5), (0.7, 0.2, 0.3), F),
    # L beats F (q(F,L) = 0.1) and R (q(L,R) = 0.9): g(L) = min(0.9, 0.9)
    ((0.1, 0.6, 0.9), (0.1, 0.9, 0.1), L),
    # R beats F and L
    ((0.6, 0.2, 0.3), (0.2, 0.3, 0.7), R),
])
def test_goodness_and_det_by_hand(q, want_g, want_m):
    np.testing.assert_allclose(im.goodness(q), want_g)
    assert im.goodness_one(q) == pytest.approx(want_g)
    assert int(im.decide_det(q)) == want_m
    assert im.decide_det_one(q) == want_m


def test_goodness_is_min_over_the_other_two_from_the_full_matrix():
    rng = np.random.default_rng(5)
    q = rng.uniform(-0.5, 1.5, (200, 3))
    Q = im.q_matrix(q)
    g = im.goodness(q)
    for i in range(3):
        others = [j for j in range(3) if j != i]
        np.testing.assert_allclose(g[:, i], np.min(Q[:, i, others], axis=-1))


def test_det_ties_go_to_forward_then_left():
    # all three goodness values 0.5
    assert int(im.decide_det((0.5, 0.5, 0.5))) == F
    assert im.decide_det_one((0.5, 0.5, 0.5)) == F
    # L and R tie at 0.6 above F's 0.4: L
    q = (0.4, 0.4, 0.5)
    np.testing.assert_allclose(im.goodness(q), (0.4, 0.5, 0.5))
    assert int(im.decide_det(q)) == L and im.decide_det_one(q) == L


def test_probabilities_by_hand_with_clamping():
    q = (1.3, 0.25, -0.2)           # clamped to (1, 0.25, 0)
    pt = {F: 1 * 0.25, L: 0 * 0, R: 0.75 * 1.0}
    s = sum(pt.values())
    want = [pt[F] / s, pt[L] / s, pt[R] / s]
    np.testing.assert_allclose(im.probabilities(q), want)
    assert im.probabilities_one(q) == pytest.approx(want)


def test_probabilities_degenerate_cycle_is_uniform():
    # F beats L for sure, R beats F for sure, L beats R for sure: every p~ is 0
    q = (1.0, 0.0, 1.0)
    np.testing.assert_allclose(im.probabilities(q), (1 / 3, 1 / 3, 1 / 3))
    assert im.probabilities_one(q) == pytest.approx((1 / 3,) * 3)
    np.testing.assert_allclose(im.probabilities((np.nan, 0.5, 0.5)), (1 / 3,) * 3)


def test_draw_rule_and_consumption():
    p = (0.5, 0.3, 0.2)
    for u, want in ((0.0, F), (0.4999, F), (0.5, L), (0.7999, L), (0.8, R), (0.9999, R)):
        assert int(im.draw(p, u)) == want
        assert im.draw_one(p, u) == want
    # a zero-probability move is never drawn, even at its boundary
    assert int(im.draw((0.5, 0.0, 0.5), 0.5)) == R


def test_prob_batched_equals_scalar_and_frequencies_match():
    rng_q = np.random.default_rng(11)
    q = rng_q.uniform(0, 1, (4000, 3))
    a = im.decide_prob(q, np.random.default_rng(2))
    rng = np.random.default_rng(2)
    b = np.array([im.decide_prob_one(row, rng) for row in q])
    np.testing.assert_array_equal(a, b)
    # one fixed q: the empirical frequencies follow p (3 sigma)
    qq = np.tile((0.7, 0.4, 0.8), (60000, 1))
    m = im.decide_prob(qq, np.random.default_rng(3))
    p = im.probabilities((0.7, 0.4, 0.8))
    freq = np.bincount(m, minlength=3) / len(m)
    assert np.all(np.abs(freq - p) < 3 * np.sqrt(p * (1 - p) / len(m)))


def test_random_walk_probabilities_and_twin():
    m = im.decide_random(90000, np.random.default_rng(4))
    freq = np.bincount(m, minlength=3) / len(m)
    np.testing.assert_allclose(freq, (2 / 3, 1 / 6, 1 / 6), atol=0.006)
    rng = np.random.default_rng(4)
    assert [im.decide_random_one(rng) for _ in range(50)] == list(m[:50])


def test_det_is_the_argmax_of_goodness_on_random_inputs():
    rng = np.random.default_rng(8)
    for q in rng.uniform(-0.2, 1.2, (300, 3)):
        g = im.goodness_one(q)
        best = max(range(3), key=lambda i: (g[i], -i))
        assert int(im.decide_det(q)) == best == im.decide_det_one(q)


def test_pairs_cover_every_unordered_pair_once():
    assert sorted(tuple(sorted(p)) for p in im.PAIRS) == sorted(itertools.combinations(range(3), 2))
