"""What the supervisor does with a cycle's simulation runs: decide at the entrance, navigate once in.

The paper classifies an arrangement from its entrance (Sect. 3.4: a run is a corridor when one
trial meets the criterion); driving through is ours.  :class:`DrivePolicy` keeps the robot's
dead-reckoned pose in the *entrance frame* ([0] ahead along the frame's axis, [1] to the left, m;
the heading in it, rad) from the moves it executed, and turns a cycle's runs
(``supervisor.runs_per_cycle`` independent runs from the same perceived state) into one :class:`Plan`.

The entrance frame (``supervisor.entrance_frame``): ``mouth`` (the default) is the arrangement's,
from what the robot perceives at the entrance (:func:`perceived_mouth`: the widest gap in bearing
between two perceived obstacles is the mouth; origin its midpoint, axis its normal into the
arrangement, half-width half the distance between its two obstacles); ``start`` (or no mouth
perceived) is the robot's pose at the entrance, the half-width ``supervisor.mouth_m``.  A robot
placed by hand stands up to 1 m before the mouth and 15 deg off its axis: its own pose is no
entrance.

* from more than ``supervisor.approach_mouth_m`` before the mouth line the robot first drives to
  the mouth's midpoint and faces along its axis (plan 'approach'), and decides there;
* a run's met trial is a *way on* when it met the simulation's corridor criterion (the
  ``simulate`` section, whatever it is) and does not lead back (:meth:`DrivePolicy.leads_back`):
  it ends at least ``supervisor.min_headway_m`` (0: the entrance line itself) ahead of the
  entrance line, or its path keeps the half-width away from the entrance point (out through a side
  gap); in a perceived mouth's frame it must also not start behind the line and end there (from
  before the mouth a way on enters), nor end heading out through the mouth (the criterion is met
  facing the mouth from inside, where every obstacle is aside).  The supervisor's own check, in a
  frame the simulation does not know of -- not a second home of ``simulate.min_progress_m``
  (which, if set, the simulation applies to every trial from the robot's present heading);
* the cycle's affordance is corridor when at least ``supervisor.corridor_runs`` of its runs
  found a way on;
* at the entrance (not committed), a corridor commits the robot: it drives the first
  ``steps_per_cycle`` moves of the way on that ends furthest from the entrance point; a dead
  end turns it away (``turn_away_deg``), the paper's classification;
* committed, each cycle navigates: the way on that ends furthest from the entrance point, if
  one was found, else the collision-free prefix (the trial up to the move the tactile FM
  predicted a collision for) of any trial that ends furthest from it, not behind the
  entrance, if that is further than the robot is now (else it stands and looks again).  "Far
  from the entrance point", not "far ahead": in a bend the way on goes sideways.  It turns
  away only after ``supervisor.dead_end_cycles`` dead-end cycles in a row.  A cycle without a way on that
  perceives an obstacle past the tactile threshold (a way on ended nearer than the FM predicted) judges
  nothing: it steps clear first (plan 'clear', :meth:`DrivePolicy.clear_moves`), up to CLEAR_CYCLES in
  a row, and is no dead-end cycle.  After a turn away
  the pose starts anew where the robot stands (its own frame); after one at the entrance the next
  cycle is an entrance again, after one inside the robot stays committed to the way it came;
* remembered exits (``supervisor.remember_exits``): every way on's end is an exit seen
  (:class:`SeenExit`, entrance frame).  A blind cycle (no way on) heads for the nearest open one
  (plan 'exit': of the trials' collision-free prefixes and the straight way to it as far as the FM
  predicts it free, the one that comes closest), and dead-end cycles turn the robot away only when
  no exit is open.  An exit closes when a perceived obstacle stands on it (``exit_closed_m``),
  when ``exit_stall_cycles`` blind cycles in a row find nothing that gets closer, or after
  ``exit_max_blind_cycles`` blind cycles headed for it; it is done when reached (``exit_reached_m``).
  A way toward an exit is judged by where it brings the robot (as far as it comes closest to the
  exit), not by its first cycle's moves; besides the trials' prefixes and the straight way, ways in
  two legs (a turn and up to 1.2 m, then straight at the exit) are imagined with the FM, and of
  those that come nearly as close the shortest is taken.  An obstacle the robot already perceives
  past the tactile threshold blocks only the moves that would bring it closer.  The ways on of the
  cycle before an approach are exits seen too, carried into the mouth's frame; at the mouth a
  dead-end cycle with one of them open enters heading for it (plan 'exit', the first dead-end
  cycle inside) instead of turning away.

With the DET IM a run's first trial is a function of the perceived state alone, so the runs of
a cycle differ only once their first trial failed (the restarts draw from the generator): more
runs per cycle are more chances where the first trial finds nothing, not independent votes.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field  # noqa: F401

import numpy as np

from pta.geometry import PAN_W, robot_frame_xy
from pta.moves import dead_reckon, format_moves, parse_moves
from pta.simulate import MOUTH_MIN_GAP_DEG, RunResult, TrialEnd, approach_moves, mouth_pair

CORRIDOR, DEAD_END = "corridor", "dead_end"


@dataclass(frozen=True)
class Plan:
    """One cycle's decision.

    label : the cycle's affordance, 'corridor' or 'dead_end'.
    moves : the moves to execute now ('FFL...'), at most steps_per_cycle unless turning away.
    kind : 'approach' (from before the mouth to it, deciding nothing yet), 'enter' (entrance, corridor), 'way_on' (committed: a met trial), 'clear' (committed, no way on, an obstacle perceived past the tactile threshold: :meth:`DrivePolicy.clear_moves`), 'exit' (committed, blind: toward a
        remembered exit), 'prefix' (committed:
        no way on, the best collision-free prefix), 'wait' (committed, no way on, nothing makes
        headway: stand and look again), 'turn_away' (a dead end), 'none' (act: none).
    turn_away : the moves are the turn away from a dead end.
    reach_m : how far from the entrance point the chosen trial ends, m (nan when none).
    ways_on : how many of the cycle's runs found a way on.
    run : index of the run whose trial the moves come from (-1: none).
    """

    label: str
    moves: str
    kind: str
    turn_away: bool = False
    reach_m: float = math.nan
    ways_on: int = 0
    run: int = -1


def collision_free_prefix(trial) -> str:
    """The trial's moves that the simulation predicted without a collision (a TrialResult): all but the
    last move when the trial ended in a collision (the last one was predicted to hit), else all."""
    seq = trial.sequence
    return seq[:-1] if trial.end == TrialEnd.COLLISION else seq


@dataclass
class SeenExit:
    """An exit the robot has seen, entrance frame, m (:meth:`DrivePolicy.decide`): ``via`` the end of a way
    on (where it met the criterion), ``xy`` ``EXIT_BEYOND_M`` on along its last heading (a robot there
    is through, not just level with the gap).

    stalls : blind cycles in a row with nothing to drive towards it; blind : blind cycles it was
    headed for; closed : shown closed (an obstacle perceived on it,
    or ``exit_stall_cycles`` stalls), reached : the robot came within ``exit_reached_m``.
    """

    xy: np.ndarray
    via: np.ndarray | None = None
    seen: int = 1
    stalls: int = 0
    closed: bool = False
    reached: bool = False
    blind: int = 0

    @property
    def open(self) -> bool:
        return not (self.closed or self.reached)


def _to_segment(pts: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(n,) distances of points (n, 2) from the segment a-b."""
    ab = b - a
    t = np.clip(((pts - a) @ ab) / max(float(ab @ ab), 1e-12), 0.0, 1.0)
    return np.hypot(*(pts - (a + t[:, None] * ab)).T)


