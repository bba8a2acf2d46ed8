"""The experiment's grid of runs (paper Sect. 4.2), parallel over cores or a Dask cluster.

A *task* is one arrangement: for each repetition its start frame is rendered with the
simulated camera (noise from that repetition's frame seed; with ``simulate.frames: once`` the
frame seed of repetition 0 for all), perceived and corrected ONCE, and
every requested condition runs from that same corrected s0 (so the conditions are compared
on the same frames; each repetition sees a fresh frame, paper Sect. 4.2: "the image of every
obstacle arrangement is presented 10 times").  Tasks run through joblib (``n_jobs``); under
``joblib.parallel_config(backend="dask")`` the same call runs on a Dask cluster.

Seeds (all 32-bit integers from ``numpy.random.SeedSequence``, recorded per run):
  frame_seed = SeedSequence([seed, arrangement index, repetition (0 if frames: once)]).generate_state(1)[0]
  run_seed   = SeedSequence([seed, arrangement index, repetition, condition index]).generate_state(1)[0]
with the condition index into :data:`pta.simulate.CONDITIONS` (so a subset of conditions
gives the same runs as the full grid).  ``python -m robot classify --world F --condition C
--seed run_seed --frame-seed frame_seed`` replays any run.
"""
from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pta.simulate import CONDITIONS, Condition

RECORD_FIELDS = ("arrangement", "truth", "repetition", "condition", "seed", "frame_seed", "label", "trials",
                 "fm_invocations", "im_invocations", "seconds", "n_obstacles", "obstacles", "sequence")


def derived_seed(*entropy: int) -> int:
    """A 32-bit seed from a tuple of non-negative integers (numpy.random.SeedSequence)."""
    return int(np.random.SeedSequence([int(e) for e in entropy]).generate_state(1)[0])


@dataclass(frozen=True)
class Task:
    """One arrangement's runs: its index (for seeds), file, repetitions and conditions."""

    index: int
    path: str
    repetitions: tuple[int, ...]
    conditions: tuple[Condition, ...]


def arrangement_files(folder: str | Path) -> list[Path]:
    """The arrangement files of a folder, sorted (their positions are the arrangement indices)."""
    from robot.errors import BadInputError

    folder = Path(folder)
    if not folder.is_dir():
        raise BadInputError(f"{folder}: arrangement folder not found")
    files = sorted(p for p in folder.iterdir() if p.suffix in (".yaml", ".yml"))
    if not files:
        raise BadInputError(f"{folder}: no arrangement (.yaml) files")
    return files


def obstacles_text(s0: np.ndarray) -> str:
    """The corrected initial state as compact JSON [[w, x, y], ...], px to 3 decimals."""
    return json.dumps([[round(float(v), 3) for v in row] for row in np.asarray(s0).reshape(-1, 3)],
                      separators=(",", ":"))


def run_task(task: Task, cfg, sim) -> list[dict]:
    """Every run of one task (see the module docstring): records as dicts of RECORD_FIELDS."""
    from robot.perception import Perception
    from robot.simulation import perceive_start

    perception = Perception(cfg)
    seed = cfg.simulate.seed
    sim.run(np.zeros((0, 3)), np.random.default_rng(0))   # load the compiled code outside `seconds`
    out = []
    for rep in task.repetitions:
        frame_seed = derived_seed(seed, task.index, rep if cfg.simulate.frames == "per_repetition" else 0)
        start = perceive_start(task.path, cfg, np.random.default_rng(frame_seed), perception)
        for cond in task.conditions:
            run_seed = derived_seed(seed, task.index, rep, CONDITIONS.index(cond))
            t0 = time.perf_counter()
            r = sim.with_condition(cond).run(start.s0, np.random.default_rng(run_seed))
            out.append({"arrangement": start.arrangement.name, "truth": start.arrangement.label or "",
                        "repetition": rep, "condition": str(cond), "seed": run_seed, "frame_seed": frame_seed,
                        "label": r.label, "trials": r.trials, "fm_invocations": r.fm_invocations,
                        "im_invocations": r.im_invocations, "seconds": time.perf_counter() - t0,
                        "n_obstacles": int(len(start.s0)), "obstacles": obstacles_text(start.s0),
                        "sequence": r.sequence})
    return out


def make_tasks(files: list[Path], repetitions: int, conditions) -> list[Task]:
    return [Task(i, str(p), tuple(range(repetitions)), tuple(conditions)) for i, p in enumerate(files)]


def run_grid(tasks: list[Task], cfg, sim, n_jobs: int = -1, progress: bool = True) -> list[dict]:
    """All tasks' records, in task order, through joblib (whatever backend is configured around the call)."""
    from joblib import Parallel, delayed
    from tqdm import tqdm

    runs = sum(len(t.repetitions) * len(t.conditions) for t in tasks)
    parallel = Parallel(n_jobs=n_jobs, return_as="generator")
    bar = tqdm(total=runs, unit="run", disable=not progress, dynamic_ncols=True)
    records: list[dict] = []
    try:
        for recs in parallel(delayed(run_task)(t, cfg, sim) for t in tasks):
            records.extend(recs)
            bar.update(len(recs))
    finally:
        bar.close()
    return records
