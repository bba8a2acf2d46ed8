"""Pure parts of the P2OS client: the SYNC handshake against scripted robots, the state tracker,
the CONFIG packet table.  Expected values come from p2os-protocol.md (sections 5, 9, 10, 11)."""
import collections
import math
import struct
import time

import pytest

from robot.errors import ProtocolError, RobotConnectionError
from robot.p2os.config_packet import CONFIG_LAYOUT, decode_config, encode_config
from robot.p2os.handshake import synchronise
from robot.p2os.packet import Packet
from robot.p2os.sip import RawSip
from robot.p2os.state import RobotState, StateTracker
from robot.p2os.subtypes import SUBTYPES

SIP = 0x32
IDENT = b"robbie\0Pioneer\0P3DX-SH\0"


class ScriptedLine:
    """A robot as a function of the command sent: ``behave(cmd) -> list of Packet`` queued for the client."""

    def __init__(self, behave):
        self.behave = behave
        self.sent = []
        self.q = collections.deque()

    def send(self, cmd):
        self.sent.append(int(cmd))
        self.q.extend(self.behave(int(cmd)))

    def recv(self, timeout):
        if self.q:
            return self.q.popleft()
        time.sleep(min(timeout, 0.005))
        return None


def fresh_robot():
    state = {"step": 0}

    def behave(cmd):
        if cmd == state["step"] and cmd < 2:
            state["step"] += 1
            return [Packet(cmd, b"")]
        if cmd == 2 and state["step"] == 2:
            state["step"] = 0
            return [Packet(2, IDENT)]
        state["step"] = 1 if cmd == 0 else 0
        return [Packet(0, b"")] if cmd == 0 else []
    return behave


def run_sync(line, tries=3):
    return synchronise(line.send, line.recv, url="/dev/ttyUSB0", baud=9600, tries=tries, timeout_s=0.02,
                       flush_s=0.01)


def test_fresh_robot_three_syncs_and_identity():
    line = ScriptedLine(fresh_robot())
    ident = run_sync(line)
    assert line.sent == [0, 1, 2]
    assert (ident.name, ident.robot_class, ident.subtype) == ("robbie", "Pioneer", "p3dx-sh")  # lower-cased


def test_stale_robot_gets_close_for_every_sip_then_a_fresh_handshake():
    fresh = fresh_robot()
    st = {"open": True, "in_flight": 2}

    def behave(cmd):
        if st["open"]:
            if cmd == 2:  # CLOSE: two SIPs were already on the wire
                st["open"] = False
                n, st["in_flight"] = st["in_flight"], 0
                return [Packet(SIP, b"")] * n
            return [Packet(SIP, b"")]  # SYNC0 is PULSE to an open robot: it just keeps sending SIPs
        return fresh(cmd)
    line = ScriptedLine(behave)
    ident = run_sync(line)
    # SYNC0 -> SIP: CLOSE; the two further SIPs each get a CLOSE; then SYNC0, SYNC1, SYNC2
    assert line.sent == [0, 2, 2, 2, 0, 1, 2]
    assert ident.name == "robbie"


def test_wrong_reply_id_goes_back_to_sync0():
    fresh = fresh_robot()
    st = {"lied": False}

    def behave(cmd):
        if cmd == 1 and not st["lied"]:
            st["lied"] = True
            fresh(99)  # robot lost its place
            return [Packet(0, b"")]  # a late SYNC0 echo in answer to SYNC1
        return fresh(cmd)
    line = ScriptedLine(behave)
    run_sync(line)
    assert line.sent == [0, 1, 0, 1, 2]


def test_reset_notice_restarts_the_handshake():
    fresh = fresh_robot()
    st = {"reset": False}

    def behave(cmd):
        if cmd == 0 and not st["reset"]:
            st["reset"] = True
            return [Packet(0xFF, b"")]
        return fresh(cmd)
    line = ScriptedLine(behave)
    run_sync(line)
    assert line.sent == [0, 0, 1, 2]


def test_silent_robot_fails_naming_port_and_baud():
    line = ScriptedLine(lambda cmd: [])
    with pytest.raises(RobotConnectionError) as ei:
        run_sync(line, tries=3)
    assert str(ei.value) == ("no SYNC reply on /dev/ttyUSB0 at 9600 baud after 3 tries "
                             "(is the robot on? right port and baud?)")
    assert line.sent == [0, 0, 0]


def test_sync2_reply_without_three_strings_is_a_protocol_error():
    fresh = fresh_robot()

    def behave(cmd):
        out = fresh(cmd)
        return [Packet(2, b"only-one-string")] if cmd == 2 else out
    with pytest.raises(ProtocolError):
        run_sync(ScriptedLine(behave))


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


# ---------------------------------------------------------------------------- CONFIG packet
def amrisim_like_config():
    """A CONFIG packet's data in the field order of reference sect. 11, with AMRISim's values (sect. 14)."""
    u8, u16 = (lambda v: struct.pack("<B", v)), (lambda v: struct.pack("<H", v))
    d = b"Pioneer\0p3dx-sh\0SIM\0" + u8(0)
    d += u16(9999) + u16(9999) + u16(9999) + u16(9999) + u16(0)     # RotVelTop TransVelTop RotAccelTop TransAccelTop PwmMax
    d += b"AMRISim\0" + u8(100) + u8(0) + u8(0)                      # name SipCycle HostBaud Aux1Baud
    d += u16(0) + u16(1) + u8(1) + u16(110) + u16(16570) + u16(2000)  # gripper fsonar rsonar lowbat revcount watchdog
    d += u8(0) + u16(0) + u16(0) + u16(0) + u16(0)                    # normalMPacs stallval stallcount joyvel joyrotvel
    d += u16(150) + u16(3000) + u16(100) + u16(100)                   # RotVelMax TransVelMax RotAccel RotDecel
    d += u16(0) * 3 + u16(300) + u16(300)                             # RotKP KV KI TransAccel TransDecel
    return d


