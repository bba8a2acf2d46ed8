"""Benchmark of the inverse model's outputs, drawn vs spans (pta/inverse.py, pta/blob.py).

    python -m tools.bench.bench_im [--n 200] [--obstacles 12]

Long-term simulation calls ``InverseModel.qhat(s)`` once per simulated step for all its
trials, s (n_trials, n_obstacles, 3) -> (n_trials, 3).  Timed for one state and for a
batch of 64, each by the span path (``qhat``: circles' per-row runs against beta's row
prefix sums) and by drawing the 42 x 197 blob images then Eq. 4 (``qhat_drawn``).  Prints
the median and the 10th-90th percentile of ``--n`` calls after 3 untimed ones, in ms.
Also discovered by ``make bench`` (:func:`benchmarks`).
"""
from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from pta.blob import BlobMapping
from pta.inverse import InverseModel


def _setup(n_obstacles: int):
    rng = np.random.default_rng(0)
    blob = BlobMapping((-2.239, 0.6501, -0.001803))
    model = InverseModel(rng.uniform(0, 0.3, (3, blob.n_pixels)), rng.normal(0, 0.01, (3, blob.n_pixels)), blob,
                         215.0)
    w = rng.uniform(20, 215, (64, n_obstacles))
    s = np.stack([w, rng.uniform(-785.5, 785.5, w.shape), 84.6 + 0.328 * w], -1)
    return model, s


def cases(n_obstacles: int = 12):
    """(name, fn) pairs timed by :func:`main` and :func:`benchmarks`."""
    model, s = _setup(n_obstacles)
    one = s[:1]
    return [(f"IM qhat spans, 1 x {n_obstacles} obst", lambda: model.qhat(one)),
            (f"IM qhat drawn, 1 x {n_obstacles} obst", lambda: model.qhat_drawn(one)),
            (f"IM qhat spans, 64 x {n_obstacles} obst", lambda: model.qhat(s)),
            (f"IM qhat drawn, 64 x {n_obstacles} obst", lambda: model.qhat_drawn(s))]


def time_ms(fn, n: int, warmup: int = 3) -> tuple[float, float, float]:
    """Median, 10th and 90th percentile of n timed calls, ms."""
    for _ in range(warmup):
        fn()
    t = np.empty(n)
    for i in range(n):
        t0 = time.perf_counter()
        fn()
        t[i] = time.perf_counter() - t0
    ms = t * 1e3
    return float(np.median(ms)), float(np.percentile(ms, 10)), float(np.percentile(ms, 90))


def benchmarks(cfg) -> list:
    """For ``make bench`` (tools/bench)."""
    from tools.bench.core import Bench

    return [Bench(name, fn, n=100 if "spans" in name else 20) for name, fn in cases()]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tools.bench.bench_im", description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=200, help="timed calls per case")
    ap.add_argument("--obstacles", type=int, default=12, help="obstacles per state")
    args = ap.parse_args(argv)
    if args.n < 1 or args.obstacles < 1:
        print("error: --n and --obstacles must be at least 1", file=sys.stderr)
        return 2
    print(f"{'case':34s} {'median ms':>10s} {'p10':>8s} {'p90':>8s}")
    for name, fn in cases(args.obstacles):
        med, p10, p90 = time_ms(fn, args.n)
        print(f"{name:34s} {med:10.3f} {p10:8.3f} {p90:8.3f}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
