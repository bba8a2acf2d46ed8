"""Short-term search of the IM's training labels (paper Sect. 3.3.2): hand-checked scenes,
a table FM whose answers are worked out by hand (forced and avoided L<->R reversals), and
equality with an independent enumeration of all 3^7 sequences written here from the
paper's rules with the scalar FM (``predict_one``, ``tactile_one``)."""
import itertools
import math
from dataclasses import dataclass, field

import numpy as np
import pytest

from pta.forward import CorrectionStep, ForwardModel, PaperFM, tactile_one
from pta.geometry import width_at, x_of_bearing
from pta.moves import Move, format_moves, parse_moves
from pta.search import SearchCosts, SearchResult, label_many, short_term_search
from robot.config import project_path
from robot.modelfiles.fm import load_model

F, L, R = int(Move.FORWARD), int(Move.LEFT), int(Move.RIGHT)
T = 215.0                      # the paper's tactile threshold, px
PAPER_COSTS = dict(forward=0, rotation=20, switch=10, reversal=1000)


# --------------------------------------------------------------------------- the reference
def motor_cost(seq, forward=0, rotation=20, switch=10, reversal=1000) -> float:
    """Paper Sect. 3.3.2: each move's cost plus a cost whenever two subsequent moves differ."""
    c = sum(forward if m == F else rotation for m in seq)
    for a, b in zip(seq, seq[1:]):
        if a != b:
            c += reversal if F not in (a, b) else switch
    return c


def enumerate_all(s0, fm, w_max, depth=7, clearance=None, **costs) -> dict:
    """Every collision-free sequence of ``depth`` moves -> its motor cost, by enumeration of
    all 3^depth rollouts through the scalar FM (walked as a tree so that shared prefixes are
    predicted once).  s0 is not tested (the module's documented decision); absent (NaN)
    obstacles are left out.  ``clearance`` (a dict), if given, gets each free sequence's
    clearance: the sum over its predicted states of the nearest obstacle's w (0 if none)."""
    rows = [tuple(float(v) for v in r) for r in np.asarray(s0, float) if not np.isnan(r).all()]
    free = {}

    def visit(prefix, rows, hit, near):
        if len(prefix) == depth:
            if not hit:
                free[prefix] = motor_cost(prefix, **costs)
                if clearance is not None:
                    clearance[prefix] = near
            return
        for m in (F, L, R):
            nxt = [fm.predict_one(r, m) for r in rows]
            widths = [r[0] for r in nxt]
            visit(prefix + (m,), nxt, hit or tactile_one(widths, w_max), near + max(widths + [0.0]))

    visit((), rows, False, 0.0)
    assert len(free) <= 3 ** depth
    return free


def seq(letters: str) -> tuple:
    return tuple(int(m) for m in parse_moves(letters))


def best_of(free: dict):
    """(cost, sequence) of least cost, ties to the lexicographically smallest (F < L < R)."""
    return min(((c, s) for s, c in free.items()), default=None)


def best_starting_with(free: dict, first: int) -> float:
    return min((c for s, c in free.items() if s[0] == first), default=math.inf)


# --------------------------------------------------------------------------- models
def geometric_fm(correction: bool) -> ForwardModel:
    params, _ = load_model(project_path("models/fm.yaml"))
    return ForwardModel(params, CorrectionStep() if correction else None)


def paper_fm(correction: bool) -> ForwardModel:
    return ForwardModel(PaperFM(), CorrectionStep() if correction else None)


FMS = {"paper": paper_fm(False), "paper+corr": paper_fm(True),
       "geometric": geometric_fm(False), "geometric+corr": geometric_fm(True)}


