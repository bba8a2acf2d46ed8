"""The simulated Pioneer (robot/sim/pioneer.py) against the protocol reference
(docs/p2os.md), not against itself.

Every packet here is built and read by tests/helpers/p2os_wire.py, written from sections 1-3
and 10-11 of the reference (it imports nothing from robot.p2os), so a bug shared by the codec
and the simulator cannot hide.  The robot runs on a stepped clock (tests/helpers/sim_rig.py,
no sleeping).  Its faults: test_faults.py; its transports: test_transports.py; the sim-robot
command: tests/commands/test_sim_robot.py.
"""
from __future__ import annotations

import math
import struct

import pytest

from robot.config import SimRobotConfig
from robot.sim.pioneer import SimPioneer

from tests.helpers.p2os_wire import (BATTERYINFO, CLOSE, CONFIG, DHEAD, DIFF_CONV, ENABLE, ENCODER, E_STOP,
                                     HEAD, IOREQUEST, MOVE, OPEN, PULSE, SETA, SETO, SETRA, SETV, SONAR,
                                     STOP, VEL, VEL2, pkt, sip, split, sync2_bytes, tail)
from tests.helpers.sim_rig import Clock, RecordingBody, Rig


# ============================================================ handshake (sect. 5, 13.2-13.4)
def test_handshake_replies_are_byte_exact():
    r = Rig(name="AMRISim")
    r.robot.receive(bytes.fromhex("FAFB03000000"))
    assert r.robot.pop_output() == bytes.fromhex("FAFB03000000")
    r.robot.receive(bytes.fromhex("FAFB03010001"))
    assert r.robot.pop_output() == bytes.fromhex("FAFB03010001")
    r.robot.receive(bytes.fromhex("FAFB03020002"))
    # the SYNC2 reply vector observed from AMRISim (reference sect. 2)
    assert r.robot.pop_output() == bytes.fromhex("FAFB1B02") + b"AMRISim\0Pioneer\0p3dx-sh\0" + bytes.fromhex("5F52")


def test_sync2_reply_carries_configured_name_and_subtype():
    r = Rig(name="robbie", subtype="p3dx")
    r.send(PULSE)
    r.send(OPEN)
    r.robot.receive(pkt(CLOSE))
    assert r.robot.pop_output() == sync2_bytes("robbie", "p3dx")


@pytest.mark.parametrize("wrong", [[OPEN], [CLOSE], [PULSE, CLOSE], [PULSE, OPEN, OPEN]])
def test_out_of_order_sync_restarts_the_handshake(wrong):
    r = Rig()
    for c in wrong[:-1]:
        r.send(c)
    assert r.send(wrong[-1]) == []            # out of turn: no reply ...
    assert r.send(OPEN) == []                 # ... and back to waiting for SYNC0
    assert r.send(CLOSE) == []
    assert r.send(PULSE) == [(0, b"")]        # a fresh SYNC0 starts again
    assert r.send(OPEN) == [(1, b"")]


def test_sync0_restarts_at_any_step():
    r = Rig()
    r.send(PULSE)
    r.send(OPEN)
    assert r.send(PULSE) == [(0, b"")]
    assert r.send(OPEN) == [(1, b"")]
    assert r.send(CLOSE)[0][0] == 2


def test_no_sip_before_open_then_every_cycle():
    r = Rig()
    r.send(PULSE)
    r.send(OPEN)
    r.send(CLOSE)
    assert r.run(3.0) == []                   # synced but not open: silence
    r.send(OPEN)
    got = r.run(1.0, step=0.005)
    assert len(got) == 10 and all(t == 0x32 for t, _ in got)
    times = [t for t, _, _ in r.sips()]
    gaps = [b - a for a, b in zip(times, times[1:])]
    assert all(abs(g - 0.1) < 0.006 for g in gaps)


