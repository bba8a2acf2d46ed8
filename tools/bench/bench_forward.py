"""Benchmarks of the visual forward models and their fits.

Long-term simulation calls ``ForwardModel.predict`` once per simulated step for all
trials at once (paper Sect. 4: many trials of up to ~100 steps), so one call on
(100 trials x 12 obstacles) must stay far below a millisecond; the fits run offline.
"""
from __future__ import annotations

import numpy as np

from pta.forward import CorrectionStep, ForwardModel, GeometricFM, PaperFM
from pta.forward_fit import fit_geometric, fit_paper
from tools.bench import Bench


def _states(rng, shape):
    return np.stack([rng.uniform(20, 215, shape), rng.uniform(-785.5, 785.5, shape),
                     rng.uniform(88, 145, shape)], -1)


def benchmarks(cfg) -> list[Bench]:
    rng = np.random.default_rng(0)
    s = _states(rng, (100, 12))
    moves = rng.integers(0, 3, 100)
    paper = ForwardModel(PaperFM(), CorrectionStep())
    geo = ForwardModel(GeometricFM(), CorrectionStep())
    n = 13000                                                   # the paper's number of learning examples
    ex_s = _states(rng, (n,))
    ex_m = rng.choice(3, n, p=[0.5, 0.25, 0.25])
    ex_ds = GeometricFM().forward_delta(ex_s[:, 0], ex_s[:, 1], ex_s[:, 2]) + rng.normal(0, 1, (n, 3))
    ex_ds[ex_m == 1] = (0, 60, 0)
    ex_ds[ex_m == 2] = (0, -60, 0)
    wy = ex_s[:, [0, 2]]
    return [
        Bench("FM predict paper+corr, 100 trials x 12 obst", lambda: paper.predict(s, moves), n=200,
              budget_ms=1.0),
        Bench("FM predict geometric+corr, 100 x 12", lambda: geo.predict(s, moves), n=200, budget_ms=1.5),
        Bench("FM fit paper forms, 13000 examples", lambda: fit_paper(ex_s, ex_m, ex_ds), n=10),
        Bench("FM fit geometric, 13000 examples", lambda: fit_geometric(ex_s, ex_m, ex_ds, wy), n=5, warmup=1),
    ]
