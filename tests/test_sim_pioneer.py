"""The simulated Pioneer against the protocol reference (p2os-protocol.md), not against itself.

Every packet here is built and read by the small codec below, written from sections 1-3 and
10-11 of the reference (it imports nothing from robot.p2os), so a bug shared by the codec
and the simulator cannot hide.  Kinematics tests step an injected clock (no sleeping);
a few tests use the real transports (pty, TCP, sim://) and one runs the sim-robot command
as a subprocess against an independent raw-socket client.
"""
from __future__ import annotations

import dataclasses
import math
import os
import socket
import struct
import subprocess
import sys
import time
from pathlib import Path

import pytest
import serial

from robot.config import SimRobotConfig
from robot.errors import ConfigError
from robot.sim.faults import parse_faults
from robot.sim.pioneer import SimPioneer
from robot.sim.transports import TcpServer, attach, detach, serve_pty, serve_tcp

ROOT = Path(__file__).resolve().parent.parent
ANGLE_RAD = 0.001534          # p3dx-sh AngleConvFactor, rad per unit (reference sect. 9)
DIFF_CONV = 0.0056            # 1/mm, rot vel = (R - L) / 2 * DIFF_CONV rad/s (sect. 9)

# command numbers (reference sect. 7)
PULSE, OPEN, CLOSE, ENABLE, SETA, SETV, SETO, MOVE = 0, 1, 2, 4, 5, 6, 7, 8
SETRV, VEL, HEAD, DHEAD, CONFIG, ENCODER, RVEL, SETRA = 10, 11, 12, 13, 18, 19, 21, 23
SONAR, STOP, VEL2, IOREQUEST, E_STOP, BATTERYINFO = 28, 29, 32, 40, 55, 62


# ============================================================ an independent codec (sect. 1-3)
def cksum(body: bytes) -> int:
    """Sect. 2: 16-bit sum of big-endian pairs; an odd last byte is XORed into the low byte."""
    s = 0
    for i in range(0, len(body) - 1, 2):
        s = (s + body[i] * 256 + body[i + 1]) % 65536
    if len(body) % 2:
        s ^= body[-1]
    return s


def pkt(cmd: int, arg: int | None = None) -> bytes:
    body = bytes([cmd])
    if arg is not None:
        body += bytes([0x3B if arg >= 0 else 0x1B]) + struct.pack("<H", abs(arg))
    c = cksum(body)
    return b"\xfa\xfb" + bytes([len(body) + 2]) + body + bytes([c >> 8, c & 0xFF])


def split(stream: bytes) -> tuple[list[tuple[int, bytes]], int]:
    """(good packets as (type, data), number of bad frames) of a byte stream."""
    out, bad, i = [], 0, 0
    while True:
        i = stream.find(b"\xfa\xfb", i)
        if i < 0 or i + 3 > len(stream):
            return out, bad
        n = stream[i + 2]
        if i + 3 + n > len(stream) or n < 3:
            if n < 3:
                bad += 1
                i += 1
                continue
            return out, bad
        body, got = stream[i + 3: i + 1 + n], stream[i + 1 + n] * 256 + stream[i + 2 + n]
        if cksum(body) == got:
            out.append((body[0], body[1:]))
            i += 3 + n
        else:
            bad += 1
            i += 1


def sip(data: bytes) -> dict:
    """Sect. 10: the standard SIP fields (offsets after the type byte)."""
    x, y, th, lv, rv, batt, stall, control, flags, compass, n = struct.unpack_from("<HHhhhBHhHBB", data, 0)
    return dict(x=x, y=y, th=th, th_deg=math.degrees(th * ANGLE_RAD), l=lv, r=rv, battery=batt,
                stall=stall, control=control, flags=flags, sonar_n=n)


def tail(data: bytes) -> dict:
    """Sect. 10: the optional fields after the sonar readings, up to FAULTFLAGS."""
    off = 19 + 3 * data[18]
    keys = ("gripper", "anport", "analog", "digin", "digout", "battery_x10", "charge", "rotvel_x10", "faults")
    return dict(zip(keys, struct.unpack_from("<BBBBBHBhH", data, off)))


