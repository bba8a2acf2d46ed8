"""Long-term internal simulation (paper Sects. 3.4 and 4.1): the scalar reference.

From the corrected initial state s0 a *trial* iterates IM -> motor command -> visual FM ->
tactile FM; a *run* is up to 30 trials from the same s0 and labels the arrangement corridor
as soon as one trial meets the corridor criterion (paper Sect. 3.4).  This module holds the
conditions, the criteria, the limits, the results and a plain reference implementation
(one obstacle list of floats, scalar FM calls :meth:`ForwardModel.predict_one`, one IM call
per decision).  :mod:`pta.simulate_fast` is its compiled twin, tested to give identical runs.

Trial (paper Sect. 3.4, as implemented)
    The trial holds the move sequence and, beside it, the predicted state after every prefix
    (``states[i]`` = the state after ``moves[:i]``; ``states[0]`` = s0).  Each step the IM
    decides on the current state, anti-oscillation may edit the decision (below), and every
    move appended to the sequence is predicted by the visual FM and checked at once by the
    *running* criteria: the tactile FM (any w > ``limits.w_max`` = collision), more than
    ``max_turns`` turns, |left - right| > ``max_turn_imbalance``, and (optional) the largest w
    along the path above ``max_w_px``.  The first violation ends the trial (not met).  A trial
    whose sequence reaches ``limits.max_steps`` (60) moves unviolated is then judged by the
    *end* criteria (optional: progress, net rotation); if they pass it meets the criterion.
    With the optional *through* criterion (``clear_ahead_deg``) a trial instead meets it at
    the first appended move after which the imagined robot has the whole arrangement behind
    it (every obstacle's |bearing| > ``clear_ahead_deg``) and the end criteria hold for the
    sequence so far; one that reaches ``max_steps`` without that has not met it (NOT_CLEAR).
    A trial that has used ``limits.max_im_invocations`` (300) IM invocations stops, not met
    (paper Sect. 4.1.2; the cap is applied in every mode, it can bind only under FORWARD).

Anti-oscillation (paper Sect. 4.1.2)
    A decision *cancels* when it is a turn and the last move of the sequence is the opposite
    turn.  NONE: kept.  CONTINUE: the decision becomes the last move's direction.  FORWARD:
    the last move (the first turn) is deleted from the sequence, the visual FM runs for the
    second turn on the current state (the result replaces the state before the deleted turn,
    "kept consistent by executing the visual FM for the second turn"; it is not
    tactile-checked: it stands for the state before the first turn, which was), then a
    forward move is tested with the FMs; if collision-free it is appended (with that
    prediction), else the IM decides again on the restored state.  FORWARD-CONTINUE: as
    FORWARD, but when the tested forward collides, two turns in the direction of the deleted
    turn are appended (each predicted and checked as any move).  Moves appended by these
    rules and by the PARTIAL restart are not IM decisions and are never edited themselves.

Collision veto (``limits.collision_veto``; off is the paper)
    The paper's trial ends at the first move the tactile FM says collides, although the same
    FMs could have said so before the move was made.  With the veto, a forward move the IM
    decides on (after anti-oscillation) is first predicted and tested; if it collides it is
    not made and a turn is appended instead: the last move's direction if that was a turn
    (never a reversal), else the turn the IM prefers, L when g(L) >= g(R) (goodness, paper
    Eq. 5; IM-RANDOM: one draw, u < 0.5 left).  The tested forward is an FM invocation
    whether it is kept or not (it is the appended move's prediction when kept).  Only a turn
    can then collide (the FMs' turns keep w, so rarely), and a trial that meets no way on
    ends by the turn limits instead, so the veto finds no passage where the FMs see none.

Restart (paper Sect. 4.1.3)
    FULL: every trial starts from s0 with an empty sequence.  PARTIAL (trials 2, 3, ...): with
    n the length of the previous trial's final sequence, a branch step k is drawn uniformly in
    {0, ..., floor(2 n / 3)}; the new trial keeps the previous ``moves[:k]`` and
    ``states[:k + 1]`` (reused, not recomputed: no FM invocations), then appends 3 rotations,
    all left or all right (equal chance), each predicted and checked as any move, then
    follows the IM again.  Settings in :class:`Limits` vary it (the paper's values: previous,
    random, (3, 3), no schedule): ``partial_from`` FIRST branches from the run's first trial
    instead of the previous one (n is then the first trial's length); ``partial_turns`` ALTERNATE draws the
    direction at the first restart only and turns the other way at each later one;
    ``partial_rotations`` (lo, hi) draws the number of rotations uniformly in {lo, ..., hi};
    ``partial_schedule`` ((f1, r1), (f2, r2), ...) fixes the branch step and the rotations of
    the first restarts, pair by pair: restarts 2i - 1 and 2i (i = 1, 2, ...; one to each side
    under ALTERNATE) branch at k = min(floor(fi (floor(2 n / 3) + 1)), floor(2 n / 3)) with ri
    rotations; the restarts after the schedule draw k and the rotations as above.

Counting (compare paper Table 3)
    One *FM invocation* = one prediction of one trial's whole state (all obstacles, visual
    and tactile FM together) for one move: every move appended to a sequence (IM decisions,
    the PARTIAL rotations, the inserted forward or turns), the FM run for a deleted second
    turn, and the tested forward move whether it is kept or not.  Reused PARTIAL prefixes are
    not counted again.  One *IM invocation* = one decision of the IM on one state (for
    RANDOM too, although no q is computed).  A run's counts are the sums over its trials.

Random stream (one ``numpy.random.Generator`` per run, consumed only through
``rng.random()``, in simulation order)
    * each IM-PROB / IM-RANDOM decision: one value (:func:`pta.inverse.draw_one`); DET: none;
    * at each PARTIAL restart, before the trial's first move: one value for the branch step
      (k = floor(u (floor(2 n / 3) + 1))), then one for the direction (u < 0.5: left; under
      ALTERNATE only at the first restart), then, when lo < hi, one for the number of
      rotations (lo + floor(u (hi - lo + 1))); a restart the schedule fixes draws only the
      direction (under ALTERNATE: only at the first restart);
    * IM-RANDOM with the collision veto: one value for each vetoed forward move after a
      forward move (the turn's direction).
    Nothing else draws, so the same seed gives the same run, and runs side by side each
    need their own generator (e.g. spawned from one ``numpy.random.SeedSequence``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from enum import Enum, IntEnum
from typing import Protocol, Sequence

import numpy as np

from pta.forward import ForwardModel, tactile_one
from pta.geometry import x_of_bearing
from pta.inverse import decide_det_one, decide_prob_one, decide_random_one, goodness_one
from pta.moves import Move, dead_reckon, format_moves
from pta.simulate_settings import CRITERION, LIMITS, table_fields

__all__ = ["IMType", "AntiOscillation", "Restart", "PartialFrom", "PartialTurns", "Condition", "CONDITIONS",
           "CorridorCriterion", "Limits", "TrialEnd", "TrialResult", "RunResult", "InverseModelLike", "progress_m",
           "Mouth", "START", "mouth_pair", "perceived_mouth", "mouth_of", "crossed_mouth",
           "approach_moves", "Approach", "approach_of", "with_approach",
           "aim_restarts", "aim_geometry",
           "net_rotation_deg", "simulate_run", "run_label"]

F, L, R = int(Move.FORWARD), int(Move.LEFT), int(Move.RIGHT)


# --------------------------------------------------------------------------- conditions
class IMType(str, Enum):
    """The three IMs of paper Sect. 4.1.1."""

    DET = "DET"
    PROB = "PROB"
    RANDOM = "RANDOM"


class AntiOscillation(str, Enum):
    """The anti-oscillation modes of paper Sect. 4.1.2."""

    NONE = "NONE"
    CONTINUE = "CONTINUE"
    FORWARD = "FORWARD"
    FORWARD_CONTINUE = "FORWARD-CONTINUE"


class Restart(str, Enum):
    """The restart modes of paper Sect. 4.1.3."""

    FULL = "FULL"
    PARTIAL = "PARTIAL"


class PartialFrom(str, Enum):
    """Which trial a PARTIAL restart branches from (the paper: the previous one)."""

    PREVIOUS = "previous"
    FIRST = "first"


class PartialTurns(str, Enum):
    """The direction of a PARTIAL restart's rotations (the paper: random at every restart)."""

    RANDOM = "random"
    ALTERNATE = "alternate"


