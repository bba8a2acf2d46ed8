""":func:`collect_fm`: the forward-model training collection, random walks (paper Sect. 3.2.1).

For each movement sequence the robot is put in front of a set-up of one or two obstacles
(data/arrangements/fm, cycled in sorted order; distance and initial orientation vary
systematically between sequences; robot/collect/stage.py), then executes a random motor
sequence (robot/collect/walk.py), perceiving after every step.  Each obstacle is associated
between perception t and t+1 (robot/collect/tracker.py), and the sequence is stored with
robot.datasets.fm (crash-safe, resumable; robot/collect/recorder.py): raw segments per track --
the paper applies no correction (Sect. 2.2.2) to the FM's training data --, moves, dropped
counts, odometry from the driver and, in the simulated world, the true pose.

A sequence ends early on a stall (contact) or when nothing has been seen for empty_steps
perceptions in a row.  Resumed or not, at any time scale, a seed gives the same moves and
segments (measured: 191 steps at time scale 1 and 20 identical; poses agree to 1e-12, the
summation order of the kinematics ticks).
"""
from __future__ import annotations

import threading
import time
from pathlib import Path
from typing import Callable

from pta.moves import format_moves
from robot.collect.recorder import odometry, perceive, record_all, sequence_rngs
from robot.collect.stage import load_set_ups, open_stage
from robot.collect.summary import FmSummary, summarize
from robot.collect.tracker import Tracker
from robot.collect.walk import WalkParams, draw_plan, execute_or_stall, safe_move
from robot.config import Config, with_overrides
from robot.datasets.fm import DatasetWriter, SequenceBuilder
from robot.errors import BadInputError


def collect_fm(cfg: Config, out_dir: str | Path, n_sequences: int | None = None, seed: int = 0, world=None,
               operator: Callable[[str], None] | None = None, progress: bool = True, *,
               set_ups: str | Path | None = None, time_scale: float | None = None,
               stop: threading.Event | None = None) -> FmSummary:
    """Record the FM training data into the dataset folder ``out_dir`` (created or resumed).

    Parameters
    ----------
    cfg : the configuration (robot.port decides simulated world vs real robot; collect_fm section).
    n_sequences : sequences the dataset must hold (default collect_fm.sequences); those already
        complete in ``out_dir`` are skipped (robot.datasets.fm: the files are the truth).
    seed : seeds every sequence's draws (motor sequence, execution and camera noise) with (seed, index).
    world : a robot.sim.world.World to drive in (simulated port only; default: one built here,
        whose execution noise is then reseeded per sequence).
    operator : real robot only: called with the placement instructions; must return when the
        obstacles are in place (default: print, wait for Enter).
    set_ups : folder of set-up files (default collect_fm.set_ups).
    time_scale : simulated world only: collect_fm.time_scale for this run (checked as the config checks it).
    stop : when set (e.g. by a SIGTERM handler), the sequence in progress is abandoned and
        the function returns with ``interrupted``.  Ctrl-C (KeyboardInterrupt) propagates after
        closing the robot; in both cases every complete sequence stays on disk.
    """
    from robot.connect import sim_robot_name
    from robot.perception import Perception

    t_start = time.monotonic()
    if time_scale is not None:
        cfg = with_overrides(cfg, {"collect_fm": {"time_scale": time_scale}}, {"collect_fm.time_scale": "time_scale"})
    n_sequences = cfg.collect_fm.sequences if n_sequences is None else int(n_sequences)
    if n_sequences < 0 or n_sequences > 99999:
        raise BadInputError(f"--sequences: {n_sequences} is outside 0..99999")
    params = WalkParams.from_config(cfg)
    set_up_dir = set_ups if set_ups is not None else cfg.collect_fm.set_ups
    named = "--world-set" if set_ups is not None else "collect_fm.set_ups"
    setups = load_set_ups(set_up_dir, cfg, named)
    simulated = sim_robot_name(cfg.robot.port) is not None
    colors = list(cfg.perception.colors)
    meta = {"mode": "collect-fm", "world": "simulated" if simulated else "real", "seed": int(seed),
            "set_ups": str(set_up_dir), "set_up_count": len(setups),
            "steps_min": params.steps_min, "steps_max": params.steps_max, "p_forward": params.p_forward,
            "near_w": params.near_w, "ahead_px": round(params.ahead_px, 3), "empty_steps": params.empty_steps,
            "step_mm": cfg.robot.step_mm, "turn_deg": cfg.robot.turn_deg,
            "segments": "raw (w, h, x, y), no correction (paper Sect. 2.2.2)"}
    writer = DatasetWriter(out_dir, colors, meta, cfg.perception.pan_w)
    todo = writer.pending(n_sequences)
    collected, interrupted = 0, False
    if todo:
        perception = Perception(cfg)
        color_index = {c: i for i, c in enumerate(colors)}
        with open_stage(cfg, setups[todo[0] % len(setups)][1], world, operator) as stage:
            examples = [0]

            def record_one(index, stop):
                path, arr = setups[index % len(setups)]
                seq = record_sequence(index, seed, path, arr, stage, perception, color_index, params, cfg, stop)
                if seq is None:
                    return None, ""
                examples[0] += seq.n_examples()
                return seq, f"{arr.name}, {seq.n_steps} steps, {examples[0]} examples"

            collected, interrupted = record_all(writer, todo, n_sequences, record_one, "collect-fm", progress, stop)
    summary = summarize(out_dir)
    summary.collected = collected
    summary.interrupted = interrupted
    summary.seconds = time.monotonic() - t_start
    return summary


def record_sequence(index, seed, path, arr, stage, perception, color_index, params, cfg, stop):
    """One FM movement sequence in set-up ``arr`` (a robot.datasets.fm.Sequence), or None when ``stop`` was set."""
    move_rng, world_rng, camera_rng = sequence_rngs(seed, index)
    plan = draw_plan(move_rng, params)
    stage.place(arr, index, world_rng, camera_rng, first_frame=index * (params.steps_max + 1))
    perception.restart()                       # each sequence perceives as if the first
    robot = stage.robot
    info = {"set_up": arr.name, "set_up_file": path.name, "seed": str(seed), "index": str(index),
            "planned": format_moves(plan)}
    builder = SequenceBuilder(info)
    tracker = Tracker()

    def observe(move):
        """Perceive; associate with the last perception (after ``move``); record both."""
        seg4, colors = perceive(stage.camera, perception, color_index)
        ids, dropped = tracker.update(seg4[:, [0, 2, 3]], colors, move)
        if move is not None:
            builder.move(move, dropped)
        builder.observe(seg4, colors, ids, odometry(robot), stage.true_pose())
        return seg4

    seg4 = observe(None)
    empty = 0 if len(seg4) else 1
    end, overridden = "length", 0
    for proposed in plan:
        if stop is not None and stop.is_set():
            return None
        if empty >= params.empty_steps:
            end = "empty"
            break
        m = safe_move(int(proposed), seg4[:, [0, 2, 3]], params)
        overridden += int(m != proposed)
        if not execute_or_stall(robot, m, cfg):
            end = "stall"                     # contact: the move is not a clean example; the sequence ends
            break
        seg4 = observe(m)
        empty = 0 if len(seg4) else empty + 1
    builder.info.update(end=end, overridden=str(overridden))
    return builder.build()
