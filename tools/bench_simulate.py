"""Benchmark of the long-term internal simulation (pta.simulate, pta.simulate_fast).

Prints, against the targets of the simulation issue (2-core machine):
  * one classification run DET/FORWARD-CONTINUE/PARTIAL (perception excluded): median and
    p10/p90 over the 60 experiment arrangements x 5 seeds; target <= 2 ms median, <= 10 ms p90;
  * the whole 24 conditions x 600 runs (60 arrangements x 10 repetitions), in this one
    process (the experiment runs it on both cores); target <= 60 s;
  * the speed-up of the compiled runs over the scalar reference, side by side on the same runs;
  * the first-call cost: compiling into an empty NUMBA_CACHE_DIR, then loading that cache,
    each in a fresh interpreter.

Initial states are the arrangements seen from the start pose through the camera geometry
(w from the distance, x from the bearing, y from the FM's Y(w); every obstacle visible),
a stand-in for perceived states.  The IM is a circle-span stub of the real IM's size
(197 x 42 px, three modules): its cost per call does not depend on the coefficients.

    .venv/bin/python -m tools.bench_simulate
"""
from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def stub_im():
    """A circle-span IM that turns away from obstacles ahead (cost stand-in for the real IM)."""
    from pta.simulate_fast import CircleSpanIM

    h, w = 42, 197
    cols = np.arange(w) + 0.5 - w / 2
    beta = np.zeros((3, h, w))
    beta[0][:, (cols > -25) & (cols < 35)] = -1 / 256     # forward-left: obstacle ahead -> left
    beta[1][:, (cols > -35) & (cols < 25)] = -1 / 256     # forward-right
    beta[2][:, (cols > 0) & (cols < 60)] = 1 / 512        # left-right: obstacle right -> left
    beta[2][:, (cols < 0) & (cols > -60)] = -1 / 512
    return CircleSpanIM(beta, [45 / 64, 45 / 64, 0.5])


def arrangement_states(fm):
    """(name, s0 (n, 3)) of every experiment arrangement, from the geometry (see the docstring)."""
    from pta.geometry import width_at, x_of_world
    from robot.yamlfile import read_yaml

    out = []
    for path in sorted((ROOT / "data" / "arrangements" / "experiment").glob("*.yaml")):
        a = read_yaml(path, "arrangement", ValueError)
        r = a["robot"]
        obs = np.array([[o["x"], o["y"]] for o in a["obstacles"]], np.float64)
        dx, dy = obs[:, 0] - r["x"], obs[:, 1] - r["y"]
        w = width_at(np.hypot(dx, dy), fm.params.radius_m, fm.pan_w, fm.params.w_offset)
        x = x_of_world(dx, dy, r["theta_deg"], fm.pan_w)
        y = fm.params.y_rel(w)
        out.append((path.stem, np.stack([w, x, y], axis=1)))
    return out


def _pct(a):
    a = np.asarray(a) * 1e3
    return f"median {np.median(a):.3f} ms, p10 {np.percentile(a, 10):.3f}, p90 {np.percentile(a, 90):.3f}"


_FIRST_CALL = r"""
import time, numpy as np
t0 = time.perf_counter()
from tools.bench_simulate import stub_im, arrangement_states, load_fm
from pta.simulate import Condition
from pta.simulate_fast import simulate_run_fast
fm = load_fm(); im = stub_im(); s0 = arrangement_states(fm)[0][1]
t1 = time.perf_counter()
simulate_run_fast(s0, fm, im, Condition.parse("DET/FORWARD-CONTINUE/PARTIAL"), np.random.default_rng(0))
t2 = time.perf_counter()
print(f"{t1 - t0:.3f} {t2 - t1:.3f}")
"""


def load_fm():
    from robot.models import load_model
    from pta.forward import ForwardModel

    params, _ = load_model(ROOT / "models" / "fm.yaml")
    return ForwardModel(params, None)


def first_call_cost() -> str:
    """Compile into an empty cache dir, then load the cache: seconds of the first run call."""
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        times = []
        for _ in range(2):
            out = subprocess.run([sys.executable, "-c", _FIRST_CALL], cwd=ROOT, env=env,
                                 capture_output=True, text=True, check=True).stdout.split()
            times.append(float(out[-1]))
    return f"first call: {times[0]:.2f} s compiling (empty cache), {times[1]:.3f} s with the cache"


def main() -> None:
    from pta.simulate import CONDITIONS, Condition, simulate_run
    from pta.simulate_fast import simulate_run_fast, spawn_generators

    print(first_call_cost())
    fm, im = load_fm(), stub_im()
    states = arrangement_states(fm)
    best = Condition.parse("DET/FORWARD-CONTINUE/PARTIAL")
    simulate_run_fast(states[0][1], fm, im, best, np.random.default_rng(0))   # load the compiled code

    times, fms, labels = [], [], []
    for seed in range(5):
        for i, (_, s0) in enumerate(states):
            rng = np.random.default_rng([seed, i])
            t0 = time.perf_counter()
            r = simulate_run_fast(s0, fm, im, best, rng)
            times.append(time.perf_counter() - t0)
            fms.append(r.fm_invocations)
            labels.append(r.corridor)
    print(f"one run {best} ({len(times)} runs, {np.mean(fms):.0f} FM invocations/run, "
          f"{np.mean(labels) * 100:.0f} % corridor): {_pct(times)}  [target: median <= 2 ms, p90 <= 10 ms]")

    ref_t, fast_t = [], []
    for i, (_, s0) in enumerate(states[::3]):
        for impl, acc in ((simulate_run, ref_t), (simulate_run_fast, fast_t)):
            rng = np.random.default_rng([99, i])
            t0 = time.perf_counter()
            impl(s0, fm, im, best, rng)
            acc.append(time.perf_counter() - t0)
    print(f"side by side on {len(ref_t)} runs {best}: reference {_pct(ref_t)}; fast {_pct(fast_t)}; "
          f"speed-up {np.sum(ref_t) / np.sum(fast_t):.0f}x (total), {np.median(ref_t) / np.median(fast_t):.0f}x (median)")

    t0 = time.perf_counter()
    per_cond = []
    for c, cond in enumerate(CONDITIONS):
        tc = time.perf_counter()
        rngs = spawn_generators([c], 10 * len(states))
        for rep in range(10):
            for i, (_, s0) in enumerate(states):
                simulate_run_fast(s0, fm, im, cond, rngs[rep * len(states) + i])
        per_cond.append((str(cond), time.perf_counter() - tc))
    total = time.perf_counter() - t0
    slow = max(per_cond, key=lambda p: p[1])
    print(f"24 x {10 * len(states)} runs in one process: {total:.1f} s  [target <= 60 s]; "
          f"slowest condition {slow[0]} {slow[1]:.1f} s")


if __name__ == "__main__":
    main()
