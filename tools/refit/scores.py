"""Never worse: the held-out scores of the current and the new models, and the rule that installs.

Each score is a per-example quantity on the held-out (newest) part of the recordings, for the
current and the new models on the same examples:

* ``fm_1`` and ``fm_5``: the visual FM's error one and five steps ahead, a *step* being one
  recorded cycle (the moves the supervisor executed between two frames), per tracked obstacle
  x / 35.5 + y / 4.75 + w / 17 (px, in units of the paper's 50-step errors, as make models
  ranks FMs), each FM with its correction step as its file says; lower is better.
* ``im``: the IM's agreement with the short-term search (IM-DET's move is the search's label)
  on each held-out frame with a label, each IM against the search with its own set's FM and
  tactile threshold; higher is better.
* ``correction_0-1m`` ... ``correction_3m+``: |w - w-hat| / w of the correction model on the held-out
  fully visible segments, in four bands of range (by the width an obstacle has at 1, 2 and 3 m): the
  relative error of w-hat is that of the distance it gives; lower is better.  A band, not one mean:
  the supervisor's recordings are mostly of obstacles within 2 m, and a correction fitted on them
  can be better on average and worse at 2-3 m, where dead ends' gaps are judged (docs/method.md).

**Beyond noise** (docs/method.md "Refit: better beyond noise"): the noise is measured by a paired
cluster bootstrap.  Examples that share a cause of error are drawn together: for the FM one step
ahead, the obstacles of one transition (they share its executed moves' noise; different
transitions' moves are drawn independently); five steps ahead, blocks of 10 consecutive start
frames of one chain (overlapping windows share moves: a moving-block bootstrap,
tools/refit/recordings.block_length); for the IM and the correction, one frame.  The clusters
are drawn with replacement (``B`` = 2000 times, a seeded Generator) and the improvement (current
minus new for errors, new minus current for the agreement), the mean over the drawn examples,
computed each time.  A score is *better* when the 2.5 % quantile of the improvement is above 0,
*worse* when the 97.5 % quantile is below 0, else *within noise*; fewer than
:data:`MIN_CLUSTERS` clusters: *unknown*.
The new set is installed when at least one score is better and none is worse; an unknown score
(too little held out for it) does not block, and does not count as better either.  The refitted
correction is taken only when it is better in every band (:func:`take_correction`); when it is not,
the set keeps the current correction (tools/refit/pipeline.py) and its bands take no part in the set's
decision.
"""
from __future__ import annotations

import numpy as np

B = 2000
LEVEL = 0.95
MIN_CLUSTERS = 3
CORRECTION_BANDS_M = ((0.0, 1.0), (1.0, 2.0), (2.0, 3.0), (3.0, None))   # range bands of the correction's score


def band_name(lo: float, hi: float | None) -> str:
    return f"correction_{lo:g}-{hi:g}m" if hi is not None else f"correction_{lo:g}m+"


CORRECTION_SCORES = tuple(band_name(lo, hi) for lo, hi in CORRECTION_BANDS_M)


def range_bands(w: np.ndarray, radius_m: float, pan_w: int) -> dict:
    """{score name: mask} of segments w px wide by the band of range their width puts them in: an obstacle of
    radius ``radius_m`` is wider than it would be at the band's far end, and no wider than at its near end."""
    from pta.geometry import width_at

    w = np.asarray(w, float)
    out = {}
    for lo, hi in CORRECTION_BANDS_M:
        band = np.ones(len(w), bool)
        if lo > 0:
            band &= w <= float(width_at(lo, radius_m, pan_w))
        if hi is not None:
            band &= w > float(width_at(hi, radius_m, pan_w))
        out[band_name(lo, hi)] = band
    return out
LOWER_IS_BETTER = {"fm_1": True, "fm_5": True, "im": False} | {k: True for k in CORRECTION_SCORES}


def relative_errors(pred: np.ndarray, truth: np.ndarray, pan_w: int) -> np.ndarray:
    """x / 35.5 + y / 4.75 + w / 17 per row of (P, 3) (w, x, y) px."""
    from pta.geometry import wrap_x
    from tools.fm.evaluation import PAPER_50

    p = PAPER_50[False]
    err = np.abs(pred - truth)
    err[:, 1] = np.abs(wrap_x(pred[:, 1] - truth[:, 1], pan_w))
    return err[:, 1] / p["x"] + err[:, 2] / p["y"] + err[:, 0] / p["w"]


def compare(current: np.ndarray, new: np.ndarray, clusters: np.ndarray, lower_is_better: bool,
            seed: int = 0, b: int = B) -> dict:
    """The paired cluster bootstrap of one score (module docstring): means, improvement, interval, verdict."""
    current, new, clusters = (np.asarray(a, float) for a in (current, new, clusters))
    ok = np.isfinite(current) & np.isfinite(new)
    current, new, clusters = current[ok], new[ok], clusters[ok].astype(int)
    out = {"n": int(len(current)), "clusters": int(len(np.unique(clusters))),
           "current": float(current.mean()) if len(current) else None,
           "new": float(new.mean()) if len(new) else None}
    if out["clusters"] < MIN_CLUSTERS:
        return out | {"improvement": None, "interval": None, "verdict": "unknown"}
    gain = (current - new) if lower_is_better else (new - current)
    ids, inv = np.unique(clusters, return_inverse=True)
    sums = np.bincount(inv, weights=gain)
    counts = np.bincount(inv).astype(float)
    rng = np.random.default_rng(seed)
    draw = rng.integers(0, len(ids), size=(b, len(ids)))
    boot = sums[draw].sum(1) / counts[draw].sum(1)
    lo, hi = np.quantile(boot, [(1 - LEVEL) / 2, (1 + LEVEL) / 2])
    verdict = "better" if lo > 0 else "worse" if hi < 0 else "within noise"
    return out | {"improvement": float(gain.mean()), "interval": [float(lo), float(hi)], "verdict": verdict}


def take_correction(scores: dict) -> tuple[bool, str]:
    """Take the refitted correction?  (yes/no, one line why): only when it is better beyond noise in every
    range band.  A calibration of the camera is replaced when the recordings show the camera changed, and
    then the current one is worse at every range; a band within noise, or with too little held out
    (unknown), keeps the current one: the recordings hold few obstacles beyond 2 m, and a correction
    fitted on them was better within 2 m and within noise beyond, where it cost dead ends
    (docs/method.md "Refit")."""
    v = {k: scores[k]["verdict"] for k in CORRECTION_SCORES if k in scores}
    if len(v) == len(CORRECTION_SCORES) and all(x == "better" for x in v.values()):
        return True, "better beyond noise in every range band"
    short = [f"{k.split('_')[1]} {x}" for k, x in v.items() if x != "better"] or ["no held-out score"]
    return False, f"not better beyond noise at every range ({', '.join(short)})"


def decide(scores: dict) -> tuple[bool, str]:
    """Install the new set?  (yes/no, one line why) by the module docstring's rule."""
    worse = [k for k, s in scores.items() if s["verdict"] == "worse"]
    better = [k for k, s in scores.items() if s["verdict"] == "better"]
    if worse:
        return False, f"not installed: worse beyond noise in {', '.join(worse)}"
    if not better:
        return False, "not installed: no held-out score better beyond noise"
    return True, f"better beyond noise in {', '.join(better)}, no score worse"