# ============================================================ a stepped-clock rig
class Clock:
    def __init__(self, t: float = 1000.0):
        self.t = t

    def __call__(self) -> float:
        return self.t


class Rig:
    """A SimPioneer on an injected clock; collects every packet it sends with its time."""

    def __init__(self, body=None, **cfg):
        self.cfg = dataclasses.replace(SimRobotConfig(), **cfg)
        self.clock = Clock()
        self.robot = SimPioneer(self.cfg, body=body, clock=self.clock)
        self.raw = bytearray()
        self.log: list[tuple[float, int, bytes]] = []   # (time, type, data)

    def send(self, cmd, arg=None, raw: bytes | None = None) -> list[tuple[int, bytes]]:
        self.robot.receive(raw if raw is not None else pkt(cmd, arg))
        return self._collect()

    def _collect(self):
        out = self.robot.pop_output()
        self.raw += out
        got, _ = split(out)
        self.log += [(self.clock.t, t, d) for t, d in got]
        return got

    def run(self, seconds: float, step: float = 0.01, keepalive: float | None = None):
        """Advance the clock in steps, ticking; PULSE every ``keepalive`` s if given."""
        got, last_pulse, start = [], self.clock.t, self.clock.t
        n = max(1, round(seconds / step))
        for i in range(1, n + 1):
            self.clock.t = start + seconds * i / n
            if keepalive is not None and self.clock.t - last_pulse >= keepalive:
                self.robot.receive(pkt(PULSE))
                last_pulse = self.clock.t
            self.robot.tick()
            got += self._collect()
        return got

    def sips(self, since: float = -1.0):
        return [(t, ty, sip(d)) for t, ty, d in self.log if ty in (0x32, 0x33) and t >= since]

    def last_sip(self):
        return self.sips()[-1]

    def last_sip_data(self) -> bytes:
        return [d for _, t, d in self.log if t in (0x32, 0x33)][-1]

    def connect(self, enable=True, check=True):
        replies = [self.send(PULSE), self.send(OPEN), self.send(CLOSE)]
        if check:
            assert replies[:2] == [[(0, b"")], [(1, b"")]]
            assert len(replies[2]) == 1 and replies[2][0][0] == 2
        self.send(OPEN, 1)
        if enable:
            self.send(ENABLE, 1)


def sync2_bytes(name: str, subtype: str) -> bytes:
    body = b"\x02" + name.encode() + b"\0Pioneer\0" + subtype.encode() + b"\0"
    c = cksum(body)
    return b"\xfa\xfb" + bytes([len(body) + 2]) + body + bytes([c >> 8, c & 0xFF])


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


def _burst(rng) -> bytes:
    """64 KiB of random bytes with an FA FB header every 97 bytes, ending in a partial header."""
    data = bytearray(rng.integers(0, 256, size=65536, dtype="uint8").tobytes())
    for i in range(0, len(data) - 2, 97):
        data[i:i + 2] = b"\xfa\xfb"
    return bytes(data) + b"\xfa\xfb\xf9"


def test_tcp_client_after_a_garbage_burst_connects_at_once():
    """The robot's clock is frozen, so the mid-packet timeout never fires: only a fresh parser
    per TCP client lets the second client's SYNC0 through."""
    import numpy as np

    robot = SimPioneer(SimRobotConfig(), clock=Clock())
    with serve_tcp(SimRobotConfig(), "127.0.0.1", 0, robot=robot) as server:
        with socket.create_connection(("127.0.0.1", server.port), timeout=2) as c1:
            c1.sendall(_burst(np.random.default_rng(97)))
            end = time.monotonic() + 5.0
            while time.monotonic() < end:           # until the robot has read it all
                with server.lock:
                    if robot.parser.stats.skipped_bytes + robot.parser.stats.bad > 60000:
                        break
                time.sleep(0.02)
        c2 = socket.create_connection(("127.0.0.1", server.port), timeout=2)
        c2.settimeout(0.05)
        try:
            _handshake(c2.sendall, _sock_reader(c2))    # each reply within 2 s (was: none for 9.7 s)
            c2.sendall(pkt(CLOSE, 1))
        finally:
            c2.close()
        assert server.clients_served == 2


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
class RecordingBody:
    def __init__(self, block_after_m: float | None = None):
        self.begins = 0
        self.forward_m = 0.0
        self.turn_deg = 0.0
        self.block_after_m = block_after_m

    def begin_motion(self):
        self.begins += 1

    def apply(self, d_forward_m, d_theta_deg):
        self.forward_m += d_forward_m
        self.turn_deg += d_theta_deg
        return self.block_after_m is not None and d_forward_m > 0 and self.forward_m >= self.block_after_m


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


