"""The fits of ``refit`` on recorded transitions (tools/refit/recordings.py), no ground truth.

* **Visual FM** (the geometric form, the one ``make models`` chooses for models/fm.yaml):
  Y(w) by :func:`pta.forward_fit.fit_y_of_w` on every recorded segment of the training part; then
  the executed step ``step_m``, the width offset ``w_offset`` (only from :data:`MIN_W_OFFSET` transitions
  with a forward move on: step and offset trade off along a narrow valley -- make models starts its
  fit from a grid for it -- and a few hundred transitions do not pin the offset, which is the
  camera's, so it stays as it was; docs/method.md "Refit") and, when the recordings hold at least
  :data:`MIN_TURNS` transitions with a turn of that side, the x shift of a left and a right turn,
  minimise the squared w and x errors of the FM's own rollout (:meth:`pta.forward.ForwardModel.rollout`,
  no correction step) through each transition's moves -- a cycle's several moves, where make models
  has one move per example; for one forward move this is the residual of
  :func:`pta.forward_fit.fit_geometric`.  Levenberg-Marquardt (pta.forward_fit) from the current
  model's values.  What the recordings cannot tell (a turn never made) stays as it was.
* **Tactile threshold** again through the camera geometry (tools/fm/tactile.py) from the new w_offset.
* **Correction** (paper Sect. 2.2.2): the frames decoded and segmented again (for the sub-pixel
  edges the ``edges`` models read; the split of merged segments off, as when make models fits
  it), the *fully visible* segments kept -- no nearer segment touching either side
  (:func:`pta.correct.occluded_sides`, 4 px) and a width within 25 % of the current model's w-hat
  (a merged pair is far wider) -- and the far, near and y(w) models fitted as make models fits
  them (tools/perception/matching.fit_all).
* **IM**: every training frame's raw state labelled by the short-term search with the new FM and
  threshold (pta.search, the costs of collect_im), the IM trained as make models trains it
  (tools/im/pls.py ``train``, with the config's augmentation, tools/im/augment.py: mirror images and
  turned copies labelled by the same search); the held-out part is the newest frames, so its own
  split of arrangements is off.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from pta.forward import ForwardModel, GeometricFM
from pta.forward_fit import levenberg_marquardt, fit_y_of_w

MIN_TURNS = 3            # transitions with a turn of one side before its x shift is refitted
MIN_W_OFFSET = 2000      # transitions with a forward move before the width offset is refitted too
FULLY_VISIBLE_PX = 4.0   # a nearer segment within this many columns of a side hides it
W_HAT_TOLERANCE = 0.25   # |w - w-hat| / w-hat beyond this: not one fully visible obstacle


def predict_through(fm: ForwardModel, s0: np.ndarray, moves: list) -> np.ndarray:
    """Each row of s0 (P, 3) predicted through its own move tuple (vectorised by length); (P, 3)."""
    s0 = np.asarray(s0, float).reshape(-1, 3)
    out = np.full_like(s0, np.nan)
    lengths = np.array([len(m) for m in moves], int)
    for k in np.unique(lengths):
        idx = np.flatnonzero(lengths == k)
        mv = np.array([moves[i] for i in idx], np.intp).T.reshape(k, len(idx))
        out[idx] = fm.rollout(s0[idx, None, :], mv)[-1, :, 0, :] if k else s0[idx]
    return out


def _turns(moves: list, side: int) -> int:
    return sum(side in m for m in moves)


def fit_fm(current: GeometricFM, s0, moves, s_end, wy) -> tuple[GeometricFM, dict]:
    """The geometric FM refitted on transitions (s0 (P, 3), moves [P tuples], s_end (P, 3)) and segments
    wy (M, 2) (w, y) (module docstring).  Returns (params, stats); ValueError when it cannot be fitted."""
    from pta.geometry import wrap_x

    if len(s0) < 4 or not any(0 in m for m in moves):
        raise ValueError(f"{len(s0)} associated transitions, {sum(0 in m for m in moves)} with a forward move: "
                         f"too few to fit the FM")
    y_of_w, ystats = fit_y_of_w(wy)
    free = ["step_m"] + (["w_offset"] if sum(0 in m for m in moves) >= MIN_W_OFFSET else [])
    if _turns(moves, 1) >= MIN_TURNS:
        free.append("left_dx")
    if _turns(moves, 2) >= MIN_TURNS:
        free.append("right_dx")
    base = dataclasses.replace(current, y_of_w=y_of_w)

    def params_of(p) -> GeometricFM:
        v = dict(zip(free, p))
        left, right = list(base.left), list(base.right)
        left[1], right[1] = v.get("left_dx", left[1]), v.get("right_dx", right[1])
        return dataclasses.replace(base, step_m=float(v["step_m"]), w_offset=float(v.get("w_offset", base.w_offset)),
                                   left=tuple(left), right=tuple(right))

    def residuals(p) -> np.ndarray:
        pred = predict_through(ForwardModel(params_of(p)), s0, moves)
        r = np.concatenate([pred[:, 0] - s_end[:, 0], wrap_x(pred[:, 1] - s_end[:, 1], base.pan_w)])
        return np.nan_to_num(r, nan=1e3)

    lo = {"step_m": 0.0, "w_offset": -10.0, "left_dx": 0.0, "right_dx": -200.0}
    hi = {"step_m": 0.5, "w_offset": 15.0, "left_dx": 200.0, "right_dx": 0.0}
    start = {"step_m": current.step_m, "w_offset": current.w_offset, "left_dx": current.left[1],
             "right_dx": current.right[1]}
    p0 = np.array([np.clip(start[k], lo[k], hi[k]) for k in free])
    p, cost = levenberg_marquardt(residuals, p0, np.array([lo[k] for k in free]), np.array([hi[k] for k in free]))
    params = params_of(p)
    stats = {"n_transitions": int(len(s0)), "n_moves": int(sum(len(m) for m in moves)),
             "n_with_forward": int(sum(0 in m for m in moves)), "n_with_left": _turns(moves, 1),
             "n_with_right": _turns(moves, 2), "refitted": free,
             "rms_w_x_px": float(np.sqrt(cost / (2 * len(s0)))), **ystats}
    at_edge = [k for k, v in zip(free, p) if np.isclose(v, lo[k]) or np.isclose(v, hi[k])]
    if at_edge:
        stats["warning"] = f"{', '.join(at_edge)} at the edge of its search range"
    return params, stats


# --------------------------------------------------------------------------- correction
def fully_visible(cfg, recordings, frames_of, current, progress: bool = False):
    """Segments of the frames ``frames_of`` ([(source, number)]) fully visible (module docstring):
    a tools.perception.matching.Collected (no truth: d and x_true NaN) and the frame index of each row."""
    from pta.correct import occluded_sides, w_hat
    from robot.perception import Perception
    from tools.perception.matching import Collected
    from tqdm import tqdm

    perception = Perception(cfg)
    perception.split = None          # as make models fits it: the split reads the model being fitted
    perception.shape = None
    pan_w = cfg.perception.pan_w
    rows, which = [], []
    for i, (src, number) in enumerate(tqdm(frames_of, desc="refit: correction frames", unit="frame",
                                           disable=not progress, leave=False)):
        rec = recordings[src]
        try:
            raw = rec.image(number)
        except Exception:       # noqa: BLE001 - a frame that does not decode is left out of this fit
            continue
        segs = perception.segments(raw, f"{rec.path} frame {number}")
        if not len(segs):
            continue
        edges = perception.edges(raw, segs)
        wh = w_hat(edges[:, 0], edges[:, 1], current.far, current.near, current.split_y) \
            if current.needs_edges else w_hat(segs["y"], segs["h"], current.far, current.near, current.split_y)
        hid_l, hid_r = occluded_sides(segs, pan_w, FULLY_VISIBLE_PX, wh)
        ok = ~hid_l & ~hid_r & np.isfinite(edges).all(1) & (np.abs(segs["w"] - wh) <= W_HAT_TOLERANCE * wh)
        for k in np.flatnonzero(ok):
            s = segs[k]
            rows.append((float(s["w"]), float(s["h"]), float(s["x"]), float(s["y"]), *map(float, edges[k])))
            which.append(i)
    a = np.array(rows, float).reshape(-1, 6)
    nan = np.full(len(a), np.nan)
    c = Collected(d=nan, x_true=nan, w=a[:, 0], h=a[:, 1], x=a[:, 2], y=a[:, 3], n_placed=0, n_missed=0,
                  n_extra=0, y_edge=a[:, 4], h_edge=a[:, 5])
    return c, np.array(which, int)


def fit_correction(collected, current):
    """The correction refitted on fully visible segments (tools.perception.correction_fit / matching);
    returns (CorrectionModel, fit record); ValueError when a model has too few segments.  The colour
    factors stay the current model's: recordings hold no true widths to fit them against."""
    from tools.perception.correction_fit import WEIGHTING, fit_record, fitted_model
    from tools.perception.matching import fit_all, paper_rms

    fits = fit_all(collected, current.split_y, current.features, WEIGHTING)
    model = dataclasses.replace(fitted_model(fits, current.split_y, current.features), color_scale=current.color_scale)
    return model, fit_record(fits, paper_rms(collected, current.split_y))