@dataclass(frozen=True)
class Condition:
    """One task condition (paper Sect. 4.2), written ``DET/FORWARD-CONTINUE/PARTIAL``."""

    im: IMType = IMType.DET
    anti_oscillation: AntiOscillation = AntiOscillation.FORWARD_CONTINUE
    restart: Restart = Restart.PARTIAL

    def __post_init__(self):
        object.__setattr__(self, "im", IMType(self.im))
        object.__setattr__(self, "anti_oscillation", AntiOscillation(self.anti_oscillation))
        object.__setattr__(self, "restart", Restart(self.restart))

    def __str__(self) -> str:
        return f"{self.im.value}/{self.anti_oscillation.value}/{self.restart.value}"

    @classmethod
    def parse(cls, text: str) -> "Condition":
        """'DET/FORWARD-CONTINUE/PARTIAL' (case-insensitive) -> Condition; ValueError naming the bad part."""
        parts = str(text).strip().upper().split("/")
        if len(parts) != 3:
            raise ValueError(f"condition {text!r}: expected IM/ANTI-OSCILLATION/RESTART, "
                             f"e.g. DET/FORWARD-CONTINUE/PARTIAL")
        for part, enum in zip(parts, (IMType, AntiOscillation, Restart)):
            if part not in {e.value for e in enum}:
                raise ValueError(f"condition {text!r}: {part!r} is not one of "
                                 f"{', '.join(e.value for e in enum)}")
        return cls(*parts)


CONDITIONS: tuple[Condition, ...] = tuple(Condition(i, a, r) for i in IMType for a in AntiOscillation
                                          for r in Restart)  # the paper's 24 (Sect. 4.2)


# --------------------------------------------------------------------------- criteria, limits
def _check_counts(obj, names: tuple[str, ...], least: int, what: str) -> None:
    """Each of obj's fields ``names`` an integer (not a bool) of at least ``least``, else ValueError."""
    for name in names:
        v = getattr(obj, name)
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < least:
            raise ValueError(f"{name}: expected a {what} integer, got {v!r}")


@dataclass(frozen=True)
@table_fields(CRITERION)
class CorridorCriterion:
    """When a trial shows a passage, from motor data (paper Sect. 3.4) plus optional extras.

    The fields and their defaults (ours, the values config.yaml holds) come from the table
    :data:`pta.simulate_settings.SETTINGS`; the paper's criterion is the profile
    data/config-paper.yaml (paper values quoted below).

    Running (checked after every appended move; the first violation ends the trial):
      max_turns : at most this many turns in the sequence (paper: 20).
      max_turn_imbalance : |left - right| at most this (paper: 10).
      max_w_px : clearance along the imagined path: the largest predicted w of any obstacle,
          px, at most this (None: off).  Collisions (``Limits.w_max``) always count.
      max_retreat_m : after a forward move, the dead-reckoned position along the initial
          heading (:func:`progress_m` of the moves so far) at least -this, m: a way through an
          arrangement does not go back out past its entrance, turned about or sideways
          (None: off).
    At the end (a sequence that reached ``Limits.max_steps`` moves):
      min_progress_m : the dead-reckoned progress along the initial heading, m, at least this
          (None: off); see :func:`progress_m`.
      max_net_rotation_deg : |final heading - initial heading|, deg, at most this (None: off).
      progress_from : 'start' (progress along the initial heading from the start) or 'mouth'
          (along the normal of the perceived mouth, from the mouth line; :func:`perceived_mouth`);
          max_retreat_m is then measured along that normal from the start, or from the line when
          the start lies inside it.
    Through (None: off, the paper's rule: a trial meets the criterion by surviving max_steps):
      clear_ahead_deg : the trial meets the criterion as soon as, after a move, every predicted
          obstacle lies more than this many degrees from straight ahead (the arrangement is
          behind the imagined robot) and the end criteria hold for the moves so far; reaching
          max_steps without that is not met (TrialEnd.NOT_CLEAR).  A dead end's inside can be
          survived for 60 moves (a wide one) but not left ahead; escaping back through the
          mouth leaves it behind only with negative progress (min_progress_m).
    Run level:
      trials_to_agree : a run is a corridor when this many trials met the criterion (paper: 1).
    Calibrations for the dead reckoning (from the robot, not the method):
      step_m : executed forward step, m (models/fm.yaml: 0.0767).
      turn_deg : executed rotation, deg (paper 13.7; ours 59.8 px / K = 13.7).
    """

    def __post_init__(self):
        _check_counts(self, ("max_turns", "max_turn_imbalance", "trials_to_agree"), 0, "non-negative")
        if self.trials_to_agree < 1:
            raise ValueError(f"trials_to_agree: must be at least 1, got {self.trials_to_agree}")
        for name in ("max_w_px", "max_retreat_m", "min_progress_m", "max_net_rotation_deg", "clear_ahead_deg", "step_m",
                     "turn_deg"):
            v = getattr(self, name)
            if v is not None and not math.isfinite(float(v)):
                raise ValueError(f"{name}: expected a finite number or None, got {v!r}")
        if self.progress_from not in ("start", "mouth"):
            raise ValueError(f"progress_from: expected start or mouth, got {self.progress_from!r}")
        if self.clear_ahead_deg is not None and not 0.0 <= self.clear_ahead_deg < 180.0:
            raise ValueError(f"clear_ahead_deg: expected 0 <= deg < 180 or None, got {self.clear_ahead_deg!r}")

    def clear_px(self, pan_w: int) -> float:
        """``clear_ahead_deg`` as a panorama offset |x|, px (NaN when off)."""
        if self.clear_ahead_deg is None:
            return math.nan
        return abs(float(x_of_bearing(math.radians(self.clear_ahead_deg), pan_w)))


