"""The split of merged segments measured on rendered frames against the obstacles placed (pta/split.py).

    python -m tools.perception.measure_split [--seed 0] [--pairs 300] [--config F] [--profile clean|lab]

* merged pairs: two obstacles of one colour, the near one at 0.5-3.6 m, the far one 0.4 m or
  more behind it (up to 4 m), showing 8 columns or more beyond the near one (from the true
  widths), on either side, at any bearing (every tenth pair straddles the seam behind the robot);
  the far one is found when a segment other than the near one's has its centre inside the far
  one's true extent.  Reported: its recall and the relative error of the distance d(w~)
  (pta.geometry.distance_at) of the part found for it;
* triples: a near obstacle with a farther one showing on each side, all of one colour;
* single obstacles at 0.45-4.5 m (every 5 cm, three bearings each, one at the seam): how often
  one is split (more than one segment of its colour with its centre inside the obstacle's true
  extent: a distractor elsewhere in the lab-profile frame is not a piece of it) and how often it is
  missed (no such segment).

Each figure is given with the split as configured and switched off.
"""
from __future__ import annotations

import argparse
import math
import sys

import numpy as np

from pta import geometry

R_DEFAULT = 0.2


def _scene_tools(cfg):
    from robot.perception import Perception
    from robot.sim.arrangement import Obstacle, Pose
    from robot.sim.omnicam import OmniCamera

    return OmniCamera.from_config(cfg), Perception(cfg), Obstacle, Pose


