"""Benchmark of the IM's short-term search (pta/search.py, paper Sect. 3.3.2).

The IM collection runs one search per real movement step (paper: 4800), from a perceived
state of ~10 obstacles.  We time ``short_term_search`` on random perceived-like states of
10 obstacles (random arrangements around the robot, w from the distance, y from w) with the
configured FM and tactile threshold, and count the FM predictions it needs against the
3279 of enumerating the prefix tree of all 3^7 sequences (15309 sequence by sequence); for
scale, one enumeration as a single batched rollout of all 2187 sequences is timed too.

    python -m tools.bench.bench_search [--n 200] [--seed 0] [--area 1.5] [--model models/fm-paper.yaml]

Self-contained (``main``); ``benchmarks(cfg)`` gives the same timings to ``make bench``.
"""
from __future__ import annotations

import argparse
import itertools
import sys
import time
from typing import Callable

import numpy as np

from pta.forward import ForwardModel, GeometricFM, tactile
from pta.geometry import width_at, x_of_bearing
from pta.search import SearchCosts, short_term_search
from tools.bench.core import Bench

RADIUS_M = 0.2       # obstacle radius of the simulated world, m


def tree_predictions(depth: int) -> int:
    """States an enumeration of all 3^depth sequences predicts when prefixes are shared."""
    return sum(3 ** k for k in range(1, depth + 1))


def perceived_states(rng: np.random.Generator, fm: ForwardModel, n_states: int, n_obstacles: int = 10,
                     area_m: float = 1.5, min_d: float = 0.45) -> list[np.ndarray]:
    """Random arrangements of ``n_obstacles`` cylinders (RADIUS_M) within ``area_m`` of the robot,
    centres at least ``min_d`` from it and 2.5 R from each other, as (n_obstacles, 3) (w, x, y) px
    seen from a random heading (occlusion ignored, 1 px noise)."""
    p = fm.params
    w_off = p.w_offset if isinstance(p, GeometricFM) else 0.0
    out = []
    while len(out) < n_states:
        pts: list[np.ndarray] = []
        while len(pts) < n_obstacles:
            q = rng.uniform(-area_m, area_m, 2)
            if np.hypot(*q) >= min_d and all(np.hypot(*(q - o)) >= 2.5 * RADIUS_M for o in pts):
                pts.append(q)
        xy = np.array(pts)
        d = np.hypot(xy[:, 0], xy[:, 1])
        alpha = np.arctan2(xy[:, 1], xy[:, 0])
        w = width_at(d, RADIUS_M, p.pan_w, w_off) + rng.normal(0, 1.0, n_obstacles)
        y = (p.y_rel(w) if isinstance(p, GeometricFM) else 0.265 * w + 87.0) + rng.normal(0, 1.0, n_obstacles)
        out.append(np.stack([w, x_of_bearing(alpha, p.pan_w), y], -1))
    return out


def enumerate_batched(s0: np.ndarray, fm: ForwardModel, tactile_w: float, depth: int = 7) -> np.ndarray:
    """Brute force for comparison: which of all 3^depth sequences collide, as one rollout."""
    seqs = np.array(list(itertools.product((0, 1, 2), repeat=depth)), np.intp)   # (3^D, D)
    states = fm.rollout(np.broadcast_to(s0, (len(seqs),) + s0.shape), seqs.T)   # (D + 1, 3^D, n, 3)
    return tactile(states[1:], tactile_w).any(axis=0)


def _timed(fn: Callable[[], object], n: int) -> np.ndarray:
    ms = np.empty(n)
    for i in range(n):
        t0 = time.perf_counter()
        fn()
        ms[i] = (time.perf_counter() - t0) * 1e3
    return ms


def _spread(a) -> str:
    a = np.asarray(a, float)
    return f"median {np.median(a):.2f}  p10 {np.percentile(a, 10):.2f}  p90 {np.percentile(a, 90):.2f}  max {a.max():.2f}"


