"""The entrance decision and the navigation inside (robot/supervisor/policy.py), on hand-made runs.

The runs are pta.simulate.RunResult values written by hand, so every expectation follows from
the rules and a little trigonometry (turn_deg 15 here: 6 turns are 90 deg exactly).
"""
import dataclasses
import math

import pytest

from pta.simulate import RunResult, TrialEnd, TrialResult
from robot.config import SupervisorConfig, load_config, with_overrides
from robot.errors import ConfigError
from robot.supervisor.policy import DrivePolicy, collision_free_prefix

STEP, TURN = 0.1, 15.0


def sup(**kw):
    base = dict(runs_per_cycle=3, corridor_runs=1, min_headway_m=0.0, mouth_m=1.0, dead_end_cycles=3, steps_per_cycle=5,
                turn_away_deg=180.0, act="drive", entrance_frame="start", remember_exits=False,
                approach_mouth_m=None)
    return dataclasses.replace(SupervisorConfig(), **{**base, **kw})


def met(seq):
    """A corridor run whose met trial is ``seq``."""
    return RunResult("corridor", 1, 0, 0, seq, (TrialResult(seq, TrialEnd.MET, 0, 0),))


def dead(*trials):
    """A dead-end run of (sequence, TrialEnd) trials."""
    tr = tuple(TrialResult(s, e, 0, 0) for s, e in trials) or (TrialResult("F", TrialEnd.COLLISION, 0, 0),)
    return RunResult("dead_end", len(tr), 0, 0, tr[-1].sequence, tr)


def committed(**kw):
    p = DrivePolicy(sup(**kw), STEP, TURN)
    plan = p.decide([met("F" * 60)])
    p.executed(plan.moves)
    assert p.committed
    return p


def test_the_dead_reckoned_pose_in_the_entrance_frame():
    p = DrivePolicy(sup(), STEP, TURN)
    p.executed("F" * 10)
    assert p.xy == pytest.approx([1.0, 0.0])
    p.executed("L" * 6 + "F" * 10)                 # a quarter turn left, then 1 m to the left
    assert p.xy == pytest.approx([1.0, 1.0])
    assert p.reach() == pytest.approx(math.sqrt(2))
    # from here, 6 more left turns face back along the entrance heading: 2 m back ends 1 m behind it
    assert p.ahead("L" * 6 + "F" * 20) == pytest.approx(-1.0)


def test_at_the_entrance_a_way_on_commits_and_the_first_steps_are_driven():
    p = DrivePolicy(sup(), STEP, TURN)
    plan = p.decide([dead(), met("FFLFFFRFF" + "F" * 51), dead()])
    assert (plan.label, plan.kind, plan.moves, plan.run) == ("corridor", "enter", "FFLFF", 1)
    assert p.committed and not plan.turn_away


def test_at_the_entrance_a_dead_end_turns_away_about_180_deg_and_the_next_cycle_is_an_entrance_again():
    p = DrivePolicy(sup(), STEP, TURN)
    plan = p.decide([dead(), dead(), dead()])
    assert plan.label == "dead_end" and plan.turn_away and plan.moves == "L" * 12    # 12 x 15 = 180 deg
    p.executed(plan.moves)
    assert not p.committed and p.xy == pytest.approx([0.0, 0.0]) and p.k == 0
    assert p.decide([met("F" * 60)]).kind == "enter"


def test_a_met_trial_that_ends_behind_the_entrance_is_no_way_on():
    # 9 left turns = 135 deg, then 40 steps: 4 m at cos 135 deg = -2.83 m along the entrance heading
    back = "L" * 9 + "F" * 40
    p = DrivePolicy(sup(), STEP, TURN)
    plan = p.decide([met(back)])
    assert plan.label == "dead_end" and plan.turn_away and plan.ways_on == 0
    # ... unless the supervisor's check is off (min_headway_m far below)
    q = DrivePolicy(sup(min_headway_m=-10.0), STEP, TURN)
    assert q.decide([met(back)]).kind == "enter"


def test_the_entrance_frame_is_kept_inside_a_trial_straight_ahead_of_a_robot_facing_back_leads_out():
    p = committed()
    p.executed("F" * 10 + "L" * 12)                 # 0.5 + 1 m in, then facing the mouth
    assert p.ahead("F" * 20) == pytest.approx(-0.5)
    plan = p.decide([met("F" * 20)])
    assert plan.label == "dead_end" and plan.kind != "way_on"


