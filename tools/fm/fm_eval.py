"""The forward models' tests: the paper's 50-step test and a range test, beside the paper's figures.

50-step test (paper Sect. 3.2.1): the FM iterates over each recorded sequence from an
obstacle's first real state (each step's input is the previous step's output), with the
recorded moves; after 50 steps the prediction is compared with the real state.  Mean
absolute errors of x (wrapped), y and w, with and without the correction step.  The
paper: x 35.5, y 4.75, w 17.0 px without; 40.6, 4.16, 16.3 px with.

Range test: an obstacle straight ahead at 2, 3 and 4 m (initial state from the camera
geometry, docs/simulated-world.md set A) must approach monotonically (w grows, y does not fall,
step after step) until the tactile FM fires, in about the number of steps the real robot
needs: (distance - contact distance) / executed step (0.10 m commanded x 0.77 = 0.077 m).

    python -m tools.fm.fm_eval --dataset DIR                     # models/fm-paper.yaml + any fitted ones
    python -m tools.fm.fm_eval --model models/fm-geometric.yaml  # range test only
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from pta.forward import CorrectionStep, ForwardModel, GeometricFM
from robot.datasets.fm import load_dataset
from tools.fm.camera import Camera
from tools.fm.evaluation import HORIZON, default_models, model_label, report


def main(argv: list[str] | None = None) -> int:
    from robot.config import DEFAULT_CONFIG, load_config
    from robot.errors import BadInputError, report_error
    from robot.modelfiles.fm import load_model

    ap = argparse.ArgumentParser(prog="python -m tools.fm.fm_eval", description=__doc__.splitlines()[0])
    ap.add_argument("--dataset", default=None, help="dataset folder for the 50-step test (omit: range test only)")
    ap.add_argument("--model", action="append", default=None,
                    help="model file (repeatable; default: models/fm-paper.yaml and any fitted models)")
    ap.add_argument("--distances", default="2,3,4", help="range test distances, m (comma-separated)")
    ap.add_argument("--horizon", type=int, default=HORIZON)
    ap.add_argument("--contact-w", type=float, default=215.0,
                    help="range test: contact width, px (default the paper's 215, as make models uses it)")
    ap.add_argument("--config", default=None)
    args = ap.parse_args(argv)
    try:
        cfg = load_config(args.config)
        paths = [Path(p) for p in args.model] if args.model else default_models(DEFAULT_CONFIG.parent)
        models = []
        for p in paths:
            model = ForwardModel(load_model(p)[0])
            models.append((model_label(p, model), model))
        if not any(m.kind == "geometric" for _, m in models):
            models.append(("built-in geometric (assumed)", ForwardModel(GeometricFM(
                radius_m=cfg.world.obstacle_diameter_m / 2,
                step_m=cfg.robot.step_mm / 1000 * cfg.sim.forward_fraction))))
        distances = tuple(float(v) for v in args.distances.split(","))
        dataset = load_dataset(args.dataset) if args.dataset else None
    except ValueError as err:
        print(f"fm_eval: {err}", file=sys.stderr)
        return 2
    except BadInputError as err:
        return report_error("fm_eval", err)
    correction = CorrectionStep(w_from_y=cfg.forward.w_from_y, y_from_w=cfg.forward.y_from_w)
    report(models, Camera.from_config(cfg), correction, dataset, distances,
           step_m=cfg.robot.step_mm / 1000 * cfg.sim.forward_fraction, w_max=args.contact_w,
           horizon=args.horizon)
    return 0


if __name__ == "__main__":
    sys.exit(main())
