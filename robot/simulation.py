"""The simulation edge: models and settings from the config, perceived start states, one run.

:func:`simulation_from_config` is the one place that builds what a simulation run needs
(visual FM, IM, task condition, corridor criterion, limits) from a :class:`robot.config.Config`;
``classify``, the experiment (tools/experiment) and the Fig. 7 picture use it (the supervisor is to).
:func:`perceive_start` renders an arrangement's start frame with the simulated camera and
perceives it (unfold, segment, correct: paper Sect. 2.2), giving the corrected initial state s0.
The maths is in :mod:`pta.simulate` (scalar reference) and :mod:`pta.simulate_fast` (its
compiled twin, the same runs).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from pta.forward import ForwardModel, GeometricFM
from pta.geometry import px_per_rad
from pta.simulate import (Condition, CorridorCriterion, IMType, Limits, RunResult, simulate_run)
from pta.simulate_settings import fields_of, split_values
from robot.errors import BadInputError

__all__ = ["Simulation", "parse_condition", "simulation_from_config", "criterion_from_config",
           "limits_from_config", "load_im_for", "perceive_start", "StartFrame", "dead_reckoning"]


def parse_condition(text: str) -> Condition:
    """'DET/FORWARD-CONTINUE/PARTIAL' -> Condition; BadInputError (one line) naming the bad part."""
    try:
        return Condition.parse(text)
    except ValueError as err:
        raise BadInputError(str(err)) from err


@dataclass(frozen=True)
class Simulation:
    """Everything one simulation run needs (paper Sect. 3.4).

    fm : the visual FM (with its correction step as configured); tactile FM = ``limits.w_max``.
    im : the IM (``qhat(s)``; an :class:`pta.inverse.InverseModel` runs compiled), None for IM-RANDOM.
    condition, criterion, limits : as :func:`pta.simulate.simulate_run` takes them.
    fast : run :func:`pta.simulate_fast.simulate_run_fast` (identical runs) instead of the reference.
    """

    fm: ForwardModel
    im: object | None
    condition: Condition
    criterion: CorridorCriterion
    limits: Limits
    fast: bool = True

    def run(self, s0, rng: np.random.Generator) -> RunResult:
        """One run from the corrected initial state s0 (n, 3) (w, x, y) px with the run's own generator."""
        if self.fast:
            from pta.simulate_fast import simulate_run_fast

            return simulate_run_fast(s0, self.fm, self.im, self.condition, rng, self.criterion, self.limits)
        return simulate_run(s0, self.fm, self.im, self.condition, rng, self.criterion, self.limits)

    def warm_up(self) -> None:
        """Compile the compiled run for this IM now (from numba's cache when it is there: milliseconds;
        after an update of the code: seconds), by one run on an empty state with its own generator."""
        if self.fast:
            self.run(np.zeros((0, 3)), np.random.default_rng(0))

    def with_condition(self, condition: Condition) -> "Simulation":
        """The same models and settings under another condition (an IM is needed unless RANDOM)."""
        if condition.im != IMType.RANDOM and self.im is None:
            raise BadInputError(f"condition {condition}: needs an IM, none loaded")
        return replace(self, condition=condition)

    def drawn_restarts(self) -> "Simulation":
        """The same without ``limits.partial_schedule``: every PARTIAL restart draws (used by the
        supervisor once the robot has entered: ``supervisor.schedule_inside``)."""
        return self if not self.limits.partial_schedule else replace(self, limits=replace(self.limits,
                                                                                           partial_schedule=()))


def dead_reckoning(cfg, fm: ForwardModel) -> tuple[float, float]:
    """(step_m, turn_deg) of one executed forward move and one rotation: the config's
    ``simulate.step_m`` / ``turn_deg`` if set, else from the FM file (forward step; the left
    rotation's dx / K, K = pan_w / 2 pi px per rad), else :class:`CorridorCriterion`'s defaults
    (the settings table's ``unset`` values)."""
    s = cfg.simulate
    default = CorridorCriterion()
    p = fm.params
    step = s.step_m if s.step_m is not None else (p.step_m if isinstance(p, GeometricFM) else default.step_m)
    if s.turn_deg is not None:
        turn = s.turn_deg
    else:
        turn = math.degrees(abs(float(p.left[1])) / px_per_rad(p.pan_w))  # dx = K * angle
    return float(step), float(turn)


