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
from pta.simulate import (START, Condition, CorridorCriterion, Limits, TrialEnd, aim_restarts, approach_moves,
                          approach_of, crossed_mouth, mouth_pair, perceived_mouth)
from tests.pta.test_simulate import ScriptIM, stub_im

GEO = ForwardModel(GeometricFM(w_offset=0.0), None)        # radius 0.20 m, step 0.077 m, turns 60 px = 13.7 deg


def state(points, y0=87.0):
    """(n, 3) states of obstacles at (ahead, left) m in the start's frame (width and column by pta.geometry)."""
    out = []
    for a, l in points:
        w = float(width_at(math.hypot(a, l), 0.2))
        out.append([w, float(x_of_bearing(math.atan2(l, a))), y0 + 0.265 * w])
    return np.array(out)


def test_the_mouth_is_the_line_through_the_obstacles_either_side_of_the_widest_gap():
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
    assert m.offset_m == pytest.approx(-0.3, abs=1e-6) and math.isnan(m.line[0])   # 0.3 m inside
    assert perceived_mouth(state([(1.0, 1.0), (2.0, 1.0)])) == START          # nothing on the right


def test_the_mouth_pair_is_the_widest_gap_in_bearing_and_none_when_surrounded():
    ring = [(math.cos(math.radians(a)), math.sin(math.radians(a))) for a in range(0, 360, 30)]
    assert mouth_pair(np.array(ring)) is None                               # 30 deg gaps everywhere
    assert mouth_pair(np.array(ring[:-2])) == (9, 0)                         # two gone: 90 deg from 270 to 0
    assert mouth_pair(np.array([(1.0, 0.0)])) is None
    # a U ahead: the gap behind, from the left mouth obstacle (index 0, 45 deg) round to the right one (1)
    assert mouth_pair(np.array([(1.0, 1.0), (1.0, -1.0), (2.5, 1.1), (2.5, -1.1), (3.5, 0.0)])) == (0, 1)


def test_from_inside_the_mouth_is_behind_even_where_a_side_obstacle_is_nearer():
    # 0.35 m past the mouth line (obstacles 1.4 m to each side), side obstacles 0.3 m ahead and 1.1 m aside are
    # nearer (1.14 m against 1.44 m): the nearest on each side would make them the mouth, a line 0.3 m ahead
    # that every way on must cross, with progress from it.  The widest gap in bearing is behind: the true mouth.
    pts = [(-0.35, 1.4), (-0.35, -1.4), (0.3, 1.1), (0.3, -1.1), (1.5, 1.2), (1.5, -1.2), (2.7, 0.6), (2.7, -0.6)]
    m = perceived_mouth(state(pts))
    assert m.offset_m == pytest.approx(-0.35, abs=1e-6) and math.isnan(m.line[0])
    assert m.axis_deg == pytest.approx(0.0, abs=1e-6)
    # turned 10 deg right there, the axis is the mouth's: 10 deg left of the heading
    c, s = math.cos(math.radians(-10)), math.sin(math.radians(-10))
    m = perceived_mouth(state([(a * c + l * s, -a * s + l * c) for a, l in pts]))
    assert m.axis_deg == pytest.approx(10.0, abs=1e-6) and m.offset_m == pytest.approx(-0.35, abs=1e-6)


# Inside the mouth by 0.6 m (mouth obstacles 1.3 m to each side), a wall 1 m to the left, a wall 2 m ahead, one
# obstacle 1.6 m ahead on the right: the way out is to the right, beside the mouth, level with the start.
INSIDE = state([(-0.6, 1.3), (-0.6, -1.3), (0.4, 1.0), (1.2, 1.0), (2.0, 1.0), (2.0, 0.3), (2.0, -0.4), (1.6, -1.0)])