# ============================================================ faults (robot/sim/faults.py)
def test_fault_garbage_between_packets():
    r = Rig(faults="garbage=1.0", seed=3)
    r.send(PULSE)
    r.connect(enable=False)
    r.run(1.0)
    got, bad = split(bytes(r.raw))
    assert len([1 for t, _ in got if t == 0x32]) == 10       # everything still comes through
    # a packet of d data bytes takes d + 6 bytes; every packet had at least one byte before it
    extra = len(r.raw) - sum(len(d) + 6 for _, d in got)
    assert extra >= len(got)
    assert extra == r.robot.faults.stats.garbage_bytes


def test_fault_checksum_corrupts_frames():
    r = Rig(faults="checksum=1.0")
    r.robot.receive(pkt(PULSE))
    out = r.robot.pop_output()
    assert len(out) == 6 and out[:5] == bytes.fromhex("FAFB030000") and out[5] != 0
    assert split(out) == ([], 1)


def test_fault_drop_loses_about_that_share_of_sips():
    r = Rig(faults="drop=0.5", seed=1)
    r.connect(enable=False)
    r.run(20.0, step=0.05, keepalive=0.5)
    n = len(r.sips())
    assert 60 <= n <= 140                     # 200 cycles, half dropped (binomial sd 7)
    assert r.robot.stats.sips == 200 or abs(r.robot.stats.sips - 200) <= 1


def test_fault_cut_silences_both_directions():
    r = Rig(faults="cut=1@0.5")
    r.connect(enable=False)
    t_open = r.clock.t
    r.run(0.7)
    r.send(ENABLE, 1)                         # lost in the cut
    r.run(1.3)
    times = [t - t_open for t, _, _ in r.sips()]
    assert not [t for t in times if 0.5 <= t < 1.5]
    assert [t for t in times if t < 0.5] and [t for t in times if t >= 1.5]
    assert r.last_sip()[2]["flags"] & 1 == 0


def test_fault_stalled_wheel():
    r = Rig(faults="stall=left@0.3+0.5")
    r.connect()
    t_open = r.clock.t
    r.run(0.4)
    r.send(VEL, 200)
    r.run(0.3)
    during = [(t - t_open, v) for t, _, v in r.sips() if 0.35 < t - t_open < 0.75]
    assert during and all(v["stall"] == 0x0001 and v["l"] == 0 for _, v in during)
    r.run(0.5)
    r.send(VEL, 200)
    r.run(1.0, keepalive=0.5)
    assert r.last_sip()[2]["stall"] == 0 and r.last_sip()[2]["l"] == 200


def test_fault_estop_pressed():
    r = Rig(faults="estop@0.5+1")
    r.connect()
    t_open = r.clock.t
    r.send(VEL, 300)
    r.run(1.0, keepalive=0.3)
    s = r.last_sip()[2]
    assert s["flags"] & (1 << 5) and s["flags"] & 1 == 0 and s["l"] == 0
    r.send(ENABLE, 1)                         # refused while pressed
    r.run(0.1)
    assert r.last_sip()[2]["flags"] & 1 == 0
    r.run(0.6, keepalive=0.3)
    assert r.clock.t - t_open > 1.5
    s = r.last_sip()[2]
    assert s["flags"] & (1 << 5) == 0 and s["flags"] & 1 == 0   # released, motors still off
    r.send(ENABLE, 1)
    r.run(0.1)
    assert r.last_sip()[2]["flags"] & 1


def test_faults_are_reproducible_by_seed():
    def stream(seed):
        r = Rig(faults="garbage=0.3,checksum=0.2,drop=0.2", seed=seed)
        r.connect(enable=False, check=False)
        r.run(3.0, keepalive=0.5)
        assert r.robot.is_open
        return bytes(r.raw)

    assert stream(5) == stream(5)
    assert stream(5) != stream(6)


