"""The simulated Pioneer's drive (robot/sim/kinematics.py) against its stated model, by hand:
trapezoidal (or triangular) speed profiles that ramp at the acceleration limit, cruise at the
top speed, slow at the deceleration limit and land exactly on the target; odometry integrated
with the mid-point heading; headings wrapped to [-180, 180).  (The wheel speeds the robot
reports from these body speeds: tests/sim/test_pioneer.py.)"""
import math

import pytest

from robot.sim.kinematics import Drive, Limits, wrap180

DT = 0.001          # s: 1 ms steps


def lag_s(v_peak: float, decel: float, dt: float = DT) -> float:
    """How much sooner than the continuous profile a discrete one may end.  Each step's speed is
    the previous one less decel * dt, which trails the stopping curve sqrt(2 decel r) by up to
    decel * dt; the robot therefore reaches the target still at about sqrt(2 v_peak decel dt)
    (14 mm/s for 300 mm/s, 300 mm/s^2, 1 ms) and stops there, that speed / decel early."""
    return math.sqrt(2.0 * v_peak * decel * dt) / decel + 3 * dt


def ramps_within_limits(vs, accel, decel, dt=DT):
    """Every step but the landing one changes the speed by at most accel * dt (speeding up) or
    decel * dt (slowing down)."""
    prev = 0.0
    for v in vs[:-1]:
        limit = accel if abs(v) > abs(prev) else decel
        assert abs(v - prev) <= limit * dt + 1e-9, (prev, v)
        prev = v


def limits(**kw) -> Limits:
    base = dict(trans_vmax=300.0, trans_accel=300.0, trans_decel=300.0, rot_vmax=60.0, rot_accel=100.0,
                rot_decel=100.0, estop_decel=1000.0, estop_rot_decel=500.0)
    return Limits(**(base | kw))


def run_until_done(d: Drive, limit_s: float = 20.0):
    """Step until the goal is reached; (time taken, peak |v|, peak |w|, every v, every w)."""
    t, vs, ws = 0.0, [], []
    while d.has_goal:
        d.step(DT)
        t += DT
        vs.append(d.v)
        ws.append(d.w)
        assert t < limit_s, "goal never reached"
    return t, max(map(abs, vs)), max(map(abs, ws) or [0.0]), vs, ws


def test_move_trapezoid_timings_by_hand():
    # a = d = 300 mm/s^2, vmax 300 mm/s: 1 s up (150 mm), 1 s down (150 mm),
    # the other 700 mm at 300 mm/s (2.333 s): 4.333 s in all
    d = Drive(limits())
    d.move(1000)
    t, vpeak, _, vs, _ = run_until_done(d)
    assert 0.0 <= 1 + 700 / 300 + 1 - t <= lag_s(300, 300)
    assert vpeak == pytest.approx(300.0)
    ramps_within_limits(vs, 300, 300)
    assert d.x_mm == pytest.approx(1000.0, abs=1e-9) and d.y_mm == 0.0 and d.v == 0.0   # on the target, stopped
    # at 0.5 s it is half-way up the ramp: 150 mm/s
    assert vs[round(0.5 / DT) - 1] == pytest.approx(150.0, abs=0.5)


def test_move_with_other_accel_and_decel_by_hand():
    # accel 500: 0.6 s up (90 mm); decel 250: 1.2 s down (180 mm); 730 mm cruise: 2.433 s; 4.233 s in all
    d = Drive(limits(trans_accel=500.0, trans_decel=250.0))
    d.move(1000)
    t, vpeak, _, vs, _ = run_until_done(d)
    assert 0.0 <= 0.6 + 730 / 300 + 1.2 - t <= lag_s(300, 250)
    assert vs[round(0.3 / DT) - 1] == pytest.approx(150.0, abs=0.5)    # 500 * 0.3 on the way up
    ramps_within_limits(vs, 500, 250)
    # slowing takes 1.2 s at 250 mm/s^2, less the lag: the speed is below 300 for that long
    slow = sum(1 for v in vs[round(0.6 / DT):] if v < 299.9) * DT
    assert 1.2 - lag_s(300, 250) <= slow <= 1.2 + 3 * DT


def test_short_move_is_a_triangle_by_hand():
    # 100 mm with a = d = 300: top speed never reached; v_peak^2 = 2 a (50 mm) -> 173.2 mm/s,
    # reached after v/a = 0.577 s; 1.155 s in all
    d = Drive(limits())
    d.move(100)
    t, vpeak, _, vs, _ = run_until_done(d)
    assert vpeak == pytest.approx(math.sqrt(2 * 300 * 50), abs=1.0)
    assert 0.0 <= 2 * math.sqrt(2 * 300 * 50) / 300 - t <= lag_s(173.2, 300)
    ramps_within_limits(vs, 300, 300)
    assert d.x_mm == pytest.approx(100.0, abs=1e-9)