@pytest.mark.parametrize("run", [pta.simulate.simulate_run, pta.simulate_fast.simulate_run_fast])
def test_from_inside_progress_and_retreat_count_from_the_mouth_line_behind(run):
    cond, lim = Condition.parse("DET/NONE/FULL"), Limits(max_trials=1, max_steps=90, collision_veto=False)
    crit = CorridorCriterion(step_m=0.077, turn_deg=13.7)
    assert perceived_mouth(INSIDE).offset_m == pytest.approx(-0.6, abs=1e-6)
    # 82 deg right, then 96 deg, and out, drifting back toward the line (0.2 m behind the start), never past it
    side = run(INSIDE, GEO, ScriptIM("R" * 6 + "F" * 5 + "R" + "F" * 30), cond, np.random.default_rng(0), crit, lim)
    assert side.label == "corridor"
    # from the start, as before, the same way is a retreat (more than 0.1 m behind the start)
    old = run(INSIDE, GEO, ScriptIM("R" * 6 + "F" * 5 + "R" + "F" * 30), cond, np.random.default_rng(0),
              CorridorCriterion(step_m=0.077, turn_deg=13.7, progress_from="start"), lim)
    assert old.label == "dead_end" and old.trial_results[0].end == TrialEnd.RETREAT
    # turned 137 deg and out through the mouth: past the line by more than 0.1 m is a retreat, 0.7 m on
    out = run(INSIDE, GEO, ScriptIM("R" * 10 + "F" * 30), cond, np.random.default_rng(0), crit, lim)
    assert out.label == "dead_end" and out.trial_results[0].end == TrialEnd.RETREAT
    assert out.sequence == "R" * 10 + "F" * 13                  # 0.7 / cos(43 deg) / 0.077 = 12.4: the 13th


def test_approach_moves_by_hand():
    assert approach_moves((1.0, 0.0), 0.0, 0.077, 13.7) == list(parse_moves("F" * 13))        # 1 / 0.077 = 13.0
    # 45 deg left: 3 turns (41.1 deg), 1.414 / 0.077 = 18.4 -> 18 steps, back onto the axis: 3 right
    assert approach_moves((1.0, 1.0), 0.0, 0.077, 13.7) == list(parse_moves("LLL" + "F" * 18 + "RRR"))
    # to the right, the axis 20 deg left of the heading: 2 right, 13 steps, then 20 + 27.4 = 47.4 deg: 3 left
    assert approach_moves((0.9, -0.5), 20.0, 0.077, 13.7) == list(parse_moves("RR" + "F" * 13 + "LLL"))


@pytest.mark.parametrize("run", [pta.simulate.simulate_run, pta.simulate_fast.simulate_run_fast])
def test_a_start_before_the_mouth_imagines_the_drive_to_it_first(run):
    crit = CorridorCriterion(approach_mouth_m=0.6, step_m=0.077, turn_deg=13.7)
    lim = Limits(max_trials=1, max_steps=90)
    app = approach_of(MOUTH, GEO, crit, lim.w_max)                  # the mouth 1.5 m ahead: 19 steps (1.46 m)
    assert app.moves == tuple(parse_moves("F" * 19)) and app.fm_invocations == 19
    expect = MOUTH
    for _ in range(19):
        expect = GEO.predict(expect, parse_moves("F")[0])
    assert app.s0 == pytest.approx(expect)
    assert perceived_mouth(app.s0).offset_m < 0.6                         # there: no second approach
    assert approach_of(MOUTH, GEO, CorridorCriterion(approach_mouth_m=1.6), lim.w_max) is None   # near enough
    assert approach_of(MOUTH, GEO, CorridorCriterion(approach_mouth_m=None), lim.w_max) is None  # off
    # the escape that turned off before the mouth now starts at the mouth; the run is told from the start
    r = run(MOUTH, GEO, ScriptIM(ESCAPE), Condition.parse("DET/NONE/FULL"), np.random.default_rng(0), crit, lim)
    there = run(app.s0, GEO, ScriptIM(ESCAPE), Condition.parse("DET/NONE/FULL"), np.random.default_rng(0),
                CorridorCriterion(approach_mouth_m=None, step_m=0.077, turn_deg=13.7), lim)
    assert r.sequence == "F" * 19 + there.sequence and r.trial_results[0].end == there.trial_results[0].end
    assert r.fm_invocations == there.fm_invocations + 19 and r.im_invocations == there.im_invocations


