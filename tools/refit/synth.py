"""``python -m tools.refit.synth --out DIR [--config F] [--set-ups N] [--cycles N] [--moves N] [--seed N]
[--first N] [--set-ups-dir DIR] [--forward-fraction F] [--turn-fraction F]``: a recording of a simulated
walk in the supervisor's format (tools/refit/walk.py says what it is and is not).
"""
from __future__ import annotations

import argparse
import sys


def main(argv: list[str] | None = None) -> int:
    from robot.config import load_config, with_overrides
    from robot.errors import BadInputError, report_error

    ap = argparse.ArgumentParser(prog="python -m tools.refit.synth", description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="data folder (the recording goes to its record/)")
    ap.add_argument("--config", default=None)
    ap.add_argument("--set-ups", type=int, default=4)
    ap.add_argument("--cycles", type=int, default=6, help="cycles per set-up")
    ap.add_argument("--moves", type=int, default=5, help="moves per cycle")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--first", type=int, default=0, help="first set-up (index in the set-up folder)")
    ap.add_argument("--set-ups-dir", default=None, help="set-up folder (default collect_im.set_ups)")
    ap.add_argument("--forward-fraction", type=float, default=None, help="override sim.forward_fraction")
    ap.add_argument("--turn-fraction", type=float, default=None, help="override sim.turn_fraction")
    args = ap.parse_args(argv)
    try:
        cfg = load_config(args.config)
        over = {k: v for k, v in (("forward_fraction", args.forward_fraction),
                                  ("turn_fraction", args.turn_fraction)) if v is not None}
        if over:
            cfg = with_overrides(cfg, {"sim": over}, {f"sim.{k}": f"--{k.replace('_', '-')}" for k in over})
        from tools.refit.walk import record_walk

        files = record_walk(cfg, args.out, args.set_ups, args.cycles, args.seed, args.moves, args.first,
                             set_up_dir=args.set_ups_dir)
    except BadInputError as err:
        return report_error("synth", err)
    for f in files:
        print(f"wrote {f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