EXIT_BEYOND_M = 0.5      # an exit is this far on from where a way on met the criterion, along its last heading
EXIT_PROGRESS_M = 0.05   # a way towards an exit must come this much closer to it than the robot is
DOGLEG_TURNS = 12        # a way to an exit in two legs turns up to this many times either way first (164 deg at 13.7)
DOGLEG_M = 1.2           # ... and its first leg is up to this long, m, in whole steps
CLEAR_STEPS = 2          # a clearing plan's forward steps after its turns (clear_moves)
CLEAR_CYCLES = 2         # clearing cycles in a row at most; then the cycle counts as a dead-end one again
CLEAR_TOL_PX = 0.5       # an obstacle past the threshold may look this much wider on a clearing way (a turn: +0.02 px)


def _moves_to(xy: np.ndarray, heading: float, target: np.ndarray, step_m: float, turn_deg: float) -> str:
    """From ``xy`` heading ``heading`` rad: the turns to face ``target``, then the steps to it (each
    count rounded to the nearest move)."""
    v = target - xy
    k = int(round(math.remainder(math.atan2(v[1], v[0]) - heading, 2.0 * math.pi) / math.radians(turn_deg)))
    return ("L" * k if k > 0 else "R" * -k) + "F" * int(round(float(np.hypot(*v)) / step_m))


