"""Short-term search: the inverse model's training labels (paper Sect. 3.3.2, "Training").

From a perceived state s0, internal simulation with the trained visual and tactile FMs
(Sect. 3.2) looks for the sequence of ``depth`` moves (paper: 7) of least motor cost that
the FMs predict to be collision-free; its first move is the IM's label for s0 ("prediction
before control").  Motor cost of a sequence m_1 .. m_D (paper Sect. 3.3.2):

    sum_t c(m_t) + sum_{t>1} c(m_{t-1} -> m_t)
    c(F) = 0, c(L) = c(R) = 20;  c(F -> L|R) = c(L|R -> F) = 10, c(L -> R) = c(R -> L) = 1000,
    c(m -> m) = 0.

Nothing is charged relative to moves made before the sequence.  A sequence is ruled out
when the tactile FM signals a collision in any *predicted* state s_1 .. s_D (after each
move).  Decisions this module makes, and why:

* **s0 itself is not tested.**  It is a perception, not a prediction; the search ranks the
  consequences of moves, and a contact that already exists is the consequence of none of
  them.  From a perceived contact the search therefore still names the sequence the FMs
  predict to leave it (e.g. forward, away from an obstacle behind); with FMs whose turns
  keep w (the paper's, ours) a contact ahead stays a contact after turning, so such states
  usually come out infeasible anyway.  :attr:`SearchResult.start_contact` says whether s0
  was in contact, so the caller (the collection) can keep or drop such examples.
* **Ties** (equal cost, which integer costs make common) are broken by
  ``SearchCosts.tie_break``:

  - ``"clearance"`` (the configured default, ``collect_im.tie_break``): the sequence that
    keeps farther from the obstacles, i.e. of least *clearance cost*, the sum over its
    predicted states s_1 .. s_D of the largest w in each (px; the nearest obstacle; a state
    with none counts 0); equal clearance then as ``"prefix"``.  Of LFFFFFF and FFFFFFL (30
    each) it takes the one that moves away from the nearest obstacle, and of mirror-image
    detours the one on the open side.  The label then follows from the picture (where the
    nearest obstacles are), which a linear IM can learn, instead of from the letter order:
    on held-out frames the IM agreed 88.6 % with labels made this way and 83.6 % with
    ``"prefix"`` labels (docs/method.md gives the comparison).
  - ``"prefix"``: the lexicographically smallest sequence with F < L < R.  That prefers the
    sequence whose first turn comes latest (the paper's "stay at a straight track as long
    as possible"), so the label is F whenever an optimal sequence starts with F; between
    mirror-image detours of equal cost it prefers L.  The L-before-R part is arbitrary and
    biases labels to the left in symmetric scenes.

  The paper does not say how it broke ties.
* **Every sequence collides:** the result has ``feasible=False``, ``first_move=None``,
  ``sequence=()`` and ``cost=inf``; what to do then is the caller's decision.
* **Each first move's least cost** (``first_costs=True``): the search goes on after the best
  sequence until every first move has its own least collision-free cost (inf when every
  sequence starting with it collides), skipping the subtrees of first moves already
  settled.  Ties between first moves are then visible: the label is the smallest move whose
  least cost equals the best, and every move with that cost is an equally cheap optimal
  first move (:attr:`SearchResult.optimal_moves`).  With the paper's costs ties are common:
  one turn costs 30 at the start (LFFFFFF) or at the end (FFFFFFL), and mirror-image
  detours cost the same.

The search is A* over the tree of move prefixes, ordered by (g + h, clearance so far,
prefix) (clearance only under ``"clearance"``): g is the cost so far, h the exact
cost-to-go of the collision-free relaxation (a small dynamic programme over (moves left,
last move)), so h is consistent; clearance only grows along a prefix (every increment is
>= 0), so each key is a lexicographic lower bound on every completion of its prefix, and the
first complete sequence taken off the queue is the optimum of (cost, clearance, prefix).  A
prefix's state is predicted only when it is taken off the queue (under ``"clearance"`` a
complete sequence goes back on the queue once with its full clearance), and a colliding
prefix cuts its whole subtree: a free run costs ``depth`` predictions, against 3 + 9 + ... +
3^7 = 3279 for enumerating the prefix tree (2187 * 7 = 15309 sequence by sequence).  The
result equals enumeration of all 3^D sequences (tests/pta/test_search.py holds it to one).
"""
from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

import numpy as np

from pta.forward import ForwardModel, tactile
from pta.moves import Move

__all__ = ["SearchCosts", "SearchResult", "TIE_BREAKS", "clearance_cost", "short_term_search", "label_many"]

