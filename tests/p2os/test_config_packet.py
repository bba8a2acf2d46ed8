"""The CONFIG packet table (robot/p2os/config_packet.py) both ways, against a packet built by
hand in the field order of docs/p2os.md sect. 11 with AMRISim's values (sect. 14)."""
import struct

import pytest

from robot.p2os.config_packet import CONFIG_LAYOUT, decode_config, encode_config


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