def criterion_from_config(cfg, fm: ForwardModel) -> CorridorCriterion:
    """The corridor criterion of ``simulate`` (paper Sect. 3.4 plus the optional extras): every
    criterion key of the settings table, the dead reckoning resolved by :func:`dead_reckoning`."""
    kwargs, _ = split_values(fields_of(cfg.simulate))
    kwargs["step_m"], kwargs["turn_deg"] = dead_reckoning(cfg, fm)
    try:
        return CorridorCriterion(**kwargs)
    except ValueError as err:
        raise BadInputError(f"simulate: {err}") from err


def limits_from_config(cfg) -> Limits:
    """Trial and run sizes, the collision veto and the PARTIAL settings of ``simulate`` (every
    limits key of the settings table); the tactile threshold as every reader takes it
    (``forward.tactile_w``, else the FM file's ``tactile.w``: :func:`robot.modelfiles.fm.tactile_w_from_config`)."""
    from robot.modelfiles.fm import tactile_w_from_config

    _, kwargs = split_values(fields_of(cfg.simulate))
    try:
        return Limits(w_max=tactile_w_from_config(cfg), **kwargs)
    except ValueError as err:
        raise BadInputError(f"simulate: {err}") from err


def load_im_for(cfg):
    """The configured IM (``im.model``); a missing file is one line that says what to do."""
    from robot.config import project_path
    from robot.modelfiles.im import inverse_model_from_config

    path = project_path(cfg.im.model)
    if not path.is_file():
        shown = cfg.im.model if not Path(cfg.im.model).is_absolute() else str(path)
        raise BadInputError(f"{shown} not found: run make models")
    im, _ = inverse_model_from_config(cfg)
    return im


def simulation_from_config(cfg, condition: Condition | str | None = None, im=None,
                           need_im: bool | None = None) -> Simulation:
    """(fm, im, condition, criterion, limits) from a config: the one builder.

    condition : a Condition or its text (default ``simulate.condition``).
    im : an IM to use instead of the configured file (tests, tools).
    need_im : load the IM file even for IM-RANDOM (the experiment needs it for DET and PROB);
        default: only when the condition needs it.
    """
    from robot.modelfiles.fm import forward_model_from_config

    if condition is None:
        condition = cfg.simulate.condition
    if not isinstance(condition, Condition):
        condition = parse_condition(condition)
    fm = forward_model_from_config(cfg)
    if need_im is None:
        need_im = condition.im != IMType.RANDOM
    if im is None and need_im:
        im = load_im_for(cfg)
    return Simulation(fm=fm, im=im, condition=condition, criterion=criterion_from_config(cfg, fm),
                      limits=limits_from_config(cfg), fast=cfg.simulate.fast)


@dataclass(frozen=True)
class StartFrame:
    """A perceived start: the arrangement, its segments and the corrected initial state s0 (n, 3) px."""

    arrangement: object
    segments: np.ndarray
    s0: np.ndarray


def perceive_start(path: str | Path, cfg, rng: np.random.Generator, perception=None) -> StartFrame:
    """Render an arrangement's start frame (camera noise from ``rng``), perceive and correct it.

    The frame is its camera's first and ``perception`` (one kept across starts, or a new one) perceives it as its
    first (:meth:`robot.perception.Perception.restart`): a start depends on nothing perceived before it."""
    from robot.perception import Perception
    from robot.sim.arrangement import load_arrangement
    from robot.sim.omnicam import OmniCamera

    arr = load_arrangement(path, cfg.world)
    raw = OmniCamera.from_config(cfg).render(arr.obstacles, arr.robot, rng)
    if perception is None:
        perception = Perception(cfg)
    else:
        perception.restart()
    segs, s0 = perception.perceive(raw, str(path))
    return StartFrame(arr, segs, np.asarray(s0, np.float64).reshape(-1, 3))
