"""`python -m robot drive --port URL [--move MM] [--turn DEG] [--json]`: connect, move, then turn, print the final state.

``--json`` prints exactly one JSON object (docs/design.md): ``{"x_mm", "y_mm", "theta_deg",
"battery_v", "motors_enabled", "packets_ok", "packets_bad"}``, the odometry as the driver
holds it at the end of the motions.  A connection error exits 1 with one line on stderr
(robot/__main__.py turns the RobotError into that line).
"""
from __future__ import annotations

import argparse
import json

from robot.connect import open_robot
from robot.errors import BadInputError
from robot.p2os.state import RobotState

CONFIG_FLAGS = {"--port": "robot.port"}    # flag -> config key it overrides (robot/__main__.py)
JSON_KEYS = ("x_mm", "y_mm", "theta_deg", "battery_v", "motors_enabled", "packets_ok", "packets_bad")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--port", default=None,
                        help="pyserial URL of the robot: /dev/ttyUSB0, socket://127.0.0.1:8101, sim:// "
                             "(default: robot.port of the config)")
    parser.add_argument("--move", type=float, default=0.0, metavar="MM", help="translate this far, mm (+ ahead)")
    parser.add_argument("--turn", type=float, default=0.0, metavar="DEG", help="then turn by this angle, deg (+ CCW)")
    parser.add_argument("--json", action="store_true", help="print one JSON object with the final state")


def summary(s: RobotState) -> dict:
    """The docs/design.md drive --json object: pose rounded to 0.1 mm / 0.01 deg."""
    return {"x_mm": round(s.x_mm, 1), "y_mm": round(s.y_mm, 1), "theta_deg": round(s.theta_deg, 2),
            "battery_v": round(s.battery_v, 1), "motors_enabled": bool(s.motors_enabled),
            "packets_ok": int(s.packets_ok), "packets_bad": int(s.packets_bad)}


def run(args, cfg) -> int:
    for flag, v in (("--move", args.move), ("--turn", args.turn)):
        if not abs(v) <= 32767:
            raise BadInputError(f"drive {flag} {v}: outside -32767..32767")
    with open_robot(cfg) as conn:           # --port is robot.port (CONFIG_FLAGS)
        robot = conn.robot
        if args.move:
            robot.move(args.move)
        if args.turn:
            robot.turn(args.turn)
        final = robot.state
        ident = robot.identity
    out = summary(final)
    if args.json:
        print(json.dumps(out))
    else:
        who = f"{ident.name} ({ident.subtype})" if ident else robot.url
        print(f"{who}: x {out['x_mm']:.1f} mm  y {out['y_mm']:.1f} mm  theta {out['theta_deg']:.2f} deg  "
              f"battery {out['battery_v']:.1f} V  motors {'on' if out['motors_enabled'] else 'off'}  "
              f"packets ok {out['packets_ok']} bad {out['packets_bad']}")
    return 0
