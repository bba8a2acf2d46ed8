"""The share of arrangements the supervisor drives through / turns away from without touching anything.

    python -m tools.drive_share [--folder data/arrangements/experiment] [--im FILE] [--cycles N] [--seed N]

For each arrangement YAML in the folder (sorted), the supervisor (robot/supervisor/) runs from
the arrangement's start over the simulated Pioneer's pty, as ``run --world F`` does, and the
world's ground truth judges it (:func:`judge`): a corridor counts when the robot got through
(docs/design.md) and never touched an obstacle; a dead end when it turned away (executed a whole turn
away), never got through and never touched one -- at the entrance (the first cycle's affordance
dead_end: the paper's classification) or after it had entered (robot/supervisor/policy.py), the
two counted apart.  Prints one line per arrangement (labels c/d, plans: e enter, w way on,
p prefix, x toward a remembered exit, a approach the mouth, - wait, t turn away), the shares, the collisions and the time of the pass.
A measurement, not a test: minutes, not seconds.

    python -m tools.drive_share --only corridor-04,dead_end-09 --pictures /tmp/pics   # a few, with pictures
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np


PLAN_LETTERS = {"enter": "e", "way_on": "w", "prefix": "p", "wait": "-", "turn_away": "t", "none": "n", "exit": "x", "approach": "a", "clear": "c"}


def judge(truth: str, s: dict) -> tuple[bool, str]:
    """(counts, how) of one run's summary ``s`` (robot.supervisor.loop.summary) in an arrangement
    whose ground truth is ``truth``: how is 'through', 'entrance' (turned away in cycle 1),
    'inside' (turned away after entering), or why it does not count."""
    if s["collided"]:
        return False, "collided"
    if truth == "corridor":
        return (True, "through") if s["through"] else (False, "not through")
    if s["through"]:
        return False, "through a dead end"
    turns = s["turn_away_cycles"]
    if not turns:
        return False, "never turned away"
    return True, "entrance" if turns[0] == 1 else "inside"


def merged_pair_in_view(world, pose, radius_m: float, pan_w: int, min_cols: float = 8.0) -> bool:
    """Whether two obstacles of one colour overlap in view from the true ``pose`` (x, y, theta_deg), the
    far one showing at least ``min_cols`` columns beyond the near one (a merged pair; obstacles
    hiding either are not considered)."""
    import math

    from pta.geometry import half_width_rad, px_per_rad, wrap_angle

    x, y, th = pose[:3]
    obs = world.arrangement.obstacles
    d = np.array([math.hypot(o.x - x, o.y - y) for o in obs])
    b = np.array([math.atan2(o.y - y, o.x - x) - math.radians(th) for o in obs])
    h = half_width_rad(d, radius_m)
    k = px_per_rad(pan_w)
    for i in range(len(obs)):
        for j in range(len(obs)):
            if i == j or obs[i].color != obs[j].color or d[i] >= d[j]:
                continue
            off = float(wrap_angle(b[j] - b[i]))               # far j relative to near i
            if abs(off) > h[i] + h[j]:
                continue                                       # apart in view
            beyond = abs(off) + h[j] - h[i]                    # how far j sticks out past i's edge, rad
            if beyond * k >= min_cols:
                return True
    return False


def drive_one(cfg, path: Path, im, seed: int, cycles: int, picture: Path | None = None,
              notes: list | None = None) -> dict:
    from robot.camera import open_camera
    from robot.perception import Perception
    from robot.supervisor.loop import Supervisor, summary
    from robot.supervisor.simlink import SimLink, simulated_world
    from robot.supervisor.loop import supervisor_simulation

    world = simulated_world(cfg, path, seed)
    link = SimLink(cfg, world)
    try:
        sup = Supervisor(cfg, link.open, lambda: open_camera(cfg, world=world), supervisor_simulation(cfg, im=im),
                         Perception(cfg), np.random.default_rng(seed), cycles=cycles, referee=link)
        if notes is not None:                                  # --merged-pairs: note every decision inside
            decide = sup.policy.decide

            def noted(runs, s0=None):
                inside = sup.policy.committed
                plan = decide(runs, s0)
                if inside:
                    notes.append((plan.label, plan.kind, merged_pair_in_view(
                        world, link.true_pose(), cfg.world.obstacle_diameter_m / 2.0, cfg.perception.pan_w)))
                return plan

            sup.policy.decide = noted
        s = summary(sup.run(), link)
        if picture is not None:
            from robot.supervisor.birdseye import save_run_picture

            title = (f"{path.stem}: {' '.join(l[0] for l in s['labels'])}; collided {s['collided']}, "
                     f"through {s['through']}")
            save_run_picture(picture, world.arrangement, sup.record.true_path, cfg.world, title,
                             cfg.supervisor.birdseye_px_per_m)
    finally:
        link.close()
    return s


def _parser():
    p = argparse.ArgumentParser(prog="python -m tools.drive_share", description=__doc__.splitlines()[0])
    p.add_argument("--config", default=None)
    p.add_argument("--folder", default="data/arrangements/experiment")
    p.add_argument("--im", default=None, help="IM file (default im.model)")
    p.add_argument("--cycles", type=int, default=None, help="cycles per arrangement (default supervisor.cycles)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--time-scale", type=float, default=10.0, help="supervisor.sim_time_scale for the runs")
    p.add_argument("--only", default=None, help="comma-separated arrangement names (file stems) to drive, e.g. "
                                                "corridor-06,dead_end-09 (default: all)")
    p.add_argument("--limit", type=int, default=None, help="drive only the first N arrangements (sorted)")
    p.add_argument("--pictures", default=None, help="folder for a bird's-eye picture of each run")
    p.add_argument("--merged-pairs", action="store_true",
                   help="count the decisions inside (committed) with a merged pair in view (two obstacles of one "
                        "colour overlapping from the true pose, the far one 8 columns beyond) and how many of "
                        "them were blind (a dead-end cycle) or turned the robot back")
    p.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                   help="override a config key for the runs, e.g. perception.split_merged=false (YAML value)")
    return p


def _with_sets(cfg, items):
    """The config with each --set SECTION.KEY=VALUE applied; None (after one line on stderr) on a bad one."""
    from robot.config import with_overrides
    from robot.errors import ConfigError

    for item in items:
        import yaml

        key, eq, value = item.partition("=")
        section, dot, name = key.partition(".")
        if not (eq and dot and section and name):
            print(f"--set {item}: expected SECTION.KEY=VALUE", file=sys.stderr)
            return None
        try:
            cfg = with_overrides(cfg, {section: {name: yaml.safe_load(value)}})
        except (ConfigError, yaml.YAMLError) as err:
            print(f"--set {item}: {err}", file=sys.stderr)
            return None
    return cfg


def main(argv: list[str] | None = None) -> int:
    from robot.config import load_config, with_overrides
    from robot.modelfiles.im import load_im

    args = _parser().parse_args(argv)
    cfg = with_overrides(load_config(args.config), {"supervisor": {"sim_time_scale": args.time_scale}})
    cfg = _with_sets(cfg, args.set)
    if cfg is None:
        return 2
    if args.im:
        cfg = with_overrides(cfg, {"im": {"model": args.im}})
    from robot.modelfiles.im import inverse_model_from_config

    im, _ = inverse_model_from_config(cfg)
    del load_im
    cycles = cfg.supervisor.cycles if args.cycles is None else args.cycles
    ok = {"corridor": [0, 0], "dead_end": [0, 0]}
    hows: dict = {}
    inside_notes: list = []
    collisions = 0
    t0 = time.monotonic()
    paths = sorted(Path(args.folder).glob("*.yaml"))
    if args.only:
        wanted = {n.strip() for n in args.only.split(",") if n.strip()}
        missing = wanted - {p.stem for p in paths}
        if missing:
            print(f"--only: no {', '.join(sorted(missing))} in {args.folder}", file=sys.stderr)
            return 2
        paths = [p for p in paths if p.stem in wanted]
    if args.limit is not None:
        paths = paths[:max(args.limit, 0)]
    for path in paths:
        from robot.sim.arrangement import load_arrangement

        truth = load_arrangement(path, cfg.world).label
        pic = Path(args.pictures) / f"birdseye-{path.stem}.png" if args.pictures else None
        notes = [] if args.merged_pairs else None
        s = drive_one(cfg, path, im, args.seed, cycles, pic, notes)
        if notes is not None:
            inside_notes.extend((truth,) + n for n in notes)
        good, how = judge(truth, s)
        hows[how] = hows.get(how, 0) + 1
        collisions += int(bool(s["collided"]))
        if truth in ok:
            ok[truth][0] += int(good)
            ok[truth][1] += 1
        plans = "".join(PLAN_LETTERS.get(k, "?") for k in s["plans"])
        turned = ",".join(str(c) for c in s["turn_away_cycles"]) or "-"
        print(f"{path.stem:16s} {truth:9s} labels {''.join(l[0] for l in s['labels']):14s} plans {plans:14s} "
              f"moves {len(s['moves']):3d} turned@{turned:5s} collided {s['collided']!s:5s} "
              f"through {s['through']!s:5s} -> {'ok' if good else 'FAIL'} ({how})", flush=True)
    g, n = ok["corridor"]
    if n:
        print(f"corridor: {g}/{n} = {100.0 * g / n:.0f} % driven through without a collision")
    g, n = ok["dead_end"]
    if n:
        print(f"dead_end: {g}/{n} = {100.0 * g / n:.0f} % turned away from without a collision "
              f"({hows.get('entrance', 0)} at the entrance, {hows.get('inside', 0)} after entering)")
    if args.merged_pairs:
        for truth in ("corridor", "dead_end"):
            ns = [n for n in inside_notes if n[0] == truth]
            pair = [n for n in ns if n[3]]
            print(f"inside {truth}s: {len(ns)} decision(s), {sum(n[1] == 'dead_end' for n in ns)} blind, "
                  f"{sum(n[2] == 'turn_away' for n in ns)} turned back; with a merged pair in view: {len(pair)}, "
                  f"{sum(n[1] == 'dead_end' for n in pair)} blind, {sum(n[2] == 'turn_away' for n in pair)} turned back")
    print(f"collisions: {collisions} of {len(paths)} run(s); {len(paths)} arrangement(s) in "
          f"{time.monotonic() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