def w_hat_errors(model, collected) -> np.ndarray:
    """|w - w-hat| px of each collected segment under a correction model."""
    from pta.correct import w_hat

    y, h = collected.features(model.features)
    return np.abs(collected.w - w_hat(y, h, model.far, model.near, model.split_y))


# --------------------------------------------------------------------------- IM
def label_states(states, fm: ForwardModel, tactile_w: float, costs, progress: bool = False, desc: str = "labels"):
    """The short-term search's label (Move value, 255 none) and optimal first moves (N, 3) of each state."""
    from pta.search import short_term_search
    from robot.datasets.im import NO_LABEL
    from tqdm import tqdm

    labels = np.full(len(states), NO_LABEL, np.int64)
    optimal = np.zeros((len(states), 3), bool)
    for i, s in enumerate(tqdm(states, desc=f"refit: {desc}", unit="state", disable=not progress, leave=False)):
        res = short_term_search(s, fm, tactile_w, costs, first_costs=True)
        if res.first_move is not None:
            labels[i] = int(res.first_move)
            fc = np.array(res.first_costs, float)
            optimal[i] = (fc == fc.min()) & np.isfinite(fc)
    return labels, optimal


def padded(states: list) -> np.ndarray:
    k = max([len(s) for s in states] + [1])
    out = np.full((len(states), k, 3), np.nan)
    for i, s in enumerate(states):
        out[i, :len(s)] = s
    return out