@pytest.mark.parametrize("open_arg", [None, 1])
@pytest.mark.parametrize("close_arg", [None, 1])
def test_open_and_close_with_or_without_argument(open_arg, close_arg):
    r = Rig()
    r.send(PULSE)
    r.send(OPEN)
    r.send(CLOSE)
    r.send(OPEN, open_arg)
    r.send(ENABLE, 1)
    r.send(VEL, 200)
    assert len(r.run(0.5)) == 5
    assert r.last_sip()[2]["flags"] & 1
    r.send(CLOSE, close_arg)
    assert r.run(1.0) == []                   # session over: no SIPs
    assert not r.robot.motors
    assert r.robot.drive.v == 0.0             # braked to a stop
    assert r.send(OPEN) == []                 # waiting for SYNC0 again
    r.connect(enable=False)
    r.run(0.15)
    assert r.last_sip()[2]["flags"] & 1 == 0  # motors came back disabled


def test_stale_open_robot_answers_sync0_with_sips_until_close():
    r = Rig()
    r.connect()
    r.run(0.5)
    # a new client (the old one vanished without CLOSE) starts with SYNC0
    r.send(PULSE)
    got = r.run(0.25)
    assert got and all(t == 0x32 for t, _ in got)
    assert (0, b"") not in got
    r.send(CLOSE, 1)                          # ARIA's stale-robot recovery
    assert r.run(0.5) == []
    assert r.send(PULSE) == [(0, b"")]


# ============================================================ SIP contents (sect. 10)
def test_first_sip_fields():
    r = Rig(battery_v=12.6)
    r.connect(enable=False)
    r.run(0.1)
    t, ty, s = r.last_sip()
    assert ty == 0x32
    assert (s["x"], s["y"], s["th"], s["l"], s["r"], s["stall"]) == (0, 0, 0, 0, 0, 0)
    assert s["battery"] == 126
    assert tail(r.last_sip_data())["battery_x10"] == 126       # decivolts, like the byte (sect. 14)
    assert s["flags"] & 1 == 0 and s["flags"] & (1 << 5) == 0
    r.send(ENABLE, 1)
    r.run(0.1)
    assert r.last_sip()[2]["flags"] & 1
    r.send(ENABLE, 0)
    r.run(0.1)
    assert r.last_sip()[2]["flags"] & 1 == 0


# ============================================================ motion (sect. 7-8)
def _done_time(r: Rig) -> float:
    """Time of the first stopped SIP after a moving one."""
    seen_moving = False
    for t, ty, _ in r.sips():
        seen_moving |= ty == 0x33
        if seen_moving and ty == 0x32:
            return t
    raise AssertionError("never stopped")


def test_move_100_ends_on_odometry_with_the_acceleration_limits():
    r = Rig(trans_vel_max_mm_s=400, trans_accel_mm_s2=300)
    r.connect()
    t0 = r.clock.t
    r.send(MOVE, 100)
    r.run(3.0, keepalive=0.5)
    types = [ty for _, ty, _ in r.sips()]
    assert types[0] == 0x33 and types[-1] == 0x32
    s = r.last_sip()[2]
    assert abs(s["x"] - 100) <= 2 and s["y"] == 0 and (s["l"], s["r"]) == (0, 0)
    # triangular profile (400 mm/s never reached): t = 2 sqrt(d / a) = 1.155 s
    assert abs(_done_time(r) - t0 - 2 * math.sqrt(100 / 300)) < 0.12
    peak = max(s["l"] for _, _, s in r.sips())
    assert peak <= math.sqrt(100 * 300) + 5     # v_peak = sqrt(d a) = 173 mm/s


def test_move_trapezoid_respects_setv_and_seta():
    r = Rig()
    r.connect()
    r.send(SETV, 200)
    r.send(SETA, 400)
    r.send(SETA, -100)
    t0 = r.clock.t
    r.send(MOVE, -500)
    r.run(6.0, keepalive=0.5)
    s = r.last_sip()[2]
    x = s["x"] - 32768 if s["x"] >= 16384 else s["x"]
    assert abs(x + 500) <= 2
    assert min(v["l"] for _, _, v in r.sips()) >= -201
    # accel 0.5 s (50 mm), decel 2 s (200 mm), cruise 250 mm at 200 mm/s (1.25 s): 3.75 s
    assert abs(_done_time(r) - t0 - 3.75) < 0.15


