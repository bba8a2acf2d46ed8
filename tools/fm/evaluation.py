"""The forward models' tests, the paper's 50-step test and a range test (the module docstring of
tools/fm/fm_eval.py tells them; used by it and by tools/fm/make_models.py)."""
from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pta.forward import CorrectionStep, ForwardModel, tactile, wrap_x
from pta.moves import Move
from tools.fm.camera import Camera

PAPER_50 = {False: {"x": 35.5, "y": 4.75, "w": 17.0}, True: {"x": 40.6, "y": 4.16, "w": 16.3}}
HORIZON = 50


# --------------------------------------------------------------------------- 50-step test
def fifty_step_pairs(sequences, horizon: int = HORIZON):
    """Start states, moves and real end states of every obstacle tracked for ``horizon`` steps
    from its first real state.  Returns s0 (P, 3), moves (horizon, P), s_end (P, 3)."""
    s0, mv, se = [], [], []
    for seq in sequences:
        st = seq.states()
        seen = ~np.isnan(st[..., 0])                     # (T+1, K)
        for k in range(seq.n_tracks):
            t_seen = np.flatnonzero(seen[:, k])
            if not len(t_seen):
                continue
            t0 = int(t_seen[0])
            if t0 + horizon > seq.n_steps or not seen[t0:t0 + horizon + 1, k].all():
                continue
            s0.append(st[t0, k])
            mv.append(seq.moves[t0:t0 + horizon])
            se.append(st[t0 + horizon, k])
    if not s0:
        return np.empty((0, 3)), np.empty((horizon, 0), np.uint8), np.empty((0, 3))
    return np.array(s0), np.array(mv).T, np.array(se)


def fifty_step_error(model: ForwardModel, s0: np.ndarray, moves: np.ndarray, s_end: np.ndarray) -> dict:
    """Mean absolute error (px) of x, y, w after iterating ``model`` over ``moves`` (T, P)."""
    if len(s0) == 0:
        return {"x": math.nan, "y": math.nan, "w": math.nan, "n": 0}
    pred = model.rollout(s0[:, None, :], moves)[-1, :, 0, :]
    err = np.abs(pred - s_end)
    err[:, 1] = np.abs(wrap_x(pred[:, 1] - s_end[:, 1], model.pan_w))
    return {"x": float(err[:, 1].mean()), "y": float(err[:, 2].mean()), "w": float(err[:, 0].mean()),
            "n": int(len(s0))}


# --------------------------------------------------------------------------- range test
@dataclass(frozen=True)
class RangeResult:
    distance_m: float
    steps: int | None          # forward steps until the tactile FM fires; None = never (within max_steps)
    steps_real: int            # what the real robot needs at the executed step
    monotone: bool             # w grew and y did not fall at every step before contact
    first_bad: int | None      # first step at which w shrank or y fell
    w_path: tuple[float, ...]  # w after each step (for plots)


def range_test(model: ForwardModel, cam: Camera, distances=(2.0, 3.0, 4.0), step_m: float = 0.077,
               w_max: float = 215.0, max_steps: int = 300) -> list[RangeResult]:
    """Drive straight at one obstacle in simulation; see the module docstring."""
    out = []
    d_contact = cam.distance_at_width(w_max)
    for d in distances:
        w, h, x, y = (float(v) for v in cam.segment(d, 0.0))
        s = np.array([[[w, x, y]]])
        ws, first_bad, steps = [], None, None
        for t in range(1, max_steps + 1):
            s2 = model.predict(s, Move.FORWARD)
            if first_bad is None and not (s2[0, 0, 0] > s[0, 0, 0] and s2[0, 0, 2] >= s[0, 0, 2]):
                first_bad = t
            s = s2
            ws.append(float(s[0, 0, 0]))
            if tactile(s, w_max)[0]:
                steps = t
                break
        steps_real = int(math.floor((d - d_contact) / step_m)) + 1
        out.append(RangeResult(d, steps, steps_real, first_bad is None and steps is not None, first_bad,
                               tuple(ws)))
    return out


# --------------------------------------------------------------------------- the report
def model_label(path: Path | None, model: ForwardModel) -> str:
    return f"{path.name} ({model.kind})" if path is not None else f"built-in {model.kind} (assumed)"


def default_models(root: Path) -> list[Path]:
    """models/fm-paper.yaml and whichever fitted models exist."""
    names = ("fm-paper.yaml", "fm.yaml", "fm-paperfit.yaml", "fm-geometric.yaml")
    return [root / "models" / n for n in names if (root / "models" / n).exists()]


def report(models: list[tuple[str, ForwardModel]], cam: Camera, correction: CorrectionStep, dataset=None,
           distances=(2.0, 3.0, 4.0), step_m: float = 0.077, w_max: float = 215.0,
           horizon: int = HORIZON, out=None) -> dict:
    """Print both tests for every model, with and without the correction step; return the figures."""
    out = out if out is not None else sys.stdout
    figures: dict = {"fifty_step": {}, "range": {}}
    if dataset is not None:
        s0, mv, se = fifty_step_pairs(dataset, horizon)
        print(f"{horizon}-step test on {dataset.path} ({len(dataset)} sequences, {len(s0)} obstacle tracks "
              f"of >= {horizon} steps): mean absolute error, px", file=out)
        print(f"  {'model':34s} {'correction':>10s} {'x':>7s} {'y':>7s} {'w':>7s}", file=out)
        for corr in (False, True):
            p = PAPER_50[corr]
            print(f"  {'paper (Sect. 3.2.1)':34s} {'on' if corr else 'off':>10s} {p['x']:7.2f} {p['y']:7.2f} "
                  f"{p['w']:7.2f}", file=out)
        for label, model in models:
            for corr in (False, True):
                e = fifty_step_error(model.with_correction(correction if corr else None), s0, mv, se)
                figures["fifty_step"][(label, corr)] = e
                print(f"  {label:34s} {'on' if corr else 'off':>10s} {e['x']:7.2f} {e['y']:7.2f} {e['w']:7.2f}",
                      file=out)
    d_c = cam.distance_at_width(w_max)
    print(f"range test: obstacle straight ahead, contact at w > {w_max:g} px (d = {d_c:.3f} m), "
          f"real robot at {step_m:.3f} m per step", file=out)
    print(f"  {'model':34s} {'correction':>10s} " + " ".join(f"{f'{d:g} m':>16s}" for d in distances), file=out)
    real = range_test(models[0][1], cam, distances, step_m, w_max)
    print(f"  {'real robot (geometry)':34s} {'':>10s} " + " ".join(f"{r.steps_real:>10d} steps" for r in real),
          file=out)
    for label, model in models:
        for corr in (False, True):
            res = range_test(model.with_correction(correction if corr else None), cam, distances, step_m, w_max)
            figures["range"][(label, corr)] = res
            cells = []
            for r in res:
                if r.steps is None:
                    cells.append(f"never (bad@{r.first_bad})" if r.first_bad else "never")
                else:
                    cells.append(f"{r.steps}" + ("" if r.monotone else f" bad@{r.first_bad}"))
            print(f"  {label:34s} {'on' if corr else 'off':>10s} " + " ".join(f"{c:>16s}" for c in cells), file=out)
    return figures
