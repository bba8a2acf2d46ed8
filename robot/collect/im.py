""":func:`collect_im`: the inverse-model training collection by short-term search (paper Sect. 3.3.2).

Starts (paper: 6 arrangements of about 10 obstacles, 8 viewing directions each): start
``i`` is set-up ``(i // headings) % n_set_ups`` (data/arrangements/im, sorted) with viewing
direction ``k = i % headings``.  **Where the robot stands**: ``start_fraction`` of the way from
the set-up's own start position to the centroid of its obstacle centres (default 1: the
centroid, i.e. among the obstacles, about 1 m from the walls of the IM set-ups, so that all
8 directions look at obstacles and none starts in open space), heading the set-up's start
heading + k * 360 / headings deg.  A start whose body would touch an obstacle is refused
when the set-ups are loaded (one line naming the file).

At each of ``steps`` real steps (paper: 100) the robot perceives (the RAW segments: the paper
applies no correction to IM training data, Sect. 2.2.2), runs the short-term search
(pta/search.py) on the perceived state with the configured FM (``forward.model``, its
correction setting: robot.modelfiles.fm.forward_model_from_config) and tactile threshold
(robot.modelfiles.fm.tactile_w_from_config: ``forward.tactile_w``, else the FM file's), stores (state, label, cost,
each first move's least cost, feasible, start_contact, best sequence),
then makes one real move of the IM walk (robot/collect/im_walk.py).  A stall (contact) ends
the start early.  Stored with robot/datasets/im.py (crash-safe, resumable; robot/collect/
recorder.py): a rerun skips the complete starts, and start ``i`` draws only from Generators
seeded by (seed, i), so a resumed collection records what an uninterrupted one would.
"""
from __future__ import annotations

import dataclasses
import threading
import time
from pathlib import Path
from typing import Callable

import numpy as np

from pta.search import SearchCosts, short_term_search
from robot.collect.im_summary import ImSummary, summarize_im
from robot.collect.im_walk import ImWalkParams, next_move
from robot.collect.recorder import odometry, perceive, record_all, sequence_rngs
from robot.collect.stage import load_set_ups, open_stage
from robot.collect.walk import execute_or_stall
from robot.config import Config, project_path, with_overrides
from robot.errors import BadInputError
from robot.datasets.im import NO_LABEL, ImDatasetWriter, ImSequence
from robot.modelfiles.fm import tactile_w_from_config


def search_costs(cfg: Config) -> SearchCosts:
    """The short-term search's costs, depth and tie-break from ``collect_im``."""
    c = cfg.collect_im
    return SearchCosts(forward=c.cost_forward, rotation=c.cost_rotation, switch=c.cost_switch,
                       reversal=c.cost_reversal, depth=c.depth, tie_break=c.tie_break)


def start_pose(arr, k: int, headings: int, fraction: float):
    """The start pose (robot.sim.arrangement.Pose) of viewing direction ``k`` in set-up ``arr`` (module docstring)."""
    from robot.sim.arrangement import Pose

    pts = np.array([(o.x, o.y) for o in arr.obstacles], float).reshape(-1, 2)
    cx, cy = pts.mean(axis=0) if len(pts) else (arr.robot.x, arr.robot.y)
    x = arr.robot.x + fraction * (cx - arr.robot.x)
    y = arr.robot.y + fraction * (cy - arr.robot.y)
    theta = (arr.robot.theta_deg + 360.0 * k / headings + 180.0) % 360.0 - 180.0
    return Pose(round(float(x), 6), round(float(y), 6), round(float(theta), 6))


def starts(set_ups: list, cfg: Config) -> list:
    """Every start as (set-up index, direction k, path, Arrangement at its start pose), checked."""
    from robot.sim.arrangement import check_arrangement

    c, out = cfg.collect_im, []
    for a, (path, arr) in enumerate(set_ups):
        for k in range(c.headings):
            placed = dataclasses.replace(arr, robot=start_pose(arr, k, c.headings, c.start_fraction))
            check_arrangement(placed, f"{path} (collect-im start, collect_im.start_fraction "
                                      f"{c.start_fraction})", cfg.world.obstacle_diameter_m, cfg.world.robot_radius_m)
            out.append((a, k, path, placed))
    return out