def test_corridor_runs_is_the_number_of_runs_that_must_find_a_way_on():
    p = DrivePolicy(sup(corridor_runs=2), STEP, TURN)
    assert p.decide([met("F" * 60), dead(), dead()]).label == "dead_end"
    p = DrivePolicy(sup(corridor_runs=2), STEP, TURN)
    assert p.decide([met("F" * 60), dead(), met("F" * 60)]).label == "corridor"


def test_inside_one_dead_end_cycle_does_not_turn_the_robot_it_drives_the_best_collision_free_prefix():
    p = committed()
    # trials of a dead-end run: the last move of a collision was predicted to hit; the longest
    # collision-free way forward is the 8 F before the hit, not the 12 F that end in one
    runs = [dead(("FFFFFFFFF", TrialEnd.COLLISION), ("LLLLLLF", TrialEnd.TURNS)),
            dead(("FFF", TrialEnd.COLLISION))]
    plan = p.decide(runs)
    assert plan.label == "dead_end" and plan.kind == "prefix" and not plan.turn_away
    assert plan.moves == "FFFFF" and plan.run == 0
    assert plan.reach_m == pytest.approx(0.5 + 0.8)  # 5 steps in before, 8 more imagined


def test_collision_free_prefix_drops_only_the_move_predicted_to_hit():
    assert collision_free_prefix(TrialResult("FFLF", TrialEnd.COLLISION, 0, 0)) == "FFL"
    for end in (TrialEnd.MET, TrialEnd.TURNS, TrialEnd.IMBALANCE, TrialEnd.IM_CAP, TrialEnd.PROGRESS):
        assert collision_free_prefix(TrialResult("FFLF", end, 0, 0)) == "FFLF"


def test_inside_the_robot_turns_away_after_dead_end_cycles_in_a_row_and_a_way_on_resets_the_count():
    p = committed(dead_end_cycles=3)
    stuck = [dead(("FF", TrialEnd.COLLISION))]
    kinds = []
    for runs in (stuck, stuck, [met("F" * 60)], stuck, stuck, stuck):
        plan = p.decide(runs)
        kinds.append(plan.kind)
        p.executed(plan.moves)
    assert kinds == ["prefix", "prefix", "way_on", "prefix", "prefix", "turn_away"]
    # the pose starts anew where it turned, and it stays committed to the way it came: the next
    # dead-end verdict is navigated (a prefix), not another turn about
    assert p.committed and p.xy == pytest.approx([0.0, 0.0]) and p.k == 0 and p.dead_ends == 0
    assert p.decide(stuck).kind == "prefix"


def test_inside_nothing_that_gets_further_from_the_entrance_means_standing_still():
    p = committed()
    p.executed("F" * 5)                               # 0.5 + 0.5 m in
    plan = p.decide([dead(("LLLLLLLLLLLLF", TrialEnd.COLLISION))])   # turns, then the step would hit
    assert plan.kind == "wait" and plan.moves == ""


def test_inside_the_way_on_that_ends_furthest_from_the_entrance_is_taken():
    p = committed()
    near, far = "F" * 10 + "L" * 3 + "F" * 5, "F" * 30
    plan = p.decide([met(near), met(far), dead()])
    assert plan.kind == "way_on" and plan.run == 1 and plan.ways_on == 2


def test_act_none_classifies_and_drives_nothing():
    p = DrivePolicy(sup(act="none"), STEP, TURN)
    plan = p.decide([met("F" * 60)])
    assert plan.label == "corridor" and plan.moves == "" and plan.kind == "none"


def test_corridor_runs_above_runs_per_cycle_is_a_config_error():
    with pytest.raises(ConfigError, match="supervisor.corridor_runs: 4 is above runs_per_cycle 3"):
        with_overrides(load_config(), {"supervisor": {"runs_per_cycle": 3, "corridor_runs": 4}})


def test_in_a_bend_a_way_sideways_counts_it_gets_further_from_the_entrance_point_not_further_ahead():
    p = committed()
    p.executed("F" * 5 + "L" * 6)                     # 1 m in, facing left (a bend)
    plan = p.decide([dead(("F" * 11, TrialEnd.COLLISION))])
    assert p.ahead("F" * 10) == pytest.approx(1.0)    # no headway along the entrance heading ...
    assert plan.kind == "prefix" and plan.moves == "FFFFF"
    assert plan.reach_m == pytest.approx(math.sqrt(2.0))   # ... but 1 m sideways: sqrt(1 + 1) from the mouth


