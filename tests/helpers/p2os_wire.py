"""A small P2OS codec for the tests, written from sections 1-3 and 9-11 of the protocol
reference (docs/p2os.md); it imports nothing from ``robot``, so a bug shared by
robot/p2os's codec and the simulated robot cannot hide behind it."""
from __future__ import annotations

import math
import struct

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



def sync2_bytes(name: str, subtype: str) -> bytes:
    body = b"\x02" + name.encode() + b"\0Pioneer\0" + subtype.encode() + b"\0"
    c = cksum(body)
    return b"\xfa\xfb" + bytes([len(body) + 2]) + body + bytes([c >> 8, c & 0xFF])