def file_sha256(path: Path) -> str:
    """The sha256 of a file's bytes, hex (the manifest's fm_sha256)."""
    from robot.files.atomic import sha256_file

    return sha256_file(path)


def collection_meta(cfg: Config, fm, seed: int, set_up_dir, n_set_ups: int, params: ImWalkParams) -> dict:
    """What the labels depend on (the dataset's manifest meta): threshold, FM file, costs, walk."""
    from robot.connect import sim_robot_name

    c = cfg.collect_im
    return {"mode": "collect-im", "world": "simulated" if sim_robot_name(cfg.robot.port) is not None else "real",
            "seed": int(seed), "set_ups": str(set_up_dir), "set_up_count": n_set_ups, "headings": c.headings,
            "start_fraction": c.start_fraction, "steps": c.steps,
            "tactile_w": tactile_w_from_config(cfg), "fm_model": str(cfg.forward.model),
            "fm_sha256": file_sha256(project_path(cfg.forward.model)), "fm_correction": fm.correction is not None,
            "search": dataclasses.asdict(search_costs(cfg)),
            "walk": {"p_forward": params.p_forward, "near_w": params.near_w, "ahead_px": round(params.ahead_px, 3),
                     "seek_w": params.seek_w, "p_seek": params.p_seek, "aim_px": round(params.aim_px, 3)},
            "step_mm": cfg.robot.step_mm, "turn_deg": cfg.robot.turn_deg,
            "states": "raw (w, x, y), no correction (paper Sect. 2.2.2)"}