def test_a_way_out_through_a_side_gap_may_end_behind_the_entrance_line_if_it_keeps_away_from_the_mouth():
    # 2 m in, then 135 deg left and 4 m: ends 0.83 m behind the entrance line, 2.83 m to the left;
    # the straight path passes the entrance point at 2 m * sin 45 deg = 1.41 m at its closest
    side = "L" * 9 + "F" * 40
    p = committed(mouth_m=1.0)
    p.executed("F" * 15)
    assert p.ahead(side) == pytest.approx(2.0 - 4.0 * math.sqrt(0.5))
    assert p.decide([met(side)]).kind == "way_on"
    q = committed(mouth_m=1.5)                        # a wider mouth: that path comes back through it
    q.executed("F" * 15)
    assert q.decide([met(side)]).kind != "way_on"


# ---------------------------------------------------------------------------- the arrangement's frame
# (issue 22: starts from 1 m before to 0.5 m inside the mouth, headings up to +-15 deg off its axis)

import numpy as np                                                   # noqa: E402

from pta.geometry import width_at, x_of_bearing                     # noqa: E402
from robot.supervisor.policy import perceived_mouth, perceived_xy   # noqa: E402

RADIUS = 0.2
# a U of obstacles, world frame (x right, y ahead): mouth obstacles at (-0.8, 0) and (0.8, 0), the
# mouth line y = 0, the axis +y; walls up to y = 2.4 and a back wall
U_WORLD = [(-0.8, 0.0), (-0.8, 0.8), (-0.8, 1.6), (-0.8, 2.4), (0.0, 2.4), (0.8, 2.4), (0.8, 1.6), (0.8, 0.8),
           (0.8, 0.0)]


def seen_from(x, y, theta_deg, world=U_WORLD):
    """s0 (n, 3) (w, x, y) px of obstacle centres ``world`` seen by a robot at (x, y) heading theta_deg
    (world frame, theta CCW from +x: 90 = along the axis), the FM's geometry exactly (y unused)."""
    th = math.radians(theta_deg)
    out = []
    for ox, oy in world:
        dx, dy = ox - x, oy - y
        ahead, left = dx * math.cos(th) + dy * math.sin(th), -dx * math.sin(th) + dy * math.cos(th)
        out.append((float(width_at(math.hypot(ahead, left), RADIUS)), float(x_of_bearing(math.atan2(left, ahead))),
                    100.0))
    return np.array(out)


def framed(x, y, theta_deg, **kw):
    p = DrivePolicy(sup(entrance_frame="mouth", **kw), STEP, TURN, radius_m=RADIUS)
    assert p.set_frame(seen_from(x, y, theta_deg))
    return p


@pytest.mark.parametrize("x, y, theta", [(0.0, -1.0, 105.0), (0.1, -0.5, 75.0), (-0.1, 0.5, 90.0), (0.05, 0.3, 78.0)])
def test_the_entrance_frame_is_the_perceived_mouths_not_the_robots_heading(x, y, theta):
    p = framed(x, y, theta)
    # the robot's pose in the arrangement's frame: [0] along the axis (world y), [1] to the left (world -x)
    assert p.xy == pytest.approx([y, -x], abs=1e-6)
    assert math.degrees(p.heading()) == pytest.approx(theta - 90.0, abs=1e-6)
    assert p.mouth_half == pytest.approx(0.8)


def test_perceived_mouth_is_the_widest_gap_in_bearing_and_none_when_surrounded():
    ring = [(math.cos(a), math.sin(a)) for a in np.radians(np.arange(0, 360, 30))]
    assert perceived_mouth(np.array(ring)) is None                          # 30 deg gaps: no mouth
    assert perceived_mouth(np.array([(1.0, 0.0)])) is None
    mid, n, half = perceived_mouth(perceived_xy(seen_from(0.0, -1.0, 90.0), RADIUS, 1571, 0.0))
    assert mid == pytest.approx([1.0, 0.0], abs=1e-6) and n == pytest.approx([1.0, 0.0], abs=1e-6)
    assert half == pytest.approx(0.8)