@dataclass(frozen=True)
class GateFM:
    """A table FM for cases worked out by hand (duck-typed FM parameters).

    A turn adds 1 px to every w and 1 px to every y (so y counts turns).  F leaves x and y
    alone and adds 10 px to w, except at a gate (x within 1 px of x_gate, y >= y_gate),
    where it takes 10 px off.
    """

    gates: tuple = ()
    left: tuple = (1.0, 60.0, 1.0)
    right: tuple = (1.0, -60.0, 1.0)
    pan_w: int = 1571
    kind: str = field(default="gate", init=False)

    def _open(self, x, y):
        return any(abs(x - xg) < 1.0 and y >= yg for xg, yg in self.gates)

    def forward_delta(self, w, x, y):
        dw = np.vectorize(lambda a, b: -10.0 if self._open(a, b) else 10.0, otypes=[float])(x, y)
        return np.stack([dw, np.zeros_like(dw), np.zeros_like(dw)], axis=-1)

    def forward_delta_one(self, w, x, y):
        return (-10.0 if self._open(x, y) else 10.0, 0.0, 0.0)


@dataclass(frozen=True)
class StepFM:
    """A table FM where a forward move's effect depends on how many came before it: y counts
    moves (+10 per F, +1 per turn), a turn adds 1 px to w and 60 px to x (L) or -60 (R); F
    takes 5 px off w straight ahead (x = 0) at the start (y < 110), adds 2 off ahead, and
    adds 50 once one F has been made (y >= 110)."""

    left: tuple = (1.0, 60.0, 1.0)
    right: tuple = (1.0, -60.0, 1.0)
    pan_w: int = 1571
    kind: str = field(default="step", init=False)

    @staticmethod
    def _dw(x, y):
        return 50.0 if y >= 110.0 else (-5.0 if abs(x) < 1.0 else 2.0)

    def forward_delta(self, w, x, y):
        dw = np.vectorize(self._dw, otypes=[float])(x, y)
        return np.stack([dw, np.zeros_like(dw), np.full_like(dw, 10.0)], axis=-1)

    def forward_delta_one(self, w, x, y):
        return (self._dw(x, y), 0.0, 10.0)


def check_against_enumeration(s0, fm, w_max=T, costs=SearchCosts()) -> tuple[SearchResult, dict]:
    """The search's result equals the best enumerated sequence: of least cost, then (tie_break
    "clearance") least clearance, then lexicographically smallest."""
    res = short_term_search(s0, fm, w_max, costs)
    near = {}
    free = enumerate_all(s0, fm, w_max, costs.depth, near, forward=costs.forward, rotation=costs.rotation,
                         switch=costs.switch, reversal=costs.reversal)
    if costs.tie_break == "clearance":
        best = min(((c, near[s], s) for s, c in free.items()), default=None)
    else:
        best = best_of(free)
    if best is None:
        assert (res.feasible, res.first_move, res.sequence, res.cost) == (False, None, (), math.inf)
        assert res.clearance == math.inf
    else:
        assert res.feasible
        assert (format_moves(res.sequence), res.cost) == (format_moves(best[-1]), best[0])
        assert res.first_move == Move(best[-1][0])
        assert res.clearance == pytest.approx(near[best[-1]], rel=1e-12)
    return res, free


# --------------------------------------------------------------------------- hand-checked scenes
@pytest.mark.parametrize("name", ["paper", "geometric", "paper+corr"])
def test_all_forward_when_nothing_is_in_the_way(name):
    fm = FMS[name]
    s0 = np.array([[60.0, 0.0, 103.0],          # ~1.7 m straight ahead: after 7 steps still far
                   [180.0, 392.75, 134.7],      # close, right abeam: recedes behind as we pass
                   [200.0, -785.0, 140.0],      # close behind
                   [np.nan, np.nan, np.nan]])   # an absent obstacle
    res, free = check_against_enumeration(s0, fm)
    assert res.letters == "FFFFFFF" and res.cost == 0 and res.first_move == Move.FORWARD
    assert res.n_predictions == 7               # pruned: one prediction per step, not 3279
    assert not res.start_contact


