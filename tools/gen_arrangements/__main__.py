"""Generate the committed obstacle arrangements under data/arrangements/ (deterministic per seed).

    python -m tools.gen_arrangements [--seed N] [--out data/arrangements]

The sets and their rules: tools/gen_arrangements/generator.py.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from tools.gen_arrangements.generator import generate_all, write_files


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tools.gen_arrangements", description=__doc__.split("\n")[0])
    ap.add_argument("--seed", type=int, default=0, help="random seed (default 0: the committed files)")
    ap.add_argument("--out", type=Path, default=Path("data/arrangements"), help="output folder")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    files, stats = generate_all(args.seed)
    removed = write_files(files, args.out)
    for name, s in stats.items():
        n_rej = sum(s.rejected.values())
        per = 1e3 * s.groundtruth_s / max(s.groundtruth_calls, 1)
        print(f"{name}: {s.accepted} accepted, {n_rej} rejected "
              f"({', '.join(f'{k} {v}' for k, v in sorted(s.rejected.items(), key=lambda kv: -kv[1]))}); "
              f"ground truth {s.groundtruth_calls} calls, {per:.1f} ms each")
    for p in removed:
        print(f"removed stale {p}")
    print(f"wrote {len(files)} files under {args.out} in {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
