"""The dataset loop every collection mode shares: seeded Generators per sequence, perceive, record.

A collection records sequences 0..n-1 into a robot.datasets.fm folder; those already complete
are skipped (the files are the truth), so a rerun resumes.  Sequence ``index`` draws from
Generators seeded by (seed, index) only, so a resumed collection records what an
uninterrupted one would.
"""
from __future__ import annotations

import sys
import threading
from typing import Callable

import numpy as np


def sequence_rngs(seed: int, index: int) -> tuple[np.random.Generator, ...]:
    """Three independent Generators of sequence ``index``: motor sequence, execution noise, camera noise."""
    return tuple(np.random.default_rng(s) for s in np.random.SeedSequence([int(seed), int(index)]).spawn(3))


def perceive(camera, perception, color_index: dict) -> tuple[np.ndarray, np.ndarray]:
    """One frame's raw segments (k, 4) (w, h, x, y) px (no correction) and their colour indices (k,)."""
    raw, _ = camera.read()
    segs = perception.segments(raw, camera.name)
    seg4 = np.stack([segs["w"], segs["h"], segs["x"], segs["y"]], axis=-1).astype(float).reshape(-1, 4)
    colors = np.array([color_index[str(c)] for c in segs["color"]], int)
    return seg4, colors


def odometry(robot) -> tuple[float, float, float]:
    """The driver's odometry (x mm, y mm, theta deg)."""
    s = robot.state
    return (s.x_mm, s.y_mm, s.theta_deg)


def record_all(writer, todo: list[int], n_total: int, record_one: Callable, desc: str,
               progress: bool = True, stop: threading.Event | None = None) -> tuple[int, bool]:
    """Record each sequence of ``todo`` with ``record_one(index, stop) -> (sequence or None, note)``
    and write it (robot.datasets.fm.DatasetWriter, crash-safe); a progress bar on stderr.

    Returns (sequences recorded, interrupted): ``record_one`` returns None when ``stop`` was set.
    """
    from tqdm import tqdm

    bar = tqdm(total=n_total, initial=n_total - len(todo), desc=desc, unit="seq", disable=not progress,
               file=sys.stderr, dynamic_ncols=True)
    collected = 0
    try:
        for index in todo:
            seq, note = record_one(index, stop)
            if seq is None:
                return collected, True
            writer.write(index, seq)
            collected += 1
            bar.set_postfix_str(note, refresh=False)
            bar.update(1)
    finally:
        bar.close()
    return collected, False