@pytest.mark.parametrize("name", ["paper", "geometric"])
@pytest.mark.parametrize("x, cheaper, dearer", [(25.0, L, R), (-25.0, R, L)])
def test_an_obstacle_just_off_ahead_is_passed_on_the_far_side(name, x, cheaper, dearer):
    # 150 px wide, 25 px right (x > 0) or left of straight ahead.  Turning away from it clears
    # it with fewer turns than turning across it, so the turn away is strictly cheaper.
    fm = FMS[name]
    s0 = np.array([[150.0, x, 0.265 * 150.0 + 87.0]])
    res, free = check_against_enumeration(s0, fm)
    assert best_starting_with(free, cheaper) < best_starting_with(free, dearer)  # the scene is as meant
    assert best_starting_with(free, F) > best_starting_with(free, cheaper)
    assert res.first_move == Move(cheaper)
    assert all(m in (F, cheaper) for m in res.sequence)


@pytest.mark.parametrize("name", ["paper", "geometric"])
def test_start_state_in_contact_is_not_tested(name):
    # Perceived in contact behind (w > 215): driving on takes it away, so that is the answer.
    s0 = np.array([[222.0, -785.0, 145.8], [70.0, 100.0, 105.0]])
    res, _ = check_against_enumeration(s0, FMS[name])
    assert res.start_contact and res.feasible and res.letters == "FFFFFFF"


@pytest.mark.parametrize("name", ["paper", "geometric", "paper+corr", "geometric+corr"])
def test_every_sequence_collides(name):
    # In contact ahead and behind: turns keep w, driving brings the one ahead nearer.
    s0 = np.array([[235.0, 0.0, 149.3], [235.0, -785.0, 149.3]])
    res, free = check_against_enumeration(s0, FMS[name])
    assert free == {}
    assert res == SearchResult(None, (), math.inf, False, res.n_predictions, True)
    assert res.letters == ""


def test_every_sequence_collides_from_a_free_start_after_one_prediction_each():
    # Table FM, no gate: any move takes w from T - 0.5 over T.
    res, free = check_against_enumeration(np.array([[T - 0.5, 0.0, 100.0]]), ForwardModel(GateFM()))
    assert free == {} and not res.feasible and not res.start_contact
    assert res.n_predictions == 3


def test_a_reversal_when_it_is_forced():
    # Table FM, worked by hand: from w = T - 2.5 any F off the gate collides (+10) and a third
    # turn collides (+1 each), so the first F must be on the gate: back at x = 0 (net no
    # turn) after two turns (y = 102).  Only LR or RL do that; then F on the gate (-10 each).
    # LRFFFFF = 20 + 20 + 1000 + 10 = 1050 = RLFFFFF; the tie goes to L.
    fm = ForwardModel(GateFM(gates=((0.0, 102.0),)))
    res, free = check_against_enumeration(np.array([[T - 2.5, 0.0, 100.0]]), fm)
    assert res.letters == "LRFFFFF" and res.cost == 1050
    assert free[seq("RLFFFFF")] == 1050
    assert all(c >= 1000 for c in free.values())          # every way out has a reversal


def test_a_costlier_detour_beats_a_reversal():
    # As above, plus a second gate three left turns away (x = 180, y >= 103) and room for a
    # third turn (w = T - 3.5): LLLFFFF = 60 + 10 = 70 avoids the 1050 of LRFFFFF.
    fm = ForwardModel(GateFM(gates=((0.0, 102.0), (180.0, 103.0))))
    res, free = check_against_enumeration(np.array([[T - 3.5, 0.0, 100.0]]), fm)
    assert free[seq("LRFFFFF")] == 1050     # the reversal is still possible
    assert res.letters == "LLLFFFF" and res.cost == 70


def _ahead_growth(fm, s, steps):
    for _ in range(steps):
        s = fm.predict_one(s, F)
    return s[0]


def test_ties_prefer_forward_then_left():
    # Straight ahead at x = 0, w chosen so that six forward steps stay below T and the seventh
    # does not: FFFFFFL, FFFFFFR, LFFFFFF and RFFFFFF all cost 30.  Label F, sequence FFFFFFL.
    fm = FMS["paper"]
    y = 130.0
    d6 = _ahead_growth(fm, (0.0, 0.0, y), 6)
    d7 = _ahead_growth(fm, (0.0, 0.0, y), 7)
    s0 = np.array([[T - (d6 + d7) / 2, 0.0, y]])
    res, free = check_against_enumeration(s0, fm)
    for letters in ("FFFFFFL", "FFFFFFR", "LFFFFFF", "RFFFFFF"):
        assert free[seq(letters)] == 30
    assert res.letters == "FFFFFFL" and res.first_move == Move.FORWARD