def measure(cfg, seed: int, n_pairs: int, split: bool) -> dict:
    cam, per, Obstacle, Pose = _scene_tools(cfg)
    if not split:
        per.split = None
    pan_w = cfg.perception.pan_w
    radius = cfg.world.obstacle_diameter_m / 2
    cx, cy = cfg.camera.sim.room_center_m
    rng = np.random.default_rng(seed)
    width = lambda d: float(geometry.width_at(d, radius, pan_w))
    x_of = lambda b: (-b * pan_w / 360.0 + pan_w / 2) % pan_w - pan_w / 2
    dx = lambda a, b: (a - b + pan_w / 2) % pan_w - pan_w / 2

    def place(pose, d, b, c):
        a = math.radians(pose.theta_deg + b)
        return Obstacle(pose.x + d * math.cos(a), pose.y + d * math.sin(a), c)

    def far_found(segs, xn, xf, wf):
        if len(segs) == 0:
            return None
        kn = int(np.argmin([abs(dx(s["x"], xn)) for s in segs]))
        hits = [k for k in range(len(segs)) if k != kn and abs(dx(segs[k]["x"], xf)) <= wf / 2 + 2]
        return hits[0] if hits else None

    found, errs, tried = 0, [], 0
    while tried < n_pairs:
        pose = Pose(cx + rng.uniform(-0.3, 0.3), cy + rng.uniform(-0.3, 0.3), rng.uniform(-180, 180))
        dn = rng.uniform(0.5, 3.6)
        df = min(rng.uniform(dn + 0.4, 4.0), 4.0)
        wn, wf = width(dn), width(df)
        beyond = rng.uniform(8, max(wf - 1, 8.5))
        side = 1 if rng.random() < 0.5 else -1
        bn = 180.0 if tried % 10 == 0 else rng.uniform(-180, 180)
        bf = bn + side * (wn / 2 + wf / 2 - wf + beyond) * 360 / pan_w
        color = ("red", "green", "yellow")[tried % 3]
        obs = [place(pose, dn, bn, color), place(pose, df, bf, color)]
        if math.hypot(obs[0].x - obs[1].x, obs[0].y - obs[1].y) < 2 * radius + 0.02:
            continue                                          # they would stand in each other
        tried += 1
        segs, s0 = per.perceive(cam.render(obs, pose, rng))
        k = far_found(segs, x_of(bn), x_of(bf), wf)
        if k is not None:
            found += 1
            errs.append(abs(float(geometry.distance_at(s0[k, 0], radius, pan_w)) - df) / df)

    triples_ok, n_triples = 0, max(n_pairs // 5, 1)
    for i in range(n_triples):
        pose = Pose(cx, cy, rng.uniform(-180, 180))
        dn = rng.uniform(0.7, 2.0)
        dl, dr = rng.uniform(dn + 0.5, 3.5), rng.uniform(dn + 0.5, 3.5)
        bn = rng.uniform(-180, 180)
        wn = width(dn)
        bl = bn + (wn / 2 + width(dl) / 2 - width(dl) + rng.uniform(10, width(dl) - 2)) * 360 / pan_w
        br = bn - (wn / 2 + width(dr) / 2 - width(dr) + rng.uniform(10, width(dr) - 2)) * 360 / pan_w
        color = ("red", "green", "yellow")[i % 3]
        obs = [place(pose, dn, bn, color), place(pose, dl, bl, color), place(pose, dr, br, color)]
        segs, _ = per.perceive(cam.render(obs, pose, rng))
        triples_ok += int(far_found(segs, x_of(bn), x_of(bl), width(dl)) is not None
                          and far_found(segs, x_of(bn), x_of(br), width(dr)) is not None)

    wrongly, singles, lost = 0, 0, 0
    for d in np.arange(0.45, 4.501, 0.05):
        for j, b in enumerate((180.0, rng.uniform(-180, 180), rng.uniform(-180, 180))):
            pose = Pose(cx + rng.uniform(-0.3, 0.3), cy + rng.uniform(-0.3, 0.3), rng.uniform(-180, 180))
            color = ("red", "green", "yellow")[j]
            segs = per.segments(cam.render([place(pose, float(d), b, color)], pose, rng))
            half = width(float(d)) / 2 + 4
            n_in = sum(1 for s in segs if s["color"] == color and abs(dx(s["x"], x_of(b))) <= half)
            singles += 1
            wrongly += int(n_in > 1)
            lost += int(n_in == 0)
    e = np.array(errs) if errs else np.array([np.nan])
    return {"pairs": tried, "far_found": found, "far_err_median": float(np.median(e)),
            "far_err_p90": float(np.percentile(e, 90)), "triples": n_triples, "triples_ok": triples_ok,
            "singles": singles, "singles_split": wrongly, "singles_lost": lost}


def main(argv: list[str] | None = None) -> int:
    from robot.errors import BadInputError, report_error

    try:
        return _main(argv)
    except BadInputError as err:
        return report_error("measure_split", err)


def _main(argv: list[str] | None) -> int:
    from robot.config import load_config

    ap = argparse.ArgumentParser(prog="python -m tools.perception.measure_split", description=__doc__.split("\n")[0])
    ap.add_argument("--config", default=None)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--pairs", type=int, default=300)
    ap.add_argument("--profile", choices=("clean", "lab"), default=None, help="camera.sim.profile (default: the config's)")
    args = ap.parse_args(argv)
    cfg = load_config(args.config, {"camera": {"sim": {"profile": args.profile}}} if args.profile else None)
    print(f"{'measure':52s} {'split on':>12s} {'split off':>12s}")
    on, off = measure(cfg, args.seed, args.pairs, True), measure(cfg, args.seed, args.pairs, False)
    rows = [("far obstacle of a merged pair found (>= 8 columns beyond)",
             lambda m: f"{m['far_found']}/{m['pairs']}"),
            ("  its distance d(w~): median relative error", lambda m: f"{100 * m['far_err_median']:.1f} %"),
            ("  90th percentile", lambda m: f"{100 * m['far_err_p90']:.1f} %"),
            ("triples: both far obstacles found", lambda m: f"{m['triples_ok']}/{m['triples']}"),
            ("single obstacles split (0.45-4.5 m)", lambda m: f"{m['singles_split']}/{m['singles']}"),
            ("single obstacles missed (0.45-4.5 m)", lambda m: f"{m['singles_lost']}/{m['singles']}")]
    for name, f in rows:
        print(f"{name:52s} {f(on):>12s} {f(off):>12s}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
