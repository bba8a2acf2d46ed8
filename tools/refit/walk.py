"""Recordings of a simulated robot walking among set-ups, written by the supervisor's own Recorder
(:func:`record_walk`; its command line: tools/refit/synth.py).

What ``make run`` records is a corridor driven straight through; a refit needs turns too, and the
tests need a recording in seconds.  This drives the simulated world (robot.sim.world.World: the
configured ``sim`` motion, its forward/turn fractions and noise) through the IM set-ups
(``collect_im.set_ups``, about 10 obstacles each, or ``--set-ups-dir``), one set-up after the other
from its start pose, renders each cycle's frame with the simulated camera and perceives it with
the robot's perception, and hands the
cycle -- frame, odometry, segments, a decision, the cycle's moves (``--moves`` per cycle, drawn as
collect-fm draws them, F replaced by a turn near an obstacle ahead: robot.collect.walk) -- to
robot.supervisor.recorder.Recorder, so the files are the supervisor's format byte for byte.  A
set-up's last cycle has no moves (the view after the moves before it).  Not the supervisor: no
P2OS link, no simulation runs; the timestamps are synthetic (2 s a cycle from a fixed start), so
the same seed gives the same frames and messages.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

T0_NS = 1_800_000_000 * 10**9
CYCLE_NS = 2 * 10**9


def record_walk(cfg, data_dir: str | Path, set_ups: int = 4, cycles: int = 6, seed: int = 0, moves: int = 5,
                first_set_up: int = 0, t0_ns: int = T0_NS, set_up_dir: str | Path | None = None) -> list[Path]:
    """Write the recording into ``data_dir``/record; returns its files.  set_up_dir : default
    ``collect_im.set_ups`` (about 10 obstacles each: many tracks a frame)."""
    from pta.moves import Move
    from robot.collect.stage import load_set_ups
    from robot.collect.walk import WalkParams, safe_move
    from robot.perception import Perception
    from robot.sim.omnicam import OmniCamera
    from robot.sim.world import World
    from robot.supervisor.recorder import Item, Recorder, segments_of

    rng = np.random.default_rng(seed)
    setups = load_set_ups(set_up_dir or cfg.collect_im.set_ups, cfg, "--set-ups-dir" if set_up_dir else
                          "collect_im.set_ups")
    params = WalkParams.from_config(cfg)
    cam, perception = OmniCamera.from_config(cfg), Perception(cfg)
    world = World(setups[first_set_up % len(setups)][1], cfg.world, cfg.sim, np.random.default_rng([seed, 1]))
    meta = {"software": "tools.refit.synth", "robot_port": "sim://", "step_mm": cfg.robot.step_mm,
            "turn_deg": cfg.robot.turn_deg, "frame_size": f"{cfg.camera.width}x{cfg.camera.height}",
            "pan_w": cfg.perception.pan_w}
    rec = Recorder(Path(data_dir), None, meta=meta)
    letters = {int(Move.FORWARD): "F", int(Move.LEFT): "L", int(Move.RIGHT): "R"}
    odo = [0.0, 0.0, 0.0]
    cycle = 0

    def odometry():
        return {"x_mm": round(odo[0], 2), "y_mm": round(odo[1], 2), "theta_deg": round(odo[2], 3),
                "sip_time_s": None, "sip_count": 0}

    def true_pose():
        p = world.true_pose
        return [round(p.x, 5), round(p.y, 5), round(p.theta_deg, 5)]

    p_turn = (1.0 - params.p_forward) / 2.0
    try:
        for i in range(set_ups):
            world.set_arrangement(setups[(first_set_up + i) % len(setups)][1])
            for c in range(cycles):
                cycle += 1
                t = t0_ns + cycle * CYCLE_NS
                raw = cam.render(world.obstacles, world.true_pose, rng)
                segs, s0 = perception.perceive(raw, f"set-up {i} cycle {c}")
                pose, truth = odometry(), true_pose()
                done = []
                if c < cycles - 1:
                    states = np.column_stack([segs["w"], segs["x"], segs["y"]]).reshape(-1, 3)
                    plan = rng.choice(3, size=moves, p=[params.p_forward, p_turn, p_turn])
                    for k, proposed in enumerate(plan):
                        m = safe_move(int(proposed), states, params)
                        world.begin_motion()
                        if m == Move.FORWARD:
                            blocked = world.apply(cfg.robot.step_mm / 1000.0, 0.0)
                            odo[0] += cfg.robot.step_mm * math.cos(math.radians(odo[2]))
                            odo[1] += cfg.robot.step_mm * math.sin(math.radians(odo[2]))
                        else:
                            turn = cfg.robot.turn_deg if m == Move.LEFT else -cfg.robot.turn_deg
                            blocked = world.apply(0.0, turn)
                            odo[2] = (odo[2] + turn + 180.0) % 360.0 - 180.0
                        done.append({"move": letters[m], "commanded": float(cfg.robot.step_mm if m == Move.FORWARD
                                                                            else cfg.robot.turn_deg),
                                     "ok": not blocked, "odometry": odometry(), "true_pose": true_pose(),
                                     "t_ns": t + (k + 1) * CYCLE_NS // (moves + 2)})
                        if blocked:
                            break
                decision = {"state": "SYNTH", "label": None, "plan": None, "plan_moves": "",
                            "executed": "".join(d["move"] for d in done), "turn_away": False, "clear": False,
                            "runs": 0, "ways_on": 0, "trials": 0, "fm_invocations": 0, "frame_skipped": None}
                rec.cycle(Item(cycle, t, raw, pose, truth, segments_of(segs),
                               np.asarray(s0, float).round(3).tolist(), decision, done))
                if done and not done[-1]["ok"]:
                    break
    finally:
        rec.close()
    return list(rec.files)