def test_mirror_ties_prefer_left():
    # Nearly touching straight ahead: no F first, and the scene is its own mirror image.
    fm = FMS["paper"]
    s0 = np.array([[T - 1.0, 0.0, 0.265 * (T - 1.0) + 87.0]])
    res, free = check_against_enumeration(s0, fm)
    assert best_starting_with(free, L) == best_starting_with(free, R) < best_starting_with(free, F)
    assert res.first_move == Move.LEFT


CLEAR = SearchCosts(tie_break="clearance")


def _six_free_scene(fm, x):
    """One obstacle at x px, w chosen so that six forward steps stay below T and the seventh does not."""
    y = 130.0
    d6 = _ahead_growth(fm, (0.0, 0.0, y), 6)
    d7 = _ahead_growth(fm, (0.0, 0.0, y), 7)
    return np.array([[T - (d6 + d7) / 2, x, y]])


@pytest.mark.parametrize("name", ["paper", "paper+corr"])
def test_clearance_ties_turn_away_first(name):
    # The scene of test_ties_prefer_forward_then_left: of the four sequences of cost 30,
    # turning first and then driving at an angle keeps the obstacle smaller than driving at
    # it first, so the label is a turn; the scene is its own mirror image, so L (letter order).
    fm = FMS[name]
    s0 = _six_free_scene(fm, 0.0)
    res, free = check_against_enumeration(s0, fm, costs=CLEAR)
    assert best_starting_with(free, F) == best_starting_with(free, L) == best_starting_with(free, R) == 30
    assert res.letters == "LFFFFFF" and res.cost == 30
    assert short_term_search(s0, fm, T).letters == "FFFFFFL"     # the letter order's answer differs


@pytest.mark.parametrize("name", ["paper", "paper+corr"])
@pytest.mark.parametrize("x, away", [(4.0, L), (-4.0, R)])
def test_clearance_ties_turn_away_from_the_obstacle(name, x, away):
    # The same obstacle a little right (x > 0) or left of ahead: still three moves of equal
    # least cost, and the turn away from it is the label (the letter order says F either way).
    fm = FMS[name]
    s0 = _six_free_scene(fm, x)
    res, free = check_against_enumeration(s0, fm, costs=CLEAR)
    assert best_starting_with(free, F) == best_starting_with(free, L) == best_starting_with(free, R)
    assert res.first_move == Move(away) and res.letters == Move(away).letter + "FFFFFF"
    assert short_term_search(s0, fm, T).first_move == Move.FORWARD


# --------------------------------------------------------------------------- random scenes
def perceived_scene(rng, fm, n_max=4, n_rows=5):
    """1..n_max obstacles as a camera would see them (w from the distance, y from w, a little
    noise), padded with NaN rows to n_rows; about half of them within 45 deg of ahead."""
    n = rng.integers(1, n_max + 1)
    d = rng.uniform(0.42, 1.8, n)
    ahead = rng.random(n) < 0.6
    alpha = np.where(ahead, rng.uniform(-np.pi / 4, np.pi / 4, n), rng.uniform(-np.pi, np.pi, n))
    w = width_at(d, 0.2) + rng.normal(0, 1.0, n)
    y = 0.265 * w + 87.0 + rng.normal(0, 1.0, n)
    s = np.full((n_rows, 3), np.nan)
    s[:n] = np.stack([w, x_of_bearing(alpha), y], -1)
    return s


@pytest.mark.parametrize("name", list(FMS))
def test_equals_enumeration_on_random_scenes(name):
    fm = FMS[name]
    rng = np.random.default_rng(20261215)
    labels, costs, saved = [], [], []
    for _ in range(50):            # x 4 models: 200 scenes
        s0 = perceived_scene(rng, fm)
        w_max = rng.uniform(205.0, 225.0)
        res, free = check_against_enumeration(s0, fm, w_max)
        labels.append(res.first_move)
        costs.append(res.cost)
        assert res.n_predictions <= 3279
    # the scenes exercise the search: every label, detours and dead ends occur
    assert {Move.FORWARD, Move.LEFT, Move.RIGHT, None} <= set(labels), labels
    assert any(10 < c < math.inf for c in costs)