@pytest.mark.parametrize("token", ["garbage=1.5", "drop=x", "cut=3", "stall=middle@4", "estop=6",
                                   "bogus", "drop=0.1,drop=0.2", "garbage=0.1,,drop=0.1", "cut=1@-2"])
def test_bad_fault_spec_names_the_token(token):
    with pytest.raises(ConfigError) as err:
        parse_faults(token, "--faults")
    msg = str(err.value)
    assert "--faults" in msg
    assert any(part in msg for part in token.split(",") if part)


def test_fault_spec_grammar():
    s = parse_faults("garbage=0.02, checksum=0.01,drop=0.1,cut=3@5,stall=left@4,stall=both@1+2.5,estop@6+1")
    assert (s.garbage, s.checksum, s.drop) == (0.02, 0.01, 0.1)
    assert [(w.start_s, w.duration_s) for w in s.cuts] == [(5.0, 3.0)]
    assert [(b, w.start_s, w.duration_s) for b, w in s.stalls] == [(0x0001, 4.0, None), (0x0101, 1.0, 2.5)]
    assert [(w.start_s, w.duration_s) for w in s.estops] == [(6.0, 1.0)]
    assert not parse_faults("")


# ============================================================ real transports
def _read_packets(read, seconds: float) -> list[tuple[int, bytes]]:
    buf, end = bytearray(), time.monotonic() + seconds
    while time.monotonic() < end:
        buf += read()
    return split(bytes(buf))[0]


def _handshake(write, read_until):
    for k in (0, 1, 2):
        write(pkt(k))
        got = read_until(lambda ps: any(t == k for t, _ in ps))
        assert any(t == k for t, _ in got), f"no reply to SYNC{k}"


def _reader(port):
    buf = bytearray()

    def read_until(pred, timeout=2.0):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            buf.extend(port.read(64))
            ps = split(bytes(buf))[0]
            if pred(ps):
                buf.clear()
                return ps
        return split(bytes(buf))[0]
    return read_until


def test_pty_is_a_real_tty_and_sips_come_every_100ms():
    server = serve_pty(SimRobotConfig())
    try:
        assert server.path.startswith("/dev/")
        port = serial.Serial(server.path, 9600, timeout=0.05)
        try:
            assert os.isatty(port.fileno())
            _handshake(port.write, _reader(port))
            assert _read_packets(lambda: port.read(256), 0.5) == []     # synced, not open: silence
            port.write(pkt(OPEN, 1))
            port.read(256)
            sips = [t for t, _ in _read_packets(lambda: port.read(256), 1.0) if t in (0x32, 0x33)]
            assert 9 <= len(sips) <= 11
            port.write(pkt(CLOSE, 1))
        finally:
            port.close()
    finally:
        server.stop()
    assert server.master is None


def test_tcp_serves_one_client_after_another_and_keeps_stale_state():
    cfg = dataclasses.replace(SimRobotConfig(), watchdog_s=0.5)
    with serve_tcp(cfg, "127.0.0.1", 0) as server:
        c1 = socket.create_connection(("127.0.0.1", server.port), timeout=2)
        c1.settimeout(0.05)

        def recv(sock):
            try:
                return sock.recv(4096)
            except socket.timeout:
                return b""

        _handshake(c1.sendall, _sock_reader(c1))
        c1.sendall(pkt(OPEN, 1) + pkt(ENABLE, 1) + pkt(VEL, 300))
        assert any(t == 0x33 for t, _ in _read_packets(lambda: recv(c1), 0.4))
        c1.close()                                            # gone without CLOSE, mid-VEL
        c2 = socket.create_connection(("127.0.0.1", server.port), timeout=2)
        c2.settimeout(0.05)
        c2.sendall(pkt(PULSE))                                # a fresh client's SYNC0 ...
        got = _read_packets(lambda: recv(c2), 1.0)
        assert got and all(t in (0x32, 0x33) for t, _ in got)  # ... is answered by SIPs: stale
        with server.lock:
            assert server.robot.drive.v == 0.0                # the watchdog stopped the VEL
        c2.sendall(pkt(CLOSE, 1))
        _read_packets(lambda: recv(c2), 0.2)
        assert _read_packets(lambda: recv(c2), 0.3) == []
        _handshake(c2.sendall, _sock_reader(c2))
        c2.close()
        assert server.clients_served == 2