def test_the_approach_stops_before_a_move_that_would_collide():
    # an obstacle 0.9 m straight ahead, between the robot and the mouth 1.5 m ahead
    s0 = state([(1.5, 1.5), (1.5, -1.5), (0.9, 0.0)])
    lim = Limits()
    app = approach_of(s0, GEO, CorridorCriterion(approach_mouth_m=0.6), lim.w_max)
    assert app is not None and app.moves == tuple(parse_moves("F" * len(app.moves)))
    assert 0 < len(app.moves) < 19 and max(app.s0[:, 0]) <= lim.w_max
    assert GEO.predict(app.s0, parse_moves("F")[0])[:, 0].max() > lim.w_max    # one more step collides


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

    def crit(**kw):                                         # the rule alone, without the imagined approach
        return CorridorCriterion(approach_mouth_m=None, **kw)
    old = run(MOUTH, GEO, ScriptIM(ESCAPE), cond, np.random.default_rng(0),
              crit(progress_from="start"), lim)
    assert old.trial_results[0].end == TrialEnd.MET and old.label == "corridor"
    new = run(MOUTH, GEO, ScriptIM(ESCAPE), cond, np.random.default_rng(0), crit(), lim)
    assert new.trial_results[0].end == TrialEnd.PROGRESS and new.label == "dead_end"
    # with progress relaxed (0.5 m along the axis is reached at 1.4 m of the walk), the line it never crossed
    loose = run(MOUTH, GEO, ScriptIM(ESCAPE), cond, np.random.default_rng(0), crit(min_progress_m=-1.0), lim)
    assert loose.trial_results[0].end == TrialEnd.PROGRESS and loose.label == "dead_end"
    # straight on between them it is one, and only once 0.3 m past the mouth line (not 0.3 m from the start)
    through = run(MOUTH, GEO, ScriptIM(""), cond, np.random.default_rng(0), crit(), lim)
    assert through.trial_results[0].end == TrialEnd.MET
    n_f = through.sequence.count("F")
    assert n_f * 0.077 >= 1.5 + 0.3 > (n_f - 1) * 0.077 - 0.077 * 3   # met within a few steps of 1.8 m
    early = run(MOUTH, GEO, ScriptIM(""), cond, np.random.default_rng(0), crit(progress_from="start"), lim)
    assert early.sequence.count("F") < n_f


# A U of obstacles: walls 1 m to each side from 0.5 m to 3.0 m ahead, a back wall 3.3 m ahead, and one opening
# in the left wall between 1.4 m and 2.5 m (0.70 m between the surfaces); the mouth (0.5 m, +-1 m) is no opening.
LEFT = [(0.5, 1.0), (1.0, 1.0), (1.4, 1.0), (2.5, 1.0), (3.0, 1.0)]
U = LEFT + [(a, -1.0) for a in (0.5, 1.0, 1.5, 2.0, 2.5, 3.0)] + [(3.3, 0.6), (3.3, 0.0), (3.3, -0.6)]


# radius, w offset, pan, step, turn, least gap, turn limits, tactile threshold (215 px: contact at 0.48 m)
AIM_GEOM = np.array([0.2, 0.0, 1571.0, 0.077, 13.7, 0.7, 20.0, 10.0, 215.0])


