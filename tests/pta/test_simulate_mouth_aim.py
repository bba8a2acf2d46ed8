"""The perceived mouth (progress_from: mouth) and the restarts aimed at openings (partial_aim), by hand."""
from __future__ import annotations

import math

import numpy as np
import pytest

import pta.simulate
import pta.simulate_fast
from pta.forward import ForwardModel, GeometricFM
from pta.geometry import width_at, x_of_bearing
from pta.moves import parse_moves
from pta.simulate import (START, Condition, CorridorCriterion, Limits, TrialEnd, aim_restarts, crossed_mouth,
                          perceived_mouth)
from tests.pta.test_simulate import ScriptIM

GEO = ForwardModel(GeometricFM(w_offset=0.0), None)        # radius 0.20 m, step 0.077 m, turns 60 px = 13.7 deg


def state(points, y0=87.0):
    """(n, 3) states of obstacles at (ahead, left) m in the start's frame (width and column by pta.geometry)."""
    out = []
    for a, l in points:
        w = float(width_at(math.hypot(a, l), 0.2))
        out.append([w, float(x_of_bearing(math.atan2(l, a))), y0 + 0.265 * w])
    return np.array(out)


def test_the_mouth_is_the_line_through_the_nearest_obstacle_on_each_side():
    m = perceived_mouth(state([(1.0, 1.0), (1.0, -1.0), (2.5, 1.1), (2.5, -1.1), (3.5, 0.0)]))
    assert m.offset_m == pytest.approx(1.0, abs=1e-6) and m.axis_deg == pytest.approx(0.0, abs=1e-6)
    assert m.line == pytest.approx((1.0, -1.0, 1.0, 1.0), abs=1e-6)
    # the same mouth seen from a heading turned 10 deg right: the axis is 10 deg left of the heading
    c, s = math.cos(math.radians(-10)), math.sin(math.radians(-10))
    turned = [(a * c + l * s, -a * s + l * c) for a, l in [(1.0, 1.0), (1.0, -1.0), (2.5, 1.1), (2.5, -1.1)]]
    m = perceived_mouth(state(turned))
    assert m.axis_deg == pytest.approx(10.0, abs=1e-6) and m.offset_m == pytest.approx(1.0, abs=1e-6)
    # a start inside (the mouth obstacles beside and behind it): progress from the start, no line to cross
    m = perceived_mouth(state([(-0.3, 1.0), (-0.3, -1.0), (1.5, 1.1), (1.5, -1.1)]))
    assert m.offset_m == 0.0 and math.isnan(m.line[0])
    assert perceived_mouth(state([(1.0, 1.0), (2.0, 1.0)])) == START          # nothing on the right


def test_crossing_the_mouth_line_by_hand():
    line = (1.0, -1.0, 1.0, 1.0)                            # 1 m ahead, from 1 m right to 1 m left
    assert crossed_mouth(parse_moves("F" * 14), 0.077, 13.7, line)            # 1.08 m straight ahead
    assert not crossed_mouth(parse_moves("F" * 12), 0.077, 13.7, line)        # 0.92 m: not yet
    assert not crossed_mouth(parse_moves("F" * 4 + "L" * 7 + "F" * 40), 0.077, 13.7, line)  # turned off before it
    assert not crossed_mouth(parse_moves("L" * 4 + "F" * 40), 0.077, 13.7, line)  # past its left end (55 deg)
    assert crossed_mouth(parse_moves("L" * 2 + "F" * 20), 0.077, 13.7, line)  # 27 deg: through it, off-centre
    assert crossed_mouth(parse_moves("F" * 3), 0.077, 13.7, (math.nan,) * 4)   # no line: nothing to cross


# Two mouth obstacles 1.5 m ahead, 1.5 m to each side; the imagined robot drives 4 steps, turns 82 deg left and
# leaves beside the arrangement, never between them.  From the start (the old rule) that is a way through: it
# made 0.31 m of progress and has everything behind it; from the mouth it is not.
MOUTH = state([(1.5, 1.5), (1.5, -1.5)])
ESCAPE = "FFFF" + "L" * 6


@pytest.mark.parametrize("run", [pta.simulate.simulate_run, pta.simulate_fast.simulate_run_fast])
def test_a_walk_that_turns_off_before_the_mouth_is_no_way_through(run):
    cond = Condition.parse("DET/NONE/FULL")
    lim = Limits(max_trials=1, max_steps=90)
    old = run(MOUTH, GEO, ScriptIM(ESCAPE), cond, np.random.default_rng(0),
              CorridorCriterion(progress_from="start"), lim)
    assert old.trial_results[0].end == TrialEnd.MET and old.label == "corridor"
    new = run(MOUTH, GEO, ScriptIM(ESCAPE), cond, np.random.default_rng(0), CorridorCriterion(), lim)
    assert new.trial_results[0].end == TrialEnd.PROGRESS and new.label == "dead_end"
    # with progress relaxed (0.5 m along the axis is reached at 1.4 m of the walk), the line it never crossed
    loose = run(MOUTH, GEO, ScriptIM(ESCAPE), cond, np.random.default_rng(0), CorridorCriterion(min_progress_m=-1.0),
                lim)
    assert loose.trial_results[0].end == TrialEnd.PROGRESS and loose.label == "dead_end"
    # straight on between them it is one, and only once 0.3 m past the mouth line (not 0.3 m from the start)
    through = run(MOUTH, GEO, ScriptIM(""), cond, np.random.default_rng(0), CorridorCriterion(), lim)
    assert through.trial_results[0].end == TrialEnd.MET
    n_f = through.sequence.count("F")
    assert n_f * 0.077 >= 1.5 + 0.3 > (n_f - 1) * 0.077 - 0.077 * 3   # met within a few steps of 1.8 m
    early = run(MOUTH, GEO, ScriptIM(""), cond, np.random.default_rng(0), CorridorCriterion(progress_from="start"), lim)
    assert early.sequence.count("F") < n_f