def _sock_reader(sock):
    class P:
        def read(self, n):
            try:
                return sock.recv(n)
            except socket.timeout:
                return b""
    return _reader(P())


def test_tcp_port_in_use_raises():
    with serve_tcp(SimRobotConfig(), "127.0.0.1", 0) as server:
        with pytest.raises(OSError):
            TcpServer(SimRobotConfig(), "127.0.0.1", server.port)


def test_sim_url_keeps_the_pyserial_contract():
    from robot.connect import register_sim_scheme

    register_sim_scheme()
    body = RecordingBody()
    attach("t-contract", SimRobotConfig(), body=body)
    try:
        port = serial.serial_for_url("sim://t-contract", timeout=0.2)
        assert port.read(10) == b""                           # nothing before SYNC0: timeout
        with pytest.raises(serial.SerialException):
            serial.serial_for_url("sim://t-contract")         # already open
        assert port.write(pkt(PULSE)) == 6
        assert port.read(6) == bytes.fromhex("FAFB03000000")
        port.write(pkt(OPEN))
        deadline = time.monotonic() + 2
        while port.in_waiting < 6 and time.monotonic() < deadline:
            time.sleep(0.01)
        assert port.in_waiting == 6
        port.reset_input_buffer()
        assert port.in_waiting == 0
        port.write(pkt(CLOSE))
        assert port.read(4)[3] == 2
        port.write(pkt(OPEN, 1) + pkt(ENABLE, 1) + pkt(MOVE, 100))
        port.close()
        with pytest.raises(serial.SerialException):
            port.read(1)
        with pytest.raises(serial.SerialException):
            port.write(b"x")
        # reopening reaches the same robot, still open (stale) and moving
        port = serial.serial_for_url("sim://t-contract", timeout=0.3)
        got = split(port.read(200))[0]
        assert got and got[0][0] in (0x32, 0x33)
        port.close()
        assert body.begins == 1 and body.forward_m > 0
        with pytest.raises(serial.SerialException):
            serial.serial_for_url("sim://t-contract?faults=drop")
    finally:
        detach("t-contract")


