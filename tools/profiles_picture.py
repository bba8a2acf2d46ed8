"""docs/profiles.png: a raw frame and its panorama under each camera profile, side by side (issue 23).

    python -m tools.profiles_picture [--out docs/profiles.png] [--config F] [--seed 0]

The same scene (the arrangement world.arrangement, the robot at its start pose) is rendered by the
clean and the lab camera (camera.sim.profile) and unfolded by the robot's own perception (which
uses camera.calibration, so the lab frame's mirror offset and tilt show in its panorama).
Rows: clean, lab; columns: raw frame (half size), panorama.
"""
from __future__ import annotations

import argparse
import sys

import cv2
import numpy as np

from robot.config import load_config, project_path, with_overrides
from robot.perception import Perception
from robot.sim.arrangement import load_arrangement
from robot.sim.omnicam import OmniCamera
from tools.plot import save_png


def picture(cfg, seed: int = 0) -> np.ndarray:
    arr = load_arrangement(project_path(cfg.world.arrangement), cfg.world)
    rows = []
    for profile in ("clean", "lab"):
        c = with_overrides(cfg, {"camera": {"sim": {"profile": profile}}})
        raw = OmniCamera.from_config(c).render(arr.obstacles, arr.robot, np.random.default_rng(seed))
        pan = Perception(c).panorama(raw)
        small = cv2.resize(raw, (raw.shape[1] // 2, raw.shape[0] // 2), interpolation=cv2.INTER_AREA)
        h = max(small.shape[0], pan.shape[0])
        pad = lambda im: cv2.copyMakeBorder(im, 0, h - im.shape[0], 0, 0, cv2.BORDER_CONSTANT,  # noqa: E731
                                            value=(255, 255, 255))
        row = np.hstack([pad(small), np.full((h, 8, 3), 255, np.uint8), pad(pan)])
        label = np.full((24, row.shape[1], 3), 255, np.uint8)
        cv2.putText(label, f"camera.sim.profile: {profile}", (4, 17), cv2.FONT_HERSHEY_SIMPLEX, 0.55, (0, 0, 0), 1,
                    cv2.LINE_AA)
        rows += [label, row]
    out = np.vstack(rows)
    return cv2.resize(out, (out.shape[1] * 2 // 3, out.shape[0] * 2 // 3), interpolation=cv2.INTER_AREA)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tools.profiles_picture", description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=None)
    ap.add_argument("--out", default="docs/profiles.png")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    path = save_png(args.out, picture(load_config(args.config), args.seed))
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