def test_aimed_restart_branches_where_the_first_trial_sees_the_opening_and_turns_toward_it():
    s0 = state(U)
    first = parse_moves("F" * 36)                           # straight up the middle, 2.76 m
    out = np.zeros((4, 6), np.int64)
    n = aim_restarts(first, len(first), s0, AIM_GEOM, out)
    assert n == 2                                           # one opening; the mouth and the walls' gaps are none
    k, r, side, ahead, r2, _ = out[0]                       # the first row: turned toward it, the IM goes on
    assert (side, ahead, r2) == (0, 0, 0)                   # left, no steps, no second turn
    # the nearest pose within the first two thirds (k <= 24, 1.85 m) whose line to the opening is clear: the
    # target is its midpoint (1.95 m, 1.0 m) pushed 0.2 m outward (1.95, 1.2); from (0.077 k, 0) it bears
    # atan2(1.2, 1.95 - 0.077 k), rounded to 13.7 deg steps
    assert k == 24
    bear = math.degrees(math.atan2(1.2, 1.95 - 0.077 * 24))
    assert r == int(math.floor(bear / 13.7 + 0.5)) == 6
    # the second row: the same opening through its gate, 0.6 m inside its midpoint along its normal (1.95, 0.4);
    # the nearest pose is again k = 24 (1.848, 0), 0.41 m from the gate: turn toward it, drive there, then turn
    # toward the target from where the whole rotations and steps end
    k, r, side, ahead, r2, _ = out[1]
    assert (k, side) == (24, 0)
    bear = math.degrees(math.atan2(0.4, 1.95 - 0.077 * 24))
    assert r == int(math.floor(bear / 13.7 + 0.5)) == 6
    assert ahead == round(math.hypot(0.4, 1.95 - 0.077 * 24) / 0.077) == 5
    # 6 x 13.7 = 82.2 deg, 5 x 0.077 m: the drive ends at (1.900, 0.381); the target (1.95, 1.2) bears 86.5 deg
    # from there, 4.3 deg more: no rotation (the normal, 90 deg, would take one)
    end = (0.077 * 24 + 5 * 0.077 * math.cos(math.radians(82.2)), 5 * 0.077 * math.sin(math.radians(82.2)))
    assert round((math.degrees(math.atan2(1.2 - end[1], 1.95 - end[0])) - 82.2) / 13.7) == 0 == r2
    # a gap narrower than the least opening is none
    narrow = AIM_GEOM.copy()
    narrow[5] = 0.75
    assert aim_restarts(first, len(first), s0, narrow, out) == 0


