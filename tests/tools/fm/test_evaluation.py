"""The FM evaluation (tools/fm/evaluation.py): the 50-step test against a rollout written out by
hand (paper Sect. 3.2.1, Eqs. 2-3), and the range test."""
import math

import numpy as np
import pytest

from pta.forward import ForwardModel, GeometricFM, PaperFM
from pta.moves import Move
from robot.datasets.fm import Sequence


def _paper_step_by_hand(s, m, aw=0.0045, bw=-0.42):
    """The paper's FM (Sect. 3.2.1, Eqs. 2-3) written out again in plain floats, for data that
    the model under test did not make: rotations (0, +-60, 0), x wrapped to [-785.5, 785.5)."""
    w, x, y = s
    if m == Move.LEFT:
        x += 60.0
    elif m == Move.RIGHT:
        x -= 60.0
    else:
        g = 2.0 * math.pi * x / 1571.0
        w, x, y = (w + math.cos(g) * (aw * y * y + bw * y), x + math.sin(g) * (0.00555 * y * y - 0.473 * y),
                   y + math.cos(g) * (0.00123 * y * y - 0.118 * y))
    return w, (x + 785.5) % 1571.0 - 785.5, y


def _track_by_hand(s0, moves, t0):
    """(T+1, 4) tracks (w, h, x, y), NaN before step t0, from s0 at t0 on."""
    out = np.full((len(moves) + 1, 4), np.nan)
    s = s0
    for t in range(t0, len(moves) + 1):
        out[t] = (s[0], 20.0, s[1], s[2])
        if t < len(moves):
            s = _paper_step_by_hand(s, int(moves[t]))
    return out


def test_fifty_step_pairs_and_error_against_an_independent_rollout(rng):
    from tools.fm.evaluation import fifty_step_error, fifty_step_pairs

    seqs, want_s0, want_end = [], [], []
    for i in range(4):
        moves = rng.choice(3, 60, p=[0.6, 0.2, 0.2]).astype(np.uint8)
        s0 = (rng.uniform(30, 120), rng.uniform(-700, 700), rng.uniform(95, 125))
        kept = _track_by_hand(s0, moves, 5)                          # first seen at step 5: 5..55
        late = _track_by_hand(s0, moves, 10 + i % 2)                 # 10 + 50 = 60 fits, 11 + 50 does not
        gap = _track_by_hand(s0, moves, 0)
        gap[30] = np.nan                                             # lost at step 30: never 50 steps in a row
        lost = _track_by_hand(s0, moves, 2)
        lost[52] = np.nan                                            # lost exactly at the 50th step after 2
        seqs.append(Sequence(moves=moves, tracks=np.stack([kept, late, gap, lost], 1), colors=[0, 1, 2, 0]))
        want_s0 += [kept[5, [0, 2, 3]]] + ([late[10, [0, 2, 3]]] if i % 2 == 0 else [])
        want_end += [kept[55, [0, 2, 3]]] + ([late[60, [0, 2, 3]]] if i % 2 == 0 else [])
    s0, mv, se = fifty_step_pairs(seqs)
    assert mv.shape == (50, 6)
    np.testing.assert_array_equal(s0, want_s0)
    np.testing.assert_array_equal(se, want_end)
    np.testing.assert_array_equal(mv[:, 0], seqs[0].moves[5:55])
    np.testing.assert_array_equal(mv[:, 1], seqs[0].moves[10:60])
    # the model with the same coefficients follows the hand rollout; the paper's dw does not
    e = fifty_step_error(ForwardModel(PaperFM(dw=(0.0045, -0.42))), s0, mv, se)
    assert e["n"] == 6 and max(e["x"], e["y"], e["w"]) < 1e-6
    other = fifty_step_error(ForwardModel(PaperFM()), s0, mv, se)
    assert other["w"] > 1.0 and other["x"] < 1e-6 < other["w"]      # dw differs, dx and dy do not


def test_fifty_step_error_by_hand_on_left_turns_across_the_seam():
    from tools.fm.evaluation import fifty_step_error

    # 50 left turns from x0 = -619: real x = -619 + 50 * 60 = 2381 -> 810 -> -761; a model turning
    # 59 px per step predicts -619 + 2950 = 2331 -> 760: 50 px apart across the seam (not 1521)
    s0 = np.array([[80.0, -619.0, 110.0]])
    se = np.array([[80.0, -761.0, 110.0]])
    mv = np.full((50, 1), Move.LEFT, np.uint8)
    assert fifty_step_error(ForwardModel(PaperFM()), s0, mv, se) == {"x": 0.0, "y": 0.0, "w": 0.0, "n": 1}
    e = fifty_step_error(ForwardModel(PaperFM(left=(0.1, 59.0, -0.2))), s0, mv, se)
    assert e["x"] == pytest.approx(50.0) and e["w"] == pytest.approx(5.0) and e["y"] == pytest.approx(10.0)


# --------------------------------------------------------------------------- range test
def test_range_test_geometric_approaches_and_paper_recedes_at_4m():
    from tools.fm.evaluation import range_test
    from tools.fm.camera import Camera

    cam = Camera.from_config()
    geo = range_test(ForwardModel(GeometricFM(step_m=0.077)), cam, (2.0, 3.0, 4.0), step_m=0.077)
    # real robot: contact at w > 215, d = 0.2 / sin(215 / (2 K)) = 0.480 m; floor((d - 0.480) / 0.077) + 1
    assert [r.steps_real for r in geo] == [20, 33, 46]
    for r in geo:
        assert r.monotone and abs(r.steps - r.steps_real) <= 1
    paper = range_test(ForwardModel(PaperFM()), cam, (4.0,), step_m=0.077)[0]
    # y(4 m) ~ 92.7: dy = 0.00123 y^2 - 0.118 y < 0 -- receding from the first step
    assert not paper.monotone and paper.first_bad == 1 and paper.steps is None