def test_dhead_15_ends_on_odometry():
    r = Rig(rot_vel_max_deg_s=100, rot_accel_deg_s2=100)
    r.connect()
    t0 = r.clock.t
    r.send(DHEAD, 15)
    r.run(2.0, keepalive=0.5)
    s = r.last_sip()[2]
    assert abs(s["th_deg"] - 15) < 0.1 and (s["x"], s["y"]) == (0, 0)
    assert r.last_sip()[1] == 0x32
    assert abs(_done_time(r) - t0 - 2 * math.sqrt(15 / 100)) < 0.12   # triangular: 0.775 s
    # while turning CCW the right wheel runs forward, the left backward, equal and opposite
    mid = [v for _, ty, v in r.sips() if ty == 0x33 and abs(v["r"]) > 20]
    assert mid and all(v["r"] > 0 and v["l"] == -v["r"] for v in mid)
    # the optional ROTVEL field (x 0.1 deg/s) agrees with the wheels: (R - L) / 2 * DiffConvFactor
    for (_, ty, d) in [e for e in r.log if e[1] == 0x33]:
        s = sip(d)
        rotvel = tail(d)["rotvel_x10"] / 10
        assert abs(rotvel - math.degrees((s["r"] - s["l"]) / 2 * DIFF_CONV)) < 0.4


def test_dhead_negative_and_head_negative():
    r = Rig()
    r.connect()
    r.send(DHEAD, -15)
    r.run(2.0, keepalive=0.5)
    assert abs(r.last_sip()[2]["th_deg"] + 15) < 0.1
    r.send(HEAD, -100)
    r.run(4.0, keepalive=0.5)
    assert abs(r.last_sip()[2]["th_deg"] + 100) < 0.1
    r.send(HEAD, 170)                         # shortest way: through 180, clockwise
    r.run(4.0, keepalive=0.5)
    th = [v["th_deg"] for _, _, v in r.sips()][-45:]
    assert abs(r.last_sip()[2]["th_deg"] - 170) < 0.1
    assert min(th) >= -180 and any(a < -150 for a in th)


def test_motion_needs_motors_enabled():
    r = Rig()
    r.connect(enable=False)
    r.send(MOVE, 100)
    r.send(VEL, 200)
    r.send(DHEAD, 30)
    r.run(1.5, keepalive=0.5)
    assert all(ty == 0x32 and v["x"] == 0 and v["th"] == 0 for _, ty, v in r.sips())


def test_stop_brakes_normally_and_e_stop_fast():
    for cmd, decel in ((STOP, 300), (E_STOP, 2000)):
        r = Rig(trans_accel_mm_s2=300, e_stop_decel_mm_s2=2000)
        r.connect()
        r.send(VEL, 400)
        r.run(2.0, keepalive=0.5)
        assert r.last_sip()[2]["l"] == 400
        t0 = r.clock.t
        r.send(cmd)
        r.run(2.0, keepalive=0.5)
        assert abs(_done_time(r) - t0 - 400 / decel) < 0.11


def test_vel2_sign_before_split_negative_left_wheel():
    r = Rig()
    r.connect()
    left, right = -5, 5                       # x 20 mm/s: left -100, right +100 mm/s
    value = ((left & 0xFF) << 8) + (right & 0xFF)
    value = value - 65536 if value >= 32768 else value   # ARIA's signed short: negative
    assert value < 0
    raw = pkt(VEL2, value)
    assert raw[4] == 0x1B                     # sent as a negative integer argument
    r.send(None, raw=raw)
    r.run(2.0, keepalive=0.5)
    s = r.last_sip()[2]
    assert (s["l"], s["r"]) == (-100, 100)
    th0 = s["th_deg"]
    r.run(1.0, keepalive=0.5)
    rate = r.last_sip()[2]["th_deg"] - th0    # deg per s, CCW
    assert abs(rate - math.degrees(100 * DIFF_CONV)) < 0.5   # (R - L)/2 * DiffConv = 32.1 deg/s
    assert r.last_sip()[2]["x"] == 0


def test_vel2_negative_right_wheel_positive_left():
    r = Rig()
    r.connect()
    value = ((3 & 0xFF) << 8) + (-2 & 0xFF)   # left +60, right -40 mm/s: still positive
    r.send(VEL2, value)
    r.run(1.5, keepalive=0.5)
    s = r.last_sip()[2]
    assert (s["l"], s["r"]) == (60, -40)


