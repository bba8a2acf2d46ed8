"""Benchmark of the long-term internal simulation (pta/simulate.py, pta/simulate_fast.py), for `make bench`.

Against the targets of the simulation issue (this 2-core machine):
  * one classification run DET/FORWARD-CONTINUE/PARTIAL from a perceived initial state
    (perception excluded): the 60 experiment arrangements' start frames rendered (frame seed 0),
    perceived and corrected once in the untimed setup, one run each in turn with its own seed;
    target median <= 2 ms (the budget), p90 <= 10 ms;
  * the full experiment, 24 conditions x 600 runs (the 60 perceived states x 10 run seeds; the
    frames are perceived once here, the experiment renders one per repetition), timed once over
    all cores with joblib; target <= 60 s.  Needs the trained IM: without models/im.npz the line
    says so and is skipped;
  * the speed-up of the compiled runs over the scalar reference, side by side on the same runs;
  * the first call of the compiled code in a fresh interpreter: compiling into an empty
    NUMBA_CACHE_DIR, then loading that cache (each subprocess's whole time is the figure; the
    note splits it into imports and the first run call).

Without a trained IM the single-run lines use a hand-set IM of the real one's size (197 x 42
blob image, three modules): a run's cost depends on the IM's decisions only through the path
it takes, not on its coefficients' values.
"""
from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
BEST = "DET/FORWARD-CONTINUE/PARTIAL"


def stub_im():
    """A hand-set IM that turns away from obstacles ahead (pta.inverse.InverseModel of the real size)."""
    from pta.blob import BlobMapping
    from pta.inverse import InverseModel

    blob = BlobMapping(h_of_w=(-2.239, 0.6501, -0.001803))
    cols = np.arange(blob.blob_w) + 0.5 - blob.blob_w / 2
    beta = np.zeros((3, blob.blob_h, blob.blob_w))
    beta[0][:, np.abs(cols) < 30] = beta[1][:, np.abs(cols) < 30] = -1 / 200
    beta[2][:, (cols > 0) & (cols < 60)] = 1 / 400
    beta[2][:, (cols < 0) & (cols > -60)] = -1 / 400
    beta += np.random.default_rng(0).normal(0.0, 2e-5, beta.shape)  # no exact ties between moves
    means = np.zeros((3, blob.n_pixels))
    means[:2] = -40.0 / blob.n_pixels
    return InverseModel(means=means, betas=beta.reshape(3, -1), blob=blob, tactile_w=215.0)


def trained_im(cfg):
    """The trained IM, or None when models/im.npz is missing."""
    from robot.errors import BadInputError
    from robot.simulation import load_im_for

    try:
        return load_im_for(cfg)
    except BadInputError:
        return None


_STATES: dict[int, tuple] = {}


def _states(cfg) -> tuple[np.ndarray, ...]:
    """The corrected initial states of the experiment arrangements (frame seed 0), once per config object."""
    if id(cfg) in _STATES:
        return _STATES[id(cfg)][1]
    from robot.config import project_path
    from robot.perception import Perception
    from robot.simulation import perceive_start
    from tools.experiment.grid import arrangement_files

    perception = Perception(cfg)
    states = tuple(perceive_start(p, cfg, np.random.default_rng(0), perception).s0
                   for p in arrangement_files(project_path(cfg.simulate.arrangements)))
    _STATES[id(cfg)] = (cfg, states)
    return states


_STATES_14: dict[int, tuple] = {}
SEED_14, MIN_14 = 301, 8       # the 14-obstacle bench's first generator seed, and how many arrangements it runs


def _states_14(cfg) -> tuple[np.ndarray, ...]:
    """Perceived start states of 14 obstacles: the wide profile's arrangements of 14 (free colours, made in memory
    by tools.gen_arrangements from seed 301 on, seed by seed, until there are at least :data:`MIN_14`), frame
    seed 0."""
    if id(cfg) in _STATES_14:
        return _STATES_14[id(cfg)][1]
    from robot.perception import Perception
    from robot.simulation import perceive_start
    from tools.gen_arrangements import generate_all

    perception = Perception(cfg)
    states = []
    with tempfile.TemporaryDirectory(prefix="pta-bench-") as tmp:
        seed = SEED_14
        while len(states) < MIN_14:
            files, _ = generate_all(seed, profile="wide", colors="free", sets=("experiment",))
            for rel, text in sorted(files.items()):
                if text.count("color:") != 14:
                    continue
                path = Path(tmp) / f"{seed}-{Path(rel).name}"
                path.write_text(text, encoding="utf-8")
                states.append(perceive_start(path, cfg, np.random.default_rng(0), perception).s0)
            seed += 1
    _STATES_14[id(cfg)] = (cfg, tuple(states))
    return tuple(states)