def test_config_packet_fields():
    c = decode_config(amrisim_like_config())
    assert (c["robot_type"], c["subtype"], c["serial"], c["name"]) == ("Pioneer", "p3dx-sh", "SIM", "AMRISim")
    assert (c["trans_vel_top"], c["rot_vel_top"], c["sip_cycle_ms"], c["watchdog_ms"]) == (9999, 9999, 100, 2000)
    assert (c["rot_vel_max"], c["trans_vel_max"], c["trans_accel"], c["trans_decel"]) == (150, 3000, 300, 300)
    assert c["trans_kp"] is None  # past the end of this short packet: missing, not an error


def test_config_packet_truncated_inside_a_string():
    c = decode_config(b"Pioneer\0p3d")
    assert c["robot_type"] == "Pioneer" and c["subtype"] is None and c["watchdog_ms"] is None


# ---------------------------------------------------------------------------- the driver's link state
def test_link_state_table_has_no_shortcut_to_up_and_close_from_anywhere():
    from robot.p2os.link_state import TRANSITIONS, LinkState as S

    into = {to: {f for f, t in TRANSITIONS if t is to} for to in S}
    assert into[S.UP] == {S.OPENING}             # up only after OPEN ...
    assert into[S.OPENING] == {S.SYNC}           # ... which only follows the SYNC handshake
    assert into[S.SYNC] == {S.IDLE, S.DOWN}
    for s in S:                                  # close() reaches IDLE from wherever the link is
        if s is not S.IDLE:
            assert (s, S.IDLE) in TRANSITIONS
    assert [s for s in S if s.link_up] == [S.UP]
    assert {s for s in S if s.takes_sips} == {S.OPENING, S.UP}


def test_link_state_machine_walks_the_table_and_refuses_the_rest(caplog):
    from robot.p2os.link_state import IllegalTransition, LinkState as S, LinkStateMachine

    m = LinkStateMachine("/dev/ttyUSB0")
    for to in (S.SYNC, S.OPENING, S.UP, S.DOWN, S.SYNC, S.DOWN, S.SYNC, S.OPENING, S.UP, S.IDLE):
        m.go(to, "test")
    assert m.state is S.IDLE
    with pytest.raises(IllegalTransition, match=r"/dev/ttyUSB0: illegal link-state transition idle -> up \(bug\)"):
        m.go(S.UP, "bug")
    assert m.state is S.IDLE                     # unchanged
    assert "idle -> up" in caplog.text           # and logged
    m.go(S.SYNC, "test")
    with pytest.raises(IllegalTransition):
        m.go(S.UP, "skips OPEN")


AMRISIM_CONFIG_VALUES = dict(   # the values amrisim_like_config() packs by hand, named as our table names them
    robot_type="Pioneer", subtype="p3dx-sh", serial="SIM", four_mot=0, rot_vel_top=9999, trans_vel_top=9999,
    rot_accel_top=9999, trans_accel_top=9999, pwm_max=0, name="AMRISim", sip_cycle_ms=100, host_baud=0,
    aux1_baud=0, has_gripper=0, front_sonar=1, rear_sonar=1, low_battery_dv=110, rev_count=16570,
    watchdog_ms=2000, normal_mpacs=0, stall_val=0, stall_count=0, joy_vel=0, joy_rot_vel=0, rot_vel_max=150,
    trans_vel_max=3000, rot_accel=100, rot_decel=100, rot_kp=0, rot_kv=0, rot_ki=0, trans_accel=300,
    trans_decel=300)


def test_config_table_encodes_the_hand_built_bytes():
    assert encode_config(AMRISIM_CONFIG_VALUES, upto="trans_decel") == amrisim_like_config()
    back = decode_config(amrisim_like_config())
    assert {k: back[k] for k in AMRISIM_CONFIG_VALUES} == AMRISIM_CONFIG_VALUES


def test_config_encode_names_a_missing_or_bad_field():
    values = dict(AMRISIM_CONFIG_VALUES)
    del values["watchdog_ms"]
    with pytest.raises(ValueError, match="'watchdog_ms' has no value"):
        encode_config(values, upto="trans_decel")
    with pytest.raises(ValueError, match="'sip_cycle_ms': value 300 does not fit"):
        encode_config(dict(AMRISIM_CONFIG_VALUES, sip_cycle_ms=300), upto="trans_decel")
    with pytest.raises(ValueError, match="NUL inside"):
        encode_config(dict(AMRISIM_CONFIG_VALUES, name="a\0b"), upto="trans_decel")


def test_config_decode_stops_inside_a_run_of_numbers():
    cut = amrisim_like_config()[:-3]                 # TransDecel gone, TransAccel cut in half
    c = decode_config(cut)
    assert c["rot_ki"] == 0 and c["trans_accel"] is None and c["trans_decel"] is None
    assert len(CONFIG_LAYOUT.names) == len(set(CONFIG_LAYOUT.names))
