"""The SIP layout (robot/p2os/sip.py) both ways and the odometry it feeds, against bytes built from
the tables of docs/p2os.md sections 9 and 10."""
import math
import struct

import pytest

from robot.p2os.sip import Odometry, decode_sip, encode_sip
from robot.p2os.subtypes import SUBTYPES


def _sip(x, y, th=0):
    t, d = encode_sip(False, x, y, th, 0, 0, 130, 0, 0, 1)
    return decode_sip(t, d)


@pytest.mark.parametrize("conv", [SUBTYPES["p3dx-sh"], SUBTYPES["p3dx"]], ids=["p3dx-sh", "p3dx"])
def test_odometry_unwraps_15_bit_counter_both_ways(conv):
    odo = Odometry(conv)
    raw = 32700
    odo.update(_sip(raw, 5))
    start = odo.x_mm
    # forward across the wrap: 32700 -> 32767 -> 0 -> 60: +128 units
    for r in (32740, 32767, 20, 60):
        odo.update(_sip(r, 5))
    assert odo.x_mm - start == pytest.approx(128 * conv.dist_mm)
    # and back across it: 60 -> 32700 is -128 units
    odo.update(_sip(32700, 5))
    assert odo.x_mm - start == pytest.approx(0.0)
    # y the same way, downward from 10 to 32758 (-20 units)
    odo.update(_sip(32700, 32758))
    assert odo.y_mm == pytest.approx((5 - 15) * conv.dist_mm)


def test_sip_round_trip_fields():
    t, d = encode_sip(True, 40000, 123, -2048, -50, 70, 131, 0x0101, 10, 0x21, rotvel_x10=-35)
    s = decode_sip(t, d)
    assert s.moving and s.xpos == 40000 & 0x7FFF and s.ypos == 123 and s.thpos == -2048
    assert (s.lvel, s.rvel, s.battery, s.stall_bumpers, s.flags) == (-50, 70, 131, 0x0101, 0x21)
    assert s.rotvel_x10 == -35
    # the head layout is the reference's: x at offset 0, flags at offset 15 (section 10)
    assert struct.unpack_from("<H", d, 15)[0] == 0x21


def test_short_sip_is_rejected():
    with pytest.raises(ValueError):
        decode_sip(0x32, b"\x00" * 10)


def _amrisim_first_sip(rotvel_x10=0, cut=None):
    """AMRISim's first SIP (reference sect. 14), built field by field from the sect. 10 table."""
    d = struct.pack("<HHhhhBHhHBB", 0, 0, 0, 0, 0, 0x82, 0, 0, 0x001F, 0, 16)   # x..compass, sonar count
    d += b"".join(struct.pack("<BH", k, 5000) for k in range(16))
    d += bytes([0, 0, 0, 0xFF, 0xFF]) + struct.pack("<H", 130) + b"\x00"         # gripper..digout, batt x10, charge
    d += struct.pack("<h", rotvel_x10) + struct.pack("<H", 0) + struct.pack("<h", 0) + struct.pack("<b", -127) + b"\x00"
    return d if cut is None else d[:cut]


def test_decode_sip_of_bytes_built_from_the_reference_table():
    data = _amrisim_first_sip(rotvel_x10=-35)
    assert len(data) == 0x56 - 3               # sect. 14: byte count 0x56 = type + data + checksum
    s = decode_sip(0x32, data)
    assert not s.moving and (s.xpos, s.ypos, s.thpos, s.lvel, s.rvel) == (0, 0, 0, 0, 0)
    assert (s.battery, s.stall_bumpers, s.control, s.flags, s.compass) == (0x82, 0, 0, 0x001F, 0)
    assert s.sonar == tuple((k, 5000) for k in range(16))
    assert (s.battery_x10, s.rotvel_x10) == (130, -35)


def test_decode_sip_reads_each_optional_field_that_is_there():
    # ARIA checks the remaining length before each optional field (sect. 10): a SIP ending
    # right after ROTVEL still has ROTVEL; one ending inside it has BATTERYX10 only
    after_sonar = 19 + 16 * 3
    s = decode_sip(0x32, _amrisim_first_sip(rotvel_x10=72, cut=after_sonar + 10))
    assert (s.battery_x10, s.rotvel_x10) == (130, 72)
    s = decode_sip(0x32, _amrisim_first_sip(rotvel_x10=72, cut=after_sonar + 9))
    assert (s.battery_x10, s.rotvel_x10) == (130, None)
    s = decode_sip(0x32, _amrisim_first_sip(cut=after_sonar))
    assert (s.battery_x10, s.rotvel_x10) == (None, None)


def test_odometry_heading_follows_thpos_and_wraps_at_180():
    # THPOS in 2 pi / 4096 rad units (sect. 9): 512 units = 45 deg, 2000 = 175.8 deg
    unit = math.degrees(0.001534)
    odo = Odometry(SUBTYPES["p3dx-sh"])
    odo.update(_sip(0, 0, 0))
    odo.update(_sip(0, 0, 512))
    assert odo.theta_deg == pytest.approx(512 * unit)
    odo.update(_sip(0, 0, -512))
    assert odo.theta_deg == pytest.approx(-512 * unit)
    odo.update(_sip(0, 0, 2000))
    odo.update(_sip(0, 0, -2000))                 # the counter jumps from +175.8 to -175.8 deg
    assert odo.theta_deg == pytest.approx(-2000 * unit)
    odo.update(_sip(0, 0, 4096 + 512))            # a counter past a full turn: 405 deg is 45 deg
    assert odo.theta_deg == pytest.approx(512 * unit, abs=0.01)
