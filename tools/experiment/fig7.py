"""Paper Fig. 7: one simulation run drawn from a bird's eye view on the arrangement as perceived.

    python -m tools.experiment.fig7 --world F [--condition IM/AO/RS] [--seed N] [--frame-seed M]
        [--config F] -o PNG

The start frame is rendered (noise from --frame-seed, default --seed), perceived and corrected,
and one run simulated from it with ``default_rng(--seed)``, exactly as ``python -m robot
classify`` does (so its JSON line describes the picture).  Perceived obstacles in their
colours, true ones faint, every trial's dead-reckoned path thin grey, the successful one blue.
"""
from __future__ import annotations

import argparse
import sys

import numpy as np


def picture(cfg, world: str, condition: str | None, seed: int, frame_seed: int | None = None):
    """(image, view, start, result, sim) of one run, as the command draws it."""
    from pta.forward import GeometricFM
    from robot.simulation import perceive_start, simulation_from_config
    from tools.experiment.birdseye import draw, path_xy, perceived_xy, true_xy

    sim = simulation_from_config(cfg, condition)
    start = perceive_start(world, cfg, np.random.default_rng(seed if frame_seed is None else frame_seed))
    result = sim.run(start.s0, np.random.default_rng(seed))
    p = sim.fm.params
    w_offset = p.w_offset if isinstance(p, GeometricFM) else 0.0
    radius = cfg.world.obstacle_diameter_m / 2
    perceived = perceived_xy(start.s0, radius, cfg.perception.pan_w, w_offset)
    paths = [path_xy(t.sequence, sim.criterion.step_m, sim.criterion.turn_deg) for t in result.trial_results]
    success = len(paths) - 1 if result.corridor else None
    title = (f"{start.arrangement.name} ({start.arrangement.label}): {result.label}\n"
             f"{sim.condition}, {result.trials} trial(s), seed {seed}")
    img, view = draw(perceived, start.segments["color"], true_xy(start.arrangement), paths, success, radius,
                     cfg.world.robot_radius_m, title)
    return img, view, start, result, sim


def main(argv) -> int:
    from robot.config import load_config
    from robot.errors import PtaError, report_error
    from robot.files.imagefile import write_image

    ap = argparse.ArgumentParser(prog="python -m tools.experiment.fig7", description=__doc__.splitlines()[0])
    ap.add_argument("--world", required=True, help="arrangement YAML")
    ap.add_argument("--condition", default=None, help="IM/AO/RS (default simulate.condition)")
    ap.add_argument("--seed", type=int, default=0, help="seed of the run")
    ap.add_argument("--frame-seed", type=int, default=None, help="seed of the rendered frame (default --seed)")
    ap.add_argument("--config", default=None)
    ap.add_argument("-o", "--out", required=True, help="PNG to write")
    args = ap.parse_args(argv)
    try:
        img, _, _, result, _ = picture(load_config(args.config), args.world, args.condition, args.seed,
                                       args.frame_seed)
        write_image(args.out, img)
    except PtaError as err:
        return report_error("fig7", err)
    print(f"{args.out}: {result.label}, {result.trials} trial(s), {result.fm_invocations} FM invocations")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