def test_aimed_restarts_branch_only_where_the_turn_limits_leave_room_for_the_turns():
    s0 = state(U)
    first = parse_moves("LR" * 5 + "F" * 40)                # 10 turns on the spot, then straight up the middle
    out = np.zeros((4, 6), np.int64)
    assert aim_restarts(first, len(first), s0, AIM_GEOM, out) == 2
    # with room for 20 turns the nearest pose is the last of the first two thirds (k = 33, 1.77 m up)
    assert out[0, 0] == 33 and 10 + out[0, 1] <= 20
    tight = AIM_GEOM.copy()
    tight[6] = 15.0                                         # 15 turns: after the 10 on the spot 5 are left
    n = aim_restarts(first, len(first), s0, tight, out)
    # so the first row branches at the nearest pose from which 5 rotations turn toward the target (1.95, 1.2):
    # its bearing below 5.5 x 13.7 = 75.35 deg, i.e. 1.95 - x > 1.2 / tan(75.35 deg) = 0.314 m: x = 0.077 k' < 1.636,
    # k' = 21 steps up the middle (k = 31), not the nearest pose (k = 33: 81.5 deg, 6 rotations)
    assert n >= 1
    assert tuple(out[0, :2]) == (31, 5)
    for k, r, _, _, r2, _ in out[:n]:
        turns_before = sum(1 for m in first[:k] if m != 0)
        assert turns_before + r + r2 <= 15
    tight[7] = 0.0                                          # no left-right imbalance allowed: no turn at all
    assert aim_restarts(first, len(first), s0, tight, out) == 0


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
    assert len(first) == 47 and seqs[1].startswith("F" * 25 + "L" * 6) and seqs[1][31] == "L"   # then the IM
    # the opening again, through its gate (1.95, 0.4): from the same pose (0.4013 m away with the criterion's
    # default step 0.0767 m: 5.2 steps, 5) it bears 85.4 deg (6 rotations: 82.2 deg); the drive ends at
    # (1.970, 0.380), from where the target (1.95, 1.2) bears 91.4 deg: 1 more rotation; then the IM
    assert round(math.hypot(1.95 - 0.0767 * 25, 0.4) / 0.0767) == 5
    assert round(math.degrees(math.atan2(0.4, 1.95 - 0.0767 * 25)) / 13.7) == 6
    assert seqs[2].startswith("F" * 25 + "L" * 6 + "F" * 5 + "L") and seqs[2][37] == "L"
    k = min(int(0.5 * (2 * len(first) // 3 + 1)), 2 * len(first) // 3)
    assert seqs[3][:k] == first[:k] and seqs[3][k:k + 3] in ("LLL", "RRR")   # then the schedule, side drawn
    off = run(s0, GEO, ScriptIM("F" * 36 + "L", "L"), Condition.parse("DET/NONE/PARTIAL"), np.random.default_rng(0),
              CorridorCriterion(max_turns=10, max_turn_imbalance=99, clear_ahead_deg=None, min_progress_m=None,
                                max_retreat_m=None), Limits(max_trials=4, partial_schedule=((0.5, 3),), partial_aim=0))
    assert off.sequences[1][:k] == first[:k] and off.sequences[1][k:k + 3] in ("LLL", "RRR")


def test_reference_and_twin_agree_with_the_mouth_the_approach_and_the_aims_on_the_u():
    # the stub IM has circle-span arrays, so the twin runs compiled (a ScriptIM would run the reference twice)
    im = stub_im()
    assert pta.simulate_fast.span_arrays_of(im) is not None
    rng = np.random.default_rng(5)
    seen = {"approach": 0, "inside": 0, "driven aim": 0, "retreat": 0, "met": 0}
    for _ in range(24):
        pts = [(a + rng.normal(0, 0.1), l + rng.normal(0, 0.1)) for a, l in U]
        turn = rng.uniform(-15, 15)
        shift = rng.uniform(-1.0, 0.7)                     # 0.5 m before the mouth line to 1.2 m inside
        c, s = math.cos(math.radians(turn)), math.sin(math.radians(turn))
        pts = [((a - shift) * c + l * s, -(a - shift) * s + l * c) for a, l in pts]
        s0 = state(pts)
        seed = int(rng.integers(1 << 30))
        for cond in ("DET/FORWARD-CONTINUE/PARTIAL", "PROB/FORWARD/PARTIAL", "RANDOM/FORWARD/PARTIAL"):
            a = pta.simulate.simulate_run(s0, GEO, im, Condition.parse(cond), np.random.default_rng(seed))
            b = pta.simulate_fast.simulate_run_fast(s0, GEO, im, Condition.parse(cond), np.random.default_rng(seed))
            assert a == b
            crit = CorridorCriterion()
            app = approach_of(s0, GEO, crit, Limits().w_max)
            seen["approach"] += app is not None
            seen["inside"] += perceived_mouth(s0).offset_m < 0
            seen["retreat"] += any(t.end == TrialEnd.RETREAT for t in a.trial_results)
            seen["met"] += a.label == "corridor"
            out = np.zeros((4, 6), np.int64)
            first = np.asarray(parse_moves(a.trial_results[0].sequence), np.int64)
            n = aim_restarts(first, len(first), s0, pta.simulate.aim_geometry(GEO, crit, Limits()), out)
            driven = out[:n, 3] > 0                         # (without an approach: the aims are the run's own)
            seen["driven aim"] += app is None and driven.any() and a.trials > 1 + int(driven.argmax())
    assert all(v > 0 for v in seen.values()), seen         # the cases compared include every new rule

def test_the_twin_measures_a_retreat_from_the_mouth_line_as_the_reference_does(monkeypatch):
    # starts 0.3-1.2 m inside the U; where measuring the retreat from the start instead of the line changes the
    # reference's run, the compiled twin must follow the line too
    im = stub_im()
    rng = np.random.default_rng(9)
    cases = []
    for _ in range(30):
        pts = [(a + rng.normal(0, 0.1), l + rng.normal(0, 0.1)) for a, l in U]
        turn, shift = rng.uniform(-15, 15), rng.uniform(0.3, 1.2)
        c, s = math.cos(math.radians(turn)), math.sin(math.radians(turn))
        cases.append((state([((a - shift) * c + l * s, -(a - shift) * s + l * c) for a, l in pts]),
                      int(rng.integers(1 << 30))))
    cond = Condition.parse("RANDOM/FORWARD/PARTIAL")
    crit, lim = CorridorCriterion(), Limits(max_trials=30)      # the paper's 30 trials: more room for a retreat
    new = [pta.simulate.simulate_run(s0, GEO, im, cond, np.random.default_rng(seed), crit, lim) for s0, seed in cases]
    fast = [pta.simulate_fast.simulate_run_fast(s0, GEO, im, cond, np.random.default_rng(seed), crit, lim)
            for s0, seed in cases]
    mouth_of = pta.simulate.mouth_of

    def from_start(*args):
        m = mouth_of(*args)
        return m if m.offset_m >= 0 else pta.simulate.Mouth(0.0, m.axis_deg)
    monkeypatch.setattr(pta.simulate, "mouth_of", from_start)
    old = [pta.simulate.simulate_run(s0, GEO, im, cond, np.random.default_rng(seed), crit, lim) for s0, seed in cases]
    assert sum(a != b for a, b in zip(new, old)) >= 3                 # the rule matters in these cases
    assert fast == new


def _drive(first, k, r, side, ahead, step=0.077, turn=13.7):
    """The points of a gate restart's drive, replayed by hand: the pose after first[:k], r rotations, the steps."""
    x = y = h = 0.0
    for m in first[:k]:
        if m == 0:
            x, y = x + step * math.cos(math.radians(h)), y + step * math.sin(math.radians(h))
        else:
            h += turn if m == 1 else -turn
    h += turn * r * (1 if side == 0 else -1)
    return np.array([(x + j * step * math.cos(math.radians(h)), y + j * step * math.sin(math.radians(h)))
                     for j in range(ahead + 1)])


def _clearance(points, obstacles):
    return min(math.hypot(px - ox, py - oy) for px, py in points for ox, oy in obstacles)


def test_a_gate_restart_prefers_a_drive_whose_whole_steps_pass_every_obstacle_clear_of_contact():
    # the first trial heads 27.4 deg left, toward the left wall's obstacle at (1.4, 1.0): the pose nearest the gate
    # (1.95, 0.4) lies close by that obstacle, and the drive from it passes within contact (0.48 m, the tactile
    # threshold's 215 px) + 0.05 m of it; the gate restart branches from a pose whose drive passes clear instead
    s0 = state(U)
    first = parse_moves("LL" + "F" * 40)
    out = np.zeros((4, 6), np.int64)
    assert aim_restarts(first, len(first), s0, AIM_GEOM, out) == 2
    k, r, side, ahead, _, _ = out[1]
    assert _clearance(_drive(first, k, r, side, ahead), U) >= 0.48 + 0.05 - 1e-3
    poses = [_drive(first, j, 0, 0, 0)[0] for j in range(2 * len(first) // 3 + 1)]
    near = int(np.argmin([math.hypot(1.95 - x, 0.4 - y) for x, y in poses]))
    head = 2 * 13.7 if near >= 2 else near * 13.7
    bear = math.degrees(math.atan2(0.4 - poses[near][1], 1.95 - poses[near][0])) - head
    r_near = round(abs(bear) / 13.7)
    f_near = round(math.hypot(1.95 - poses[near][0], 0.4 - poses[near][1]) / 0.077)
    assert _clearance(_drive(first, near, r_near, 0 if bear > 0 else 1, f_near), U) < 0.48 + 0.05
    assert k != near
    # where no drive passes clear (contact at 1.67 m: a threshold of 60 px), the nearest pose is taken all the same
    blind = AIM_GEOM.copy()
    blind[8] = 60.0
    assert aim_restarts(parse_moves("F" * 36), 36, s0, blind, out) == 2
    assert out[1, 0] == 24 and out[1, 3] == 5
