"""What the supervisor does with a cycle's simulation runs: decide at the entrance, navigate once in.

The paper classifies an arrangement from its entrance (Sect. 3.4: a run is a corridor when one
trial meets the criterion); driving through is ours.  :class:`DrivePolicy` keeps the robot's
dead-reckoned pose in the *entrance frame* (the pose at the cycle where it last decided: [0]
ahead along the entrance heading, [1] to the left, m; heading k turns of ``turn_deg``) from the
moves it executed, and turns a cycle's runs (``supervisor.runs_per_cycle`` independent runs
from the same perceived state) into one :class:`Plan`:

* a run's met trial is a *way on* when it met the simulation's corridor criterion (the
  ``simulate`` section, whatever it is) and does not lead back out of the mouth: its
  dead-reckoned end, placed at the robot's pose, lies at least ``supervisor.min_headway_m``
  (0: the entrance line itself) ahead of the entrance along the entrance heading, or its path
  keeps ``supervisor.mouth_m`` away from the entrance point (out through a side gap).  At the
  entrance this is the trial's progress along the robot's heading
  (pta.simulate.progress_m); inside, it still refers to the entrance, which the simulation
  does not know of -- the supervisor's own check, not a second home of
  ``simulate.min_progress_m`` (which, if set, the simulation applies to every trial from the
  robot's present heading);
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
  away only after ``supervisor.dead_end_cycles`` dead-end cycles in a row.  After a turn away
  the pose starts anew where the robot stands; after one at the entrance the next cycle is an
  entrance again, after one inside the robot stays committed to the way it came.

With the DET IM a run's first trial is a function of the perceived state alone, so the runs of
a cycle differ only once their first trial failed (the restarts draw from the generator): more
runs per cycle are more chances where the first trial finds nothing, not independent votes.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pta.moves import dead_reckon
from pta.simulate import RunResult, TrialEnd

CORRIDOR, DEAD_END = "corridor", "dead_end"


@dataclass(frozen=True)
class Plan:
    """One cycle's decision.

    label : the cycle's affordance, 'corridor' or 'dead_end'.
    moves : the moves to execute now ('FFL...'), at most steps_per_cycle unless turning away.
    kind : 'enter' (entrance, corridor), 'way_on' (committed: a met trial), 'prefix' (committed:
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


class DrivePolicy:
    """The entrance decision and the navigation inside (module docstring).

    sup : robot.config.SupervisorConfig (runs_per_cycle, corridor_runs, min_headway_m,
        dead_end_cycles, steps_per_cycle, turn_away_deg, act).
    step_m, turn_deg : the dead reckoning of one executed forward move (m) and rotation (deg):
        the simulation criterion's calibration, so imagined and executed moves reckon alike.
    """

    def __init__(self, sup, step_m: float, turn_deg: float):
        self.sup = sup
        self.step_m, self.turn_deg = float(step_m), float(turn_deg)
        self.reset()

    # ------------------------------------------------------------------ the pose
    def reset(self) -> None:
        """A new entrance: the present pose is the entrance frame's origin, not committed."""
        self.committed = False
        self.xy = np.zeros(2)          # m, entrance frame
        self.k = 0                     # net left turns since the entrance
        self.dead_ends = 0             # dead-end cycles in a row while committed
        self._reset_after = None       # a turn away was planned: its moves end the frame (value: committed after)

    def executed(self, moves: str) -> None:
        """Dead-reckon executed moves ('FLR' letters) onto the pose; after a turn away (all of it or
        the part a fault left), the present pose is a new entrance."""
        if self._reset_after is not None:
            stay = self._reset_after
            self.reset()
            self.committed = stay
            return
        if not moves:
            return
        self.xy = self.end_of(moves)
        self.k += moves.count("L") - moves.count("R")

    def path_of(self, moves: str) -> np.ndarray:
        """(len(moves) + 1, 2) the dead-reckoned path of ``moves`` from the present pose, entrance frame, m."""
        d = dead_reckon(moves, self.step_m, self.turn_deg)
        h = math.radians(self.k * self.turn_deg)
        c, s = math.cos(h), math.sin(h)
        return self.xy + d @ np.array([[c, s], [-s, c]])

    def end_of(self, moves: str) -> np.ndarray:
        """(2,) the dead-reckoned end of ``moves`` started at the present pose, entrance frame, m."""
        return self.path_of(moves)[-1] if moves else self.xy.copy()

    def leads_back(self, moves: str) -> bool:
        """Whether ``moves`` from here lead back out of the mouth: they end less than ``min_headway_m``
        ahead of the entrance line and their path comes within ``mouth_m`` of the entrance point.
        A way out through a side gap may end behind the entrance line too after a long trial, but
        it keeps away from where the robot came in.  At the entrance (the path starts at the
        entrance point) this is just: the trial ends behind the line."""
        if self.ahead(moves) >= self.sup.min_headway_m:
            return False
        return float(np.min(np.hypot(*self.path_of(moves).T))) < self.sup.mouth_m

    def ahead(self, moves: str) -> float:
        """How far ahead of the entrance, along its heading, ``moves`` from here end, m."""
        return float(self.end_of(moves)[0])

    def reach(self, moves: str = "") -> float:
        """How far from the entrance point ``moves`` from here end, m (no moves: the robot's own)."""
        return float(np.hypot(*self.end_of(moves)))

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

    def decide(self, runs: list[RunResult]) -> Plan:
        """The plan for this cycle from its runs (all from the same perceived state)."""
        if not runs:
            raise ValueError("decide: no simulation run")
        ways = self._ways_on(runs)
        label = CORRIDOR if len(ways) >= self.sup.corridor_runs else DEAD_END
        n = self.sup.steps_per_cycle
        if self.sup.act == "none":
            return Plan(label, "", "none", ways_on=len(ways))
        if not self.committed:
            if label == DEAD_END:
                return self._turn_away(label, ways)
            h, i, seq = max(ways, key=lambda w: w[0])
            self.committed, self.dead_ends = True, 0
            return Plan(label, seq[:n], "enter", reach_m=h, ways_on=len(ways), run=i)
        self.dead_ends = 0 if label == CORRIDOR else self.dead_ends + 1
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

    def _turn_away(self, label: str, ways: list) -> Plan:
        """Turn away; once it is executed the pose starts anew (:meth:`executed`).  At the entrance the
        next cycle decides anew; inside, the robot stays committed to the way it came (it came that
        way), so it navigates back rather than turning about again on the next cycle's verdict."""
        self._reset_after = self.committed
        return Plan(label, self.turn_away_moves(), "turn_away", turn_away=True, ways_on=len(ways))
