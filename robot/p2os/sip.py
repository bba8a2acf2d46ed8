"""The standard SIP: layout as a table, encoding (simulator), decoding and odometry (driver).

Protocol sections 9 and 10; the conversion factors come from robot/p2os/subtypes.py.  Offsets count from the first byte after the type byte.
XPOS/YPOS are 15-bit counters that wrap at 32768; :class:`Odometry` unwraps them into
continuous millimetres the way ARIA does (differences above 4096 are wraps).
"""
from __future__ import annotations

import math
import struct
from dataclasses import dataclass

from robot.p2os.commands import PacketType
from robot.p2os.layout import Layout
from robot.p2os.subtypes import Subtype

# field name, struct code (little-endian), meaning -- in wire order (section 10)
SIP_FIELDS: tuple[tuple[str, str, str], ...] = (
    ("xpos", "H", "x, 15 bits used, robot distance units"),
    ("ypos", "H", "y, 15 bits used"),
    ("thpos", "h", "heading, angle units"),
    ("lvel", "h", "left wheel velocity, vel units"),
    ("rvel", "h", "right wheel velocity"),
    ("battery", "B", "battery, 0.1 V"),
    ("stall_bumpers", "H", "bit 0 left stall, 1-7 rear bumpers, 8 right stall, 9-15 front bumpers"),
    ("control", "h", "heading set-point, angle units"),
    ("flags", "H", "bit 0 motors enabled, 1-4 sonar arrays, 5 e-stop pressed"),
    ("compass", "B", "compass / 2 deg"),
    ("sonar_count", "B", "number of sonar readings that follow"),
)
SIP_HEAD = struct.Struct("<" + "".join(code for _, code, _ in SIP_FIELDS))
SONAR_READING = struct.Struct("<BH")
# the optional fields after the sonar readings, in wire order (a SIP may end after any of them)
SIP_TAIL_FIELDS: tuple[tuple[str, str], ...] = (
    ("gripper", "B"), ("anport", "B"), ("analog", "B"), ("digin", "B"), ("digout", "B"),
    ("battery_x10", "H"),      # decivolts
    ("charge_state", "B"),
    ("rotvel_x10", "h"),       # 0.1 deg/s, CCW +
    ("fault_flags", "H"), ("latvel", "h"), ("temperature", "b"), ("state_of_charge", "B"),
)
SIP_TAIL = Layout(SIP_TAIL_FIELDS)
SIP_TAIL_LAST_SENT = "fault_flags"   # the simulated robot's SIPs end here

FLAG_MOTORS = 1 << 0
FLAG_ESTOP = 1 << 5
STALL_LEFT = 1 << 0
STALL_RIGHT = 1 << 8
POS_MASK = 0x7FFF
WRAP = 32768


@dataclass(frozen=True)
class RawSip:
    """The fields of one SIP, still in robot units."""

    moving: bool
    xpos: int
    ypos: int
    thpos: int
    lvel: int
    rvel: int
    battery: int
    stall_bumpers: int
    control: int
    flags: int
    compass: int
    sonar: tuple[tuple[int, int], ...]
    battery_x10: int | None = None
    rotvel_x10: int | None = None


def decode_sip(ptype: int, data: bytes) -> RawSip:
    """Decode a SIP's data (after the type byte).  Raises ValueError if it is too short."""
    if len(data) < SIP_HEAD.size:
        raise ValueError(f"SIP of {len(data)} data bytes, need at least {SIP_HEAD.size}")
    vals = SIP_HEAD.unpack_from(data, 0)
    head = dict(zip((n for n, _, _ in SIP_FIELDS), vals))
    off = SIP_HEAD.size
    n = head.pop("sonar_count")
    if len(data) < off + n * SONAR_READING.size:
        raise ValueError(f"SIP announces {n} sonar readings but has {len(data) - off} bytes left")
    sonar = tuple(SONAR_READING.unpack_from(data, off + k * SONAR_READING.size) for k in range(n))
    off += n * SONAR_READING.size
    # like ARIA, check the remaining length before each optional field: a SIP may end anywhere
    tail = SIP_TAIL.decode(data[off:])
    return RawSip(moving=ptype == PacketType.SIP_MOVING, sonar=sonar, battery_x10=tail["battery_x10"],
                  rotvel_x10=tail["rotvel_x10"], **head)


def encode_sip(moving: bool, xpos: int, ypos: int, thpos: int, lvel: int, rvel: int, battery: int,
               stall_bumpers: int, control: int, flags: int, rotvel_x10: int = 0,
               sonar: tuple[tuple[int, int], ...] = ()) -> tuple[int, bytes]:
    """(packet type, data) of a SIP; x/y are masked to 15 bits as the firmware does."""
    data = SIP_HEAD.pack(xpos & POS_MASK, ypos & POS_MASK, _s16(thpos), _s16(lvel), _s16(rvel),
                         max(0, min(255, battery)), stall_bumpers & 0xFFFF, _s16(control), flags & 0xFFFF,
                         0, len(sonar))
    data += b"".join(SONAR_READING.pack(d, r) for d, r in sonar)
    data += SIP_TAIL.encode(dict(gripper=0, anport=0, analog=0, digin=0xFF, digout=0xFF,
                                 battery_x10=max(0, min(65535, battery)), charge_state=0,
                                 rotvel_x10=_s16(rotvel_x10), fault_flags=0), upto=SIP_TAIL_LAST_SENT)
    return (PacketType.SIP_MOVING if moving else PacketType.SIP_STOPPED), data


def _s16(v: int) -> int:
    v = int(round(v))
    return max(-32768, min(32767, v))


class Odometry:
    """Continuous odometry from successive SIPs (section 10): the 15-bit x/y wrap unwrapped.

    The first SIP gives the starting pose as the robot holds it (x/y read as signed 15-bit
    values, so a robot just behind its origin starts at a small negative x, not at +32 m);
    every later SIP adds its unwrapped difference.  SETO on the robot shows up as a jump
    back to 0, which is a difference like any other.
    """

    def __init__(self, conv: Subtype):
        self.conv = conv
        self._last: tuple[int, int, int] | None = None
        self.x_mm = 0.0
        self.y_mm = 0.0
        self.theta_deg = 0.0

    def reset(self) -> None:
        self._last = None
        self.x_mm = self.y_mm = self.theta_deg = 0.0

    def update(self, sip: RawSip) -> None:
        raw = (sip.xpos & POS_MASK, sip.ypos & POS_MASK, sip.thpos)
        if self._last is None:
            self._last = raw
            self.x_mm = _signed15(raw[0]) * self.conv.dist_mm
            self.y_mm = _signed15(raw[1]) * self.conv.dist_mm
            self.theta_deg = norm_deg(math.degrees(raw[2] * self.conv.angle_rad))
            return
        dx = _unwrap(raw[0] - self._last[0])
        dy = _unwrap(raw[1] - self._last[1])
        dth = math.degrees((raw[2] - self._last[2]) * self.conv.angle_rad)
        self._last = raw
        self.x_mm += dx * self.conv.dist_mm
        self.y_mm += dy * self.conv.dist_mm
        self.theta_deg = norm_deg(self.theta_deg + dth)


def norm_deg(a: float) -> float:
    """Angle in degrees wrapped to [-180, 180)."""
    return (a + 180.0) % 360.0 - 180.0


def _signed15(v: int) -> int:
    return v - WRAP if v >= WRAP // 2 else v


def _unwrap(d: int) -> int:
    if d > 4096:
        d -= WRAP
    elif d < -4096:
        d += WRAP
    return d