@dataclass(frozen=True)
@table_fields(LIMITS)
class Limits:
    """Sizes of trials and runs (paper Sects. 3.2.3, 3.4, 4.1.2).

    The fields and their defaults (ours, the values config.yaml holds) come from the table
    :data:`pta.simulate_settings.SETTINGS`, all but ``w_max``; the paper's values (quoted in
    parentheses) are the profile data/config-paper.yaml.

    max_steps : moves in a complete trial (paper: 60).
    max_trials : trials per run (30).
    max_im_invocations : IM invocations after which a trial stops, not met (300).
    w_max : tactile FM threshold, px: a predicted w above it is a collision (paper: 215; the
        config sets it from forward.tactile_w, else the FM file's tactile.w).
    collision_veto : a forward move the FMs predict to collide is replaced by a turn (module
        docstring, "Collision veto"); False: the paper (the collision ends the trial).
    partial_from, partial_turns, partial_rotations : the PARTIAL restart's branch source,
        direction rule and (lo, hi) number of rotations (module docstring, "Restart"); the
        paper's: previous trial, random, (3, 3).
    partial_schedule : ((fraction, rotations), ...) for the first pairs of PARTIAL restarts,
        fraction in [0, 1] of the branch range, rotations >= 1 (module docstring, "Restart");
        empty (the paper): every restart draws.
    partial_aim, partial_aim_gap_m : the first restarts (at most ``partial_aim``, one per opening)
        aim at the openings of at least ``partial_aim_gap_m`` the initial state shows
        (:func:`aim_restarts`; only with ``partial_from`` FIRST); the schedule and the drawn
        restarts follow them.  0: off.
    The config's keys partial_rotations_min and partial_rotations_max make ``partial_rotations``.
    """

    w_max: float = 215.0    # not a simulate key: the config's forward.tactile_w or the FM file's sets it

    def __post_init__(self):
        _check_counts(self, ("max_steps", "max_trials", "max_im_invocations"), 1, "positive")
        for name, kind in (("partial_from", PartialFrom), ("partial_turns", PartialTurns)):
            try:
                object.__setattr__(self, name, kind(getattr(self, name)))
            except ValueError as err:
                raise ValueError(f"{name}: expected one of {', '.join(k.value for k in kind)}, "
                                 f"got {getattr(self, name)!r}") from err
        rot = self.partial_rotations
        if (not isinstance(rot, (tuple, list)) or len(rot) != 2
                or any(isinstance(v, bool) or not isinstance(v, (int, np.integer)) for v in rot)
                or not 1 <= rot[0] <= rot[1]):
            raise ValueError(f"partial_rotations: expected (lo, hi) integers with 1 <= lo <= hi, got {rot!r}")
        object.__setattr__(self, "partial_rotations", (int(rot[0]), int(rot[1])))
        object.__setattr__(self, "partial_schedule", _schedule(self.partial_schedule))
        if not math.isfinite(float(self.w_max)):
            raise ValueError(f"w_max: expected a finite number, got {self.w_max!r}")
        _check_counts(self, ("partial_aim",), 0, "non-negative")
        if not math.isfinite(float(self.partial_aim_gap_m)) or self.partial_aim_gap_m < 0:
            raise ValueError(f"partial_aim_gap_m: expected a non-negative number, got {self.partial_aim_gap_m!r}")
        if not isinstance(self.collision_veto, (bool, np.bool_)):
            raise ValueError(f"collision_veto: expected true or false, got {self.collision_veto!r}")


def _schedule(sch) -> tuple[tuple[float, int], ...]:
    """``Limits.partial_schedule`` checked and normalised to ((float, int), ...), else ValueError."""
    bad = ValueError(f"partial_schedule: expected a list of (fraction in [0, 1], rotations >= 1) pairs, got {sch!r}")
    if not isinstance(sch, (tuple, list)):
        raise bad
    out = []
    for st in sch:
        if not isinstance(st, (tuple, list)) or len(st) != 2:
            raise bad
        f, r = st
        if (isinstance(f, bool) or not isinstance(f, (int, float, np.integer, np.floating))
                or not 0.0 <= float(f) <= 1.0 or isinstance(r, bool)
                or not isinstance(r, (int, np.integer)) or r < 1):
            raise bad
        out.append((float(f), int(r)))
    return tuple(out)


class TrialEnd(IntEnum):
    """Why a trial ended (MET: it meets the corridor criterion)."""

    MET = 0
    COLLISION = 1
    TURNS = 2
    IMBALANCE = 3
    CLEARANCE = 4
    IM_CAP = 5
    PROGRESS = 6
    NET_ROTATION = 7
    NOT_CLEAR = 8
    RETREAT = 9


# --------------------------------------------------------------------------- results
@dataclass(frozen=True)
class TrialResult:
    """One trial: its final sequence (a move string), why it ended, its own invocation counts."""

    sequence: str
    end: TrialEnd
    fm_invocations: int
    im_invocations: int


@dataclass(frozen=True)
class RunResult:
    """One simulation run (paper Sect. 3.4).

    label : 'corridor' or 'dead_end'.
    trials : trials carried out (1..max_trials).
    fm_invocations, im_invocations : sums over the trials (see the module docstring).
    sequence : the moves of the last trial (the successful one for a corridor), e.g. 'FFLF'.
    trial_results : every trial in order (for pictures and diagnostics).
    """

    label: str
    trials: int
    fm_invocations: int
    im_invocations: int
    sequence: str
    trial_results: tuple[TrialResult, ...] = field(default=())

    @property
    def corridor(self) -> bool:
        return self.label == "corridor"

    @property
    def sequences(self) -> tuple[str, ...]:
        return tuple(t.sequence for t in self.trial_results)


def run_label(corridor: bool) -> str:
    return "corridor" if corridor else "dead_end"


# --------------------------------------------------------------------------- dead reckoning
def progress_m(moves, step_m: float, turn_deg: float, axis_deg: float = 0.0) -> float:
    """Dead-reckoned progress along the initial heading (or along ``axis_deg``, deg CCW from it), m,
    from the moves alone.

    Rotations turn on the spot by ``turn_deg`` (L +, R -); each forward move advances
    ``step_m`` along the current heading: progress = sum over F of step_m cos(heading - axis).
    """
    p = dead_reckon(moves, step_m, turn_deg)[-1]
    if axis_deg == 0.0:
        return float(p[0])
    a = math.radians(axis_deg)
    return float(p[0] * math.cos(a) + p[1] * math.sin(a))


