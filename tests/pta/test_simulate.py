"""Long-term internal simulation (paper Sects. 3.4, 4.1): modes and criteria on hand-built cases,
invocation counts traced by hand, and the compiled twin held to the scalar reference.

The cases start from the paper's criterion and limits (data/config-paper.yaml: paper_criterion,
paper_limits) and change what each one varies; the code's own defaults are ours."""
import math

import numpy as np
import pytest

from pta.forward import CorrectionStep, ForwardModel, GeometricFM, PaperFM
from pta.geometry import width_at, x_of_bearing
from pta.moves import Move, format_moves, parse_moves
import pta.simulate
import pta.simulate_fast
from pta.simulate import CONDITIONS, Condition, PartialFrom, PartialTurns, TrialEnd, net_rotation_deg, progress_m
from pta.simulate_fast import CircleSpanIM, spawn_generators
from robot.modelfiles.fm import load_model
from tests.helpers.paper_profile import paper_criterion, paper_limits


# The reference, its compiled twin and the batch, with the paper's criterion and limits where a case gives none
def simulate_run(s0, fm, im, condition, rng, criterion=None, limits=None):
    return pta.simulate.simulate_run(s0, fm, im, condition, rng, criterion or paper_criterion(),
                                     limits or paper_limits())


def simulate_run_fast(s0, fm, im, condition, rng, criterion=None, limits=None):
    return pta.simulate_fast.simulate_run_fast(s0, fm, im, condition, rng, criterion or paper_criterion(),
                                               limits or paper_limits())


def simulate_runs(s0_batch, fm, im, condition, rngs, criterion=None, limits=None):
    return pta.simulate_fast.simulate_runs(s0_batch, fm, im, condition, rngs, criterion or paper_criterion(),
                                           limits or paper_limits())


PAPER = ForwardModel(PaperFM(), None)                     # rotations exactly (0, +-60, 0)
ONE = paper_limits(max_trials=1)
EMPTY = np.empty((0, 3))
BLOCK = np.array([[200.0, 0.0, 150.0]])                   # straight ahead: every forward collides (w + 40)
# Module outputs (F-L, F-R, L-R) for which IM-DET picks each move (goodness 1 vs 0, paper Eq. 5)
Q_FOR = {Move.FORWARD: (1.0, 1.0, 0.5), Move.LEFT: (0.0, 0.5, 1.0), Move.RIGHT: (0.5, 0.0, 0.0)}


class ScriptIM:
    """Says the scripted moves in turn, then ``then`` for ever; records the states it saw."""

    def __init__(self, script: str, then: str = "F"):
        self.script = list(parse_moves(script))
        self.then = Move.from_letter(then)
        self.seen = []

    def qhat(self, s):
        assert s.shape[0] == 1 and s.shape[-1] == 3
        self.seen.append(np.array(s[0]))
        m = self.script.pop(0) if self.script else self.then
        return np.array([Q_FOR[Move(int(m))]])


def run(script, cond, s0=EMPTY, then="F", fm=PAPER, criterion=paper_criterion(), limits=ONE, seed=0):
    im = ScriptIM(script, then)
    return simulate_run(s0, fm, im, Condition.parse(cond), np.random.default_rng(seed), criterion, limits), im


# --------------------------------------------------------------------------- anti-oscillation
def test_continue_turns_a_cancelling_turn_into_the_previous_direction():
    r_none, _ = run("FLR", "DET/NONE/FULL")
    r_cont, _ = run("FLR", "DET/CONTINUE/FULL")
    assert r_none.sequence == "FLR" + "F" * 57
    assert r_cont.sequence == "FLL" + "F" * 57
    r_cont, _ = run("RL", "DET/CONTINUE/FULL")
    assert r_cont.sequence.startswith("RRF")


def test_forward_deletes_the_pair_and_inserts_a_forward_counted_by_hand():
    r, im = run("FLRL", "DET/FORWARD/FULL")
    assert r.sequence == "FFL" + "F" * 57
    # IM: F, L, R, L, then 57 F = 61.  FM: the 60 moves of the sequence (the inserted F is the
    # tested forward's prediction) + the deleted L + the run for the cancelling R = 62.
    assert (r.im_invocations, r.fm_invocations, r.trials, r.label) == (61, 62, 1, "corridor")
    # the IM decided its 4th move on the state after F, F (the L-R pair gone, x back where it was)
    assert np.array_equal(im.seen[3], im.seen[0])          # no obstacles: both empty
    r2, im2 = run("FLRL", "DET/FORWARD/FULL", s0=np.array([[50.0, -300.0, 100.0]]))
    expected = PAPER.predict_one(PAPER.predict_one((50.0, -300.0, 100.0), 0), 0)
    np.testing.assert_allclose(im2.seen[3][0], expected, rtol=0, atol=1e-12)


def test_forward_lets_the_im_decide_again_when_forward_collides():
    r, im = run("LRF", "DET/FORWARD/FULL", s0=BLOCK)
    assert r.sequence == "F" and r.trial_results[0].end == TrialEnd.COLLISION
    assert (r.im_invocations, r.fm_invocations) == (3, 4)   # L; R-run + tested F; F
    np.testing.assert_allclose(im.seen[2], BLOCK, atol=1e-12)  # decided again on the restored state


def test_forward_continue_inserts_two_turns_of_the_first_direction_when_forward_collides():
    r, _ = run("LRF", "DET/FORWARD-CONTINUE/FULL", s0=BLOCK)
    assert r.sequence == "LLF" and r.trial_results[0].end == TrialEnd.COLLISION
    assert (r.im_invocations, r.fm_invocations) == (3, 6)   # L; R-run + tested F + L + L; F
    r, _ = run("RLF", "DET/FORWARD-CONTINUE/FULL", s0=BLOCK)
    assert r.sequence == "RRF"
    r, _ = run("FLR", "DET/FORWARD-CONTINUE/FULL")           # forward free: a forward, as FORWARD
    assert r.sequence == "FF" + "F" * 58