_F, _L, _R = int(Move.FORWARD), int(Move.LEFT), int(Move.RIGHT)
_START = 3  # "no previous move" row of the transition table
_MOVES = (_F, _L, _R)  # expansion order; the heap key decides the order of search
TIE_BREAKS = ("clearance", "prefix")   # SearchCosts.tie_break (module docstring)


@dataclass(frozen=True)
class SearchCosts:
    """Motor costs of the short-term search (paper Sect. 3.3.2); defaults are the paper's.

    forward, rotation : cost of one F move, of one L or R move.
    switch : cost when F follows a turn or a turn follows F.
    reversal : cost when L follows R or R follows L.
    depth : moves per simulated sequence (paper: 7), 1 .. 12 (3^12 sequences is already far past use).
    tie_break : how sequences of equal cost are ranked, one of :data:`TIE_BREAKS` (module
        docstring); the default is the paper-neutral letter order, the config's is clearance.
    All costs finite and >= 0 (the search's bound needs non-negative costs).
    """

    forward: float = 0.0
    rotation: float = 20.0
    switch: float = 10.0
    reversal: float = 1000.0
    depth: int = 7
    tie_break: str = "prefix"

    def __post_init__(self):
        for name in ("forward", "rotation", "switch", "reversal"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)) \
                    or not math.isfinite(float(v)) or float(v) < 0:
                raise ValueError(f"SearchCosts.{name}: expected a finite number >= 0, got {v!r}")
            object.__setattr__(self, name, float(v))
        d = self.depth
        if isinstance(d, bool) or not isinstance(d, (int, np.integer)) or not 1 <= int(d) <= 12:
            raise ValueError(f"SearchCosts.depth: expected an integer in [1, 12], got {d!r}")
        object.__setattr__(self, "depth", int(d))
        if self.tie_break not in TIE_BREAKS:
            raise ValueError(f"SearchCosts.tie_break: expected one of {list(TIE_BREAKS)}, got {self.tie_break!r}")

    def move_costs(self) -> np.ndarray:
        """(3,) cost of each move, indexed by Move value."""
        return np.array([self.forward, self.rotation, self.rotation])

    def transition_costs(self) -> np.ndarray:
        """(4, 3) cost of move ``next`` (column) after ``prev`` (row; row 3 = no previous move)."""
        s, r = self.switch, self.reversal
        return np.array([[0.0, s, s],      # after F
                         [s, 0.0, r],      # after L
                         [s, r, 0.0],      # after R
                         [0.0, 0.0, 0.0]])  # first move: nothing before the sequence is charged

    def cost_to_go(self) -> np.ndarray:
        """(depth + 1, 4) least cost of k more moves after ``prev`` when nothing collides.

        h[k, prev] = min_m (trans[prev, m] + move[m] + h[k - 1, m]), h[0, :] = 0: the exact
        cost-to-go of the relaxed problem, hence a consistent lower bound for the search.
        """
        move, trans = self.move_costs(), self.transition_costs()
        h = np.zeros((self.depth + 1, 4))
        for k in range(1, self.depth + 1):
            h[k] = np.min(trans + move + h[k - 1, :3], axis=1)
        return h


@dataclass(frozen=True)
class SearchResult:
    """Outcome of one short-term search.

    first_move : the label (first move of the best sequence), or None when every sequence
        collides.
    sequence : the best sequence, ``depth`` moves, or () when none is collision-free.
    cost : its motor cost, or inf.
    feasible : whether any sequence is predicted to be collision-free.
    n_predictions : states the visual FM predicted (one ``ForwardModel.predict`` of all
        obstacles after one move = 1).
    start_contact : whether the tactile FM signals contact in s0 itself (s0 is not tested
        for the search; see the module docstring).
    first_costs : (3,) least cost of a collision-free sequence starting with F, L, R (inf:
        none), when the search was asked for them (``first_costs=True``), else None.
    clearance : the best sequence's clearance cost (:func:`clearance_cost`), px; inf when
        infeasible.
    """

    first_move: Move | None
    sequence: tuple[Move, ...]
    cost: float
    feasible: bool
    n_predictions: int
    start_contact: bool
    first_costs: tuple[float, float, float] | None = None
    clearance: float = math.inf

    @property
    def optimal_moves(self) -> tuple[Move, ...] | None:
        """Every first move whose least cost equals the best (the label among them), () when
        infeasible, None when ``first_costs`` was not asked for."""
        if self.first_costs is None:
            return None
        return tuple(Move(m) for m in _MOVES if self.feasible and self.first_costs[m] == self.cost)

    @property
    def letters(self) -> str:
        """The sequence as letters, 'FFLFFFF' ('' when infeasible)."""
        return "".join(m.letter for m in self.sequence)