@dataclass(frozen=True)
class Mouth:
    """Where progress is measured from (``CorridorCriterion.progress_from``): ``axis_deg`` the
    direction progress is measured along (deg CCW from the initial heading), ``offset_m`` how far
    along it the mouth line lies ahead of the start (progress must pass it by ``min_progress_m``;
    negative: the start is that far inside, and a retreat is measured from the line, not the start)."""

    offset_m: float = 0.0
    axis_deg: float = 0.0
    line: tuple[float, float, float, float] = (math.nan, math.nan, math.nan, math.nan)   # (ahead, left) of the
    # right and the left mouth obstacle, m: a start before the mouth (offset_m > 0) must cross the line between them


def crossed_mouth(moves, step_m: float, turn_deg: float, line) -> bool:
    """Whether the dead-reckoned path of ``moves`` crosses the segment ``line`` = (a_r, l_r, a_l, l_l)
    (the mouth, start frame, m) on one of its forward moves; True when ``line`` is NaN (no mouth
    ahead).  Written for both the reference and the compiled twin."""
    ar, lr, al, ll = line[0], line[1], line[2], line[3]
    if not ar == ar:
        return True
    ex = al - ar
    ey = ll - lr
    x = 0.0
    y = 0.0
    h = 0
    for j in range(len(moves)):
        m = moves[j]
        if m == F:
            nx = x + step_m * math.cos(math.radians(h * turn_deg))
            ny = y + step_m * math.sin(math.radians(h * turn_deg))
            s1 = ex * (y - lr) - ey * (x - ar)
            s2 = ex * (ny - lr) - ey * (nx - ar)
            if (s1 <= 0.0 < s2) or (s2 <= 0.0 < s1):
                dx = nx - x
                dy = ny - y
                t1 = dx * (lr - y) - dy * (ar - x)
                t2 = dx * (ll - y) - dy * (al - x)
                if (t1 <= 0.0 <= t2) or (t2 <= 0.0 <= t1):
                    return True
            x = nx
            y = ny
        elif m == L:
            h += 1
        else:
            h -= 1
    return False


START = Mouth()


MOUTH_MIN_GAP_DEG = 60.0     # the widest bearing gap must be at least this for a mouth (else the robot is surrounded)


def mouth_pair(xy, min_gap_deg: float = MOUTH_MIN_GAP_DEG):
    """The two mouth obstacles among ``xy`` (n, 2) obstacle centres in the robot frame ([0] ahead,
    [1] left), m: indices (a, c), or None.

    An arrangement is a wall of obstacles open on one side.  Seen from before its mouth or inside it,
    the widest gap in bearing between two obstacles adjacent in bearing is the mouth: the robot
    stands in it or before it, and a gap in the wall is farther and subtends less.  The gap runs
    counter-clockwise from obstacle a to obstacle c; the rest of the obstacles lie counter-clockwise
    from c round to a.  None with fewer than two obstacles or a widest gap under ``min_gap_deg``."""
    xy = np.asarray(xy, np.float64).reshape(-1, 2)
    if len(xy) < 2:
        return None
    b = np.arctan2(xy[:, 1], xy[:, 0])
    order = np.argsort(b, kind="mergesort")
    bs = b[order]
    gaps = np.diff(np.append(bs, bs[0] + 2.0 * math.pi))
    i = int(np.argmax(gaps))
    if math.degrees(gaps[i]) < min_gap_deg:
        return None
    return int(order[i]), int(order[(i + 1) % len(xy)])


def perceived_mouth(s0, radius_m: float = 0.2, w_offset: float = 0.0, pan_w: int = 1571,
                    max_axis_deg: float = 30.0) -> Mouth:
    """The way in as the initial state shows it (``progress_from: mouth``).

    Each obstacle is placed in the robot frame by its width and column (pta.geometry.robot_frame_xy);
    the mouth obstacles are the two either side of the widest gap in bearing (:func:`mouth_pair`, the
    rule the supervisor frames its entrance by).  Progress is measured along the normal of the line
    through them, pointing into the arrangement (at most ``max_axis_deg`` off the heading), from that
    line: offset = the line's distance ahead of the start along the normal, negative when the start
    lies beyond it (inside the mouth: the way on may go back toward the line, not out past it).
    When the line lies ahead of the start, a met trial must also cross it (:func:`crossed_mouth`): a
    way that turns off before the mouth and leaves beside the arrangement did not go through it.
    Without a mouth, or with both its obstacles on one side of the heading: the start frame (``START``).
    """
    from pta.geometry import robot_frame_xy

    s0 = np.asarray(s0, np.float64).reshape(-1, 3)
    s0 = s0[~np.isnan(s0).any(axis=1)]
    if len(s0) < 2:
        return START
    xy = np.asarray(robot_frame_xy(s0[:, 0], s0[:, 1], radius_m, pan_w, w_offset), np.float64).reshape(-1, 2)
    pair = mouth_pair(xy)
    if pair is None:
        return START
    p_l, p_r = xy[pair[0]], xy[pair[1]]                 # a, then c clockwise of it across the arrangement
    if not p_l[1] > 0.0 >= p_r[1]:
        return START                                    # not one on each side: no way in between them
    t = p_l - p_r
    norm = math.hypot(t[0], t[1])
    if norm < 1e-9:
        return START
    n = np.array([t[1], -t[0]]) / norm                  # the normal on the arrangement's side of the line
    if n[0] < 0:
        n = -n
    axis = math.degrees(math.atan2(n[1], n[0]))
    axis = max(-max_axis_deg, min(max_axis_deg, axis))
    a = math.radians(axis)
    n = np.array([math.cos(a), math.sin(a)])
    offset = float(0.5 * (p_l + p_r) @ n)
    if offset <= 0.0:                                   # inside: progress and retreat from the line behind
        return Mouth(offset_m=offset, axis_deg=float(axis))
    return Mouth(offset_m=offset, axis_deg=float(axis),
                 line=(float(p_r[0]), float(p_r[1]), float(p_l[0]), float(p_l[1])))


def approach_moves(target, axis_deg: float, step_m: float, turn_deg: float) -> list[int]:
    """The moves from the start (robot frame, heading 0) to ``target`` (ahead, left), m, then facing
    ``axis_deg`` (deg CCW from the heading): turns toward it, forward steps, turns onto the axis,
    each count rounded to the nearest move."""
    tx, ty = float(target[0]), float(target[1])
    k1 = int(round(math.degrees(math.atan2(ty, tx)) / turn_deg))
    steps = int(round(math.hypot(tx, ty) / step_m))
    k2 = int(round((math.remainder(axis_deg - k1 * turn_deg, 360.0)) / turn_deg))

    def turns(k):
        return [L] * k if k > 0 else [R] * -k

    return turns(k1) + [F] * steps + turns(k2)


