"""The share of arrangements the supervisor drives through / turns away from without touching anything.

    python -m tools.drive_share [--folder data/arrangements/experiment] [--im FILE] [--cycles N] [--seed N]

For each arrangement YAML in the folder (sorted), the supervisor (robot/supervisor/) runs from
the arrangement's start over the simulated Pioneer's pty, as ``run --world F`` does, and the
world's ground truth judges it: a corridor counts when the robot got through (DESIGN.md) and
never touched an obstacle; a dead end when it turned away (the first affordance dead_end and
the turn executed) and never touched one.  Prints one line per arrangement and the shares.
A measurement, not a test: minutes, not seconds.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np


def drive_one(cfg, path: Path, im, seed: int, cycles: int) -> dict:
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
        s = summary(sup.run(), link)
        s["turned_away_first"] = bool(s["labels"] and s["labels"][0] == "dead_end" and sup.record.turned_away)
    finally:
        link.close()
    return s


def main(argv: list[str] | None = None) -> int:
    from robot.config import load_config, with_overrides
    from robot.im_model import load_im

    p = argparse.ArgumentParser(prog="python -m tools.drive_share", description=__doc__.splitlines()[0])
    p.add_argument("--config", default=None)
    p.add_argument("--folder", default="data/arrangements/experiment")
    p.add_argument("--im", default=None, help="IM file (default im.model)")
    p.add_argument("--cycles", type=int, default=None, help="cycles per arrangement (default supervisor.cycles)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--time-scale", type=float, default=10.0, help="supervisor.sim_time_scale for the runs")
    args = p.parse_args(argv)
    cfg = with_overrides(load_config(args.config), {"supervisor": {"sim_time_scale": args.time_scale}})
    if args.im:
        cfg = with_overrides(cfg, {"im": {"model": args.im}})
    from robot.im_model import inverse_model_from_config

    im, _ = inverse_model_from_config(cfg)
    del load_im
    cycles = cfg.supervisor.cycles if args.cycles is None else args.cycles
    ok = {"corridor": [0, 0], "dead_end": [0, 0]}
    for path in sorted(Path(args.folder).glob("*.yaml")):
        from robot.sim.arrangement import load_arrangement

        truth = load_arrangement(path, cfg.world).label
        s = drive_one(cfg, path, im, args.seed, cycles)
        good = (not s["collided"]) and (s["through"] if truth == "corridor" else s["turned_away_first"])
        if truth in ok:
            ok[truth][0] += int(bool(good))
            ok[truth][1] += 1
        print(f"{path.stem:16s} {truth:9s} labels {' '.join(l[0] for l in s['labels']):24s} moves {len(s['moves']):3d} "
              f"collided {s['collided']!s:5s} through {s['through']!s:5s} -> {'ok' if good else 'FAIL'}", flush=True)
    for k, (g, n) in ok.items():
        if n:
            print(f"{k}: {g}/{n} = {100.0 * g / n:.0f} % without a collision"
                  f"{' (through)' if k == 'corridor' else ' (turned away)'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
