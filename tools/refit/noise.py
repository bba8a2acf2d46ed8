"""How often the never-worse rule calls a refit better or worse: refits of simulated walks (tools.refit.synth)
of the unchanged robot and of one whose step is ``--longer`` times the configured, several seeds each.

    python -m tools.refit.noise [--seeds N] [--set-ups N] [--cycles N] [--longer F] [--out DIR]

For each walk it prints the verdict of every held-out score by the rule (tools/refit/scores.py: a
cluster bootstrap), and beside it what the same bootstrap says when every example is its own
cluster (the naive bootstrap), and the share of each verdict per robot at the end
(docs/method.md "Refit: better beyond noise").
"""
from __future__ import annotations

import argparse
import sys
import tempfile
from collections import Counter
from pathlib import Path

import numpy as np


def main(argv: list[str] | None = None) -> int:
    from robot.config import load_config, with_overrides
    from tools.refit import scores as sc
    from tools.refit.pipeline import refit
    from tools.refit.walk import record_walk

    ap = argparse.ArgumentParser(prog="python -m tools.refit.noise", description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("--set-ups", type=int, default=5)
    ap.add_argument("--cycles", type=int, default=6)
    ap.add_argument("--longer", type=float, default=1.15)
    ap.add_argument("--out", default=None, help="keep the recordings here (default a temporary folder)")
    args = ap.parse_args(argv)
    base = load_config(None)
    ff = base.sim.forward_fraction
    tally = {}
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(args.out or tmp)
        print(f"{'robot':8s} {'seed':>4s} {'step_m':>8s}  " + "  ".join(f"{k:>22s}" for k in sc.LOWER_IS_BETTER))
        for robot, scale in (("same", 1.0), ("longer", args.longer)):
            for seed in range(args.seeds):
                cfg = with_overrides(base, {"sim": {"forward_fraction": ff * scale}})
                rec_dir = root / f"{robot}-{seed}"
                if not any(rec_dir.glob("record/*.mcap")):
                    record_walk(cfg, rec_dir, args.set_ups, args.cycles, seed=100 + seed)
                ex: dict = {}
                rec = refit(base, [rec_dir], root / f"out-{robot}-{seed}", progress=False, warn=lambda _: None,
                            log=lambda _: None, examples=ex)
                cells = []
                for k, lower in sc.LOWER_IS_BETTER.items():
                    cur, new, cl = ex[k]
                    naive = sc.compare(cur, new, np.arange(len(cur)), lower)["verdict"]
                    v = rec["scores"][k]["verdict"]
                    tally.setdefault((robot, k, "rule"), Counter())[v] += 1
                    tally.setdefault((robot, k, "naive"), Counter())[naive] += 1
                    cells.append(f"{v:>12s} ({naive:>7s})")
                tally.setdefault((robot, "decision", "rule"), Counter())[rec["decision"]["install"]] += 1
                print(f"{robot:8s} {seed:4d} {rec['fm']['after']['step_m']:8.5f}  " + "  ".join(cells), flush=True)
    print("verdicts per robot and score, the rule's (the naive bootstrap's):")
    for (robot, k, kind), c in sorted(tally.items()):
        print(f"  {robot:8s} {k:10s} {kind:5s} " + ", ".join(f"{v}: {n}" for v, n in sorted(c.items(), key=str)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
