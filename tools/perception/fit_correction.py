"""Refit the correction models of paper Sect. 2.2.2 on segments of the simulated camera.

    python -m tools.perception.fit_correction [--n 13000] [--seed 0] [--out out/fig4] [--config F]
                                              [--features edges|bbox] [--weighting relative|px]
                                              [--write models/correction.yaml]

Collects segments of fully visible obstacles as the paper did (13,000 obstacles, distance
d uniform in [0.42, 4.0] m, bearing uniform), rendered by the simulated camera and put
through the robot's own perception (unfold, segment).  Several obstacles share a frame,
spaced in bearing so that none hides another.  Fits

    w = a y + b h + c     for y <= 135 and for y > 135   (paper: R^2 0.97 and 0.80;
                          y, h of the sub-pixel edges, or of the bbox with --features bbox)
    y = a w + b           all segments                   (paper Eq. 1: 0.265, 87.0, R^2 0.98)
    w = a y + b           all segments                   (paper Fig. 4: 3.68, -316.2)

prints the coefficients and R^2 beside the paper's, the rms of the paper's own formulas on
these segments, and writes the relation plots of the paper's Fig. 4 as PNG.  With ``--write``
it also writes the fitted correction-model file as ``make models`` does
(tools/perception/correction_fit.py; same seed and n, same coefficients).
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

from robot.config import load_config, project_path
from tools.perception.correction_fit import FEATURES, SPLIT_Y, WEIGHTING, fit_correction_file
from tools.perception.matching import PAPER, collect, figures, fit_all, paper_rms
from tools.plot import hstack, save_png

def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tools.perception.fit_correction", description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=None)
    ap.add_argument("--n", type=int, default=13000, help="obstacles to collect (paper: 13,000)")
    ap.add_argument("--per-frame", type=int, default=4, help="obstacles per rendered frame")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default="out/fig4", help="PNG prefix (writes PREFIX.png and PREFIX-*.png)")
    ap.add_argument("--split-y", type=float, default=SPLIT_Y, help="far/near split, px (paper: 135)")
    ap.add_argument("--features", choices=("edges", "bbox"), default=FEATURES,
                    help="y and h of w-hat's models: sub-pixel edges (default) or the bbox (the paper)")
    ap.add_argument("--weighting", choices=("relative", "px"), default=WEIGHTING,
                    help="least squares of w-hat's relative error (default: the distance's) or in px (the paper)")
    ap.add_argument("--write", default=None, metavar="FILE",
                    help="write the fitted correction-model file (e.g. models/correction.yaml)")
    args = ap.parse_args(argv)
    cfg = load_config(args.config)
    rng = np.random.default_rng(args.seed)
    c = collect(cfg, args.n, rng, args.per_frame)
    if args.write:
        cmd = "python -m tools.perception.fit_correction " + " ".join(sys.argv[1:] if argv is None else argv)
        path, _, _ = fit_correction_file(cfg, project_path(args.write), args.n, args.seed, args.per_frame,
                                         args.split_y, command=cmd, collected=c, features=args.features,
                                         weighting=args.weighting)
        print(f"wrote {path}")
    split = args.split_y
    fits, rms = fit_all(c, split, args.features, args.weighting), paper_rms(c, split)
    print(f"obstacles rendered {c.n_placed}, segments matched {len(c.w)}, missed {c.n_missed}, "
          f"unmatched segments {c.n_extra} (seed {args.seed})")
    print(f"{'relation':30s} | {'paper':32s} | {'this camera':40s} | n     | paper formula rms")
    on = "" if args.features == "bbox" else " [edges]"
    names = {"far": f"w = a y + b h + c, y <= {split:g}{on}", "near": f"w = a y + b h + c, y > {split:g}{on}",
             "y_from_w": "y = a w + b (all)", "w_from_y": "w = a y + b (all)"}
    for key in ("far", "near", "y_from_w", "w_from_y"):
        coef, r2, n = fits[key]
        p = PAPER[key]
        ptxt = ", ".join(f"{v:g}" for v in p[:-1]) + (f"  R2 {p[-1]:.2f}" if not math.isnan(p[-1]) else "")
        otxt = ", ".join(f"{v:.3f}" if abs(v) < 10 else f"{v:.1f}" for v in coef) + f"  R2 {r2:.3f}"
        rtxt = f"{rms[key]:.2f} px" if key in rms else ""
        print(f"{names[key]:30s} | {ptxt:32s} | {otxt:40s} | {n:5d} | {rtxt}")
    imgs = figures(c, fits, split)
    out = Path(args.out)
    for img, suffix in zip(imgs, ("y-h", "h-w", "y-w")):
        save_png(out.with_name(out.name + f"-{suffix}.png"), img)
    import cv2

    bottom = hstack(imgs[1:])
    top = cv2.copyMakeBorder(imgs[0], 0, 0, 0, max(0, bottom.shape[1] - imgs[0].shape[1]),
                             cv2.BORDER_CONSTANT, value=(255, 255, 255))
    save_png(out.with_name(out.name + ".png"), np.vstack([top, bottom]))
    print(f"wrote {out}.png and {out}-y-h.png, -h-w.png, -y-w.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