# ============================================================ an independent client vs the command
class RawP2osClient:
    """A minimal P2OS client written from the reference alone: raw socket, own checksum, own SIP parse."""

    def __init__(self, host, port):
        self.sock = socket.create_connection((host, port), timeout=5)
        self.sock.settimeout(0.05)
        self.buf = bytearray()
        self.sips: list[tuple[int, dict]] = []
        self.other: list[tuple[int, bytes]] = []

    def send(self, cmd, arg=None):
        self.sock.sendall(pkt(cmd, arg))

    def pump(self, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            try:
                self.buf += self.sock.recv(4096)
            except socket.timeout:
                continue
            while True:
                i = self.buf.find(b"\xfa\xfb")
                if i < 0 or len(self.buf) < i + 3 or len(self.buf) < i + 3 + self.buf[i + 2]:
                    break
                n = self.buf[i + 2]
                body = bytes(self.buf[i + 3: i + 1 + n])
                ok = cksum(body) == self.buf[i + 1 + n] * 256 + self.buf[i + 2 + n]
                del self.buf[: i + (3 + n if ok else 1)]
                if ok and body[0] in (0x32, 0x33):
                    self.sips.append((body[0], sip(body[1:])))
                elif ok:
                    self.other.append((body[0], body[1:]))

    def expect(self, ptype, timeout=1.5):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            for i, (t, d) in enumerate(self.other):
                if t == ptype:
                    del self.other[: i + 1]
                    return d
            self.pump(0.05)
        raise AssertionError(f"no packet of type {ptype:#x}")

    def settle(self, done, timeout=10.0):
        """PULSE every 0.4 s until ``done(sip)`` holds for 3 stopped SIPs in a row."""
        end, last = time.monotonic() + timeout, 0.0
        while time.monotonic() < end:
            if time.monotonic() - last > 0.4:
                self.send(PULSE)
                last = time.monotonic()
            self.pump(0.1)
            tail = self.sips[-3:]
            if len(tail) == 3 and all(t == 0x32 and done(s) for t, s in tail):
                return tail[-1][1]
        raise AssertionError(f"motion not done; last SIP {self.sips[-1:]}")


@pytest.mark.timeout(60)
def test_independent_client_against_the_sim_robot_command():
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    proc = subprocess.Popen([sys.executable, "-m", "robot", "sim-robot", "--tcp", "127.0.0.1:0"],
                            cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        first = proc.stdout.readline().strip()
        assert first.startswith("socket://127.0.0.1:"), first
        c = RawP2osClient("127.0.0.1", int(first.rsplit(":", 1)[1]))
        for k in (0, 1):
            c.send(k)
            assert c.expect(k) == b""
        c.send(2)
        name, rtype, subtype, rest = c.expect(2).split(b"\0")
        assert (rtype, subtype, rest) == (b"Pioneer", b"p3dx-sh", b"")
        assert name
        c.pump(0.3)
        assert c.sips == []                                   # none before OPEN
        c.send(OPEN)
        c.send(ENABLE, 1)
        c.pump(0.35)
        assert c.sips and c.sips[-1][1]["flags"] & 1
        c.send(MOVE, 100)
        c.pump(0.3)
        assert any(t == 0x33 for t, _ in c.sips)
        s = c.settle(lambda s: abs(s["x"] - 100) <= 5)
        assert s["y"] == 0
        c.send(DHEAD, 15)
        s = c.settle(lambda s: abs(s["th_deg"] - 15) <= 1.0)
        assert abs(s["x"] - 100) <= 5
        c.send(ENABLE, 0)
        c.send(CLOSE, 1)
        c.sock.close()
    finally:
        proc.terminate()
        try:
            rc = proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            proc.kill()
            raise
    assert rc == 0, proc.stderr.read()


@pytest.mark.parametrize("argv, named", [
    (["--tcp", "127.0.0.1:0", "--faults", "drop=7"], "drop=7"),
    (["--tcp", "nonsense"], "nonsense"),
    (["--pty", "--world", "/nonexistent/arrangement.yaml"], "/nonexistent/arrangement.yaml"),
    (["--pty", "--seed", "-1"], "--seed: -1 is below the minimum 0"),
])
def test_sim_robot_command_bad_input_is_a_bad_input_error(argv, named):
    """BadInputError is what robot/__main__.py turns into exit 2 with its one-line message;
    --faults and --seed reach the config as overrides (robot/__main__.py), checked there."""
    import argparse

    from robot.__main__ import config_overrides
    from robot.commands import sim_robot
    from robot.config import load_config
    from robot.errors import BadInputError

    parser = argparse.ArgumentParser()
    sim_robot.add_arguments(parser)
    args = parser.parse_args(argv)
    with pytest.raises(BadInputError) as err:
        sim_robot.run(args, load_config(None, *config_overrides(sim_robot, args)))
    assert named in str(err.value) and "\n" not in str(err.value)


def test_on_output_callback_gets_the_bytes_instead_of_the_queue():
    sent = []
    robot = SimPioneer(SimRobotConfig(), clock=Clock(), on_output=sent.append)
    robot.receive(pkt(PULSE) + pkt(OPEN))
    assert sent == [bytes.fromhex("FAFB03000000"), bytes.fromhex("FAFB03010001")]
    assert robot.pop_output() == b""


def test_fault_checksum_always_changes_the_checksum():
    """Each corruption must change the checksum (a flip by 0 would let a 'corrupted' packet through)."""
    import numpy as np

    from robot.sim.faults import FaultInjector

    inj = FaultInjector(parse_faults("checksum=1"), np.random.default_rng(11))
    good = pkt(MOVE, 100)
    for _ in range(3000):
        out = inj.outgoing(good, is_sip=True)
        assert out[:-1] == good[:-1] and out[-1] != good[-1]
    assert inj.stats.corrupted == 3000