def test_watchdog_stops_a_vel_after_2s_of_silence():
    r = Rig(watchdog_s=2.0, e_stop_decel_mm_s2=2000)
    r.connect()
    r.send(VEL, 300)
    t0 = r.clock.t
    r.run(1.9)
    assert r.last_sip()[1] == 0x33
    r.run(1.0)
    stopped = [t for t, ty, _ in r.sips() if ty == 0x32 and t > t0]
    assert stopped and 2.0 <= stopped[0] - t0 <= 2.0 + 300 / 2000 + 0.11
    assert r.last_sip()[2]["l"] == 0
    # not a cycle early either: the SIP at 2.0 s of silence still shows (about) the full speed
    at_2s = [v["l"] for t, _, v in r.sips() if abs(t - t0 - 2.0) < 0.006]
    assert len(at_2s) == 1 and at_2s[0] >= 300 - 2000 * 0.01


def test_pulse_keeps_the_watchdog_quiet():
    r = Rig(watchdog_s=2.0)
    r.connect()
    r.send(VEL, 100)
    r.run(6.0, keepalive=0.5)
    assert r.last_sip()[1] == 0x33 and r.last_sip()[2]["l"] == 100


def test_seto_resets_odometry():
    r = Rig()
    r.connect()
    r.send(MOVE, 50)
    r.run(1.5, keepalive=0.5)
    assert abs(r.last_sip()[2]["x"] - 50) <= 1
    r.send(SETO)
    r.run(0.1)
    assert (r.last_sip()[2]["x"], r.last_sip()[2]["th"]) == (0, 0)


def test_x_is_reported_masked_to_15_bits():
    r = Rig()
    r.connect()
    r.send(SETV, 2000)
    r.send(SETA, 2000)
    r.send(SETA, -2000)
    r.send(MOVE, 32768 - 1)
    r.run(18.0, step=0.02, keepalive=0.5)
    r.send(MOVE, 1000)
    r.run(3.0, step=0.02, keepalive=0.5)
    s = r.last_sip()[2]
    assert s["x"] < 32768 and abs(s["x"] - (32767 + 1000 - 32768)) <= 2


# ============================================================ bad input (sect. 4, 13.6-13.7)
def test_bad_checksum_dropped_and_counted():
    r = Rig()
    r.connect(enable=False)
    bad = bytearray(pkt(ENABLE, 1))
    bad[-1] ^= 0x01
    r.send(None, raw=bytes(bad))
    r.run(0.2)
    assert r.last_sip()[2]["flags"] & 1 == 0
    assert r.robot.parser.stats.bad_checksum == 1
    r.send(None, raw=b"\x00\x17WMS2\r" + pkt(ENABLE, 1))   # garbage before a good packet
    r.run(0.1)
    assert r.last_sip()[2]["flags"] & 1


def test_unknown_and_ignored_commands_are_silent():
    r = Rig()
    r.connect()
    for c, a in ((BATTERYINFO, 1), (IOREQUEST, 2), (ENCODER, 2), (99, 7), (200, None), (SONAR, 1)):
        assert r.send(c, a) == []
    got = r.run(0.5)
    assert [t for t, _ in got] == [0x32] * 5
    assert r.send(MOVE, 10) == []             # and it still obeys
    r.run(1.0, keepalive=0.5)
    assert abs(r.last_sip()[2]["x"] - 10) <= 1


# ============================================================ half-received packets (sect. 4)
BOGUS_HEADER = b"\xfa\xfb\x40\x0b"          # announces 64 more bytes that never come


def test_partial_packet_dropped_after_100ms_of_silence():
    r = Rig()
    r.robot.receive(BOGUS_HEADER)
    r.clock.t += 0.05
    r.robot.tick()
    assert r.robot.parser.pending                # 50 ms: still waiting for the rest
    r.clock.t += 0.06                             # 110 ms without a byte: ARIA drops it
    assert r.send(PULSE) == [(0, b"")]            # a clean SYNC0 is answered at once
    assert r.robot.parser.stats.timeout == 1