def perceived_xy(s0, radius_m: float, pan_w: int, w_offset: float) -> np.ndarray:
    """(n, 2) the centres of the perceived obstacles s0 (n, 3) (w, x, y) px in the robot frame, m
    ([0] ahead, [1] to the left): pta.geometry.robot_frame_xy."""
    s0 = np.asarray(s0, float).reshape(-1, 3)
    return robot_frame_xy(s0[:, 0], s0[:, 1], radius_m, pan_w, w_offset).reshape(-1, 2)


def perceived_mouth(pts: np.ndarray, min_gap_deg: float = MOUTH_MIN_GAP_DEG):
    """The arrangement's mouth from the perceived obstacle centres ``pts`` (n, 2), robot frame, m:
    (midpoint (2,), axis (2,) unit, into the arrangement, half-width m), or None.

    Its two obstacles are those either side of the widest gap in bearing (pta.simulate.mouth_pair,
    the rule the internal simulation measures progress from); the axis is the normal to the line
    through them, on the side away from the gap.  None when fewer than two obstacles are seen or the
    widest gap is under ``min_gap_deg`` (the robot is surrounded: no mouth to tell)."""
    pts = np.asarray(pts, float).reshape(-1, 2)
    pair = mouth_pair(pts, min_gap_deg)
    if pair is None:
        return None
    a, c = pts[pair[0]], pts[pair[1]]
    mid, u = (a + c) / 2.0, c - a
    length = float(np.hypot(*u))
    if length < 1e-9:
        return None
    # the obstacles lie counter-clockwise from c round to a, so the left normal of a -> c points
    # away from the empty gap, into the arrangement
    n = np.array([-u[1], u[0]]) / length
    return mid, n, length / 2.0


