"""The benchmark harness of `make bench` (the command line is tools/bench/__main__.py).

Benchmarks live in modules ``tools/bench/bench_*.py``; each defines ``benchmarks(cfg)`` that
returns a list of :class:`Bench`.  A bench's ``fn`` is timed ``n`` times after
``warmup`` untimed calls (:func:`run_bench`): median and 10th-90th percentile spread, ms.
``setup`` (if any) runs once before, untimed; a bench with ``skip`` set is not run, and the
harness prints the reason instead of figures.  ``fn`` may rewrite ``note`` (printed after it ran).
"""
from __future__ import annotations

import importlib
import os
import pkgutil
import platform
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
    setup: Callable[[], object] | None = None
    skip: str = ""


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
    """The benchmark modules tools/bench/bench_*.py, by name."""
    import tools.bench

    for info in sorted(pkgutil.iter_modules(tools.bench.__path__), key=lambda m: m.name):
        if info.name.startswith("bench_"):
            yield importlib.import_module(f"tools.bench.{info.name}")


def run_bench(b: Bench) -> tuple[float, float, float]:
    if b.setup is not None:
        b.setup()
    for _ in range(b.warmup):
        b.fn()
    times = np.empty(b.n)
    for i in range(b.n):
        t0 = time.perf_counter()
        b.fn()
        times[i] = time.perf_counter() - t0
    ms = times * 1e3
    return float(np.median(ms)), float(np.percentile(ms, 10)), float(np.percentile(ms, 90))
