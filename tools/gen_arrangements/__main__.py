"""Generate obstacle arrangements (deterministic per seed): the committed ones under data/arrangements/, or new sets.

    python -m tools.gen_arrangements [--seed N] [--out DIR] [--profile paper|wide] [--colors free|separated]
                                     [--sets experiment,fm,im]

    python -m tools.gen_arrangements --seed 7 --out /tmp/wide7 --profile wide --sets experiment   # an unseen test set

The committed files: ``--seed 0 --sets experiment`` (free colours) and
``--seed 0 --colors separated --sets fm,im``.  The profiles, the colour rules and the sets:
tools/gen_arrangements/generator.py and docs/method.md.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from tools.gen_arrangements.generator import COLOR_MODES, PROFILES, SETS, generate_all, write_files


def sets_arg(text: str) -> tuple[str, ...]:
    names = tuple(s.strip() for s in text.split(",") if s.strip())
    bad = [s for s in names if s not in SETS]
    if bad or not names:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a comma-separated list of {', '.join(SETS)}")
    return names


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tools.gen_arrangements", description=__doc__.split("\n")[0])
    ap.add_argument("--seed", type=int, default=0, help="random seed (default 0: the committed files)")
    ap.add_argument("--out", type=Path, default=Path("data/arrangements"), help="output folder")
    ap.add_argument("--profile", choices=sorted(PROFILES), default="paper",
                    help="paper: the paper's set-up (robot in the mouth, 10 obstacles); wide: 8-14 obstacles, "
                         "deeper and wider, start from 1 m before to 0.5 m inside the mouth, heading +-15 deg")
    ap.add_argument("--colors", choices=COLOR_MODES, default="free",
                    help="free: colours drawn uniformly (default); separated: obstacles overlapping in view "
                         "from the start get different colours (the old rule)")
    ap.add_argument("--sets", type=sets_arg, default=SETS, help=f"sets to make (default {','.join(SETS)})")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    files, stats = generate_all(args.seed, profile=args.profile, colors=args.colors, sets=args.sets)
    removed = write_files(files, args.out)
    for name, s in stats.items():
        n_rej = sum(s.rejected.values())
        per = 1e3 * s.groundtruth_s / max(s.groundtruth_calls, 1)
        print(f"{name}: {s.accepted} accepted, {n_rej} rejected "
              f"({', '.join(f'{k} {v}' for k, v in sorted(s.rejected.items(), key=lambda kv: -kv[1]))}); "
              f"ground truth {s.groundtruth_calls} calls, {per:.1f} ms each")
    for p in removed:
        print(f"removed stale {p}")
    print(f"wrote {len(files)} files under {args.out} ({args.profile} profile, {args.colors} colours, "
          f"sets {','.join(args.sets)}) in {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