def test_from_before_the_mouth_a_trial_along_the_outside_of_the_arrangement_is_no_way_on():
    # 1 m before the mouth: a quarter turn left and 1.5 m on ends 0.75 m ahead of the robot's start
    # line after the turn ... no: it ends level with the start, 1 m behind the mouth line, never entering
    along_outside = "L" * 6 + "F" * 15
    p = framed(0.0, -1.0, 90.0)
    plan = p.decide([met(along_outside)], seen_from(0.0, -1.0, 90.0))
    assert plan.label == "dead_end" and plan.turn_away
    # the robot's own frame (the old rule) takes it: it ends on its start line, not behind it
    q = DrivePolicy(sup(entrance_frame="start"), STEP, TURN, radius_m=RADIUS)
    assert q.decide([met(along_outside)], seen_from(0.0, -1.0, 90.0)).kind == "enter"


def test_from_before_the_mouth_at_15_deg_off_its_axis_a_way_in_is_a_way_on():
    # heading 15 deg right of the axis, 1 m before the mouth: turn 15 deg left and drive 2 m in
    p = framed(0.0, -1.0, 75.0)
    plan = p.decide([met("L" + "F" * 20)], seen_from(0.0, -1.0, 75.0))
    assert plan.kind == "enter" and p.ahead("L" + "F" * 20) == pytest.approx(1.0)


def test_inside_a_way_on_that_ends_facing_the_mouth_leads_back_even_before_the_line():
    # 1.2 m inside, facing the mouth: 0.6 m on ends 0.6 m inside (ahead of the line), but heading out of it
    p = framed(0.0, 1.2, 270.0)
    p.committed = True
    assert p.ahead("F" * 6) == pytest.approx(0.6)
    plan = p.decide([met("F" * 6)], seen_from(0.0, 1.2, 270.0))
    assert plan.kind != "way_on" and plan.ways_on == 0
    # the same trial towards a side of the mouth frame crosses the line beyond the mouth obstacles
    # (out through a side gap): 1.2 m in, facing left and a little back: a way on
    q = framed(0.0, 1.2, 195.0)                      # 105 deg left of the axis
    q.committed = True
    assert q.decide([met("F" * 6)], seen_from(0.0, 1.2, 195.0)).kind == "way_on"


# ---------------------------------------------------------------------------- remembered exits

def blind():
    """A dead-end run whose trials go straight on (collides after 9 F) or turn left first."""
    return [dead(("F" * 10, TrialEnd.COLLISION), ("LLL" + "F" * 10, TrialEnd.COLLISION))]


def test_a_robot_near_an_exit_it_has_seen_does_not_give_up_after_dead_end_cycles_blind_cycles():
    kinds = {}
    for remember in (True, False):
        p = framed(0.0, 0.5, 90.0, remember_exits=remember, exit_stall_cycles=3)
        p.executed(p.decide([met("F" * 25)], seen_from(0.0, 0.5, 90.0)).moves)   # an exit seen 2 m in
        ks = []
        for _ in range(4):
            plan = p.decide(blind(), None)
            ks.append(plan.kind)
            p.executed(plan.moves)
        kinds[remember] = ks
    assert kinds[True] == ["exit"] * 4                 # it keeps heading for the exit: 5 F a cycle
    assert kinds[False] == ["prefix", "prefix", "turn_away", "prefix"]


def test_a_remembered_exit_shown_closed_by_an_obstacle_on_it_is_given_up():
    p = framed(0.0, 0.5, 90.0, remember_exits=True)
    p.executed(p.decide([met("F" * 25)], seen_from(0.0, 0.5, 90.0)).moves)   # an exit seen 2.5 m on
    exit_xy = p.exits[0].xy.copy()
    # the robot (now 1.0 m in) sees an obstacle standing on the exit
    world = U_WORLD + [(-exit_xy[1], exit_xy[0])]
    kinds, closed = [], []
    for _ in range(3):
        plan = p.decide(blind(), seen_from(-p.xy[1], p.xy[0], 90.0, world))
        kinds.append(plan.kind)
        closed.append(p.exits[0].closed)
        p.executed(plan.moves)
    assert closed == [True] * 3 and kinds == ["prefix", "prefix", "turn_away"]


