"""The correction model of paper Sect. 2.2.2 fitted on our camera and written as a model file
(models/correction.yaml, format robot/modelfiles/correction.py); used by ``make models``
(tools/fm/make_models.py) and by ``python -m tools.perception.fit_correction --write``.

The data are the paper's kind: fully visible obstacles, distance uniform in [0.42, 4.0] m, bearing
uniform, rendered by the simulated camera and segmented by the robot's own perception
(tools/perception/matching.py ``collect``).  The far and near models of w-hat are fitted on the
segments' sub-pixel edges by default (``features: edges``, pta/segment.py ``edge_rows``): at range
a bounding box's whole rows cost w-hat 1.5-2 px rms, the edges 0.6 px.  They are fitted for the
distance's relative error (``WEIGHTING``, :func:`tools.perception.matching.fit_all`), and each
colour's factor (``color_scale``, :func:`color_scale`) on the same segments against their true widths.  Deterministic: one
Generator from ``seed``, and no date in the file, so the same seed and n give the same file byte
for byte.
"""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from pta.correct import correct
from robot.modelfiles.correction import CorrectionModel, save_correction
from tools.perception.matching import PAPER, collect, fit_all, paper_rms

SPLIT_Y = 135.0   # px: the paper's split between far (fully visible) and near (partly hidden by the chassis)
FEATURES = "edges"  # what make models fits w-hat on (robot/modelfiles/correction.py: bbox | edges)
WEIGHTING = "relative"  # what make models' least squares minimise: the relative error of w-hat (the distance's), not px
SCALE_MIN_N = 50    # segments of a colour needed for its factor (fewer: none, a factor 1)


def color_scale(c, model: CorrectionModel) -> tuple[tuple[str, float], ...]:
    """Each colour's factor on w~: the median of true width / w~ over its segments, over that median
    of every segment (so the colours together keep the paper's scale, the fit on measured w).

    c : :class:`tools.perception.matching.Collected` with ``color`` and ``w_true`` (fully visible
    obstacles, so w~ is the paper's average of w and w-hat).  A colour with fewer than SCALE_MIN_N
    segments gets none."""
    if c.color is None or c.w_true is None or not len(c.w):
        return ()
    y, h = c.features(model.features)
    w_t, _ = correct(c.w, h, y, model.far, model.near, model.y_from_w, model.split_y)
    ratio = c.w_true / w_t
    pooled = float(np.median(ratio))
    return tuple((str(col), round(float(np.median(ratio[c.color == col])) / pooled, 4))
                 for col in sorted(set(c.color.tolist())) if np.count_nonzero(c.color == col) >= SCALE_MIN_N)


def fitted_model(fits: dict, split_y: float = SPLIT_Y, features: str = "bbox") -> CorrectionModel:
    """A :class:`CorrectionModel` of :func:`tools.perception.matching.fit_all`'s fits; ValueError when a
    model could not be fitted (fewer than 4 segments on one side of the split)."""
    for key in ("far", "near", "y_from_w"):
        if not np.all(np.isfinite(fits[key][0])):
            raise ValueError(f"correction fit: {key}: only {fits[key][2]} segments, too few to fit "
                             f"(raise the number of obstacles)")
    r = lambda v: round(float(v), 6)  # noqa: E731 - short, keeps the file readable and stable
    return CorrectionModel(far=tuple(map(r, fits["far"][0])), near=tuple(map(r, fits["near"][0])),
                           y_from_w=tuple(map(r, fits["y_from_w"][0])), split_y=float(split_y),
                           features=features)


def fit_record(fits: dict, rms_paper: dict) -> dict:
    """R^2, n and the paper's own R^2 and rms on these segments, per model."""
    out = {}
    for key in ("far", "near", "y_from_w"):
        _, r2, n = fits[key]
        out[key] = {"r2": round(float(r2), 4), "n": int(n), "paper_r2": PAPER[key][-1],
                    "paper_formula_rms_px": round(float(rms_paper[key]), 3)}
    return out


def fit_correction_file(cfg, path: str | Path, n: int, seed: int, per_frame: int = 4, split_y: float = SPLIT_Y,
                        command: str = "", collected=None, features: str = FEATURES,
                        weighting: str = WEIGHTING) -> tuple[Path, CorrectionModel, dict]:
    """Render n obstacles (a Generator from ``seed``), fit the correction models (``weighting``:
    :func:`tools.perception.matching.fit_all`) and each colour's factor, write ``path``.

    collected : the :class:`tools.perception.matching.Collected` of exactly that rendering, when the
    caller has it already (fit_correction prints and plots the same data).
    features : the (y, h) w-hat is fitted on, ``edges`` (default) or ``bbox`` (the paper's).
    Returns (path written, model, fit record).  ValueError when a model cannot be fitted.
    """
    c = collected if collected is not None else collect(cfg, n, np.random.default_rng(seed), per_frame)
    fits = fit_all(c, split_y, features, weighting)
    model = fitted_model(fits, split_y, features)
    model = replace(model, color_scale=color_scale(c, model))
    fit = fit_record(fits, paper_rms(c, split_y))
    prov = {"source": "tools.perception.correction_fit", "command": command, "seed": int(seed), "n": int(n),
            "per_frame": int(per_frame), "segments_matched": int(len(c.w)), "obstacles_missed": int(c.n_missed),
            "camera": "robot/sim/omnicam.py (config camera.sim), segmented by robot/perception.py",
            "data": "fully visible obstacles, d uniform in [0.42, 4.0] m, bearing uniform (paper Sect. 2.2.2)",
            "weighting": {"px": "least squares in px (the paper)",
                          "relative": "least squares of the relative error (weights 1 / w^2)"}[weighting],
            "color_scale": "median true width / w~ of each colour over that of all",
            "features": {"bbox": "bounding-box y and h (the paper)",
                         "edges": "sub-pixel top and bottom edges (pta/segment.py edge_rows)"}[features]}
    header = ("Correction of the initial sensory state (paper Sect. 2.2.2) fitted on OUR camera (provenance.command:\n"
              "make models, or the same fit by tools.perception.fit_correction --write); the paper's coefficients\n"
              "(its camera) are in correction-paper.yaml. Format: robot/modelfiles/correction.py.")
    return save_correction(path, model, fit, prov, header), model, fit
