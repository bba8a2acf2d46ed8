"""The state tracker (robot/p2os/state.py): SIP bits, velocities, battery, the pose across a
controller reset.  Expected values come from docs/p2os.md (sections 9, 10)."""
import math

import pytest

from robot.p2os.sip import RawSip
from robot.p2os.state import RobotState, StateTracker
from robot.p2os.subtypes import SUBTYPES


# ---------------------------------------------------------------------------- state tracker
P3DX_SH = SUBTYPES["p3dx-sh"]


def raw(x=0, y=0, th=0, lvel=0, rvel=0, battery=130, sb=0, flags=1, moving=False, bx10=None, rv10=None):
    return RawSip(moving=moving, xpos=x, ypos=y, thpos=th, lvel=lvel, rvel=rvel, battery=battery,
                  stall_bumpers=sb, control=0, flags=flags, compass=0, sonar=(), battery_x10=bx10, rotvel_x10=rv10)


def test_state_bits_velocities_and_battery():
    tr = StateTracker(P3DX_SH)
    # bit 0 left stall, bit 8 right stall, front bumpers segments 1 and 3 (bits 9 + 0, 9 + 2), rear segment 2 (bit 2)
    sb = 0x0001 | 0x0100 | (1 << 9) | (1 << 11) | (1 << 2)
    s = tr.update(raw(lvel=100, rvel=200, battery=131, sb=sb, flags=0x21, moving=True), 5.0, 7, 2)
    assert (s.stall_left, s.stall_right, s.bumpers_front, s.bumpers_rear) == (True, True, 0b101, 0b10)
    assert s.motors_enabled and s.e_stop and s.moving and not s.stopped
    assert s.vel_mm_s == 150.0
    # no ROTVEL field: (R - L) / 2 * DiffConvFactor 0.0056 rad/s = 0.28 rad/s
    assert s.rotvel_deg_s == pytest.approx(math.degrees(0.28))
    assert s.battery_v == pytest.approx(13.1)
    assert (s.sip_time, s.sip_count, s.packets_ok, s.packets_bad, s.link_up) == (5.0, 1, 7, 2, True)
    # with the optional fields: BATTERYX10 in decivolts, ROTVEL in 0.1 deg/s
    s = tr.update(raw(battery=131, bx10=127, rv10=-35, flags=0), 5.1, 8, 2)
    assert s.battery_v == pytest.approx(12.7) and s.rotvel_deg_s == pytest.approx(-3.5)
    assert not s.motors_enabled and not s.e_stop and not s.stalled


def test_stopped_uses_velocities_not_only_the_sip_type():
    tr = StateTracker(P3DX_SH)
    # AMRISim sends 0x32 even while moving: a 0x32 SIP at 100 mm/s is not "stopped"
    assert not tr.update(raw(lvel=100, rvel=100), 0.0, 1, 0).stopped
    assert not tr.update(raw(rv10=20), 0.1, 2, 0).stopped          # 2 deg/s > ARIA's 1 deg/s
    assert tr.update(raw(lvel=3, rvel=3, rv10=5), 0.2, 3, 0).stopped  # 3 mm/s, 0.5 deg/s
    assert not tr.update(raw(moving=True), 0.3, 4, 0).stopped         # 0x33 says moving


def test_rebase_keeps_the_pose_after_a_controller_reset():
    tr = StateTracker(P3DX_SH)
    tr.update(raw(x=100, y=50, th=512), 0.0, 1, 0)   # 512 units = 45.0 deg
    tr.update(raw(x=300, y=50, th=512), 0.1, 2, 0)
    tr.rebase()                                       # the robot's counters restart at 0
    s = tr.update(raw(x=0, y=0, th=0), 0.2, 3, 0)
    assert (s.x_mm, s.y_mm) == (300.0, 50.0)
    assert s.theta_deg == pytest.approx(math.degrees(512 * 0.001534))
    s = tr.update(raw(x=10, y=0, th=0), 0.3, 4, 0)
    assert s.x_mm == 310.0


def test_link_lost_treats_motors_as_stopped_and_snapshots_are_immutable():
    tr = StateTracker(P3DX_SH)
    s = tr.update(raw(lvel=200, rvel=200, moving=True, x=5), 0.0, 1, 0)
    d = tr.link_lost()
    assert (d.vel_mm_s, d.moving, d.link_up, d.x_mm) == (0.0, False, False, 5.0)
    assert s.vel_mm_s == 200.0  # the earlier snapshot did not change
    with pytest.raises(Exception):
        s.x_mm = 1.0  # frozen
    assert isinstance(d, RobotState)
