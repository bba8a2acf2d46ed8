"""The CONFIG packet (type 0x20): its field order as one table, read by the driver and written
by the simulated robot (docs/p2os.md sect. 11).

Like ARIA, a packet that ends early gives None for the missing fields instead of failing
(AMRISim's ends at ChargeThreshold); the simulated robot ends there too.
"""
from __future__ import annotations

from robot.p2os.layout import Layout

# (name, kind): "s" NUL-terminated string, else a little-endian struct code -- in wire order
CONFIG_FIELDS: tuple[tuple[str, str], ...] = (
    ("robot_type", "s"), ("subtype", "s"), ("serial", "s"), ("four_mot", "B"),
    ("rot_vel_top", "H"), ("trans_vel_top", "H"), ("rot_accel_top", "H"), ("trans_accel_top", "H"),
    ("pwm_max", "H"), ("name", "s"), ("sip_cycle_ms", "B"), ("host_baud", "B"), ("aux1_baud", "B"),
    ("has_gripper", "H"), ("front_sonar", "H"), ("rear_sonar", "B"), ("low_battery_dv", "H"),
    ("rev_count", "H"), ("watchdog_ms", "H"), ("normal_mpacs", "B"), ("stall_val", "H"),
    ("stall_count", "H"), ("joy_vel", "H"), ("joy_rot_vel", "H"), ("rot_vel_max", "H"),
    ("trans_vel_max", "H"), ("rot_accel", "H"), ("rot_decel", "H"), ("rot_kp", "H"), ("rot_kv", "H"),
    ("rot_ki", "H"), ("trans_accel", "H"), ("trans_decel", "H"), ("trans_kp", "H"), ("trans_kv", "H"),
    ("trans_ki", "H"), ("front_bumps", "B"), ("rear_bumps", "B"), ("charger", "B"), ("sonar_cycle", "B"),
    ("autobaud", "B"), ("gyro_type", "B"), ("drift_factor", "h"), ("aux2_baud", "B"), ("aux3_baud", "B"),
    ("ticks_mm", "H"), ("shutdown_voltage_dv", "H"), ("firmware", "s"), ("gyro_cw", "H"), ("gyro_ccw", "H"),
    ("kinematics_delay", "B"), ("lat_vel_top", "H"), ("lat_accel_top", "H"), ("lat_vel_max", "H"),
    ("lat_accel", "H"), ("lat_decel", "H"), ("charge_threshold", "H"),
    # newer firmware only
    ("pdb_port", "B"), ("gyro_rate_limit", "H"), ("high_temp_shutdown", "b"), ("power_bits", "H"),
    ("battery_type", "B"), ("soc_low", "H"), ("soc_shutdown", "H"), ("bootloader", "s"),
    ("config_flags", "I"), ("gyro_fw_version", "h"),
)
CONFIG_LAYOUT = Layout(CONFIG_FIELDS)
AMRISIM_LAST_FIELD = "charge_threshold"   # where AMRISim's CONFIG ends (sect. 11), and ours


def decode_config(data: bytes) -> dict[str, str | int | None]:
    """Fields of a CONFIG packet's data (after the type byte); missing trailing fields are None."""
    return CONFIG_LAYOUT.decode(data)


def encode_config(values: dict, upto: str = AMRISIM_LAST_FIELD) -> bytes:
    """A CONFIG packet's data from ``values`` (every field up to ``upto``); ValueError names a bad one."""
    return CONFIG_LAYOUT.encode(values, upto)
