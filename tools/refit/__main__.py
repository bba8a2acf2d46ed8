"""``python -m tools.refit --from DIR... [--out DIR] [--config F] [--holdout F] [--seed N]
[--correction-frames N] [--no-progress] [--json]``: the refit of ``python -m robot refit --from``
(robot/commands/refit.py runs this; the fitting is the lab tools', which the robot package does
not import, docs/design.md "Dependency rule").  Prints the held-out scores and the decision,
writes the model set and refit.yaml into ``--out`` (tools/refit/pipeline.py); refused recordings
are one line each on stderr.  Exit 0 (whatever the decision), 2 when nothing usable is left or on
bad input.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def main(argv: list[str] | None = None) -> int:
    from robot.config import load_config
    from robot.errors import BadInputError, report_error
    from tools.refit.pipeline import print_report, refit

    ap = argparse.ArgumentParser(prog="python -m tools.refit", description=__doc__.splitlines()[0])
    ap.add_argument("--from", dest="sources", nargs="+", required=True, metavar="DIR")
    ap.add_argument("--out", default="models-new")
    ap.add_argument("--config", default=None)
    ap.add_argument("--holdout", type=float, default=0.2)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--correction-frames", type=int, default=400)
    ap.add_argument("--no-progress", action="store_true")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    try:
        cfg = load_config(args.config)
        record = refit(cfg, args.sources, Path(args.out), args.holdout, args.seed, progress=not args.no_progress,
                       warn=lambda line: print(line, file=sys.stderr, flush=True),
                       correction_frames=args.correction_frames)
    except BadInputError as err:
        return report_error("pta-robot refit", err)
    print_report(record)
    print(f"wrote {args.out}/ (fm.yaml, correction.yaml, im.npz, im.yaml, refit.yaml)")
    if args.json:
        print(json.dumps(record))
    return 0


if __name__ == "__main__":
    sys.exit(main())
