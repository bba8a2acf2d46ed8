"""(fm, im, condition, criterion, limits) for the supervisor's simulation runs -- PRIVATE, temporary.

Until the ``simulate:`` config section and its one builder (robot/simulation.py, branch
``experiment``) are on main, this builds the paper's defaults: the configured FM and IM, the
condition DET/FORWARD-CONTINUE/PARTIAL, the paper's corridor criterion and limits (tactile
threshold robot.models.tactile_w_from_config), with the supervisor's extra ``min_progress_m``.  To be
deleted in favour of that builder.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from pta.simulate import Condition, CorridorCriterion, Limits, RunResult


@dataclass(frozen=True)
class Simulation:
    fm: object
    im: object
    condition: Condition
    criterion: CorridorCriterion
    limits: Limits

    def run(self, s0, rng: np.random.Generator) -> RunResult:
        """One run from s0 (n, 3) (w, x, y) px, compiled (pta/simulate_fast.py)."""
        from pta.simulate_fast import simulate_run_fast

        return simulate_run_fast(s0, self.fm, self.im, self.condition, rng, self.criterion, self.limits)


def supervisor_simulation(cfg, im=None) -> Simulation:
    """The simulation the supervisor runs each cycle (``im``: an IM instead of ``im.model``)."""
    from robot.im_model import inverse_model_from_config
    from robot.models import forward_model_from_config, tactile_w_from_config

    fm = forward_model_from_config(cfg)
    if im is None:
        im, _ = inverse_model_from_config(cfg)
    crit = CorridorCriterion(step_m=_step_m(fm))
    if cfg.supervisor.min_progress_m is not None:
        crit = dataclasses.replace(crit, min_progress_m=cfg.supervisor.min_progress_m)
    return Simulation(fm, im, Condition(), crit, Limits(w_max=tactile_w_from_config(cfg)))


def _step_m(fm) -> float:
    step = getattr(fm.params, "step_m", None)
    return float(step) if step is not None else CorridorCriterion().step_m