def test_backward_move_mirrors_the_forward_one():
    d = Drive(limits())
    d.move(-1000)
    t, vpeak, _, vs, _ = run_until_done(d)
    assert 0.0 <= 4.3334 - t <= lag_s(300, 300) and max(vs) <= 0.0
    assert d.x_mm == pytest.approx(-1000.0, abs=1e-9)


def test_dhead_trapezoid_by_hand():
    # rot a = d = 100 deg/s^2, vmax 60: 0.6 s up (18 deg), 0.6 s down (18 deg), 54 deg at 60 (0.9 s)
    d = Drive(limits())
    d.dhead(90)
    t, _, wpeak, _, ws = run_until_done(d)
    assert 0.0 <= 0.6 + 0.9 + 0.6 - t <= lag_s(60, 100)
    assert wpeak == pytest.approx(60.0) and min(ws) >= 0.0
    ramps_within_limits(ws, 100, 100)
    assert d.th_deg == 90.0 and d.x_mm == 0.0                          # a turn on the spot


def test_dhead_across_the_seam_turns_the_short_way():
    d = Drive(limits())
    d.th_deg = 170.0
    d.dhead(20)                                  # to -170: 20 deg CCW, not 340 deg CW
    t, _, _, _, ws = run_until_done(d)
    assert d.th_deg == -170.0 and min(ws) >= 0.0
    # 20 deg with a = d = 100 and vmax 60: a triangle, w_peak = sqrt(2 * 100 * 10) = 44.7 deg/s
    assert 0.0 <= 2 * math.sqrt(2 * 100 * 10) / 100 - t <= lag_s(44.7, 100)


def test_odometry_uses_the_mid_point_heading():
    # 1 s at 100 mm/s and 90 deg/s from heading 0: the mid-point heading is 45 deg, so
    # x = y = 100 cos 45 = 70.71 mm (start heading would give (100, 0), end heading (0, 100))
    d = Drive(limits(trans_accel=1e9, rot_accel=1e9, rot_vmax=90.0))
    d.v = d.v_target = 100.0
    d.w = d.w_target = 90.0
    ds, dth = d.step(1.0)
    assert (ds, dth) == (pytest.approx(100.0), pytest.approx(90.0))
    assert d.x_mm == pytest.approx(100 * math.cos(math.radians(45)))
    assert d.y_mm == pytest.approx(100 * math.sin(math.radians(45)))
    assert d.th_deg == pytest.approx(90.0)


def test_velocity_mode_ramps_and_is_capped_at_the_top_speed():
    d = Drive(limits())
    d.set_vel(1000)                            # above vmax 300: capped
    assert d.v_target == 300.0
    d.step(0.5)
    assert d.v == pytest.approx(150.0)         # 300 mm/s^2 x 0.5 s
    assert d.x_mm == pytest.approx(37.5)       # the mean speed 75 mm/s over 0.5 s
    d.step(2.0)
    assert d.v == pytest.approx(300.0)


def test_normal_stop_uses_decel_and_e_stop_its_own():
    d = Drive(limits(trans_decel=300.0, estop_decel=1000.0))
    d.v = d.v_target = 300.0
    d.stop()                                   # 300 mm/s at 300 mm/s^2: 1 s
    d.step(0.5)
    assert d.v == pytest.approx(150.0)
    e = Drive(limits(trans_decel=300.0, estop_decel=1000.0))
    e.v = e.v_target = 300.0
    e.stop(fast=True)                          # at 1000 mm/s^2: 0.3 s
    e.step(0.2)
    assert e.v == pytest.approx(100.0)
    e.step(0.2)
    assert e.v == 0.0 and not e.braking


def test_slowing_down_uses_the_deceleration_even_when_accel_is_larger():
    d = Drive(limits(trans_accel=1000.0, trans_decel=100.0))
    d.v, d.v_target = 300.0, 300.0
    d.set_vel(100)                              # 300 -> 100 mm/s at 100 mm/s^2: 2 s
    d.step(1.0)
    assert d.v == pytest.approx(200.0)


def test_wrap180_by_hand():
    assert wrap180(180.0) == -180.0 and wrap180(-180.0) == -180.0
    assert wrap180(190.0) == -170.0 and wrap180(-190.0) == 170.0
    assert wrap180(540.0) == -180.0 and wrap180(359.0) == -1.0 and wrap180(0.0) == 0.0


def test_reset_odometry_keeps_the_remaining_turn():
    d = Drive(limits())
    d.dhead(90)
    for _ in range(round(1.0 / DT)):          # some of the way
        d.step(DT)
    done = d.th_deg
    d.reset_odometry()
    assert (d.x_mm, d.y_mm, d.th_deg) == (0.0, 0.0, 0.0)
    assert d.head_goal == pytest.approx(90.0 - done)
    run_until_done(d)
    assert d.th_deg == pytest.approx(90.0 - done)
