"""`run`: the robot's main job.

Until the supervisor (capture -> unfold -> segment -> correct -> simulate -> act) exists,
this connects to the robot (by default the in-process simulated Pioneer standing in
``world.arrangement``), drives it through a short scripted sequence with the real driver
and prints odometry, and, in the simulated world, the true pose, after every step.
SIGINT/SIGTERM only set a flag; the loop then stops the robot and closes the link.
"""
from __future__ import annotations

import json
import signal
import threading
from pathlib import Path

import numpy as np

from robot.config import project_path
from robot.errors import BadInputError, RobotMotionError
from robot.sdnotify import notify

CONFIG_FLAGS = {"--port": "robot.port"}    # flag -> config key it overrides (robot/__main__.py)
SCRIPT = "FFLFFRRFFL"  # forward 100 mm, left/right 15 deg (paper Sect. 2.1)


def add_arguments(p) -> None:
    p.add_argument("--world", default=None, help="arrangement YAML for the simulated robot (default: world.arrangement)")
    p.add_argument("--cycles", type=int, default=len(SCRIPT), help=f"steps to drive (default {len(SCRIPT)})")
    p.add_argument("--out", default=None, help="folder for a JSON-lines log of every step")
    p.add_argument("--seed", type=int, default=0, help="seed of the simulated world")
    p.add_argument("--port", default=None, help="override robot.port (pyserial URL)")


def _simulated_world(cfg, world_path, seed):
    """The World of the arrangement ``world_path`` (checked with the config's world sizes), noise from ``seed``."""
    from robot.sim.arrangement import load_arrangement
    from robot.sim.world import World

    arr = load_arrangement(project_path(world_path), cfg.world)
    return World(arr, cfg.world, cfg.sim, np.random.default_rng(seed)), arr


def run(args, cfg) -> int:
    from robot.connect import open_robot, sim_robot_name

    if args.cycles < 0:
        raise BadInputError(f"--cycles {args.cycles}: must be >= 0")
    port = cfg.robot.port                       # --port is robot.port (CONFIG_FLAGS)
    world = None
    if sim_robot_name(port) is not None:
        world, arr = _simulated_world(cfg, args.world or cfg.world.arrangement, args.seed)
        print(f"simulated Pioneer in {arr.name} ({len(arr.obstacles)} obstacles, label {arr.label})")
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    log = None
    if args.out:
        Path(args.out).mkdir(parents=True, exist_ok=True)
        log = open(Path(args.out) / "run.jsonl", "a", encoding="utf-8")
    try:
        with open_robot(cfg, world=world) as conn:
            robot = conn.robot
            ident = robot.identity
            print(f"connected to {port}: {ident.name if ident else '?'} ({ident.subtype if ident else '?'})")
            notify("READY=1")
            print(f"{'step':>4} {'move':>4} | {'odo x mm':>9} {'y mm':>8} {'th deg':>7}"
                  + (" | true x m   y m  th deg" if world else ""))
            for k in range(args.cycles):
                if stop.is_set():
                    break
                m = SCRIPT[k % len(SCRIPT)]
                try:
                    if m == "F":
                        st = robot.move(cfg.robot.step_mm)
                    else:
                        st = robot.turn(cfg.robot.turn_deg if m == "L" else -cfg.robot.turn_deg)
                except RobotMotionError as err:
                    print(f"{k:4d} {m:>4} | stopped: {err}")
                    break
                line = f"{k:4d} {m:>4} | {st.x_mm:9.1f} {st.y_mm:8.1f} {st.theta_deg:7.1f}"
                rec = {"step": k, "move": m, "x_mm": st.x_mm, "y_mm": st.y_mm, "theta_deg": st.theta_deg}
                if world is not None:
                    tp = world.true_pose
                    line += f" | {tp.x:6.3f} {tp.y:6.3f} {tp.theta_deg:6.1f}"
                    rec["true_pose"] = [tp.x, tp.y, tp.theta_deg]
                print(line, flush=True)
                notify("WATCHDOG=1")
                if log:
                    log.write(json.dumps(rec) + "\n")
                    log.flush()
            notify("STOPPING=1")
            st = robot.state
            print(f"final odometry: x {st.x_mm:.1f} mm, y {st.y_mm:.1f} mm, theta {st.theta_deg:.1f} deg; "
                  f"battery {st.battery_v:.1f} V; packets ok {st.packets_ok}, bad {st.packets_bad}")
    finally:
        if log:
            log.close()
    return 0