def test_packet_hidden_behind_a_bogus_header_is_found_after_the_timeout():
    r = Rig()
    r.robot.receive(BOGUS_HEADER[:3] + pkt(PULSE))   # the SYNC0 sits inside the announced 64 bytes
    assert r.robot.pop_output() == b""
    r.clock.t += 0.15
    r.robot.tick()
    assert split(r.robot.pop_output())[0] == [(0, b"")]


def test_new_client_forgets_a_half_sent_packet():
    r = Rig()
    r.robot.receive(BOGUS_HEADER)
    r.robot.new_client()                          # no time passes: only the fresh parser helps
    assert r.send(PULSE) == [(0, b"")]


# ============================================================ CONFIG (sect. 11)
CONFIG_LAYOUT = [  # written from the reference's field order
    ("type", "s"), ("subtype", "s"), ("serial", "s"), ("fourmot", "B"), ("rot_vel_top", "H"),
    ("trans_vel_top", "H"), ("rot_accel_top", "H"), ("trans_accel_top", "H"), ("pwm_max", "H"),
    ("name", "s"), ("sip_cycle", "B"), ("host_baud", "B"), ("aux1_baud", "B"), ("has_gripper", "H"),
    ("front_sonar", "H"), ("rear_sonar", "B"), ("low_battery", "H"), ("rev_count", "H"),
    ("watchdog", "H"), ("normal_mpacs", "B"), ("stall_val", "H"), ("stall_count", "H"),
    ("joy_vel", "H"), ("joy_rot_vel", "H"), ("rot_vel_max", "H"), ("trans_vel_max", "H"),
    ("rot_accel", "H"), ("rot_decel", "H"), ("rot_kp", "H"), ("rot_kv", "H"), ("rot_ki", "H"),
    ("trans_accel", "H"), ("trans_decel", "H"), ("trans_kp", "H"), ("trans_kv", "H"), ("trans_ki", "H"),
    ("front_bumps", "B"), ("rear_bumps", "B"), ("charger", "B"), ("sonar_cycle", "B"), ("autobaud", "B"),
    ("gyro_type", "B"), ("drift_factor", "h"), ("aux2_baud", "B"), ("aux3_baud", "B"), ("ticks_mm", "H"),
    ("shutdown_voltage", "H"), ("firmware", "s"), ("gyro_cw", "H"), ("gyro_ccw", "H"),
    ("kinematics_delay", "B"), ("lat_vel_top", "H"), ("lat_accel_top", "H"), ("lat_vel_max", "H"),
    ("lat_accel", "H"), ("lat_decel", "H"), ("charge_threshold", "H"),
]


def parse_config(data: bytes) -> tuple[dict, int]:
    out, off = {}, 0
    for name, kind in CONFIG_LAYOUT:
        if kind == "s":
            end = data.index(b"\0", off)
            out[name], off = data[off:end].decode(), end + 1
        else:
            out[name] = struct.unpack_from("<" + kind, data, off)[0]
            off += struct.calcsize(kind)
    return out, len(data) - off


def test_our_config_table_is_the_references_field_order():
    """robot/p2os/config_packet.py's table, which the driver reads and the robot writes, against
    the one typed here from sect. 11 (names differ, kinds and order must not)."""
    from robot.p2os.config_packet import CONFIG_FIELDS

    assert [k for _, k in CONFIG_FIELDS[:len(CONFIG_LAYOUT)]] == [k for _, k in CONFIG_LAYOUT]
    assert CONFIG_FIELDS[len(CONFIG_LAYOUT) - 1][0] == "charge_threshold"


def test_driver_decoder_reads_the_robots_config_as_this_test_does():
    from robot.p2os.config_packet import CONFIG_FIELDS, decode_config

    r = Rig(name="pta-sim")
    r.connect()
    (reply,) = r.send(CONFIG, 1)
    ours = decode_config(reply[1])
    mine, _ = parse_config(reply[1])
    for (name, _), (their, _) in zip(CONFIG_LAYOUT, CONFIG_FIELDS):
        assert ours[their] == mine[name], name