class DeadlockIM:
    """A deterministic IM (a function of the state alone): left while the obstacle is at x < 30
    px, else right -- with an obstacle ahead it says L, R, L, R, ... for ever."""

    def qhat(self, s):
        return np.array([Q_FOR[Move.LEFT] if s[0, 0, 1] < 30 else Q_FOR[Move.RIGHT]])


def test_the_300_invocation_cap_ends_an_im_det_deadlock_under_forward():
    r = simulate_run(BLOCK, PAPER, DeadlockIM(), Condition.parse("DET/FORWARD/FULL"),
                     np.random.default_rng(0), limits=ONE)
    t = r.trial_results[0]
    assert t.end == TrialEnd.IM_CAP and r.label == "dead_end"
    assert t.im_invocations == 300 and t.sequence == ""     # the 300th decision was an R, deleted
    assert t.fm_invocations == 150 * 3                      # per L, R: the L, the R-run, the tested F
    r = simulate_run(BLOCK, PAPER, DeadlockIM(), Condition.parse("DET/FORWARD/FULL"),
                     np.random.default_rng(0), limits=paper_limits(max_trials=1, max_im_invocations=7))
    assert r.im_invocations == 7 and r.sequence == "L"


# --------------------------------------------------------------------------- restart
def test_partial_keeps_a_prefix_within_two_thirds_then_three_equal_rotations():
    geo = ForwardModel(GeometricFM(), None)
    w = float(width_at(1.5, 0.2))
    s0 = np.array([[w, 0.0, 87.0 + 0.265 * w]])             # 1.5 m ahead: all-forward collides
    ks, dirs = set(), set()
    for seed in range(40):
        im = ScriptIM("", "F")
        r = simulate_run(s0, geo, im, Condition.parse("DET/NONE/PARTIAL"), np.random.default_rng(seed),
                         limits=paper_limits(max_trials=2))
        first, second = r.trial_results
        n = len(first.sequence)
        assert first.sequence == "F" * n and first.end == TrialEnd.COLLISION and n > 6
        u = np.random.default_rng(seed).random(2)           # DET draws nothing but the restart's two
        k = int(u[0] * (2 * n // 3 + 1))
        turn = "L" if u[1] < 0.5 else "R"
        assert 0 <= k <= 2 * n // 3
        assert second.sequence.startswith("F" * k + turn * 3)
        assert second.fm_invocations == len(second.sequence) - k   # the prefix is reused, not recomputed
        ks.add(k)
        dirs.add(turn)
    assert dirs == {"L", "R"} and len(ks) >= 4


def _ring(d=1.5, n=16):
    """n obstacles d m away all round: every all-forward trial collides, whatever its heading."""
    w = float(width_at(d, 0.2))
    return np.array([[w, x, 87.0 + 0.265 * w] for x in np.arange(n) * 1571 / n - 785.0])


def _partial_runs(limits, seeds=range(30)):
    """(first trial, later trials, the run's raw stream) of DET/NONE/PARTIAL runs on the ring."""
    geo = ForwardModel(GeometricFM(), None)
    for seed in seeds:
        r = simulate_run(_ring(), geo, ScriptIM("", "F"), Condition.parse("DET/NONE/PARTIAL"),
                         np.random.default_rng(seed), paper_criterion(max_turns=99, max_turn_imbalance=99), limits)
        assert r.trials == limits.max_trials and all(t.end == TrialEnd.COLLISION for t in r.trial_results)
        yield r.trial_results[0], r.trial_results[1:], iter(np.random.default_rng(seed).random(40))


def test_partial_from_the_first_trial_branches_every_restart_off_the_first_sequence():
    other = 0
    for first, later, u in _partial_runs(paper_limits(max_trials=4, partial_from=PartialFrom.FIRST)):
        n = len(first.sequence)                              # k's range is the first trial's, not the last's
        for t in later:
            k = int(next(u) * (2 * n // 3 + 1))
            turn = "L" if next(u) < 0.5 else "R"
            assert t.sequence.startswith(first.sequence[:k] + turn * 3 + "F")
            assert t.fm_invocations == len(t.sequence) - k   # the prefix is reused, not recomputed
        other += sum(2 * len(t.sequence) // 3 != 2 * n // 3 for t in later[:-1])
    assert other > 10                                        # branching off the previous would draw otherwise


def test_partial_from_the_previous_trial_is_the_paper_default():
    assert paper_limits().partial_from == PartialFrom.PREVIOUS and paper_limits().partial_turns == PartialTurns.RANDOM
    assert paper_limits().partial_rotations == (3, 3)
    for first, later, u in _partial_runs(paper_limits(max_trials=3)):
        prev = first.sequence
        for t in later:
            k = int(next(u) * (2 * len(prev) // 3 + 1))
            turn = "L" if next(u) < 0.5 else "R"
            assert t.sequence.startswith(prev[:k] + turn * 3 + "F")
            prev = t.sequence


def test_partial_alternate_draws_the_first_direction_then_turns_the_other_way_each_restart():
    firsts = set()
    for first, later, u in _partial_runs(paper_limits(max_trials=5, partial_turns=PartialTurns.ALTERNATE)):
        prev, turn = first.sequence, None
        for t in later:
            k = int(next(u) * (2 * len(prev) // 3 + 1))
            if turn is None:
                turn = "L" if next(u) < 0.5 else "R"
                firsts.add(turn)
            else:
                turn = {"L": "R", "R": "L"}[turn]
            assert t.sequence.startswith(prev[:k] + turn * 3 + "F")
            prev = t.sequence
    assert firsts == {"L", "R"}


@pytest.mark.parametrize("lo, hi", [(2, 6), (3, 4)])
def test_partial_rotations_drawn_in_their_range(lo, hi):
    seen = set()
    for first, later, u in _partial_runs(paper_limits(max_trials=4, partial_rotations=(lo, hi))):
        prev = first.sequence
        for t in later:
            k = int(next(u) * (2 * len(prev) // 3 + 1))
            turn = "L" if next(u) < 0.5 else "R"
            r = lo + int(next(u) * (hi - lo + 1))
            assert t.sequence.startswith(prev[:k] + turn * r + "F")
            seen.add(r)
            prev = t.sequence
    assert seen == set(range(lo, hi + 1))


def test_partial_schedule_fixes_the_first_restarts_pair_by_pair_then_draws():
    # stage 1 (restarts 1, 2): 40 % of the branch range, 6 rotations; stage 2 (3, 4): the top
    # of the range (the fraction 1.0 clipped to floor(2n/3)), 1 rotation; restarts 5, 6 draw
    # k and the rotations.  Only the first restart draws its direction (ALTERNATE).
    sch = ((0.4, 6), (1.0, 1))
    lim = paper_limits(max_trials=7, partial_from=PartialFrom.FIRST, partial_turns=PartialTurns.ALTERNATE,
                 partial_rotations=(3, 7), partial_schedule=sch)
    assert paper_limits().partial_schedule == ()                  # the paper: every restart draws
    firsts = set()
    for first, later, u in _partial_runs(lim):
        n = len(first.sequence)
        top = 2 * n // 3
        turn = None
        for j, t in enumerate(later, start=1):
            if j <= 4:
                frac, r = sch[(j - 1) // 2]
                k = min(int(frac * (top + 1)), top)
            else:
                k = int(next(u) * (top + 1))
            if turn is None:
                turn = "L" if next(u) < 0.5 else "R"
                firsts.add(turn)
            else:
                turn = {"L": "R", "R": "L"}[turn]
            if j > 4:
                r = 3 + int(next(u) * 5)
            assert t.sequence.startswith(first.sequence[:k] + turn * r + "F"), (j, t.sequence)
            assert t.fm_invocations == len(t.sequence) - k
        assert later[2].sequence.startswith(first.sequence[:top] + later[2].sequence[top] + "F")
    assert firsts == {"L", "R"}


@pytest.mark.parametrize("sch", [((1.2, 3),), ((-0.1, 3),), ((0.5, 0),), ((0.5,),), (0.5, 3), ((True, 3),),
                                 ((0.5, 2.5),), ((0.5, True),), "0.5"])
def test_partial_schedule_refuses_bad_values(sch):
    with pytest.raises(ValueError, match="partial_schedule"):
        paper_limits(partial_schedule=sch)


@pytest.mark.parametrize("kw, what", [
    ({"partial_from": "last"}, "partial_from"), ({"partial_turns": "both"}, "partial_turns"),
    ({"partial_rotations": (4, 3)}, "partial_rotations"), ({"partial_rotations": (0, 3)}, "partial_rotations"),
    ({"partial_rotations": 3}, "partial_rotations"), ({"partial_rotations": (3, 4.5)}, "partial_rotations")])
def test_partial_settings_refuse_bad_values(kw, what):
    with pytest.raises(ValueError, match=what):
        paper_limits(**kw)


# --------------------------------------------------------------------------- the criterion
@pytest.mark.parametrize("script, end, length", [
    ("LF" * 10 + "RF" * 10, TrialEnd.MET, 60),              # 20 turns, |L-R| up to 10: passes
    ("LF" * 10 + "RF" * 11, TrialEnd.TURNS, 41),            # the 21st turn (move 41) ends it
    ("LF" * 10, TrialEnd.MET, 60),                          # |L-R| = 10 at the end: passes
    ("LF" * 11, TrialEnd.IMBALANCE, 21),                    # the 11th left turn ends it
    ("RF" * 11, TrialEnd.IMBALANCE, 21),
])
def test_corridor_criterion_at_its_edges(script, end, length):
    r, _ = run(script, "DET/NONE/FULL")
    t = r.trial_results[0]
    assert (t.end, len(t.sequence)) == (end, length)
    assert r.label == ("corridor" if end == TrialEnd.MET else "dead_end")


def test_a_run_stops_at_the_first_trial_that_meets_the_criterion_and_counts_all_trials():
    r, _ = run("", "RANDOM/NONE/FULL", limits=paper_limits())     # no obstacles: the walk must only keep the turns
    assert r.label == "corridor" and r.trial_results[-1].end == TrialEnd.MET
    assert all(t.end != TrialEnd.MET for t in r.trial_results[:-1])
    assert r.fm_invocations == sum(len(t.sequence) for t in r.trial_results)   # NONE: one FM per move
    assert r.im_invocations == r.fm_invocations


def test_progress_and_net_rotation_by_hand():
    assert progress_m(parse_moves("FFLF"), 0.1, 90.0) == pytest.approx(0.2)
    assert progress_m(parse_moves("LLLF"), 0.1, 60.0) == pytest.approx(-0.1)
    assert progress_m(parse_moves("RFLF"), 0.1, 90.0) == pytest.approx(0.1)
    assert progress_m(parse_moves("LFRRF"), 0.5, 60.0) == pytest.approx(0.5)   # 0.5 cos 60 + 0.5 cos -60
    assert net_rotation_deg(parse_moves("LLRFL"), 13.7) == pytest.approx(27.4)


def test_progress_criterion_on_a_hand_built_trial():
    script = "F" * 20 + "L" * 5
    hand = 20 * 0.0767 + 35 * 0.0767 * math.cos(math.radians(5 * 13.7))    # 2.518 m
    for need, end in ((hand - 0.01, TrialEnd.MET), (hand + 0.01, TrialEnd.PROGRESS)):
        r, _ = run(script, "DET/NONE/FULL", criterion=paper_criterion(min_progress_m=need))
        assert r.trial_results[0].end == end and len(r.sequence) == 60
    r, _ = run("L" * 10, "DET/NONE/FULL")                   # the mouth escape: turns about, 'corridor'
    assert r.label == "corridor"
    r, _ = run("L" * 10, "DET/NONE/FULL", criterion=paper_criterion(min_progress_m=0.3))
    assert r.trial_results[0].end == TrialEnd.PROGRESS      # 50 x 0.0767 cos 137 deg < 0


def test_net_rotation_and_clearance_criteria():
    crit = paper_criterion(max_net_rotation_deg=90.0)
    r, _ = run("L" * 6, "DET/NONE/FULL", criterion=crit)    # 82.2 deg
    assert r.trial_results[0].end == TrialEnd.MET
    r, _ = run("L" * 7, "DET/NONE/FULL", criterion=crit)    # 95.9 deg
    assert r.trial_results[0].end == TrialEnd.NET_ROTATION
    geo = ForwardModel(GeometricFM(), None)
    w = float(width_at(1.0, 0.2))
    s0 = np.array([[w, 0.0, 87.0 + 0.265 * w]])
    r0, _ = run("", "DET/NONE/FULL", s0=s0, fm=geo)
    r1, _ = run("", "DET/NONE/FULL", s0=s0, fm=geo, criterion=paper_criterion(max_w_px=150.0))
    assert r0.trial_results[0].end == TrialEnd.COLLISION
    assert r1.trial_results[0].end == TrialEnd.CLEARANCE and len(r1.sequence) < len(r0.sequence)


def _obstacle(d, bearing_deg, fm):
    """One obstacle (w, x, y) at distance d m and bearing deg (+ = left) as the geometric FM sees it."""
    p = fm.params
    w = float(width_at(d, p.radius_m, p.pan_w, p.w_offset))
    return [w, float(x_of_bearing(math.radians(bearing_deg), p.pan_w)), 87.0 + 0.265 * w]


def test_through_criterion_meets_at_the_first_move_with_the_obstacle_behind():
    geo = ForwardModel(GeometricFM(), None)
    step = geo.params.step_m
    d, a = 1.0, 40.0                                        # 0.766 m ahead, 0.643 m to the left
    s0 = np.array([_obstacle(d, a, geo)])
    k_behind = math.floor(d * math.cos(math.radians(a)) / step) + 1    # first k with k step > 0.766: 10
    r, _ = run("", "DET/NONE/FULL", s0=s0, fm=geo, criterion=paper_criterion(clear_ahead_deg=90.0))
    assert r.trial_results[0].end == TrialEnd.MET and r.sequence == "F" * k_behind
    # a narrower 'ahead' (60 deg): behind sooner, where tan(bearing) = 0.643 / (0.766 - k step) > tan 60
    k60 = next(k for k in range(1, 60) if math.degrees(math.atan2(0.6428, 0.7660 - k * step)) > 60.0)
    r, _ = run("", "DET/NONE/FULL", s0=s0, fm=geo, criterion=paper_criterion(clear_ahead_deg=60.0))
    assert r.sequence == "F" * k60 and k60 < k_behind
    # through needs the end criteria too: progress 3 steps beyond k_behind's keeps it going 3 moves
    need = (k_behind + 3) * step - 1e-6
    r, _ = run("", "DET/NONE/FULL", s0=s0, fm=geo,
               criterion=paper_criterion(clear_ahead_deg=90.0, min_progress_m=need, step_m=step))
    assert r.trial_results[0].end == TrialEnd.MET and r.sequence == "F" * (k_behind + 3)


def test_through_criterion_fails_a_trial_that_only_survives_or_escapes_backwards():
    geo = ForwardModel(GeometricFM(), None)
    far = np.array([_obstacle(10.0, 5.0, geo)])             # 10 m ahead: 60 moves never pass it
    r, _ = run("", "DET/NONE/FULL", s0=far, fm=geo)
    assert r.label == "corridor"                            # the paper's rule: 60 moves survived
    r, _ = run("", "DET/NONE/FULL", s0=far, fm=geo, criterion=paper_criterion(clear_ahead_deg=90.0))
    assert (r.label, r.trial_results[0].end, len(r.sequence)) == ("dead_end", TrialEnd.NOT_CLEAR, 60)
    # turning about (13 x 13.7 deg) puts an obstacle ahead behind at once, with no progress
    near = np.array([_obstacle(1.5, 0.0, geo)])
    loose = dict(max_turn_imbalance=20, clear_ahead_deg=90.0)
    r, _ = run("L" * 13, "DET/NONE/FULL", s0=near, fm=geo, criterion=paper_criterion(**loose))
    assert r.trial_results[0].end == TrialEnd.MET and len(r.sequence) < 13
    r, _ = run("L" * 13, "DET/NONE/FULL", s0=near, fm=geo,
               criterion=paper_criterion(min_progress_m=0.3, **loose))
    assert (r.label, r.trial_results[0].end) == ("dead_end", TrialEnd.PROGRESS)   # behind it, going back
    # nothing perceived: through after the first move
    r, _ = run("", "DET/NONE/FULL", criterion=paper_criterion(clear_ahead_deg=90.0))
    assert r.trial_results[0].end == TrialEnd.MET and r.sequence == "F"
    with pytest.raises(ValueError, match="clear_ahead_deg"):
        paper_criterion(clear_ahead_deg=180.0)


def test_retreat_ends_the_trial_at_the_forward_move_that_goes_back_past_the_start():
    crit = paper_criterion(max_retreat_m=0.1, max_turn_imbalance=20)
    per_f = 0.0767 * math.cos(math.radians(-7 * 13.7))      # after 7 right turns (95.9 deg): -0.0079 m a move
    k = math.floor(0.1 / -per_f) + 1                         # forward moves until behind by more than 0.1 m: 13
    r, _ = run("R" * 7, "DET/NONE/FULL", criterion=crit)
    assert (r.trial_results[0].end, len(r.sequence)) == (TrialEnd.RETREAT, 7 + k)
    r, _ = run("R" * 7, "DET/NONE/FULL", criterion=paper_criterion(max_turn_imbalance=20))
    assert r.label == "corridor"                             # the paper's rule: 60 moves survived
    r, _ = run("L" * 13 + "RL" * 3, "DET/NONE/FULL", criterion=paper_criterion(max_retreat_m=0.0, max_turns=40,
                                                                                  max_turn_imbalance=20))
    assert len(r.sequence) == 20                             # turning about moves nothing ...
    assert r.trial_results[0].end == TrialEnd.RETREAT        # ... the first forward move after it does


def test_retreat_exactly_at_the_limit_is_allowed_in_both_implementations():
    """Headings 0 or 180 deg and 0.125 m steps keep every progress exact: a trial may stand exactly
    0.25 m behind its start; the RETREAT comes at the first forward move past it (-0.375 m)."""
    crit = paper_criterion(max_retreat_m=0.25, step_m=0.125, turn_deg=180.0, max_turns=60, max_turn_imbalance=60)
    cond, back = Condition.parse("RANDOM/NONE/FULL"), []
    for seed in range(40):
        a = simulate_run(EMPTY, PAPER, None, cond, np.random.default_rng(seed), crit, paper_limits(max_trials=5))
        b = simulate_run_fast(EMPTY, PAPER, None, cond, np.random.default_rng(seed), crit, paper_limits(max_trials=5))
        assert a == b
        back += [progress_m(parse_moves(t.sequence), 0.125, 180.0) for t in a.trial_results
                 if t.end == TrialEnd.RETREAT]
    assert len(back) > 20 and set(back) == {-0.375}


def test_conditions_parse_and_print():
    assert len(CONDITIONS) == 24 and len(set(CONDITIONS)) == 24
    c = Condition.parse("prob/forward-continue/full")
    assert str(c) == "PROB/FORWARD-CONTINUE/FULL"
    for bad in ("DET/FORWARD", "DET/SIDEWAYS/FULL", "SMART/NONE/FULL"):
        with pytest.raises(ValueError):
            Condition.parse(bad)


# --------------------------------------------------------------------------- the circle-span IM
def test_blob_image_by_hand_and_wrapping():
    # a 20 x 9 image with sx = sy = 1 and h-hat = 0: u = x + 10, v = y, r = w / 2
    im = CircleSpanIM(np.zeros((3, 9, 20)), [0.5] * 3, (0.0, 0.0, 0.0, 1.0, 20, 9, 20, 9))
    plus = [(4, 10), (5, 9), (5, 10), (5, 11), (6, 10)]
    img = im.image(np.array([[[2.4, 0.5, 5.5]]]))[0]        # centre of pixel (5, 10), r = 1.2
    assert sorted(zip(*np.nonzero(img))) == plus
    img = im.image(np.array([[[2.0, 0.5, 5.5]]]))[0]        # r = 1: distance 1 is inside (<=)
    assert sorted(zip(*np.nonzero(img))) == plus
    img = im.image(np.array([[[2.4, -9.5, 5.5]]]))[0]       # centre in column 0: wraps to 19
    assert sorted(zip(*np.nonzero(img))) == [(4, 0), (5, 0), (5, 1), (5, 19), (6, 0)]
    img = im.image(np.array([[[2.4, -9.5, 5.5], [np.nan, 0.0, 0.0]]]))[0]   # NaN row: absent
    assert img.sum() == 5
    from pta.simulate_fast import _qhat_spans               # the compiled runs cover the same pixels
    beta = np.zeros((3, 9, 20))
    beta[0] = 1.0                                           # module 0 counts white pixels
    beta[1, 5] = np.arange(20)                              # module 1 sums the columns of row 5
    counter = CircleSpanIM(beta, [0.0] * 3, im.mapping)
    for s, count, cols in (([2.4, 0.5, 5.5], 5, 9 + 10 + 11), ([2.0, 0.5, 5.5], 5, 30),
                           ([2.4, -9.5, 5.5], 5, 0 + 1 + 19), ([0.0, 0.5, 5.5], 1, 10)):
        q = np.empty(3)
        buf = np.empty((9, 4), np.int64)
        _qhat_spans(np.array([s]), 1, *counter.span_arrays(), q, buf, buf.copy(), np.zeros(9, np.int64))
        assert (q[0], q[1]) == (count, cols)


def _random_states(rng, n_states, lo=3, hi=12):
    out = []
    for _ in range(n_states):
        n = int(rng.integers(lo, hi))
        w = rng.uniform(20, 190, n)
        out.append(np.stack([w, rng.uniform(-785, 785, n), 87 + 0.3 * w + rng.normal(0, 2, n)], 1))
    return out


def test_compiled_spans_equal_drawing_then_dot_product(rng):
    from pta.simulate_fast import _qhat_spans
    beta = rng.normal(0, 1e-3, (3, 42, 197))
    im = CircleSpanIM(beta, rng.normal(0.5, 0.1, 3))
    for s in _random_states(rng, 30, 8, 25):                # crowded: circles overlap and wrap
        q = np.empty(3)
        n = len(s)
        buf = np.empty((42, 3 * n + 1), np.int64)
        _qhat_spans(s, n, *im.span_arrays(), q, buf, buf.copy(), np.zeros(42, np.int64))
        np.testing.assert_allclose(q, im.qhat(s[None])[0], rtol=0, atol=1e-12)
    dyadic = CircleSpanIM(np.round(beta * 2**20) / 2**20, [0.5, 0.25, 0.75])    # sums exact in any order
    for s in _random_states(rng, 30, 8, 25):
        q = np.empty(3)
        n = len(s)
        buf = np.empty((42, 3 * n + 1), np.int64)
        _qhat_spans(s, n, *dyadic.span_arrays(), q, buf, buf.copy(), np.zeros(42, np.int64))
        assert np.array_equal(q, dyadic.qhat(s[None])[0])       # the same pixels, bit for bit


def stub_im():
    """Turns away from obstacles ahead; dyadic coefficients, so every sum is exact in any order."""
    h, w = 42, 197
    cols = np.arange(w) + 0.5 - w / 2
    beta = np.zeros((3, h, w))
    beta[0][:, (cols > -25) & (cols < 35)] = -1 / 256
    beta[1][:, (cols > -35) & (cols < 25)] = -1 / 256
    beta[2][:, (cols > 0) & (cols < 60)] = 1 / 512
    beta[2][:, (cols < 0) & (cols > -60)] = -1 / 512
    return CircleSpanIM(beta, [45 / 64, 45 / 64, 0.5])


def test_stub_im_turns_away_from_an_obstacle_ahead():
    from pta.inverse import decide_det
    im = stub_im()
    s = np.array([[[120.0, 60.0, 120.0]], [[120.0, -60.0, 120.0]], [[120.0, 600.0, 120.0]]])
    assert list(decide_det(im.qhat(s))) == [Move.LEFT, Move.RIGHT, Move.FORWARD]


FILE_FM = ForwardModel(load_model("models/fm.yaml")[0], None)
PAPER_CORR = ForwardModel(PaperFM(), CorrectionStep())


@pytest.mark.parametrize("cond", CONDITIONS, ids=str)
def test_fast_equals_reference_in_every_condition(cond):
    rng = np.random.default_rng(CONDITIONS.index(cond))
    im = stub_im()
    limits = paper_limits(max_trials=5)
    for i, s0 in enumerate(_random_states(rng, 6)):
        fm = FILE_FM if i % 2 == 0 else PAPER_CORR
        seed = int(rng.integers(2**31))
        a = simulate_run(s0, fm, im, cond, np.random.default_rng(seed), limits=limits)
        b = simulate_run_fast(s0, fm, im, cond, np.random.default_rng(seed), limits=limits)
        assert a == b


def _through_equality(cond):
    """Fast == reference on random states under the through criterion; the trial ends seen."""
    rng = np.random.default_rng(100 + CONDITIONS.index(cond))
    im = stub_im()
    crit = paper_criterion(clear_ahead_deg=90.0, min_progress_m=0.3, max_retreat_m=0.1)
    limits = paper_limits(max_trials=6, max_steps=90)
    ends = set()
    for i, s0 in enumerate(_random_states(rng, 6)):
        fm = FILE_FM if i % 2 == 0 else PAPER_CORR
        seed = int(rng.integers(2**31))
        a = simulate_run(s0, fm, im, cond, np.random.default_rng(seed), crit, limits)
        b = simulate_run_fast(s0, fm, im, cond, np.random.default_rng(seed), crit, limits)
        assert a == b
        ends |= {t.end for t in a.trial_results}
    return ends


@pytest.mark.parametrize("cond", CONDITIONS, ids=str)
def test_fast_equals_reference_under_the_through_criterion_in_every_condition(cond):
    _through_equality(cond)


def test_the_through_equality_cases_reach_both_new_ends():
    ends = set().union(*(_through_equality(c) for c in CONDITIONS[:6]))
    assert {TrialEnd.MET, TrialEnd.NOT_CLEAR, TrialEnd.RETREAT} <= ends


@pytest.mark.parametrize("cond", ["DET/FORWARD-CONTINUE/PARTIAL", "PROB/FORWARD/FULL", "RANDOM/CONTINUE/PARTIAL"])
def test_fast_equals_reference_with_the_extra_criteria_and_full_runs(cond):
    cond = Condition.parse(cond)
    rng = np.random.default_rng(7)
    im = stub_im()
    crits = [paper_criterion(min_progress_m=0.3), paper_criterion(max_net_rotation_deg=60.0, max_w_px=190.0),
             paper_criterion(trials_to_agree=2, max_turns=12),
             paper_criterion(clear_ahead_deg=90.0, min_progress_m=0.3),
             paper_criterion(clear_ahead_deg=45.0, trials_to_agree=2, max_net_rotation_deg=90.0)]
    for i, s0 in enumerate(_random_states(rng, len(crits))):
        seed = int(rng.integers(2**31))
        crit = crits[i]
        limits = paper_limits() if i == 0 else paper_limits(max_trials=8, w_max=200.0, max_im_invocations=45 * i)
        a = simulate_run(s0, FILE_FM, im, cond, np.random.default_rng(seed), crit, limits)
        b = simulate_run_fast(s0, FILE_FM, im, cond, np.random.default_rng(seed), crit, limits)
        assert a == b


def test_same_seed_same_run_and_the_seed_matters():
    im = stub_im()
    s0 = _random_states(np.random.default_rng(3), 1)[0]
    for text in ("PROB/FORWARD/PARTIAL", "RANDOM/NONE/FULL"):
        cond = Condition.parse(text)
        a = simulate_run_fast(s0, FILE_FM, im, cond, np.random.default_rng(11))
        b = simulate_run_fast(s0, FILE_FM, im, cond, np.random.default_rng(11))
        assert a == b
        others = [simulate_run_fast(s0, FILE_FM, im, cond, np.random.default_rng(s)) for s in range(12, 16)]
        assert any(o.sequences != a.sequences for o in others)
    a = simulate_run(s0, FILE_FM, im, Condition.parse("PROB/NONE/FULL"), np.random.default_rng(5),
                     limits=paper_limits(max_trials=3))
    b = simulate_run(s0, FILE_FM, im, Condition.parse("PROB/NONE/FULL"), np.random.default_rng(5),
                     limits=paper_limits(max_trials=3))
    assert a == b


def test_runs_side_by_side_equal_runs_one_by_one():
    im = stub_im()
    states = _random_states(np.random.default_rng(4), 5)
    cond = Condition.parse("PROB/FORWARD-CONTINUE/PARTIAL")
    batch = simulate_runs(states, FILE_FM, im, cond, spawn_generators(8, 5))
    single = [simulate_run_fast(s, FILE_FM, im, cond, g) for s, g in zip(states, spawn_generators(8, 5))]
    assert batch == single
    with pytest.raises(ValueError):
        simulate_runs(states, FILE_FM, im, cond, spawn_generators(8, 4))


def test_nan_rows_are_absent_obstacles():
    im = stub_im()
    s0 = _random_states(np.random.default_rng(5), 1)[0]
    padded = np.vstack([s0, np.full((3, 3), np.nan)])
    cond = Condition.parse("DET/FORWARD-CONTINUE/PARTIAL")
    a = simulate_run_fast(s0, FILE_FM, im, cond, np.random.default_rng(1))
    assert simulate_run_fast(padded, FILE_FM, im, cond, np.random.default_rng(1)) == a
    assert simulate_run(padded, FILE_FM, im, cond, np.random.default_rng(1)) == a


def test_clearance_ends_the_trial_at_the_first_move_past_it_in_both_implementations():
    geo = ForwardModel(GeometricFM(), None)
    w0 = float(width_at(1.2, 0.2))
    s0 = np.array([[w0, 0.0, 87.0 + 0.265 * w0]])
    ws, s = [], tuple(s0[0])
    for _ in range(8):                                     # the approach, predicted by hand
        s = geo.predict_one(s, Move.FORWARD)
        ws.append(s[0])
    always_f = CircleSpanIM(np.zeros((3, 42, 197)), [1.0, 1.0, 0.5])
    crit = paper_criterion(max_w_px=ws[5] - 1e-9)        # the 6th forward is the first past it
    for impl in (simulate_run, simulate_run_fast):
        r = impl(s0, geo, always_f, Condition.parse("DET/NONE/FULL"), np.random.default_rng(0), crit, ONE)
        assert r.sequence == "F" * 6 and r.trial_results[0].end == TrialEnd.CLEARANCE


def test_det_full_repeats_the_same_trial_even_when_rotations_do_not_cancel():
    # IM-DET with FULL restarts always gives the same sequence (paper Sect. 4.1.3); with
    # rotations of 60 and 45 px a FORWARD deletion re-predicts a state that differs from s0,
    # which must not leak into the next trial's start.
    skew = ForwardModel(PaperFM(left=(0.0, 60.0, 0.0), right=(0.0, -45.0, 0.0)), None)
    im = stub_im()
    cond = Condition.parse("DET/FORWARD/FULL")
    deleted_early = 0
    rng = np.random.default_rng(21)
    for s0 in _random_states(rng, 40):
        ahead = [rng.uniform(120, 180), rng.uniform(-100, 100), 0.0]   # an obstacle ahead: turn at once
        s0 = np.vstack([s0, [ahead[0], ahead[1], 87 + 0.3 * ahead[0]]])
        r = simulate_run_fast(s0, skew, im, cond, np.random.default_rng(0), limits=paper_limits(max_trials=3))
        assert len(set(r.trial_results)) == 1
        ref = simulate_run(s0, skew, im, cond, np.random.default_rng(0), limits=paper_limits(max_trials=3))
        assert ref == r
        t = r.trial_results[0]
        deleted_early += t.im_invocations > len(t.sequence)
    assert deleted_early > 0                                # the case the test is about did occur


# --------------------------------------------------------------------------- collision veto
VETO = paper_limits(max_trials=1, collision_veto=True)


class QListIM:
    """Gives the listed module outputs in turn, then the last for ever."""

    def __init__(self, *qs):
        self.qs = [np.asarray(q, float) for q in qs]

    def qhat(self, s):
        return np.array([self.qs.pop(0) if len(self.qs) > 1 else self.qs[0]])


def test_veto_off_a_predicted_collision_ends_the_trial_as_in_the_paper():
    r, _ = run("", "DET/NONE/FULL", s0=BLOCK)
    assert r.sequence == "F" and r.trial_results[0].end == TrialEnd.COLLISION


@pytest.mark.parametrize("q, turn", [((1.0, 1.0, 0.5), Move.LEFT),        # g(L) = g(R) = 0: L
                                     ((0.95, 0.8, 0.2), Move.RIGHT),      # g(R) = 0.2 > g(L) = 0.05
                                     ((0.8, 0.95, 0.8), Move.LEFT)])      # g(L) = 0.2 > g(R) = 0.05
def test_veto_turns_the_way_the_im_prefers_and_continues_a_turn(q, turn):
    # IM-DET says F throughout (g(F) is the largest in each q); BLOCK is straight ahead, so
    # forwards collide until it has turned aside.  The expected sequence is replayed here with
    # the scalar FM: a forward that would collide becomes the last move's turn, or after a
    # forward (or at the start) the IM's preferred turn.
    s, moves, vetoed = tuple(BLOCK[0]), [], 0
    for _ in range(60):
        m = Move.FORWARD
        if PAPER.predict_one(s, m)[0] > 215.0:
            vetoed += 1
            m = moves[-1] if moves and moves[-1] != Move.FORWARD else turn
        s = PAPER.predict_one(s, m)
        moves.append(m)
    want = format_moves(moves)
    assert want.startswith(Move(turn).letter * 2) and "F" + Move(turn).letter in want   # both rules used
    for impl in (simulate_run, simulate_run_fast):
        im = QListIM(q) if impl is simulate_run else CircleSpanIM(np.zeros((3, 42, 197)), q)
        r = impl(BLOCK, PAPER, im, Condition.parse("DET/NONE/FULL"), np.random.default_rng(0), limits=VETO)
        t = r.trial_results[0]
        assert t.sequence == want and t.end == TrialEnd.MET
        # IM: 60 decisions; FM: 60 appended moves + the tested forwards that were not made
        assert (t.im_invocations, t.fm_invocations) == (60, 60 + vetoed)


def test_veto_after_a_turn_continues_that_turn_whatever_the_im_prefers():
    # The IM turns L once, then says F and prefers R (g(R) > g(L)): every vetoed forward right
    # after the L becomes another L, never the reversal R; the first vetoed forward after a
    # forward takes the IM's R.
    im = QListIM(Q_FOR[Move.LEFT], (0.95, 0.8, 0.2))
    r = simulate_run(BLOCK, PAPER, im, Condition.parse("DET/NONE/FULL"), np.random.default_rng(0), limits=VETO)
    head, rest = r.sequence.split("F", 1)
    assert len(head) >= 2 and set(head) == {"L"}
    assert rest.lstrip("F")[0] == "R"


def test_veto_leaves_a_free_forward_alone_and_counts_it_once():
    r_on = simulate_run(EMPTY, PAPER, ScriptIM("FLF"), Condition.parse("DET/NONE/FULL"), np.random.default_rng(0),
                        limits=VETO)
    r_off, _ = run("FLF", "DET/NONE/FULL")
    assert r_on == r_off                                    # nothing collides: the same run, the same counts


def test_veto_with_im_random_draws_the_turn_once_per_vetoed_forward_after_a_forward():
    # RANDOM/NONE/FULL on BLOCK: replay the stream by hand.  Each decision draws one value
    # (F below 2/3); a vetoed F after an F (or at the start) draws one more for its turn.
    seed = 3
    r = simulate_run(BLOCK, PAPER, None, Condition.parse("RANDOM/NONE/FULL"), np.random.default_rng(seed),
                     limits=VETO)
    rng = np.random.default_rng(seed)
    s, moves = tuple(BLOCK[0]), []
    for _ in range(60):
        u = rng.random()
        m = Move.FORWARD if u < 2 / 3 else (Move.LEFT if u < 5 / 6 else Move.RIGHT)
        prev = moves[-1] if moves else Move.FORWARD
        if m != Move.FORWARD and prev != Move.FORWARD and m != prev:
            pass                                            # NONE: a reversal is kept
        if m == Move.FORWARD and PAPER.predict_one(s, m)[0] > 215.0:
            m = prev if prev != Move.FORWARD else (Move.LEFT if rng.random() < 0.5 else Move.RIGHT)
        s = PAPER.predict_one(s, m)
        moves.append(m)
        if len([x for x in moves if x != Move.FORWARD]) > 20 or abs(moves.count(Move.LEFT) - moves.count(Move.RIGHT)) > 10:
            break
    assert r.sequence == format_moves(moves)
    assert r == simulate_run_fast(BLOCK, PAPER, None, Condition.parse("RANDOM/NONE/FULL"),
                                  np.random.default_rng(seed), limits=VETO)


def test_veto_must_be_a_boolean():
    with pytest.raises(ValueError, match="collision_veto"):
        paper_limits(collision_veto="yes")


def _veto_equality(cond) -> int:
    """Fast == reference with the veto on random states; how many runs the veto changed."""
    rng = np.random.default_rng(300 + CONDITIONS.index(cond))
    im = CircleSpanIM(rng.normal(0, 2e-3, (3, 42, 197)), [0.7, 0.7, 0.5])   # often F, whatever is ahead
    crit = paper_criterion(clear_ahead_deg=75.0, min_progress_m=0.3, max_retreat_m=0.1)
    on, off = (paper_limits(max_trials=5, max_steps=90, w_max=200.0, collision_veto=v) for v in (True, False))
    changed = 0
    for i, s0 in enumerate(_random_states(rng, 6)):
        w = rng.uniform(150, 195)                           # and one near, about ahead: forwards collide
        s0 = np.vstack([s0, [w, rng.uniform(-60, 60), 87 + 0.3 * w]])
        fm = FILE_FM if i % 2 == 0 else PAPER_CORR
        seed = int(rng.integers(2**31))
        a = simulate_run(s0, fm, im, cond, np.random.default_rng(seed), crit, on)
        b = simulate_run_fast(s0, fm, im, cond, np.random.default_rng(seed), crit, on)
        assert a == b
        changed += simulate_run_fast(s0, fm, im, cond, np.random.default_rng(seed), crit, off) != a
    return changed


@pytest.mark.parametrize("cond", CONDITIONS, ids=str)
def test_fast_equals_reference_with_the_veto_in_every_condition(cond):
    _veto_equality(cond)


OURS_PARTIAL = dict(partial_from=PartialFrom.FIRST, partial_turns=PartialTurns.ALTERNATE, partial_rotations=(3, 7))


@pytest.mark.parametrize("cond", CONDITIONS, ids=str)
def test_fast_equals_reference_with_the_partial_settings_in_every_condition(cond):
    """Branching from the first trial copies its states back; FORWARD may re-predict prefix states."""
    rng = np.random.default_rng(500 + CONDITIONS.index(cond))
    im = CircleSpanIM(rng.normal(0, 2e-3, (3, 42, 197)), [0.6, 0.6, 0.5])
    crit = paper_criterion(clear_ahead_deg=75.0, min_progress_m=0.3, max_retreat_m=0.1)
    variants = [paper_limits(max_trials=8, max_steps=90, w_max=200.0, collision_veto=True, **OURS_PARTIAL),
                paper_limits(max_trials=8, w_max=200.0, partial_from=PartialFrom.FIRST),
                paper_limits(max_trials=8, w_max=200.0, partial_turns=PartialTurns.ALTERNATE, partial_rotations=(1, 9)),
                paper_limits(max_trials=8, max_steps=90, w_max=200.0, collision_veto=True,
                       partial_schedule=((0.4, 6), (1.0, 2), (0.0, 1)), **OURS_PARTIAL)]
    for i, s0 in enumerate(_random_states(rng, 8)):
        w = rng.uniform(150, 195)
        s0 = np.vstack([s0, [w, rng.uniform(-60, 60), 87 + 0.3 * w]])
        fm = FILE_FM if i % 2 == 0 else PAPER_CORR
        seed = int(rng.integers(2**31))
        lim = variants[i % 4]
        c = crit if i % 4 in (0, 3) else paper_criterion()
        a = simulate_run(s0, fm, im, cond, np.random.default_rng(seed), c, lim)
        b = simulate_run_fast(s0, fm, im, cond, np.random.default_rng(seed), c, lim)
        assert a == b


def test_the_veto_equality_cases_are_changed_by_the_veto():
    changed = [_veto_equality(Condition.parse(c)) for c in ("DET/NONE/FULL", "PROB/FORWARD/PARTIAL",
                                                            "RANDOM/CONTINUE/FULL", "DET/FORWARD-CONTINUE/PARTIAL")]
    assert all(c > 0 for c in changed), changed