@dataclass(frozen=True)
class Approach:
    """The imagined drive to the perceived mouth before the trials (``approach_mouth_m``): its moves,
    the state predicted after them (the trials' initial state) and its FM invocations."""

    moves: tuple[int, ...]
    s0: np.ndarray
    fm_invocations: int


def approach_of(s0, fm: ForwardModel, criterion: "CorridorCriterion", w_max: float,
                mouth: Mouth | None = None) -> Approach | None:
    """The imagined approach of a start more than ``criterion.approach_mouth_m`` before the perceived
    mouth (:func:`perceived_mouth`): the robot drives to the mouth's midpoint and faces along its axis
    (:func:`approach_moves`), as the supervisor does before it decides, each move predicted by the
    visual FM (:meth:`ForwardModel.predict_one`, one FM invocation).  The approach stops before a move
    the tactile FM (``w_max``) says collides.  None when off, without a mouth ahead, or when nothing of
    it can be driven.  ``mouth``: the perceived mouth of s0 when the caller has it (:func:`mouth_of`
    under ``progress_from: mouth``), else it is perceived here."""
    if criterion.approach_mouth_m is None:
        return None
    if mouth is None:
        p = fm.params
        mouth = perceived_mouth(s0, getattr(p, "radius_m", 0.2), getattr(p, "w_offset", 0.0), fm.pan_w)
    if not mouth.offset_m > criterion.approach_mouth_m:
        return None
    mid = (0.5 * (mouth.line[0] + mouth.line[2]), 0.5 * (mouth.line[1] + mouth.line[3]))
    moves = approach_moves(mid, mouth.axis_deg, criterion.step_m, criterion.turn_deg)
    s0 = np.asarray(s0, np.float64).reshape(-1, 3)
    state = [tuple(float(v) for v in row) for row in s0 if not np.isnan(row).any()]
    done: list[int] = []
    for m in moves:
        nxt = _predict(fm, state, m)
        if tactile_one([o[0] for o in nxt], w_max):
            break
        state = nxt
        done.append(m)
    if not done:
        return None
    return Approach(tuple(done), np.array(state, np.float64).reshape(-1, 3), len(done))


def with_approach(result: "RunResult", app: Approach | None) -> "RunResult":
    """A run from an approach's end, told from the start: every trial's sequence (and the run's)
    begins with the approach moves, and the first trial carries its FM invocations."""
    if app is None:
        return result
    pre = format_moves(app.moves)
    trials = tuple(replace(t, sequence=pre + t.sequence,
                           fm_invocations=t.fm_invocations + (app.fm_invocations if i == 0 else 0))
                   for i, t in enumerate(result.trial_results))
    return replace(result, fm_invocations=result.fm_invocations + app.fm_invocations, sequence=pre + result.sequence,
                   trial_results=trials)


def net_rotation_deg(moves, turn_deg: float) -> float:
    """(left - right) turn_deg, deg: the final heading relative to the initial one."""
    n_l = sum(1 for m in moves if int(m) == L)
    n_r = sum(1 for m in moves if int(m) == R)
    return (n_l - n_r) * turn_deg


# --------------------------------------------------------------------------- restarts aimed at openings
AIM_PUSH_M = 0.2        # an opening's target: its midpoint, this far outward (away from the obstacles' centroid)
AIM_CLEAR_M = 0.45      # a branch pose "sees" an opening when no obstacle centre lies this close to the line to it
AIM_MAX_ROT = 12        # rotations an aimed restart may make (12 x 13.7 = 164 deg)
AIM_GATE_M = 0.6        # a second aimed restart drives to this far before an opening's midpoint, faces it, then the IM
AIM_GATE_CLEAR_M = 0.05  # ... along a drive that passes every obstacle this much farther than the tactile FM's contact


