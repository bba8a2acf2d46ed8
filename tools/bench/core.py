"""`make bench`: every benchmark of the project, median and spread, on this machine.

Benchmarks live in modules ``tools/bench_*.py``; each defines ``benchmarks(cfg)`` that
returns a list of :class:`Bench`.  A bench's ``fn`` is timed ``n`` times after
``warmup`` untimed calls; we report the median, the 10th-90th percentile spread and the
budget it must stay under (if any), and exit 1 if a median exceeds its budget.

    python -m tools.bench                 # all
    python -m tools.bench render          # only benches whose name contains 'render'
"""
from __future__ import annotations

import importlib
import os
import pkgutil
import platform
import sys
import time
from dataclasses import dataclass
from typing import Callable

import numpy as np


@dataclass
class Bench:
    name: str
    fn: Callable[[], object]
    n: int = 50
    warmup: int = 3
    budget_ms: float | None = None
    note: str = ""


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}, numpy {np.__version__}"


def discover():
    import tools

    for info in sorted(pkgutil.iter_modules(tools.__path__), key=lambda m: m.name):
        if info.name.startswith("bench_"):
            yield importlib.import_module(f"tools.{info.name}")


def run_bench(b: Bench) -> tuple[float, float, float]:
    for _ in range(b.warmup):
        b.fn()
    times = np.empty(b.n)
    for i in range(b.n):
        t0 = time.perf_counter()
        b.fn()
        times[i] = time.perf_counter() - t0
    ms = times * 1e3
    return float(np.median(ms)), float(np.percentile(ms, 10)), float(np.percentile(ms, 90))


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
