"""What each lab effect does to the paper's segment statistics (issue 23; docs/simulated-world.md Sect. 12).

    python -m tools.perception.effect_table [--n 4000] [--seed 0] [--config F] [--only lab,tilt_deg,...]

For the clean profile, each camera effect alone at the lab profile's value (clean otherwise), and
the whole lab profile, collects segments as tools.perception.fit_correction does
(tools/perception/matching.py ``collect``: fully visible obstacles, d uniform in [0.42, 4.0] m) and
prints the R^2 of w-hat from (y, h) far (y <= 135) and near (y > 135) and of y from w, beside the
paper's 0.97 / 0.80 / 0.98, with the obstacles missed and the segments matching none.
"""
from __future__ import annotations

import argparse
import dataclasses
import sys

import numpy as np

from robot.config import load_config, with_overrides
from robot.sim.profiles import LAB_CAMERA
from tools.perception.correction_fit import FEATURES, SPLIT_Y
from tools.perception.matching import PAPER, collect, fit_all

EFFECTS = [f.name for f in dataclasses.fields(LAB_CAMERA) if f.name not in ("day_frames", "seed")]


def rows_of(names: list[str]) -> list[tuple[str, dict]]:
    """(row label, camera.sim overrides) for 'clean', 'lab' and effect names."""
    out = []
    for name in names:
        if name == "clean":
            out.append(("clean", {"profile": "clean"}))
        elif name == "lab":
            out.append(("lab (all effects)", {"profile": "lab"}))
        elif name in EFFECTS:
            out.append((f"clean + {name} {getattr(LAB_CAMERA, name)}",
                        {"profile": "clean", "effects": {name: getattr(LAB_CAMERA, name)}}))
        else:
            raise SystemExit(f"--only: {name!r} is not clean, lab or one of {', '.join(EFFECTS)}")
    return out


def calibrated(cfg):
    """cfg with camera.calibration's centre where pta.mirror.find_mirror (robot calibrate) finds the
    mirror in an empty frame of cfg's rendered camera."""
    from types import SimpleNamespace as NS

    from pta.mirror import find_mirror
    from robot.sim.omnicam import OmniCamera

    cxr, cyr = cfg.camera.sim.room_center_m
    m = find_mirror(OmniCamera.from_config(cfg).render([], NS(x=cxr, y=cyr, theta_deg=90.0),
                                                        np.random.default_rng(0)))
    return with_overrides(cfg, {"camera": {"calibration": {"cx": round(m.cx, 1), "cy": round(m.cy, 1)}}})


def measure(cfg, n: int, seed: int, features: str = FEATURES, calibrate: bool = False) -> dict:
    """R^2 far / near / y-from-w, and the counts, of n collected obstacles (perceived with the
    calibration found on the frames when ``calibrate``)."""
    # each effect's own mark on the statistics: the perception does not look for the mirror itself
    # (perception.mirror_find off); --calibrated gives it the centre calibrate finds, as a lab would
    off = {"perception": {"mirror_find": "off"}}
    c = collect(cfg, n, np.random.default_rng(seed),
                perception_cfg=with_overrides(calibrated(cfg) if calibrate else cfg, off))
    fits = fit_all(c, SPLIT_Y, features)
    return {"far": fits["far"][1], "near": fits["near"][1], "y_from_w": fits["y_from_w"][1],
            "n_near": fits["near"][2], "missed": c.n_missed, "extra": c.n_extra, "placed": c.n_placed}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tools.perception.effect_table", description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=None)
    ap.add_argument("--n", type=int, default=4000, help="obstacles per row")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--features", choices=("edges", "bbox"), default=FEATURES)
    ap.add_argument("--calibrated", action="store_true",
                    help="perceive with camera.calibration's centre found on the frames (robot calibrate), as a lab "
                         "would: the mirror offset is then calibrated away")
    ap.add_argument("--only", default=None, help="comma-separated rows: clean, lab, effect names")
    ap.add_argument("--lab", action="append", default=[], metavar="KEY=V,...",
                    help="a further row: the lab profile with these camera.sim.effects values (repeatable)")
    args = ap.parse_args(argv)
    base = load_config(args.config)
    names = args.only.split(",") if args.only else ["clean", *EFFECTS, "lab"]
    print(f"{'row':34s} | far R2 | near R2 | y(w) R2 | missed | extra   (n {args.n}, seed {args.seed}, "
          f"features {args.features}{', calibrated' if args.calibrated else ''})")
    print(f"{'paper':34s} | {PAPER['far'][-1]:6.2f} | {PAPER['near'][-1]:7.2f} | {PAPER['y_from_w'][-1]:7.2f} |")
    rows = rows_of(names) if (args.only or not args.lab) else []
    for spec in args.lab:
        eff = {}
        for kv in spec.split(","):
            k, v = kv.split("=")
            eff[k] = v if k == "chroma" else (int(v) if k == "distractors" else float(v))
        rows.append((f"lab, {spec}", {"profile": "lab", "effects": eff}))
    for label, over in rows:
        cfg = with_overrides(base, {"camera": {"sim": over}})
        m = measure(cfg, args.n, args.seed, args.features, args.calibrated)
        print(f"{label:34s} | {m['far']:6.3f} | {m['near']:7.3f} | {m['y_from_w']:7.3f} | "
              f"{m['missed'] / m['placed']:6.1%} | {m['extra']:5d}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