def test_a_remembered_exit_the_robot_gets_no_closer_to_is_given_up_after_exit_stall_cycles():
    p = framed(0.0, 0.5, 90.0, remember_exits=True, exit_stall_cycles=2, dead_end_cycles=3)
    p.executed(p.decide([met("F" * 25)], seen_from(0.0, 0.5, 90.0)).moves)
    stuck = [dead(("F", TrialEnd.COLLISION))]          # every step collides: nothing gets closer
    kinds = []
    for _ in range(4):
        plan = p.decide(stuck, None)
        kinds.append(plan.kind)
        p.executed(plan.moves)
    # two blind cycles with nothing to drive towards it close it (the first sets the closest so
    # far, and standing is a stall); the third dead-end cycle then turns the robot away
    assert kinds == ["wait", "wait", "turn_away", "wait"]
    assert p.exits == []                               # the turn away starts a new frame


@pytest.mark.parametrize("x, y, theta", [(0.0, -1.0, 105.0), (0.1, -0.6, 75.0), (-0.08, -0.3, 90.0)])
def test_from_before_the_mouth_the_robot_first_drives_to_it_and_decides_there(x, y, theta):
    p = framed(x, y, theta, approach_mouth_m=0.2)
    plan = p.decide([met("F" * 40)], seen_from(x, y, theta))
    assert plan.kind == "approach" and not p.committed and not plan.turn_away
    p.executed(plan.moves)
    # dead-reckoned: at the mouth's midpoint within half a step and half a turn, facing along the axis
    assert np.hypot(*p.xy) < 0.08 and abs(math.degrees(p.heading())) <= TURN / 2 + 1e-9
    # the next cycle perceives the mouth anew (from (0, 0) facing the axis) and decides: no second approach
    assert not p.framed
    nxt = p.decide([met("F" * 40)], seen_from(0.0, 0.0, 90.0))
    assert nxt.kind == "enter" and p.framed and p.xy == pytest.approx([0.0, 0.0], abs=1e-6)


def test_in_or_just_before_the_mouth_the_robot_decides_where_it_stands():
    for y in (0.3, -0.1):
        p = framed(0.0, y, 90.0, approach_mouth_m=0.2)
        assert p.decide([met("F" * 40)], seen_from(0.0, y, 90.0)).kind == "enter"


def test_blind_the_robot_takes_the_straight_way_to_its_exit_as_far_as_the_fm_predicts_it_free():
    from pta.forward import ForwardModel, GeometricFM

    fm = ForwardModel(GeometricFM(radius_m=RADIUS, step_m=STEP))
    turning = [dead(("LLLLLLF", TrialEnd.COLLISION), ("RRRRRRF", TrialEnd.COLLISION))]  # prefixes: turns only
    open_back = [o for o in U_WORLD if o[1] < 2.0]     # the U without its back wall: the exit beyond it is free
    plans = {}
    for with_fm in (True, False):
        p = DrivePolicy(sup(entrance_frame="mouth", remember_exits=True), STEP, TURN, radius_m=RADIUS,
                        fm=fm if with_fm else None, w_max=float(width_at(0.55, RADIUS)))
        p.set_frame(seen_from(0.0, 0.5, 90.0))
        p.executed(p.decide([met("F" * 25)], seen_from(0.0, 0.5, 90.0)).moves)       # exit 2.5 m on, 1 m in now
        plans[with_fm] = p.decide(turning, seen_from(0.0, 1.0, 90.0, open_back))
    assert (plans[True].kind, plans[True].moves, plans[True].run) == ("exit", "FFFFF", -1)
    assert plans[False].kind == "wait"
    # an obstacle perceived 0.9 m ahead: the FM predicts the tactile threshold crossed after 3-4 steps
    p = DrivePolicy(sup(entrance_frame="mouth", remember_exits=True), STEP, TURN, radius_m=RADIUS, fm=fm,
                    w_max=float(width_at(0.55, RADIUS)))
    p.set_frame(seen_from(0.0, 0.5, 90.0))
    p.executed(p.decide([met("F" * 25)], seen_from(0.0, 0.5, 90.0)).moves)
    straight = p.imagined_prefix(seen_from(0.0, 1.0, 90.0, U_WORLD + [(0.0, 1.9)]), "F" * 15)
    assert straight == "FFF"                          # 1.0 + 0.3 = 1.3: 0.6 m from the centre; a 4th is 0.5 m