class DrivePolicy:
    """The entrance decision and the navigation inside (module docstring).

    sup : robot.config.SupervisorConfig (runs_per_cycle, corridor_runs, min_headway_m, mouth_m,
        dead_end_cycles, steps_per_cycle, turn_away_deg, act, entrance_frame, remember_exits, exit_*).
    step_m, turn_deg : the dead reckoning of one executed forward move (m) and rotation (deg):
        the simulation criterion's calibration, so imagined and executed moves reckon alike.
    radius_m, pan_w, w_offset : how a perceived (w, x) gives an obstacle's centre
        (pta.geometry.robot_frame_xy): the FM's obstacle radius, panorama width, width offset.
    fm, w_max : the visual FM (pta.forward.ForwardModel) and the tactile threshold, px, that check the
        straight way to a remembered exit (None: trials' prefixes only).
    """

    def __init__(self, sup, step_m: float, turn_deg: float, radius_m: float = 0.2, pan_w: int = PAN_W,
                 w_offset: float = 0.0, fm=None, w_max: float = math.inf):
        self.sup = sup
        self.fm, self.w_max = fm, float(w_max)
        self.step_m, self.turn_deg = float(step_m), float(turn_deg)
        self.radius_m, self.pan_w, self.w_offset = float(radius_m), int(pan_w), float(w_offset)
        self.reset()

    # ------------------------------------------------------------------ the pose
    def reset(self) -> None:
        """A new entrance: the present pose is the entrance frame's origin, not committed."""
        self.committed = False
        self.xy = np.zeros(2)          # m, entrance frame
        self.k = 0                     # net left turns since the entrance
        self.h0 = 0.0                  # the heading at the frame's start, rad (0: the frame is the robot's own)
        self.mouth_half = None         # the perceived mouth's half-width, m (None: supervisor.mouth_m)
        self.framed = False            # the frame was set from a perceived mouth
        self.exits: list[SeenExit] = []
        self.heading_for: SeenExit | None = None   # the exit a blind cycle heads for (:meth:`_target`)
        self.dead_ends = 0             # dead-end cycles in a row while committed
        self.clears = 0                # clearing cycles in a row (:meth:`clear_moves`)
        self._reset_after = None       # a turn away was planned: its moves end the frame (value: committed after)
        self.approached = False        # the robot drove to the mouth from before it (approach_mouth_m)
        self.leaving = False           # it turned away: the frame stays its own pose
        self._reframe = False          # an approach was planned: the next cycle perceives the mouth anew

    def set_frame(self, s0) -> bool:
        """At an entrance: the entrance frame becomes the arrangement's, from the perceived obstacles
        s0 (:func:`perceived_mouth`): origin the mouth's midpoint, [0] along its axis into the
        arrangement; the robot's pose in it from where it sees the mouth.  Without a perceived mouth
        (or ``entrance_frame: start``) the frame stays the robot's own pose.  Returns whether it was set."""
        if getattr(self.sup, "entrance_frame", "start") != "mouth" or s0 is None:
            return False
        m = perceived_mouth(perceived_xy(s0, self.radius_m, self.pan_w, self.w_offset))
        if m is None:
            return False
        mid, n, half = m
        e_l = np.array([-n[1], n[0]])
        seen = [(e, self._from_frame(e.xy), None if e.via is None else self._from_frame(e.via)) for e in self.exits]
        self.xy = np.array([-float(np.dot(mid, n)), -float(np.dot(mid, e_l))])
        self.h0 = math.atan2(-float(n[1]), float(n[0]))
        self.k = 0
        self.mouth_half = half
        self.framed = True
        for e, xy, via in seen:                        # exits seen before an approach, in the new frame
            e.xy = self.to_frame(xy)[0]
            e.via = None if via is None else self.to_frame(via)[0]
        return True

    def heading(self) -> float:
        """The robot's heading in the entrance frame, rad (0: along its axis, + to the left)."""
        return self.h0 + math.radians(self.k * self.turn_deg)

    def executed(self, moves: str) -> None:
        """Dead-reckon executed moves ('FLR' letters) onto the pose; after a turn away (all of it or
        the part a fault left), the present pose is a new entrance."""
        if self._reset_after is not None:
            stay = self._reset_after
            self.reset()
            self.committed = stay
            self.framed = False
            self.leaving = True        # turned away: no mouth is perceived again until a fresh entrance (reset)
            return
        if self._reframe:
            self._reframe, self.framed = False, False
        if not moves:
            return
        self.xy = self.end_of(moves)
        self.k += moves.count("L") - moves.count("R")

    def approach_moves(self) -> str:
        """From before the mouth to its midpoint, then facing along its axis: turns, steps, turns (the
        mouth obstacles stand half a mouth aside of the line; the robot comes in between them), by the
        rule the internal simulation imagines its approach with (pta.simulate.approach_moves)."""
        h = self.heading()
        c, s = math.cos(h), math.sin(h)
        v = -self.xy                                   # the frame's origin, seen from the robot
        target = (c * v[0] + s * v[1], -s * v[0] + c * v[1])
        return format_moves(approach_moves(target, math.degrees(-h), self.step_m, self.turn_deg))

    def _rot(self, pts: np.ndarray) -> np.ndarray:
        h = self.heading()
        c, s = math.cos(h), math.sin(h)
        return pts @ np.array([[c, s], [-s, c]])

    def path_of(self, moves: str) -> np.ndarray:
        """(len(moves) + 1, 2) the dead-reckoned path of ``moves`` from the present pose, entrance frame, m."""
        return self.xy + self._rot(dead_reckon(moves, self.step_m, self.turn_deg))

    def _from_frame(self, pts: np.ndarray) -> np.ndarray:
        """Points of the entrance frame (n, 2) m -> the robot frame (:meth:`to_frame` inverted)."""
        h = self.heading()
        c, s = math.cos(h), math.sin(h)
        return (np.asarray(pts, float).reshape(-1, 2) - self.xy) @ np.array([[c, -s], [s, c]])

    def to_frame(self, pts_robot: np.ndarray) -> np.ndarray:
        """Points of the robot frame (n, 2) m -> the entrance frame."""
        return self.xy + self._rot(np.asarray(pts_robot, float).reshape(-1, 2))

    def end_of(self, moves: str) -> np.ndarray:
        """(2,) the dead-reckoned end of ``moves`` started at the present pose, entrance frame, m."""
        return self.path_of(moves)[-1] if moves else self.xy.copy()

    @property
    def half_m(self) -> float:
        """The mouth's half-width: the perceived one, else ``supervisor.mouth_m``."""
        return self.sup.mouth_m if self.mouth_half is None else self.mouth_half

    def leads_back(self, moves: str) -> bool:
        """Whether ``moves`` from here lead back out of the mouth (or, from before it, never in):

        * they end less than ``min_headway_m`` ahead of the entrance line and their path comes
          within the mouth's half-width (:attr:`half_m`) of the entrance point, or, in a perceived
          mouth's frame, they start behind the line too (from before the mouth a way on must enter).
          A way out through a side gap may end behind the entrance line too after a long trial, but
          it keeps away from where the robot came in;
        * or, in a perceived mouth's frame, they end heading back at the mouth: the line from their
          end along their last heading crosses the entrance line within the half-width (the
          criterion is met facing the mouth from inside, where every obstacle is aside: a way back).
        At the entrance without a perceived mouth (the path starts at the entrance point) this is
        just: the trial ends behind the line."""
        path = self.path_of(moves)
        end = path[-1]
        half = self.half_m
        if end[0] < self.sup.min_headway_m:
            if self.framed and path[0][0] < self.sup.min_headway_m:
                return True
            return float(np.min(np.hypot(*path.T))) < half
        if not self.framed:
            return False
        h = self.heading() + math.radians((moves.count("L") - moves.count("R")) * self.turn_deg)
        c, s = math.cos(h), math.sin(h)
        if c >= -1e-9:
            return False
        lat = end[1] + end[0] / -c * s
        return abs(lat) <= half

    def ahead(self, moves: str) -> float:
        """How far ahead of the entrance, along its heading, ``moves`` from here end, m."""
        return float(self.end_of(moves)[0])

    def reach(self, moves: str = "") -> float:
        """How far from the entrance point ``moves`` from here end, m (no moves: the robot's own)."""
        return float(np.hypot(*self.end_of(moves)))

    # ------------------------------------------------------------------ seen exits
    def _remember(self, ways: list) -> None:
        """Each way on's end is an exit seen; one within ``exit_merge_m`` of a remembered one is that one
        (moved to where it was seen last, unless it was closed: a closed exit stays closed).  The exit
        of the way on the robot drives (the one that ends furthest from the entrance point) becomes
        the one it heads for when blind (:meth:`_target`)."""
        chosen = max(ways, key=lambda w: w[0])[2] if ways else None
        for _, _, seq in ways:
            via = self.end_of(seq)
            h = self.heading() + math.radians((seq.count("L") - seq.count("R")) * self.turn_deg)
            p = via + EXIT_BEYOND_M * np.array([math.cos(h), math.sin(h)])
            near = [e for e in self.exits if float(np.hypot(*(e.xy - p))) < self.sup.exit_merge_m]
            if near:
                e = min(near, key=lambda e: float(np.hypot(*(e.xy - p))))
                e.seen += 1
                if e.open:
                    e.xy, e.via = p, via
            else:
                e = SeenExit(p, via)
                self.exits.append(e)
            if seq == chosen:
                self.heading_for = e

    def _close_exits(self, s0) -> None:
        """A remembered exit is shown closed when a perceived obstacle stands within ``exit_closed_m`` of
        the stretch from its way on's end to it; reached when the robot is within ``exit_reached_m`` of it."""
        obs = np.empty((0, 2))
        if s0 is not None and len(np.asarray(s0).reshape(-1, 3)):
            obs = self.to_frame(perceived_xy(s0, self.radius_m, self.pan_w, self.w_offset))
        for e in self.exits:
            if not e.open:
                continue
            if float(np.hypot(*(e.xy - self.xy))) < self.sup.exit_reached_m:
                e.reached = True
            elif len(obs) and float(np.min(_to_segment(obs, e.via, e.xy))) < self.sup.exit_closed_m:
                e.closed = True

    def open_exits(self) -> list[SeenExit]:
        return [e for e in self.exits if e.open]

    def _target(self) -> SeenExit | None:
        """The open exit a blind cycle heads for: that of the way on the robot drove last, while it is
        open (not another one nearer: between a way on and a blind cycle the robot would swing from
        one to the other), else the nearest to the robot."""
        if self.heading_for is not None and self.heading_for.open:
            return self.heading_for
        ex = self.open_exits()
        if not ex:
            return None
        self.heading_for = min(ex, key=lambda e: float(np.hypot(*(e.xy - self.xy))))
        return self.heading_for

    def _stalled(self, e: SeenExit, plan: Plan) -> bool:
        """A blind cycle that finds nothing to drive closer to its exit is a stall; ``exit_stall_cycles``
        of them in a row close the exit, and so does the blind cycle after ``exit_max_blind_cycles`` headed for it.  Returns
        whether it closed."""
        e.stalls = e.stalls + 1 if plan.kind == "wait" else 0
        if e.stalls >= self.sup.exit_stall_cycles or e.blind >= self.sup.exit_max_blind_cycles:
            e.closed = True
        e.blind += 1
        return e.closed

    # ------------------------------------------------------------------ the decision
    def _ways_on(self, runs: list[RunResult]) -> list[tuple[float, int, str]]:
        """(reach m, run index, sequence) of every run whose met trial is a way on."""
        out = []
        for i, r in enumerate(runs):
            if r.corridor and not self.leads_back(r.sequence):
                out.append((self.reach(r.sequence), i, r.sequence))
        return out

    def turn_away_moves(self) -> str:
        """About ``turn_away_deg`` in executed left turns."""
        return "L" * int(round(self.sup.turn_away_deg / self.turn_deg))

    def decide(self, runs: list[RunResult], s0=None) -> Plan:
        """The plan for this cycle from its runs (all from the same perceived state ``s0``, (n, 3) px:
        at an entrance it sets the entrance frame, inside it shows remembered exits closed; None: not known)."""
        if not runs:
            raise ValueError("decide: no simulation run")
        if not self.committed and not self.framed and not self.leaving:
            self.set_frame(s0)
        ways = self._ways_on(runs)
        label = CORRIDOR if len(ways) >= self.sup.corridor_runs else DEAD_END
        n = self.sup.steps_per_cycle
        if self.sup.act == "none":
            return Plan(label, "", "none", ways_on=len(ways))
        before = getattr(self.sup, "approach_mouth_m", None)
        if not self.committed and self.framed and not self.approached and before is not None \
                and self.xy[0] < -before:
            self.approached, self._reframe = True, True
            if getattr(self.sup, "remember_exits", False):
                self._remember(ways)                   # carried to the mouth's frame (set_frame)
            return Plan(label, self.approach_moves(), "approach", ways_on=len(ways))
        remember = getattr(self.sup, "remember_exits", False)
        if not self.committed:
            if label == DEAD_END:
                if remember and self.exits:
                    plan = self._enter_toward_seen(label, runs, s0)
                    if plan is not None:
                        return plan
                return self._turn_away(label, ways)
            h, i, seq = max(ways, key=lambda w: w[0])
            self.committed, self.dead_ends = True, 0
            if remember:
                self._remember(ways)
            return Plan(label, seq[:n], "enter", reach_m=h, ways_on=len(ways), run=i)
        if not ways and self.clears < CLEAR_CYCLES:
            clear = self.clear_moves(s0)
            if clear:                                  # too near to judge: step clear first, no dead-end cycle
                self.clears += 1
                return Plan(label, clear, "clear")
        self.clears = 0
        self.dead_ends = 0 if label == CORRIDOR else self.dead_ends + 1
        target = None
        if remember:
            self._remember(ways)
            self._close_exits(s0)
            if ways:
                for e in self.exits:
                    e.stalls = 0
            else:
                target = self._target()
        while target is not None:
            plan = self._toward(label, runs, target, s0)
            if not self._stalled(target, plan):
                return plan
            target = self._target()
        if self.dead_ends >= self.sup.dead_end_cycles:
            return self._turn_away(label, ways)
        if ways:
            h, i, seq = max(ways, key=lambda w: w[0])
            return Plan(label, seq[:n], "way_on", reach_m=h, ways_on=len(ways), run=i)
        best, best_r, best_i = "", -math.inf, -1
        for i, r in enumerate(runs):
            for t in r.trial_results:
                pre = collision_free_prefix(t)
                if not pre or self.leads_back(pre):
                    continue
                d = self.reach(pre)
                if d > best_r:
                    best, best_r, best_i = pre, d, i
        if best and best_r > self.reach():
            return Plan(label, best[:n], "prefix", reach_m=best_r, run=best_i)
        return Plan(label, "", "wait")

    def _enter_toward_seen(self, label: str, runs: list[RunResult], s0=None) -> Plan | None:
        """At the mouth after an approach, a dead-end cycle while an exit seen from before the approach
        is open: the robot enters heading for it (plan 'exit', committed, the cycle counted as the
        first dead-end cycle and a blind one headed for the exit) rather than turning away on one
        cycle's verdict against another's; None when no exit is open or nothing gets closer to it."""
        self._close_exits(s0)
        target = self._target()
        if target is None:
            return None
        plan = self._toward(label, runs, target, s0)
        if plan.kind != "exit":
            return None
        self.committed, self.dead_ends = True, 1
        self._stalled(target, plan)
        return plan

    def _toward(self, label: str, runs: list[RunResult], target: SeenExit, s0=None) -> Plan:
        """A blind cycle with an open exit remembered: of the collision-free prefixes of the runs' trials,
        the straight way to the exit (turn to face it, then steps) and the ways to it in two legs
        (:meth:`doglegs`), the last two cut before the first move the FM and the tactile threshold
        predict a collision for from ``s0`` (:meth:`imagined_prefixes`), each as far as it comes
        closest to the exit and not leading back that far (:meth:`leads_back`): of those that come
        ``EXIT_PROGRESS_M`` closer than the robot is, the shortest of the ones within
        ``EXIT_PROGRESS_M`` of the closest, its first ``steps_per_cycle`` moves; else stand and
        look again.  A way is judged to where it brings the robot, not by
        its first moves: from behind the mouth line the first cycle's moves of a way in still end
        behind it (wide 511 corridor-15: 0.29 m behind, 62 deg off the axis, three cycles stood
        still and the robot turned away), and a trial that goes in and then turns back to face the
        mouth (met there, every obstacle aside) still goes in first."""
        n = self.sup.steps_per_cycle
        now = float(np.hypot(*(target.xy - self.xy)))
        cands = [(collision_free_prefix(t), i) for i, r in enumerate(runs) for t in r.trial_results]
        ways = [self.moves_to(target.xy)] + self.doglegs(target.xy)
        cands += [(pre, -1) for pre in self.imagined_prefixes(s0, ways) if pre]
        found = []                                     # (distance, moves, run) of the ways that get closer
        for pre, i in cands:
            if not pre:
                continue
            dist = np.hypot(*(self.path_of(pre) - target.xy).T)
            j = int(np.argmin(dist))                   # the way as far as it comes closest to the exit
            if j == 0 or float(dist[j]) >= now - EXIT_PROGRESS_M or self.leads_back(pre[:j]):
                continue
            found.append((float(dist[j]), pre[:j], i))
        reach = float(np.hypot(*target.xy))
        if found:
            # the shortest of the ways that come within EXIT_PROGRESS_M of the closest (the first found of equals)
            best_d = min(f[0] for f in found)
            _, best, best_i = min((f for f in found if f[0] <= best_d + EXIT_PROGRESS_M), key=lambda f: len(f[1]))
            return Plan(label, best[:n], "exit", reach_m=reach, run=best_i)
        return Plan(label, "", "wait", reach_m=reach)

    def _imagine(self, s: np.ndarray, ways: list[str]) -> np.ndarray:
        """The FM's states along each of ``ways`` from the perceived state ``s`` (n, 3), in one batched
        rollout: (T + 1, B, n, 3), T the longest way (the shorter padded with turns, read no further)."""
        longest = max(len(w) for w in ways)
        padded = np.array([parse_moves(w.ljust(longest, "L")) for w in ways]).T      # (T, B)
        return self.fm.rollout(np.broadcast_to(s, (len(ways),) + s.shape), padded)

    def clear_moves(self, s0) -> str:
        """Moves that take the robot clear of obstacles it perceives past the tactile threshold, or '' when
        none is (or no FM, no state, nothing gains clearance).

        A cycle that starts past the threshold cannot judge anything: every trial of the simulation
        collides at its first move, turns included (the obstacle stays past it), and three such cycles
        turn the robot about inside a corridor (wide 653 corridor-03, paper 671 corridor-03: a way on
        ended 0.55 m from a red beside the bend, at 187 px against 185.4).  The ways: up to a half
        turn either way, then 1 to CLEAR_STEPS steps; imagined with the FM from ``s0``, each must bring
        none of the others past the threshold nor any of the near ones closer (by CLEAR_TOL_PX) at any
        move, and the one leaving the widest obstacle narrowest at its end is taken (the fewest moves
        among equals, to 0.5 px).  The robot looks again from there."""
        if self.fm is None or s0 is None:
            return ""
        s = np.asarray(s0, float).reshape(-1, 3)
        near = s[:, 0] > self.w_max
        if not len(s) or not near.any():
            return ""
        half = max(1, int(round(180.0 / self.turn_deg)))
        ways = [t * k + "F" * m for t in "LR" for k in range(0 if t == "L" else 1, half + 1)
                for m in range(1, CLEAR_STEPS + 1)]
        states = self._imagine(s, ways)
        limit = np.where(near, s[:, 0] + CLEAR_TOL_PX, self.w_max)                     # (n,)
        best, best_w = "", float(np.max(s[:, 0]))
        for b, w in enumerate(ways):
            path = states[1:len(w) + 1, b, :, 0]                                        # (len, n)
            if np.any(path > limit + 1e-9):
                continue
            end = float(np.max(path[-1]))
            if end < best_w - 0.5 or (end < best_w + 0.5 and best and len(w) < len(best)):
                best, best_w = w, min(best_w, end)
        return best

    def doglegs(self, xy) -> list[str]:
        """Ways to ``xy`` (entrance frame) in two legs: up to ``DOGLEG_TURNS`` turns either way and 1 to
        ``DOGLEG_M`` of steps, then turns to face it and the steps to it (:meth:`moves_to` from there).
        Where the straight way passes too close to the wall beside an exit, the way in two legs goes
        in front of the gap first and then through it (wide 611 corridor-12: the robot had passed its
        side exit; the straight way back to it grazed the gap's far obstacle)."""
        out = []
        h0 = self.heading()
        target = np.asarray(xy, float)
        for k in range(-DOGLEG_TURNS, DOGLEG_TURNS + 1):
            h = h0 + math.radians(k * self.turn_deg)
            first = ("L" * k if k > 0 else "R" * -k)
            for m in range(1, max(1, int(round(DOGLEG_M / self.step_m))) + 1):
                p = self.xy + m * self.step_m * np.array([math.cos(h), math.sin(h)])
                out.append(first + "F" * m + _moves_to(p, h, target, self.step_m, self.turn_deg))
        return out

    def moves_to(self, xy) -> str:
        """Turns to face ``xy`` (entrance frame) from the present pose, then the steps to it."""
        return _moves_to(self.xy, self.heading(), np.asarray(xy, float), self.step_m, self.turn_deg)

    def imagined_prefix(self, s0, moves: str) -> str:
        """``moves`` up to the first one the FM (with the tactile threshold) predicts a collision for,
        from the perceived state ``s0``; '' without an FM or a state (:meth:`imagined_prefixes`)."""
        return self.imagined_prefixes(s0, [moves])[0]

    def imagined_prefixes(self, s0, ways: list[str]) -> list[str]:
        """Each of ``ways`` up to the first move the FM predicts a collision for from the perceived
        state ``s0``, all in one batched rollout; '' each without an FM or a state.

        A collision: an obstacle's predicted w above the tactile threshold and above its w in ``s0``.
        The robot stands where it stands without touching anything, so an obstacle perceived already
        past the threshold (the threshold keeps 0.35 m from an obstacle's surface; a way on may end
        at it) blocks only the moves that bring it closer (wide 613 corridor-11: the robot stood in
        its exit gap with the near obstacle at the threshold, and every way on was a collision)."""
        if self.fm is None or s0 is None or not ways:
            return [""] * len(ways)
        s = np.asarray(s0, float).reshape(-1, 3)
        if not len(s):
            return list(ways)
        lengths = [len(w) for w in ways]
        if max(lengths) == 0:
            return [""] * len(ways)
        states = self._imagine(s, ways)
        hit = np.any(states[1:, :, :, 0] > np.maximum(self.w_max, s[:, 0]), axis=-1)   # (T, B)
        out = []
        for b, w in enumerate(ways):
            h = hit[:lengths[b], b]
            out.append(w[:int(np.argmax(h))] if h.any() else w)
        return out

    def _turn_away(self, label: str, ways: list) -> Plan:
        """Turn away; once it is executed the pose starts anew (:meth:`executed`).  At the entrance the
        next cycle decides anew; inside, the robot stays committed to the way it came (it came that
        way), so it navigates back rather than turning about again on the next cycle's verdict."""
        self._reset_after = self.committed
        return Plan(label, self.turn_away_moves(), "turn_away", turn_away=True, ways_on=len(ways))