def run(fm: ForwardModel, tactile_w: float, n: int, seed: int, costs: SearchCosts = SearchCosts(),
        area_m: float = 1.5) -> dict:
    """Search every state once (timed) -> per-call ms, predictions, labels."""
    states = perceived_states(np.random.default_rng(seed), fm, n, area_m=area_m)
    ms, preds, labels, ms_fc, preds_fc, ties = [], [], [], [], [], 0
    for s in states:
        t0 = time.perf_counter()
        res = short_term_search(s, fm, tactile_w, costs)
        ms.append((time.perf_counter() - t0) * 1e3)
        preds.append(res.n_predictions)
        labels.append(res.first_move.letter if res.feasible else "-")
        t0 = time.perf_counter()
        res = short_term_search(s, fm, tactile_w, costs, first_costs=True)    # as collect-im searches
        ms_fc.append((time.perf_counter() - t0) * 1e3)
        preds_fc.append(res.n_predictions)
        ties += len(res.optimal_moves) > 1
    return {"states": states, "ms": np.array(ms), "predictions": np.array(preds), "labels": labels,
            "ms_first_costs": np.array(ms_fc), "predictions_first_costs": np.array(preds_fc), "ties": ties}


def main(argv: list[str] | None = None) -> int:
    from robot.config import load_config
    from robot.modelfiles.fm import forward_model_from_config, tactile_w_from_config

    ap = argparse.ArgumentParser(prog="python -m tools.bench.bench_search", description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=200, help="random states (calls), default 200")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--model", default=None, help="FM file (default: the config's forward.model)")
    ap.add_argument("--area", type=float, default=1.5,
                    help="obstacles within this many m of the robot (x and y), default 1.5: dense, mostly turns")
    ap.add_argument("--brute-n", type=int, default=20, help="states for the batched-enumeration timing")
    args = ap.parse_args(argv)
    from robot.collect.im import search_costs

    cfg = load_config(None)
    fm = forward_model_from_config(cfg, args.model)
    tw = tactile_w_from_config(cfg, args.model)
    costs = search_costs(cfg)                   # the costs, depth and tie-break collect-im searches with
    r = run(fm, tw, args.n, args.seed, costs, args.area)
    tree = tree_predictions(costs.depth)
    p = r["predictions"]
    counts = {k: r["labels"].count(k) for k in "FLR-"}
    print(f"FM {fm.kind}, correction {'on' if fm.correction else 'off'}, tactile_w {tw} px, tie-break {costs.tie_break}, "
          f"{args.n} states x 10 obstacles within {args.area} m, seed {args.seed}")
    print(f"search ms/call:       {_spread(r['ms'])}")
    print(f"FM predictions/call:  {_spread(p)}  mean {p.mean():.1f}")
    print(f"  enumeration: {tree} (prefix tree), {3 ** costs.depth * costs.depth} (per sequence); "
          f"saved {100 * (1 - p.mean() / tree):.1f} % of the tree's predictions on average")
    print(f"labels: F {counts['F']}  L {counts['L']}  R {counts['R']}  infeasible {counts['-']}")
    pf = r["predictions_first_costs"]
    print(f"with each first move's least cost (collect-im): ms/call {_spread(r['ms_first_costs'])}; "
          f"predictions mean {pf.mean():.1f}; {r['ties']} of {args.n} states have tied optimal first moves")
    bn = min(args.brute_n, args.n)
    if bn > 0:
        bf = np.concatenate([_timed(lambda s=s: enumerate_batched(s, fm, tw, costs.depth), 1)
                             for s in r["states"][:bn]])
        print(f"batched enumeration of all {3 ** costs.depth} sequences, ms/call ({bn} states): {_spread(bf)}")
    return 0


# --------------------------------------------------------------------------- make bench
def benchmarks(cfg) -> list:
    from robot.collect.im import search_costs
    from robot.modelfiles.fm import forward_model_from_config, tactile_w_from_config

    fm = forward_model_from_config(cfg)
    tw = tactile_w_from_config(cfg)
    costs = search_costs(cfg)
    states = perceived_states(np.random.default_rng(0), fm, 200)
    it = itertools.cycle(states)
    return [Bench("IM short-term search, 10 obstacles", lambda: short_term_search(next(it), fm, tw, costs), n=200,
                   note=f"random perceived-like states, one per call, tie-break {costs.tie_break}"),
            Bench("IM short-term search, each first move's cost", lambda: short_term_search(next(it), fm, tw, costs,
                                                                                          first_costs=True),
                  n=200, note="as collect-im searches")]


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