def test_an_exit_the_robot_heads_for_blind_is_given_up_after_exit_max_blind_cycles():
    p = framed(0.0, 0.5, 90.0, remember_exits=True, exit_max_blind_cycles=2, exit_stall_cycles=5)
    p.executed(p.decide([met("F" * 40)], seen_from(0.0, 0.5, 90.0)).moves)
    kinds = []
    for _ in range(3):
        plan = p.decide(blind(), None)
        kinds.append(plan.kind)
        p.executed(plan.moves)
    assert kinds == ["exit", "exit", "turn_away"]      # the third blind cycle: no exit left, 3 dead ends


def test_blind_the_robot_heads_for_the_exit_of_the_way_on_it_drove_not_a_nearer_one():
    p = framed(0.0, 0.5, 90.0, remember_exits=True)
    far, near = "F" * 40, "L" * 6 + "F" * 8          # 4 m ahead (driven: it ends furthest), 0.8 m to the left
    p.executed(p.decide([met(far), met(near)], seen_from(0.0, 0.5, 90.0)).moves)
    assert len(p.exits) == 2
    plan = p.decide(blind(), None)                  # 1 m in now: the left exit is 0.94 m away, the far one 3.5 m
    assert plan.kind == "exit" and plan.moves == "FFFFF"
    assert p.heading_for is p.exits[0]


def test_blind_from_behind_the_mouth_line_a_way_in_counts_by_where_it_brings_the_robot_not_its_first_moves():
    # 0.8 m before the mouth, an exit seen 2.7 m on (the way on was not driven: the robot still stands there)
    p = framed(0.0, -0.8, 90.0, remember_exits=True)
    assert p.decide([met("F" * 30)], seen_from(0.0, -0.8, 90.0)).kind == "enter"
    p.executed("")
    assert p.exits[0].xy == pytest.approx([2.7, 0.0])
    # the only trial goes 1.2 m in (to 0.4 m inside), turns about and comes back 0.3 m: met facing the
    # mouth from inside, a way back; its first 5 moves still end 0.3 m behind the line
    back = "F" * 12 + "L" * 12 + "FFF"
    assert p.leads_back(back) and p.leads_back(back[:5])
    plan = p.decide([met(back)], None)
    assert plan.ways_on == 0
    # it comes closest to the exit 0.4 m inside (2.3 m from it; the robot is 3.5 m from it): that far it goes in
    assert (plan.kind, plan.moves, plan.run) == ("exit", "FFFFF", 0)
    assert not p.leads_back("F" * 12)


def test_at_the_mouth_after_an_approach_an_exit_seen_before_it_is_carried_over_and_entered_for():
    kinds = {}
    for remember in (True, False):
        p = framed(0.0, -1.0, 90.0, approach_mouth_m=0.2, remember_exits=remember)
        plan = p.decide([met("F" * 40)], seen_from(0.0, -1.0, 90.0))      # the way on ends 3 m inside
        assert plan.kind == "approach" and plan.moves == "F" * 10         # straight to the midpoint
        p.executed(plan.moves)
        if remember:
            assert p.exits[0].xy == pytest.approx([3.5, 0.0])             # 0.5 m on from the way on's end
        # the robot in fact stands 0.1 m right of the midpoint, 0.05 m in, 5 deg left of the axis; it
        # perceives the mouth from there, and this cycle finds no way on
        plan = p.decide(blind(), seen_from(0.1, 0.05, 95.0))
        kinds[remember] = plan.kind
        if remember:
            # the exit in the new frame: where the robot stands plus the exit as it was seen, turned by
            # the 5 deg the dead reckoning did not know of
            a = math.radians(5.0)
            assert p.xy == pytest.approx([0.05, -0.1], abs=1e-6)
            assert p.exits[0].xy == pytest.approx([0.05 + 3.5 * math.cos(a), -0.1 + 3.5 * math.sin(a)], abs=1e-6)
            assert p.committed and p.dead_ends == 1 and plan.moves == "FFFFF"
    assert kinds == {True: "exit", False: "turn_away"}


