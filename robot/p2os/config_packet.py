"""The CONFIG packet (type 0x20), field order as a table (p2os-protocol.md sect. 11).

Only the leading fields up to TransKI are read; like ARIA, a packet that ends early gives
None for the missing fields instead of failing (AMRISim's ends at ChargeThreshold).
"""
from __future__ import annotations

import struct

# (name, kind): "s" NUL-terminated string, "B" u8, "H" u16, "h" s16 -- in wire order
CONFIG_FIELDS: tuple[tuple[str, str], ...] = (
    ("robot_type", "s"), ("subtype", "s"), ("serial", "s"), ("four_mot", "B"),
    ("rot_vel_top", "H"), ("trans_vel_top", "H"), ("rot_accel_top", "H"), ("trans_accel_top", "H"),
    ("pwm_max", "H"), ("name", "s"), ("sip_cycle_ms", "B"), ("host_baud", "B"), ("aux1_baud", "B"),
    ("has_gripper", "H"), ("front_sonar", "H"), ("rear_sonar", "B"), ("low_battery_dv", "H"),
    ("rev_count", "H"), ("watchdog_ms", "H"), ("normal_mpacs", "B"), ("stall_val", "H"),
    ("stall_count", "H"), ("joy_vel", "H"), ("joy_rot_vel", "H"), ("rot_vel_max", "H"),
    ("trans_vel_max", "H"), ("rot_accel", "H"), ("rot_decel", "H"), ("rot_kp", "H"), ("rot_kv", "H"),
    ("rot_ki", "H"), ("trans_accel", "H"), ("trans_decel", "H"), ("trans_kp", "H"), ("trans_kv", "H"),
    ("trans_ki", "H"),
)
_STRUCTS = {k: struct.Struct("<" + k) for k in "BHh"}


def decode_config(data: bytes) -> dict[str, str | int | None]:
    """Fields of a CONFIG packet's data (after the type byte); missing trailing fields are None."""
    out: dict[str, str | int | None] = {}
    off = 0
    for name, kind in CONFIG_FIELDS:
        if kind == "s":
            end = data.find(b"\0", off)
            if end < 0:
                out[name] = None
                off = len(data)
                continue
            out[name] = data[off:end].decode("latin-1")
            off = end + 1
        else:
            st = _STRUCTS[kind]
            if off + st.size > len(data):
                out[name] = None
                off = len(data)
                continue
            out[name] = st.unpack_from(data, off)[0]
            off += st.size
    return out