def collect_im(cfg: Config, out_dir: str | Path, n_starts: int | None = None, seed: int = 0, world=None,
               operator: Callable[[str], None] | None = None, progress: bool = True, *,
               set_ups: str | Path | None = None, steps: int | None = None, time_scale: float | None = None,
               stop: threading.Event | None = None) -> ImSummary:
    """Record the IM training data into the dataset folder ``out_dir`` (created or resumed).

    cfg : the configuration (robot.port: simulated world or real robot; collect_im, forward sections).
    n_starts : starts the dataset must hold (default: every set-up x collect_im.headings; at most
        that many); those already complete are skipped.
    seed : seeds start ``i``'s draws (walk, execution and camera noise) with (seed, i).
    world, operator, stop : as :func:`robot.collect.fm.collect_fm`.
    set_ups : folder of set-up files (default collect_im.set_ups).
    steps, time_scale : this run's collect_im.steps and collect_im.time_scale (checked as the config checks them).
    """
    from robot.modelfiles.fm import forward_model_from_config
    from robot.perception import Perception

    t_start = time.monotonic()
    over = {k: v for k, v in (("steps", steps), ("time_scale", time_scale)) if v is not None}
    if over:
        cfg = with_overrides(cfg, {"collect_im": over}, {f"collect_im.{k}": k for k in over})
    set_up_dir = set_ups if set_ups is not None else cfg.collect_im.set_ups
    named = "--world-set" if set_ups is not None else "collect_im.set_ups"
    all_starts = starts(load_set_ups(set_up_dir, cfg, named), cfg)
    n_starts = len(all_starts) if n_starts is None else int(n_starts)
    if not 0 <= n_starts <= len(all_starts):
        raise BadInputError(f"--starts: {n_starts} is outside 0..{len(all_starts)} "
                            f"({len(all_starts) // cfg.collect_im.headings} set-ups x {cfg.collect_im.headings} "
                            f"directions)")
    fm = forward_model_from_config(cfg)
    params = ImWalkParams.from_config(cfg)
    colors = list(cfg.perception.colors)
    meta = collection_meta(cfg, fm, seed, set_up_dir, len(all_starts) // cfg.collect_im.headings, params)
    writer = ImDatasetWriter(out_dir, colors, meta, cfg.perception.pan_w)
    todo = writer.pending(n_starts)
    collected, interrupted = 0, False
    if todo:
        perception = Perception(cfg)
        color_index = {c: i for i, c in enumerate(colors)}
        costs = search_costs(cfg)
        with open_stage(cfg, all_starts[todo[0]][3], world, operator, time_scale=cfg.collect_im.time_scale) as stage:
            def record_one(index, stop):
                seq = record_start(index, seed, all_starts[index], stage, perception, color_index, fm, costs,
                                   params, cfg, stop)
                if seq is None:
                    return None, ""
                c = seq.label_counts()
                return seq, f"{seq.info['set_up']} dir {seq.start}: F {c['F']} L {c['L']} R {c['R']} none {c['none']}"

            collected, interrupted = record_all(writer, todo, n_starts, record_one, "collect-im", progress, stop)
    summary = summarize_im(out_dir)
    summary.collected, summary.interrupted = collected, interrupted
    summary.seconds = time.monotonic() - t_start
    return summary


def record_start(index, seed, start, stage, perception, color_index, fm, costs, params, cfg, stop):
    """The ``collect_im.steps`` steps of one start (an :class:`ImSequence`), or None when ``stop`` was set."""
    a, k, path, arr = start
    move_rng, world_rng, camera_rng = sequence_rngs(seed, index)
    stage.place(arr, index, world_rng, camera_rng, first_frame=index * (cfg.collect_im.steps + 1))
    perception.restart()                       # each sequence perceives as if the first
    robot, tactile_w = stage.robot, tactile_w_from_config(cfg)
    rows = []
    end = "length"
    whys = {"random": 0, "seek": 0, "backoff": 0}
    for _ in range(cfg.collect_im.steps):
        if stop is not None and stop.is_set():
            return None
        seg4, col = perceive(stage.camera, perception, color_index)
        s = seg4[:, [0, 2, 3]]
        res = short_term_search(s, fm, tactile_w, costs, first_costs=True)   # paper Sect. 3.3.2: the label of s
        move, why = next_move(move_rng, s, params)
        whys[why] += 1
        rows.append((seg4, col, res, move, odometry(robot), stage.true_pose()))
        if not execute_or_stall(robot, move, cfg):
            end = "stall"                     # contact: the start ends
            break
    kmax = max([len(r[0]) for r in rows] + [0])
    t = len(rows)
    seg = np.full((t, kmax, 4), np.nan)
    colors = np.full((t, kmax), -1, np.int8)
    for i, r in enumerate(rows):
        seg[i, :len(r[0])], colors[i, :len(r[1])] = r[0], r[1]
    res = [r[2] for r in rows]
    nan3 = (np.nan, np.nan, np.nan)
    info = {"set_up": arr.name, "set_up_file": path.name, "seed": str(seed), "index": str(index),
            "start_pose": f"{arr.robot.x:.6f},{arr.robot.y:.6f},{arr.robot.theta_deg:.6f}", "end": end,
            **{f"moves_{w}": str(n) for w, n in whys.items()}}
    return ImSequence(states=seg[..., [0, 2, 3]], heights=seg[..., 1], colors=colors,
                      labels=[NO_LABEL if r.first_move is None else int(r.first_move) for r in res],
                      cost=[r.cost for r in res], first_costs=[r.first_costs for r in res], feasible=[r.feasible for r in res],
                      start_contact=[r.start_contact for r in res], best=[r.letters for r in res],
                      n_predictions=[r.n_predictions for r in res], moves=[r[3] for r in rows],
                      odom=[r[4] for r in rows], true_pose=[r[5] if r[5] is not None else nan3 for r in rows],
                      arrangement=a, start=k, info=info)


__all__ = ["collect_im", "file_sha256", "record_start", "search_costs", "start_pose", "starts"]