# a box with a side gap: the left wall open between y = 0.6 and 2.0 (1.4 m between centres: 0.7 m from
# each at its middle, past the 0.55 m threshold), the right wall and the back wall closed
GAP_WORLD = [(-0.8, 0.0), (-0.8, 0.6), (-0.8, 2.0), (-0.8, 2.6), (-0.8, 3.2), (0.0, 3.2), (0.8, 3.2), (0.8, 2.6),
             (0.8, 2.0), (0.8, 1.4), (0.8, 0.8), (0.8, 0.0)]


def _clearance(x, y):
    return min(math.hypot(ox - x, oy - y) for ox, oy in GAP_WORLD)


def test_blind_past_a_side_exit_the_robot_goes_back_to_it_in_two_legs_where_the_straight_way_grazes_the_wall():
    from pta.forward import ForwardModel, GeometricFM
    from robot.supervisor.policy import SeenExit

    k = 1571 / (2.0 * math.pi)                          # the FM turns as the dead reckoning does: 15 deg
    fm = ForwardModel(GeometricFM(radius_m=RADIUS, step_m=STEP, left=(0.0, k * math.radians(TURN), 0.0),
                                  right=(0.0, -k * math.radians(TURN), 0.0)))
    p = DrivePolicy(sup(entrance_frame="mouth", remember_exits=True, exit_stall_cycles=3, exit_max_blind_cycles=30,
                        dead_end_cycles=99), STEP, TURN, radius_m=RADIUS, fm=fm, w_max=float(width_at(0.55, RADIUS)))
    # the mouth's frame ([0] = world y, [1] = -world x); the robot entered and stands at world (0.2, 2.2)
    # heading along the axis: it has passed the gap; its exit 0.7 m beyond the wall, world (-1.5, 1.3)
    p.committed, p.framed, p.mouth_half = True, True, 0.8
    p.xy = np.array([2.2, -0.2])
    exit_xy = np.array([1.3, 1.5])
    p.exits = [SeenExit(exit_xy, exit_xy - [0.0, 0.5])]

    def world_pose():
        return -p.xy[1], p.xy[0], 90.0 + math.degrees(p.heading())

    # the straight way grazes the gap's far obstacle (-0.8, 2.0): the FM cuts it short of the gap
    straight = p.imagined_prefix(seen_from(*world_pose(), GAP_WORLD), p.moves_to(exit_xy))
    assert np.min(np.hypot(*(p.path_of(straight) - exit_xy).T)) > 1.0
    nowhere = [dead(("L", TrialEnd.COLLISION))]          # the runs' trials: nothing to drive
    kinds, closest = [], []
    for _ in range(12):
        plan = p.decide(nowhere, seen_from(*world_pose(), GAP_WORLD))
        if p.exits[0].reached:
            break
        kinds.append(plan.kind)
        for k in range(1, len(plan.moves) + 1):         # the ground truth along the driven path
            x, y = p.path_of(plan.moves[:k])[-1]
            closest.append(_clearance(-y, x))
        p.executed(plan.moves)
    assert p.exits[0].reached and set(kinds) == {"exit"}
    assert min(closest) > 0.55 - 1e-9                  # it never came within the threshold of an obstacle
    assert world_pose()[0] < -0.8                      # through the gap: outside the left wall


def test_an_obstacle_perceived_already_past_the_threshold_blocks_only_the_moves_that_bring_it_closer():
    from pta.forward import ForwardModel, GeometricFM

    fm = ForwardModel(GeometricFM(radius_m=RADIUS, step_m=STEP))
    p = DrivePolicy(sup(), STEP, TURN, radius_m=RADIUS, fm=fm, w_max=float(width_at(0.55, RADIUS)))
    s = seen_from(0.0, 0.0, 90.0, [(-0.5, 0.0), (0.0, 3.0)])   # 0.5 m to the left, abeam; one far ahead
    assert p.imagined_prefix(s, "FFFF") == "FFFF"       # straight on: it only falls behind
    assert p.imagined_prefix(s, "LLLLLLF") == "LLLLLL"  # facing it, the step toward it is a collision
    assert p.imagined_prefix(s, "RRRRRRFF") == "RRRRRRFF"


