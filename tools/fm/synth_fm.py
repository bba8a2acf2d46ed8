"""A synthetic forward-model dataset from the camera geometry alone (no rendering).

For trying the fit and the 50-step test before ``collect-fm`` runs, and for tests:
obstacles are cylinders seen by the docs/simulated-world.md set-A camera, measured with the
closed-form segment model of docs/simulated-world.md Sect. 6 (w = 2K asin(R/d), the top row at the
silhouette "horn", the bottom at the floor contact or the chassis edge), with Gaussian
jitter on every bounding-box edge; the robot moves by the executed step and turn with
relative noise.  It is a stand-in for the simulated world, not a replacement: segmentation
artefacts, occlusion and association errors are absent.

    python -m tools.fm.synth_fm --out runs/fm-synth --sequences 120 --seed 0
"""
from __future__ import annotations

import argparse
import sys

from tools.fm.camera import Camera
from tools.fm.synth import write_dataset


def main(argv: list[str] | None = None) -> int:
    from robot.config import load_config
    from robot.errors import BadInputError, report_error

    ap = argparse.ArgumentParser(prog="python -m tools.fm.synth_fm", description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="dataset folder (resumed if it exists)")
    ap.add_argument("--sequences", type=int, default=120)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--step", type=float, default=0.077, help="executed forward step, m")
    ap.add_argument("--noise", type=float, default=1.0, help="bbox edge jitter, px (s.d.)")
    ap.add_argument("--config", default=None)
    args = ap.parse_args(argv)
    try:
        cam = Camera.from_config(load_config(args.config))
        w = write_dataset(args.out, args.sequences, args.seed, cam, step_m=args.step, noise_sd=args.noise)
    except BadInputError as err:
        return report_error("synth_fm", err)
    print(f"{args.out}: {len(w.completed)} sequences")
    return 0


if __name__ == "__main__":
    sys.exit(main())
