"""`make bench`: every benchmark of the project, median and spread, on this machine.

Each bench's median, its 10th-90th percentile spread and the budget it must stay under
(if any); exit 1 if a median exceeds its budget.  The benchmarks: tools/bench/bench_*.py.

    python -m tools.bench                 # all
    python -m tools.bench render          # only benches whose name contains 'render'
"""
from __future__ import annotations

import sys

from tools.bench.core import discover, machine, run_bench


def main(argv: list[str]) -> int:
    from robot.config import load_config

    cfg = load_config(None)
    pattern = argv[0] if argv else ""
    print(f"machine: {machine()}")
    print(f"{'benchmark':44s} {'n':>5s} {'median ms':>10s} {'p10':>8s} {'p90':>8s} {'budget':>8s}")
    failed = []
    for mod in discover():
        for b in mod.benchmarks(cfg):
            if pattern not in b.name:
                continue
            if b.skip:
                print(f"{b.name:44s} SKIPPED: {b.skip}", flush=True)
                continue
            med, p10, p90 = run_bench(b)
            budget = f"{b.budget_ms:.1f}" if b.budget_ms is not None else "-"
            flag = ""
            if b.budget_ms is not None and med > b.budget_ms:
                flag = "  OVER BUDGET"
                failed.append(b.name)
            print(f"{b.name:44s} {b.n:5d} {med:10.2f} {p10:8.2f} {p90:8.2f} {budget:>8s}{flag}"
                  + (f"  ({b.note})" if b.note else ""), flush=True)
    if failed:
        print(f"over budget: {', '.join(failed)}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