def aim_restarts(moves, n_moves, s0, geom, out):
    """The restarts aimed at the openings the perceived state shows (``Limits.partial_aim``).

    moves[:n_moves] : the run's first trial; s0 : (n, 3) the initial state; geom : (radius_m,
    w_offset, pan_w, step_m, turn_deg, min_gap_m, max_turns, max_turn_imbalance) floats
    (:func:`aim_geometry`); out : (m, 6) int64, filled with one row per aimed restart: branch
    step k, rotations, their side (0 left / 1 right), forward steps, then rotations and their
    side again.  Returns the rows filled (0 .. m).

    Each obstacle is placed in the start's frame by its width and column; ordered by their angle
    about the obstacles' centroid they make a ring, and each pair of neighbours a gap, its width
    the distance of their centres less two radii.  A gap of at least ``min_gap_m`` is an opening,
    except the mouth, the gap the line from the start to the centroid crosses before the
    centroid.  Openings are taken widest first; for each, the branch step k in
    {0, ..., floor(2 n / 3)} of the first trial (its pose dead-reckoned) whose line to the
    opening passes no obstacle centre within AIM_CLEAR_M, and of those the nearest (else the
    nearest of any); the rotations turn the heading at k toward the target (AIM_PUSH_M beyond
    the midpoint), rounded, 1 .. AIM_MAX_ROT, and the IM goes on from there (no forward steps,
    no second rotations).  Rows left after one per opening take the openings again, in the same
    order, through a gate: the point AIM_GATE_M inside the opening's midpoint along its normal.
    The robot turns toward the gate (0 .. AIM_MAX_ROT rotations), drives there (rounded steps,
    at least one) and turns toward the target from where those whole rotations and steps end
    (0 .. AIM_MAX_ROT); then the IM goes on with the opening ahead.  It branches from the
    nearest step whose drive, as made, passes every obstacle centre AIM_GATE_CLEAR_M beyond the
    tactile contact distance (the distance at which w reaches the threshold), else from the
    nearest of any.  That is how a side
    exit is reached, which a straight line from the first trial's path meets at a slant, close
    by one of its obstacles.  In both passes a branch step is not taken where its rotations,
    with the turns of moves[:k], would break the criterion's turn limits (max_turns,
    max_turn_imbalance): the trial would end there.
    Written for both the reference and the compiled twin (pta.simulate_fast compiles this source).
    """
    radius, w_off, pan_w, step, turn, min_gap = geom[0], geom[1], geom[2], geom[3], geom[4], geom[5]
    max_turns, max_imb = geom[6], geom[7]
    n = s0.shape[0]
    if n < 3 or out.shape[0] == 0:
        return 0
    kk = pan_w / (2.0 * math.pi)
    contact = radius / math.sin(min(max((geom[8] - w_off) / (2.0 * kk), 1e-6), math.pi / 2))   # w = w_max
    px = np.empty(n)
    py = np.empty(n)
    for i in range(n):
        u = min(max((s0[i, 0] - w_off) / (2.0 * kk), 1e-6), math.pi / 2)
        d = radius / math.sin(u)
        a = -s0[i, 1] / kk
        px[i] = d * math.cos(a)
        py[i] = d * math.sin(a)
    cx = px.sum() / n
    cy = py.sum() / n
    ang = np.empty(n)
    for i in range(n):
        ang[i] = math.atan2(py[i] - cy, px[i] - cx)
    order = np.argsort(ang, kind="mergesort")
    big = 2 * n_moves // 3 + 1
    pos_x = np.zeros(big)
    pos_y = np.zeros(big)
    head = np.zeros(big)
    n_turns = np.zeros(big)                          # turns and left - right in moves[:j]
    net = np.zeros(big)
    x = 0.0
    y = 0.0
    h = 0
    c = 0
    for j in range(big):
        pos_x[j] = x
        pos_y[j] = y
        head[j] = h * turn
        n_turns[j] = c
        net[j] = h
        if j < n_moves:
            if moves[j] == F:
                x += step * math.cos(math.radians(h * turn))
                y += step * math.sin(math.radians(h * turn))
            elif moves[j] == L:
                h += 1
                c += 1
            else:
                h -= 1
                c += 1
    gaps = np.empty(n)
    ia = np.empty(n, np.int64)
    ib = np.empty(n, np.int64)
    m = 0
    for i in range(n):
        a = order[i]
        b = order[(i + 1) % n]
        ex = px[b] - px[a]
        ey = py[b] - py[a]
        gap = math.hypot(ex, ey) - 2.0 * radius
        if gap < min_gap:
            continue
        det = ex * cy - cx * ey                      # t (cx, cy) = p_a + v (ex, ey)
        if abs(det) > 1e-12:
            t = (ex * py[a] - ey * px[a]) / det
            v = (cx * py[a] - cy * px[a]) / det
            if 0.0 <= v <= 1.0 and t < 1.0:
                continue                             # the mouth
        gaps[m] = -gap
        ia[m] = a
        ib[m] = b
        m += 1
    rank = np.argsort(gaps[:m], kind="mergesort")    # widest first
    gate_x = np.zeros(out.shape[0])
    gate_y = np.zeros(out.shape[0])
    gate_tx = np.zeros(out.shape[0])
    gate_ty = np.zeros(out.shape[0])
    filled = 0
    for o in range(m):
        if filled >= out.shape[0]:
            break
        a = ia[rank[o]]
        b = ib[rank[o]]
        mx = 0.5 * (px[a] + px[b])
        my = 0.5 * (py[a] + py[b])
        ex = px[b] - px[a]
        ey = py[b] - py[a]
        ln = math.hypot(ex, ey)
        nx = ey / ln
        ny = -ex / ln
        if (mx - cx) * nx + (my - cy) * ny < 0.0:
            nx = -nx
            ny = -ny
        tx = mx + AIM_PUSH_M * nx
        ty = my + AIM_PUSH_M * ny
        best_blocked = 2
        best_dist = 0.0
        best_k = -1
        best_r = 0
        best_side = 0
        for k in range(big):
            vx = tx - pos_x[k]
            vy = ty - pos_y[k]
            bear = math.degrees(math.atan2(vy, vx)) - head[k]
            bear -= 360.0 * math.floor((bear + 180.0) / 360.0)      # wrapped into [-180, 180)
            r = int(math.floor(abs(bear) / turn + 0.5))
            if r < 1 or r > AIM_MAX_ROT:
                continue
            if n_turns[k] + r > max_turns or abs(net[k] + (r if bear > 0.0 else -r)) > max_imb:
                continue                             # the turn limits would end the trial there
            sx = mx - pos_x[k]
            sy = my - pos_y[k]
            l2 = sx * sx + sy * sy
            blocked = 0
            for i in range(n):
                f = 0.0 if l2 == 0.0 else min(max(((px[i] - pos_x[k]) * sx + (py[i] - pos_y[k]) * sy) / l2, 0.0), 1.0)
                if math.hypot(pos_x[k] + f * sx - px[i], pos_y[k] + f * sy - py[i]) < AIM_CLEAR_M:
                    blocked = 1
                    break
            dist = math.hypot(vx, vy)
            if blocked < best_blocked or (blocked == best_blocked and dist < best_dist):
                best_blocked = blocked
                best_dist = dist
                best_k = k
                best_r = r
                best_side = 0 if bear > 0.0 else 1
        if best_k >= 0:
            out[filled, 0] = best_k
            out[filled, 1] = best_r
            out[filled, 2] = best_side
            out[filled, 3] = 0
            out[filled, 4] = 0
            out[filled, 5] = 0
            gate_x[filled] = mx - AIM_GATE_M * nx
            gate_y[filled] = my - AIM_GATE_M * ny
            gate_tx[filled] = tx
            gate_ty[filled] = ty
            filled += 1
    turned = filled
    for o in range(turned):                          # then each again, through its gate, while rows are left
        if filled >= out.shape[0]:
            break
        gx = gate_x[o]
        gy = gate_y[o]
        best_blocked = 2
        best_dist = math.inf
        best_k = -1
        best_r = 0
        best_side = 0
        best_f = 0
        best_r2 = 0
        best_side2 = 0
        for k in range(big):
            vx = gx - pos_x[k]
            vy = gy - pos_y[k]
            dist = math.hypot(vx, vy)
            bear = math.degrees(math.atan2(vy, vx)) - head[k]
            bear -= 360.0 * math.floor((bear + 180.0) / 360.0)
            r = int(math.floor(abs(bear) / turn + 0.5))
            h1 = head[k] + (r * turn if bear > 0.0 else -r * turn)
            f = int(math.floor(dist / step + 0.5))
            dx = f * step * math.cos(math.radians(h1))          # the drive as made: whole rotations and steps
            dy = f * step * math.sin(math.radians(h1))
            bear2 = math.degrees(math.atan2(gate_ty[o] - pos_y[k] - dy, gate_tx[o] - pos_x[k] - dx)) - h1
            bear2 -= 360.0 * math.floor((bear2 + 180.0) / 360.0)
            r2 = int(math.floor(abs(bear2) / turn + 0.5))
            if r > AIM_MAX_ROT or r2 > AIM_MAX_ROT or f == 0:
                continue
            h1n = net[k] + (r if bear > 0.0 else -r)
            if (n_turns[k] + r + r2 > max_turns or abs(h1n) > max_imb
                    or abs(h1n + (r2 if bear2 > 0.0 else -r2)) > max_imb):
                continue
            l2 = dx * dx + dy * dy
            blocked = 0
            for i in range(n):
                t = min(max(((px[i] - pos_x[k]) * dx + (py[i] - pos_y[k]) * dy) / l2, 0.0), 1.0)
                if math.hypot(pos_x[k] + t * dx - px[i], pos_y[k] + t * dy - py[i]) < contact + AIM_GATE_CLEAR_M:
                    blocked = 1
                    break
            if blocked < best_blocked or (blocked == best_blocked and dist < best_dist):
                best_blocked = blocked
                best_dist = dist
                best_k = k
                best_r = r
                best_side = 0 if bear > 0.0 else 1
                best_f = f
                best_r2 = r2
                best_side2 = 0 if bear2 > 0.0 else 1
        if best_k < 0:
            continue
        out[filled, 0] = best_k
        out[filled, 1] = best_r
        out[filled, 2] = best_side
        out[filled, 3] = best_f
        out[filled, 4] = best_r2
        out[filled, 5] = best_side2
        filled += 1
    return filled