def test_past_the_threshold_the_robot_steps_clear_before_it_judges_and_that_is_no_dead_end_cycle():
    """An obstacle 0.5 m away at 30 deg to the right (past the threshold, 0.55 m): every trial collides at once,
    which says nothing of the arrangement.  The way that leaves it farthest: 10 left turns (150 deg: it
    stands straight behind) and two steps, 0.5 + 0.2 = 0.70 m (9 or 11 turns: 0.695 m, 12 right: 0.68 m).
    Such cycles are no dead-end cycles, two in a row at most; an obstacle within the threshold: none."""
    from pta.forward import ForwardModel, GeometricFM
    from robot.supervisor.policy import CLEAR_CYCLES

    k = 1571 / 360 * TURN                                      # the FM turns as the robot reckons: 15 deg
    fm = ForwardModel(GeometricFM(radius_m=RADIUS, step_m=STEP, left=(0.0, k, 0.0), right=(0.0, -k, 0.0)))
    p = DrivePolicy(sup(dead_end_cycles=3), STEP, TURN, radius_m=RADIUS, fm=fm, w_max=float(width_at(0.55, RADIUS)))
    p.executed(p.decide([met("F" * 60)]).moves)
    near = (0.5 * math.sin(math.radians(30)), 0.5 * math.cos(math.radians(30)))   # robot at 0, 0 facing +y
    s = seen_from(0.0, 0.0, 90.0, [near, (-1.5, 2.0)])
    stuck = [dead(("F", TrialEnd.COLLISION), ("L", TrialEnd.COLLISION))]
    assert p.clear_moves(s) == "L" * 10 + "FF"
    kinds = []
    for _ in range(CLEAR_CYCLES + 1):
        plan = p.decide(stuck, s)
        kinds.append((plan.kind, plan.moves))
    assert kinds[:CLEAR_CYCLES] == [("clear", "L" * 10 + "FF")] * CLEAR_CYCLES
    assert kinds[-1][0] != "clear" and p.dead_ends == 1        # the cycles before it not counted
    # within the threshold (0.6 m), or without an FM: no clearing way
    assert p.clear_moves(seen_from(0.0, 0.0, 90.0, [(0.3, 0.52), (-1.5, 2.0)])) == ""
    assert DrivePolicy(sup(), STEP, TURN, radius_m=RADIUS, w_max=float(width_at(0.55, RADIUS))).clear_moves(s) == ""
    # a way that would bring another obstacle past the threshold is not taken: one where the step back goes
    behind = seen_from(0.0, 0.0, 90.0, [near, (-0.35, -0.61)])    # 0.70 m off on the 240 deg heading: 0.50 at its end
    way = p.clear_moves(behind)
    assert way and way != "L" * 10 + "FF"
    # a way on between resets the count: past the threshold again, the robot steps clear again
    p.executed(p.decide([met("F" * 60)], s).moves)
    assert p.decide(stuck, s).kind == "clear"


def test_a_clearing_way_never_brings_another_obstacle_past_the_threshold_nor_the_near_one_closer():
    """Random crowded scenes (seeded): one obstacle 0.45-0.54 m away, four more 0.56-0.9 m away; the FM's own
    rollout of the way taken keeps every other obstacle within the threshold and the near one no wider at
    any move, and ends with the widest obstacle narrower than it began."""
    import numpy as np

    from pta.forward import ForwardModel, GeometricFM
    from pta.moves import parse_moves

    k = 1571 / 360 * TURN
    fm = ForwardModel(GeometricFM(radius_m=RADIUS, step_m=STEP, left=(0.0, k, 0.0), right=(0.0, -k, 0.0)))
    w_max = float(width_at(0.55, RADIUS))
    p = DrivePolicy(sup(), STEP, TURN, radius_m=RADIUS, fm=fm, w_max=w_max)
    rng = np.random.default_rng(5)
    taken = 0
    for _ in range(40):
        pts = [(d * math.cos(a), d * math.sin(a)) for d, a in
               [(rng.uniform(0.45, 0.54), rng.uniform(0, 2 * math.pi))] +
               [(rng.uniform(0.56, 0.9), rng.uniform(0, 2 * math.pi)) for _ in range(4)]]
        s = np.array(seen_from(0.0, 0.0, 90.0, pts))
        way = p.clear_moves(s)
        if not way:
            continue
        taken += 1
        path = fm.rollout(s[None], np.array([parse_moves(way)]).T)[1:, 0, :, 0]     # (moves, n)
        assert np.all(path[:, 1:] <= w_max + 1e-9), way
        assert np.all(path[:, 0] <= s[0, 0] + 0.5 + 1e-9), way
        assert path[-1].max() < s[:, 0].max()
    assert taken >= 20