def test_config_packet_field_by_field():
    r = Rig(name="pta-sim", trans_vel_max_mm_s=400, rot_vel_max_deg_s=100, trans_accel_mm_s2=300,
            rot_accel_deg_s2=100)
    r.connect()
    r.send(SETV, 350)
    r.send(SETRA, -80)
    (reply,) = r.send(CONFIG, 1)
    assert reply[0] == 0x20
    c, left = parse_config(reply[1])
    assert left == 0                          # ends exactly at ChargeThreshold
    assert (c["type"], c["subtype"], c["name"]) == ("Pioneer", "p3dx-sh", "pta-sim")
    assert (c["sip_cycle"], c["watchdog"], c["autobaud"]) == (100, 2000, 0)
    assert (c["trans_vel_max"], c["rot_vel_max"]) == (350, 100)          # current values
    assert (c["trans_accel"], c["trans_decel"], c["rot_accel"], c["rot_decel"]) == (300, 300, 100, 80)
    for top in ("rot_vel_top", "trans_vel_top", "rot_accel_top", "trans_accel_top", "pwm_max"):
        assert c[top] > 0
    assert c["trans_vel_top"] >= c["trans_vel_max"] and c["rot_vel_top"] >= c["rot_vel_max"]
    assert len(reply[1]) + 6 <= 200


# ============================================================ the world seam (robot/sim/body.py)
def test_body_gets_every_odometry_increment_and_one_begin_per_motion():
    body = RecordingBody()
    r = Rig(body=body)
    r.connect()
    r.send(MOVE, 100)
    r.run(2.0, keepalive=0.5)
    r.send(DHEAD, 15)
    r.run(2.0, keepalive=0.5)
    r.send(VEL, 100)
    for _ in range(4):                        # ARIA re-sends the same VEL: not a new motion
        r.run(0.5)
        r.send(VEL, 100)
    r.send(VEL, 0)
    r.run(1.0, keepalive=0.5)
    assert body.begins == 4                   # MOVE, DHEAD, VEL 100, VEL 0
    s = r.last_sip()[2]
    assert abs(body.turn_deg - 15) < 0.1 and abs(s["th_deg"] - 15) < 0.1
    # odometry: 100 mm along x, then the rest of the path along 15 degrees
    rest = body.forward_m * 1000 - 100
    assert rest > 150
    assert abs(s["x"] - (100 + rest * math.cos(math.radians(15)))) <= 1
    assert abs(s["y"] - rest * math.sin(math.radians(15))) <= 1


def test_contact_raises_stall_bits_and_stops():
    body = RecordingBody(block_after_m=0.05)
    r = Rig(body=body)
    r.connect()
    r.send(MOVE, 200)
    r.run(2.0, keepalive=0.5)
    t, ty, s = r.last_sip()
    assert ty == 0x32 and s["stall"] == 0x0101            # bits 0 and 8
    assert 48 <= s["x"] <= 53
    r.send(MOVE, -20)                          # the next motion clears them
    r.run(0.2)
    assert r.last_sip()[2]["stall"] == 0


def test_on_output_callback_gets_the_bytes_instead_of_the_queue():
    sent = []
    robot = SimPioneer(SimRobotConfig(), clock=Clock(), on_output=sent.append)
    robot.receive(pkt(PULSE) + pkt(OPEN))
    assert sent == [bytes.fromhex("FAFB03000000"), bytes.fromhex("FAFB03010001")]
    assert robot.pop_output() == b""


@pytest.mark.parametrize("v, w_deg", [(200.0, 0.0), (0.0, 30.0), (100.0, -20.0)])
def test_sip_wheel_speeds_from_the_body_speeds_by_hand(v, w_deg):
    """Sect. 9-10: with DiffConv 0.0056 /mm, L = v - w / DiffConv and R = v + w / DiffConv (w in
    rad/s, speeds in mm/s on the p3dx-sh); ROTVEL is w in 0.1 deg/s.  Read with the test codec."""
    robot = SimPioneer(SimRobotConfig(), clock=Clock())
    robot.drive.v, robot.drive.w = v, w_deg
    [(ptype, data)], bad = split(robot.sip_packet())
    s, w = sip(data), math.radians(w_deg)
    assert bad == 0 and (s["l"], s["r"]) == (round(v - w / DIFF_CONV), round(v + w / DIFF_CONV))
    assert tail(data)["rotvel_x10"] == round(w_deg * 10)