def _one_run(sim, cfg, states_of=None):
    """fn of the single-run bench: each call one run, the perceived states in turn, a fresh seed each."""
    k = [0]

    def fn():
        states = (states_of or _states)(cfg)
        i = k[0]
        k[0] += 1
        return sim.run(states[i % len(states)], np.random.default_rng(i))
    return fn


def _grid_task(sim, states, cond, reps: int):
    s = sim.with_condition(cond)
    return sum(s.run(s0, np.random.default_rng([c, r])).fm_invocations
               for r in range(reps) for c, s0 in enumerate(states))


def _full_grid(sim, cfg, bench):
    from joblib import Parallel, delayed

    from pta.simulate import CONDITIONS

    def fn():
        states = _states(cfg)
        t0 = time.perf_counter()
        Parallel(n_jobs=-1)(delayed(_grid_task)(sim, states, c, 10) for c in CONDITIONS)
        bench.note = (f"{len(CONDITIONS)} x {10 * len(states)} runs, {os.cpu_count()} cores: "
                      f"{time.perf_counter() - t0:.1f} s [target <= 60 s]")
    return fn


def _side_by_side(sim, cfg, bench):
    import dataclasses

    def fn():
        states = _states(cfg)[::5]
        ref, fast = dataclasses.replace(sim, fast=False), dataclasses.replace(sim, fast=True)
        t = {}
        for name, s in (("reference", ref), ("fast", fast)):
            t0 = time.perf_counter()
            for i, s0 in enumerate(states):
                s.run(s0, np.random.default_rng(i))
            t[name] = (time.perf_counter() - t0) / len(states)
        bench.note = (f"{len(states)} runs {BEST}: reference {t['reference'] * 1e3:.1f} ms/run, fast "
                      f"{t['fast'] * 1e3:.2f} ms/run, speed-up {t['reference'] / t['fast']:.0f}x")
    return fn


_FIRST_CALL = r"""
import time
t0 = time.perf_counter()
import numpy as np
from robot.config import load_config
from robot.simulation import simulation_from_config
from tools.bench.bench_simulate import stub_im
sim = simulation_from_config(load_config(None), "{cond}", im=stub_im())
s0 = np.array([[60.0, -200.0, 103.0], [40.0, 30.0, 97.0], [120.0, 400.0, 120.0]])
t1 = time.perf_counter()
sim.run(s0, np.random.default_rng(0))
print(f"{{t1 - t0:.3f}} {{time.perf_counter() - t1:.3f}}")
"""


def _first_call(cache_dir: list, bench, label: str):
    def fn():
        env = dict(os.environ, NUMBA_CACHE_DIR=cache_dir[0])
        out = subprocess.run([sys.executable, "-c", _FIRST_CALL.format(cond=BEST)], cwd=ROOT, env=env,
                             capture_output=True, text=True, check=True).stdout.split()
        bench.note = f"{label}: imports {float(out[-2]):.2f} s, first run call {float(out[-1]):.3f} s"
    return fn


def benchmarks(cfg) -> list:
    """For ``make bench`` (tools/bench)."""
    from robot.simulation import simulation_from_config
    from tools.bench.core import Bench

    trained = trained_im(cfg)
    im = trained if trained is not None else stub_im()
    which = "trained IM" if trained is not None else "hand-set IM (no models/im.npz)"
    sim = simulation_from_config(cfg, BEST, im=im)
    one = Bench(f"simulate one run {BEST}", _one_run(sim, cfg), n=300, warmup=5, budget_ms=2.0,
                note=f"perceived states, {which}; target p90 <= 10 ms", setup=lambda: _states(cfg))
    one_14 = Bench(f"simulate one run {BEST}, 14 obstacles", _one_run(sim, cfg, _states_14), n=300, warmup=5,
                   budget_ms=2.0, note=f"wide arrangements of 14 (seeds {SEED_14} on, at least {MIN_14}), {which}; target p90 <= 10 ms",
                   setup=lambda: _states_14(cfg))
    grid = Bench("simulate experiment 24 x 600, all cores", None, n=1, warmup=0, budget_ms=60000.0,
                 skip="" if trained is not None else "models/im.npz not found: run make models (needs the trained IM)")
    grid.fn = _full_grid(sim, cfg, grid)
    grid.setup = lambda: _states(cfg)
    side = Bench("simulate speed-up fast vs scalar reference", None, n=1, warmup=0, note=which)
    side.fn = _side_by_side(sim, cfg, side)
    side.setup = lambda: _states(cfg)
    cache = [tempfile.mkdtemp(prefix="pta-numba-")]
    compile_ = Bench("simulate first call, empty numba cache", None, n=1, warmup=0)
    compile_.fn = _first_call(cache, compile_, "compiling")
    cached = Bench("simulate first call, numba cache filled", None, n=1, warmup=0)
    cached.fn = _first_call(cache, cached, "loading the cache")
    return [one, one_14, grid, side, compile_, cached]