def test_clearance_counts_the_last_state_too():
    # StepFM, every move free of cost, two moves: F first gives the smallest obstacle after one
    # move (95 against 101 after a turn), but a second F then adds 50.  Sums of the nearest w:
    # FF 95 + 145 = 240, FL = FR 95 + 96 = 191, LF 101 + 103 = 204, LL = LR 101 + 102 = 203.
    # A search that ranked complete sequences by the clearance before their last state would
    # take FF (95 is the least); the answer is FL (191; FR ties and loses on the letter order).
    costs = SearchCosts(forward=0, rotation=0, switch=0, reversal=0, depth=2, tie_break="clearance")
    res, free = check_against_enumeration(np.array([[100.0, 0.0, 100.0]]), ForwardModel(StepFM()), T, costs)
    assert len(free) == 9
    assert res.letters == "FL" and res.clearance == 191.0 and res.cost == 0


@pytest.mark.parametrize("name", list(FMS))
def test_equals_enumeration_on_random_scenes_clearance(name):
    fm = FMS[name]
    rng = np.random.default_rng(20261216)
    labels, differ = [], 0
    for _ in range(40):            # x 4 models: 160 scenes
        s0 = perceived_scene(rng, fm)
        w_max = rng.uniform(205.0, 225.0)
        res, _ = check_against_enumeration(s0, fm, w_max, CLEAR)
        plain = short_term_search(s0, fm, w_max)
        assert res.cost == plain.cost            # the tie-break never changes the least cost
        labels.append(res.first_move)
        differ += res.first_move != plain.first_move
    assert {Move.FORWARD, Move.LEFT, Move.RIGHT, None} <= set(labels), labels
    assert differ > 0                            # the scenes have ties the two rules break differently


@pytest.mark.parametrize("costs", [SearchCosts(forward=5, rotation=3, switch=7, reversal=4, depth=4),
                                   SearchCosts(forward=2, rotation=0, switch=1, reversal=30, depth=5),
                                   SearchCosts(forward=2, rotation=0, switch=1, reversal=30, depth=5,
                                               tie_break="clearance")])
def test_equals_enumeration_with_other_costs(costs):
    # Costs where F is not free, reversals are cheap or turning costs nothing: the bound must hold.
    rng = np.random.default_rng(7)
    for name in ("paper", "geometric"):
        for _ in range(15):
            check_against_enumeration(perceived_scene(rng, FMS[name]), FMS[name], T, costs)


def test_label_many_and_empty_scene():
    fm = FMS["geometric"]
    states = [np.zeros((0, 3)), np.full((3, 3), np.nan), np.array([[150.0, 25.0, 126.75]])]
    out = label_many(states, fm, T)
    assert [r.letters for r in out] == ["FFFFFFF", "FFFFFFF", short_term_search(states[2], fm, T).letters]


# --------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("kwargs, word", [({"rotation": -1}, "rotation"), ({"reversal": math.inf}, "reversal"),
                                          ({"depth": 0}, "depth"), ({"depth": 2.5}, "depth"),
                                          ({"switch": True}, "switch"), ({"tie_break": "left"}, "tie_break")])
def test_bad_costs(kwargs, word):
    with pytest.raises(ValueError, match=word):
        SearchCosts(**kwargs)


def test_paper_defaults_and_bad_state():
    c = SearchCosts()
    assert (c.forward, c.rotation, c.switch, c.reversal, c.depth, c.tie_break) == (0, 20, 10, 1000, 7, "prefix")
    with pytest.raises(ValueError, match="s0"):
        short_term_search(np.zeros((4, 2)), FMS["paper"], T)
    with pytest.raises(ValueError, match="tactile_w"):
        short_term_search(np.zeros((1, 3)), FMS["paper"], math.nan)