# A U of obstacles: walls 1 m to each side from 0.5 m to 3.0 m ahead, a back wall 3.3 m ahead, and one opening
# in the left wall between 1.4 m and 2.5 m (0.70 m between the surfaces); the mouth (0.5 m, +-1 m) is no opening.
LEFT = [(0.5, 1.0), (1.0, 1.0), (1.4, 1.0), (2.5, 1.0), (3.0, 1.0)]
U = LEFT + [(a, -1.0) for a in (0.5, 1.0, 1.5, 2.0, 2.5, 3.0)] + [(3.3, 0.6), (3.3, 0.0), (3.3, -0.6)]


def test_aimed_restart_branches_where_the_first_trial_sees_the_opening_and_turns_toward_it():
    s0 = state(U)
    first = parse_moves("F" * 36)                           # straight up the middle, 2.76 m
    geom = np.array([0.2, 0.0, 1571.0, 0.077, 13.7, 0.7])
    out = np.zeros((4, 3), np.int64)
    n = aim_restarts(first, len(first), s0, geom, out)
    assert n == 1                                           # one opening; the mouth and the walls' gaps are none
    k, r, side = out[0]
    assert side == 0                                        # left
    # the nearest pose within the first two thirds (k <= 24, 1.85 m) whose line to the opening is clear: the
    # target is its midpoint (1.95 m, 1.0 m) pushed 0.2 m outward (1.95, 1.2); from (0.077 k, 0) it bears
    # atan2(1.2, 1.95 - 0.077 k), rounded to 13.7 deg steps
    assert k == 24
    bear = math.degrees(math.atan2(1.2, 1.95 - 0.077 * 24))
    assert r == int(math.floor(bear / 13.7 + 0.5)) == 6
    # a gap narrower than the least opening is none
    assert aim_restarts(first, len(first), s0, np.array([0.2, 0.0, 1571.0, 0.077, 13.7, 0.75]), out) == 0


@pytest.mark.parametrize("run", [pta.simulate.simulate_run, pta.simulate_fast.simulate_run_fast])
def test_the_first_restarts_are_the_aimed_ones_then_the_schedule(run):
    s0 = state(U)
    lim = Limits(max_trials=4, partial_schedule=((0.5, 3),), partial_aim=4)
    im = ScriptIM("F" * 36 + "L", "L")                      # first trial: 36 F, then turns until the limit
    r = run(s0, GEO, im, Condition.parse("DET/NONE/PARTIAL"), np.random.default_rng(0),
            CorridorCriterion(max_turns=10, max_turn_imbalance=99, clear_ahead_deg=None, min_progress_m=None,
                              max_retreat_m=None), lim)
    seqs = r.sequences
    first = seqs[0]
    # the aimed restart: the first trial is 36 F + 11 L (47 moves, k <= 31), so the nearest pose to the target
    # (1.95 m ahead) is k = 25 (1.925 m), from which it bears atan2(1.2, 0.025) = 88.8 deg: 6 rotations
    assert len(first) == 47 and seqs[1].startswith("F" * 25 + "L" * 6)
    k = min(int(0.5 * (2 * len(first) // 3 + 1)), 2 * len(first) // 3)
    assert seqs[2][:k] == first[:k] and seqs[2][k:k + 3] in ("LLL", "RRR")   # then the schedule, side drawn
    off = run(s0, GEO, ScriptIM("F" * 36 + "L", "L"), Condition.parse("DET/NONE/PARTIAL"), np.random.default_rng(0),
              CorridorCriterion(max_turns=10, max_turn_imbalance=99, clear_ahead_deg=None, min_progress_m=None,
                                max_retreat_m=None), Limits(max_trials=4, partial_schedule=((0.5, 3),), partial_aim=0))
    assert off.sequences[1][:k] == first[:k] and off.sequences[1][k:k + 3] in ("LLL", "RRR")


def test_reference_and_twin_agree_with_the_mouth_and_the_aims_on_the_u():
    rng = np.random.default_rng(5)
    for _ in range(20):
        pts = [(a + rng.normal(0, 0.1), l + rng.normal(0, 0.1)) for a, l in U]
        turn = rng.uniform(-15, 15)
        shift = rng.uniform(-1.0, 0.5)
        c, s = math.cos(math.radians(turn)), math.sin(math.radians(turn))
        pts = [((a - shift) * c + l * s, -(a - shift) * s + l * c) for a, l in pts]
        s0 = state(pts)
        seed = int(rng.integers(1 << 30))
        for cond in ("DET/FORWARD-CONTINUE/PARTIAL", "RANDOM/FORWARD/PARTIAL"):
            a = pta.simulate.simulate_run(s0, GEO, None if cond.startswith("RANDOM") else ScriptIM("F" * 20, "F"),
                                          Condition.parse(cond), np.random.default_rng(seed))
            b = pta.simulate_fast.simulate_run_fast(s0, GEO, None if cond.startswith("RANDOM") else
                                                    ScriptIM("F" * 20, "F"), Condition.parse(cond),
                                                    np.random.default_rng(seed))
            assert a.sequences == b.sequences and a.label == b.label and a.fm_invocations == b.fm_invocations