def aim_geometry(fm: ForwardModel, criterion: "CorridorCriterion", limits: "Limits") -> np.ndarray:
    """The ``geom`` array of :func:`aim_restarts`: the FM's obstacle radius and width offset (a
    PaperFM: 0.20 m, 0), the panorama width, the dead reckoning's step and turn, the least opening,
    the criterion's turn limits, the tactile FM's threshold."""
    p = fm.params
    return np.array([getattr(p, "radius_m", 0.2), getattr(p, "w_offset", 0.0), float(fm.pan_w),
                     float(criterion.step_m), float(criterion.turn_deg), float(limits.partial_aim_gap_m),
                     float(criterion.max_turns), float(criterion.max_turn_imbalance), float(limits.w_max)], np.float64)


# --------------------------------------------------------------------------- the reference
class InverseModelLike(Protocol):
    """What the simulation needs of an IM: module outputs q-hat for a batch of states."""

    def qhat(self, s: np.ndarray) -> np.ndarray:
        """s: (n_trials, n_obstacles, 3) (w, x, y) px -> q (n_trials, 3) in ``pta.inverse.PAIRS`` order."""


class _Trial:
    """The working state of one trial in the reference (sequence, states, counters)."""

    def __init__(self, moves: list[int], states: list[list[tuple]]):
        self.moves = moves
        self.states = states
        self.fm = 0
        self.im = 0


def _running_violation(tr: _Trial, crit: CorridorCriterion, lim: Limits, mouth: Mouth = START) -> TrialEnd | None:
    """The running criteria on the sequence and its last predicted state."""
    s = tr.states[-1]
    if tactile_one([o[0] for o in s], lim.w_max):
        return TrialEnd.COLLISION
    n_l = tr.moves.count(L)
    n_r = tr.moves.count(R)
    if n_l + n_r > crit.max_turns:
        return TrialEnd.TURNS
    if abs(n_l - n_r) > crit.max_turn_imbalance:
        return TrialEnd.IMBALANCE
    if crit.max_w_px is not None and any(o[0] > crit.max_w_px for o in s):
        return TrialEnd.CLEARANCE
    if (crit.max_retreat_m is not None and tr.moves[-1] == F
            and progress_m(tr.moves, crit.step_m, crit.turn_deg, mouth.axis_deg) - min(mouth.offset_m, 0.0)
            < -crit.max_retreat_m):
        return TrialEnd.RETREAT
    return None


def _through(tr: _Trial, crit: CorridorCriterion, clear_px: float, mouth: Mouth = START) -> bool:
    """The through criterion after the last move: everything behind and the end criteria hold."""
    if not clear_px == clear_px:                    # off (NaN)
        return False
    return all(abs(o[1]) > clear_px for o in tr.states[-1]) and _end_violation(tr, crit, mouth) is None


def _end_violation(tr: _Trial, crit: CorridorCriterion, mouth: Mouth = START) -> TrialEnd | None:
    """The end criteria on a complete sequence (progress from ``mouth``)."""
    if (crit.min_progress_m is not None and progress_m(tr.moves, crit.step_m, crit.turn_deg, mouth.axis_deg)
            - mouth.offset_m < crit.min_progress_m):
        return TrialEnd.PROGRESS
    if crit.min_progress_m is not None and not crossed_mouth(tr.moves, crit.step_m, crit.turn_deg, mouth.line):
        return TrialEnd.PROGRESS                    # a start before the mouth: the way did not go in by it
    if (crit.max_net_rotation_deg is not None
            and abs(net_rotation_deg(tr.moves, crit.turn_deg)) > crit.max_net_rotation_deg):
        return TrialEnd.NET_ROTATION
    return None


def _predict(fm: ForwardModel, s: list[tuple], move: int) -> list[tuple]:
    return [fm.predict_one(o, move) for o in s]


def _decide(im, im_type: IMType, s: list[tuple], rng: np.random.Generator) -> tuple[int, np.ndarray | None]:
    """(the IM's move, its module outputs q; None for RANDOM)."""
    if im_type == IMType.RANDOM:
        return int(decide_random_one(rng)), None
    q = np.asarray(im.qhat(np.asarray(s, np.float64).reshape(1, len(s), 3)), np.float64).reshape(3)
    return int(decide_det_one(q) if im_type == IMType.DET else decide_prob_one(q, rng)), q


def _veto_turn(prev: int, q: np.ndarray | None, rng: np.random.Generator) -> int:
    """The turn that replaces a vetoed forward move (module docstring, "Collision veto")."""
    if prev != F:
        return prev
    if q is None:                                    # IM-RANDOM
        return L if rng.random() < 0.5 else R
    _, g_l, g_r = goodness_one(q)
    return R if g_r > g_l else L