def _check_state(s0) -> np.ndarray:
    s = np.asarray(s0, np.float64)
    if s.ndim != 2 or s.shape[1] != 3:
        raise ValueError(f"s0: expected an (n_obstacles, 3) array of (w, x, y) px, got shape {s.shape}")
    return s


def clearance_cost(state: np.ndarray) -> float:
    """One predicted state's share of a sequence's clearance cost: its largest w, px (0 when no
    obstacle is present or every w is negative), so that the sum over a sequence never falls."""
    w = state[:, 0]
    w = w[~np.isnan(w)]
    return max(0.0, float(w.max())) if len(w) else 0.0


def short_term_search(s0, fm: ForwardModel, tactile_w: float,
                      costs: SearchCosts = SearchCosts(), first_costs: bool = False) -> SearchResult:
    """The least-cost collision-free move sequence from s0 (paper Sect. 3.3.2).

    s0 : (n_obstacles, 3) float, perceived (w, x, y) px; NaN rows = absent obstacles.
    fm : the visual FM as long-term simulation uses it (its correction step as configured);
        every step is ``fm.predict`` of the previous predicted state.
    tactile_w : px; a predicted state with any w above it is a collision (tactile FM,
        Sect. 3.2.3; the paper's camera: 215 px).
    costs : motor costs, depth and tie-break.
    first_costs : also find each first move's least cost (module docstring; more predictions).
    Returns a :class:`SearchResult`; ties and the every-sequence-collides case as the module
    docstring says.
    """
    s0 = _check_state(s0)
    tactile_w = float(tactile_w)
    if not math.isfinite(tactile_w):
        raise ValueError(f"tactile_w: expected a finite width in px, got {tactile_w}")
    depth = costs.depth
    move, trans, h = costs.move_costs().tolist(), costs.transition_costs().tolist(), costs.cost_to_go().tolist()

    # Queue entries (f, key_c, prefix, done, g, c, state): f = g + h; c the clearance cost so far
    # (of the parent for done 0, of the sequence for done 1), key_c = c when tie_break is
    # "clearance" (else 0, so the order is (f, prefix)); done 0 for a prefix whose own state is
    # predicted when it is popped (state = its parent's), 1 for a complete sequence back on the
    # queue with its full clearance.  (f, key_c, prefix, done) is unique, so comparisons never
    # reach g or the arrays.
    by_clearance = costs.tie_break == "clearance"
    heap: list = []

    def push_children(prefix: tuple, g: float, c: float, state: np.ndarray) -> None:
        last = prefix[-1] if prefix else _START
        left = depth - len(prefix) - 1  # moves after the child
        for m in _MOVES:
            g2 = g + trans[last][m] + move[m]
            heapq.heappush(heap, (g2 + h[left][m], c if by_clearance else 0.0, prefix + (m,), 0, g2, c, state))

    push_children((), 0.0, 0.0, s0)
    n_pred = 0
    best = None                           # (cost, clearance, prefix) of the first complete sequence popped
    settled = [math.inf, math.inf, math.inf]   # least cost per first move, once popped complete
    while heap:
        f, _, prefix, done, g, c, parent = heapq.heappop(heap)
        if best is not None and settled[prefix[0]] < math.inf:
            continue                      # this first move already has its least cost
        if not done:
            state = fm.predict(parent, prefix[-1])
            n_pred += 1
            if tactile(state, tactile_w):
                continue                  # a collision rules out every sequence through it
            c += clearance_cost(state)
            if len(prefix) < depth:
                push_children(prefix, g, c, state)
                continue
            if by_clearance:
                heapq.heappush(heap, (f, c, prefix, 1, g, c, None))
                continue
        # A complete sequence: f = g here and keys never decrease (h consistent, clearance
        # increments >= 0), so the first complete sequence of a first move is that move's
        # least cost, and the first of all is the best (ties as tie_break says).
        settled[prefix[0]] = g
        if best is None:
            best = (g, c, prefix)
        if not first_costs or all(v < math.inf for v in settled):
            break
    contact = bool(tactile(s0, tactile_w))
    fc = tuple(settled) if first_costs else None
    if best is None:
        return SearchResult(None, (), math.inf, False, n_pred, contact, fc)
    seq = tuple(Move(m) for m in best[2])
    return SearchResult(seq[0], seq, best[0], True, n_pred, contact, fc, best[1])


def label_many(states, fm: ForwardModel, tactile_w: float,
               costs: SearchCosts = SearchCosts(), first_costs: bool = False) -> list[SearchResult]:
    """:func:`short_term_search` of each state in ``states`` (an iterable of (n_i, 3) arrays;
    obstacle counts may differ)."""
    return [short_term_search(s, fm, tactile_w, costs, first_costs) for s in states]