def _trial(tr: _Trial, forced: Sequence[int], fm: ForwardModel, im, cond: Condition,
           crit: CorridorCriterion, lim: Limits, rng: np.random.Generator, mouth: Mouth = START) -> TrialEnd:
    """Run one trial on ``tr`` (which may hold a reused prefix) and say why it ended."""
    clear_px = crit.clear_px(fm.pan_w)

    def push(m: int, state=None) -> TrialEnd | None:
        if state is None:
            state = _predict(fm, tr.states[-1], m)
            tr.fm += 1
        tr.moves.append(m)
        tr.states.append(state)
        bad = _running_violation(tr, crit, lim, mouth)
        if bad is None and _through(tr, crit, clear_px, mouth):
            return TrialEnd.MET                      # through: the trial ends here
        return bad

    def full() -> bool:
        return len(tr.moves) >= lim.max_steps

    def tested_forward():
        """A forward move tested with the FMs (one FM invocation): its state, or None if it collides."""
        ahead = _predict(fm, tr.states[-1], F)
        tr.fm += 1
        return None if tactile_one([o[0] for o in ahead], lim.w_max) else ahead

    for m in forced:                                 # the PARTIAL restart's rotations
        if full():
            break
        bad = push(m)
        if bad is not None:
            return bad
    ao = cond.anti_oscillation
    while not full():
        if tr.im >= lim.max_im_invocations:          # paper Sect. 4.1.2: stop after 300
            return TrialEnd.IM_CAP
        m, q = _decide(im, cond.im, tr.states[-1], rng)
        tr.im += 1
        prev = tr.moves[-1] if tr.moves else F
        if m != F and prev != F and m != prev:       # the decision cancels the last turn
            if ao == AntiOscillation.CONTINUE:
                m = prev
            elif ao in (AntiOscillation.FORWARD, AntiOscillation.FORWARD_CONTINUE):
                tr.moves.pop()                       # delete both turns ...
                after_first = tr.states.pop()
                tr.states[-1] = _predict(fm, after_first, m)  # ... the FM runs for the second
                tr.fm += 1
                ahead = tested_forward()
                if ahead is not None:
                    bad = push(F, ahead)
                    if bad is not None:
                        return bad
                elif ao == AntiOscillation.FORWARD_CONTINUE:
                    for _ in range(2):               # two turns in the first turn's direction
                        if full():
                            break
                        bad = push(prev)
                        if bad is not None:
                            return bad
                continue                             # FORWARD on a collision: the IM again
        if m == F and lim.collision_veto:
            ahead = tested_forward()                 # tested before it is made
            bad = push(F, ahead) if ahead is not None else push(_veto_turn(prev, q, rng))
        else:
            bad = push(m)
        if bad is not None:
            return bad
    bad = _end_violation(tr, crit, mouth)
    if bad is None and crit.clear_ahead_deg is not None:
        bad = TrialEnd.NOT_CLEAR                     # survived, but never through
    return TrialEnd.MET if bad is None else bad


def mouth_of(s0, fm: ForwardModel, criterion: CorridorCriterion) -> Mouth:
    """Where a run measures progress from: the start, or the perceived mouth
    (``criterion.progress_from``; :func:`perceived_mouth` with the FM's obstacle geometry)."""
    if criterion.progress_from != "mouth":
        return START
    p = fm.params
    return perceived_mouth(s0, getattr(p, "radius_m", 0.2), getattr(p, "w_offset", 0.0), fm.pan_w)


def simulate_run(s0, fm: ForwardModel, im: InverseModelLike | None, condition: Condition,
                 rng: np.random.Generator, criterion: CorridorCriterion = CorridorCriterion(),
                 limits: Limits = Limits()) -> RunResult:
    """One simulation run from s0 (paper Sect. 3.4), the scalar reference.

    s0 : (n_obstacles, 3) corrected initial state (w, x, y), px; NaN rows (absent) are dropped.
    fm : the visual FM (its correction step as configured); the tactile FM is ``limits.w_max``.
    im : anything with ``qhat(s)`` (:class:`InverseModelLike`); unused (may be None) for RANDOM.
    condition : IM type, anti-oscillation and restart mode.
    rng : the run's own generator; draws as the module docstring lists.
    """
    mouth = mouth_of(s0, fm, criterion)
    app = approach_of(s0, fm, criterion, limits.w_max, mouth if criterion.progress_from == "mouth" else None)
    if app is not None:                             # the trials start at the mouth the approach drove to
        return with_approach(simulate_run(app.s0, fm, im, condition, rng, replace(criterion, approach_mouth_m=None),
                                          limits), app)
    s0 = np.asarray(s0, np.float64).reshape(-1, 3)
    start = [tuple(float(v) for v in row) for row in s0 if not np.isnan(row).any()]
    trials: list[TrialResult] = []
    prev: _Trial | None = None                      # the trial the next PARTIAL restart branches from
    turn = F                                        # the last PARTIAL restart's direction
    lo, hi = limits.partial_rotations
    met = 0
    aims = np.zeros((0, 6), np.int64)                 # the restarts aimed at openings (after the first trial)
    n_aims = 0
    while len(trials) < limits.max_trials:
        forced: list[int] = []
        if condition.restart == Restart.PARTIAL and prev is not None:
            n = len(prev.moves)
            j = len(trials) - n_aims                       # the restart's number after the aimed ones
            if j <= 0:
                k, n_rot, side, n_fwd, n_rot2, side2 = (int(v) for v in aims[len(trials) - 1])
                turn = L if side == 0 else R
                forced = [turn] * n_rot + [F] * n_fwd + [L if side2 == 0 else R] * n_rot2
                if j == 0:
                    turn = F                               # the restarts after the aimed ones start afresh
                tr = _Trial(prev.moves[:k], prev.states[:k + 1])
                end = _trial(tr, forced, fm, im, condition, criterion, limits, rng, mouth)
                trials.append(TrialResult(format_moves(tr.moves), end, tr.fm, tr.im))
                if end == TrialEnd.MET:
                    met += 1
                    if met >= criterion.trials_to_agree:
                        break
                continue
            stage = (j - 1) // 2                           # restarts 1, 2 -> stage 0; 3, 4 -> 1; ...
            fixed = stage < len(limits.partial_schedule)
            if fixed:
                frac, n_rot = limits.partial_schedule[stage]
                k = min(int(frac * (2 * n // 3 + 1)), 2 * n // 3)
            else:
                k = int(rng.random() * (2 * n // 3 + 1))    # branch step in {0, ..., floor(2n/3)}
            if limits.partial_turns == PartialTurns.ALTERNATE and turn != F:
                turn = R if turn == L else L
            else:
                turn = L if rng.random() < 0.5 else R
            if not fixed:
                n_rot = lo + int(rng.random() * (hi - lo + 1)) if lo < hi else lo
            forced = [turn] * n_rot
            tr = _Trial(prev.moves[:k], prev.states[:k + 1])
        else:
            tr = _Trial([], [start])
        end = _trial(tr, forced, fm, im, condition, criterion, limits, rng, mouth)
        trials.append(TrialResult(format_moves(tr.moves), end, tr.fm, tr.im))
        if prev is None and limits.partial_aim > 0 and limits.partial_from == PartialFrom.FIRST:
            aims = np.zeros((limits.partial_aim, 6), np.int64)
            n_aims = aim_restarts(np.asarray(tr.moves, np.int64), len(tr.moves), np.asarray(start, np.float64).reshape(-1, 3),
                                  aim_geometry(fm, criterion, limits), aims)
        if prev is None or limits.partial_from == PartialFrom.PREVIOUS:
            prev = tr
        if end == TrialEnd.MET:
            met += 1
            if met >= criterion.trials_to_agree:
                break
    return RunResult(label=run_label(met >= criterion.trials_to_agree), trials=len(trials),
                     fm_invocations=sum(t.fm_invocations for t in trials),
                     im_invocations=sum(t.im_invocations for t in trials),
                     sequence=trials[-1].sequence, trial_results=tuple(trials))
