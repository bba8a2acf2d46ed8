"""Correction-model files (YAML): the coefficients of paper Sect. 2.2.2 for one camera.

The correction of the initial sensory state (pta/correct.py) uses two linear models of the
width from the vertical offset and the height, split at ``split_y``, and the line y(w) of
paper Eq. 1.  They were fitted on the paper's camera; they belong to the camera, not to the
method, so they live in a model file that ``make models`` fits on ours (models/correction.yaml,
the default) beside the paper's own (models/correction-paper.yaml).  Format::

    split_y: 135.0                   # far model for y <= split_y, near model above, px
    far: [2.12, 1.35, -197.6]        # w-hat = a y + b h + c, y <= split_y
    near: [3.53, -0.039, -291.4]     # w-hat = a y + b h + c, y > split_y
    y_from_w: [0.265, 87.0]          # y-tilde = a w-tilde + b (paper Eq. 1)
    features: bbox                   # optional, default bbox: the y and h w-hat reads (below)
    color_scale: {red: 1.0, ...}     # optional: w~ times its colour's factor (below); a colour not named: 1
    fit: {...}                       # optional: R^2, n, rms per model
    provenance: {...}                # optional: command, seed, n, ...

``features`` says which y and h the far and near models were fitted on, and so must be fed:
``bbox`` the segment's bounding box, whole rows (the paper); ``edges`` the sub-pixel top and
bottom edges that :func:`pta.segment.edge_rows` finds in the saturation, which
:meth:`robot.perception.Perception.perceive` measures when the model asks for them.

``color_scale`` is how much wider each colour's obstacles are, at one distance, than this camera
shows them against the colours together (``make models`` fits it on the same obstacles, against
their true widths: a paint of lower saturation loses more of its blurred rim to the segmentation's
threshold and looks narrower, so farther).  The paper has none: a file without it scales nothing.

Every error is a :class:`robot.modelfiles.fm.ModelFileError` whose one line names the file, the key
and the bad value.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from robot.modelfiles.fields import ModelFileError, keyed_numbers, mapping, num, plain_stats
from robot.files.yamlfile import read_yaml, write_yaml

_KEYS = {"split_y": None, "far": 3, "near": 3, "y_from_w": 2}
_TOP_KEYS = set(_KEYS) | {"features", "color_scale", "fit", "provenance"}
SCALE_RANGE = (0.5, 2.0)   # a colour factor outside this is no calibration of a paint but a broken file
FEATURES = ("bbox", "edges")


@dataclass(frozen=True)
class CorrectionModel:
    """The correction coefficients (paper Sect. 2.2.2), px.

    far, near : (a, b, c) of w-hat = a y + b h + c for y <= split_y and y > split_y.
    y_from_w : (a, b) of y-tilde = a w-tilde + b (paper Eq. 1).
    features : "bbox" (w-hat from the bounding box's y and h) or "edges" (from the sub-pixel
        edges, :func:`pta.segment.edge_rows`).
    color_scale : ((colour, factor), ...), w~ of a segment of that colour times the factor.
    """

    far: tuple[float, float, float]
    near: tuple[float, float, float]
    y_from_w: tuple[float, float]
    split_y: float = 135.0
    features: str = "bbox"
    touch_px: float | None = None
    merged_ratio: float | None = None
    pan_w: int = 1571
    color_scale: tuple[tuple[str, float], ...] = ()

    def scale_of(self, colors) -> np.ndarray | None:
        """(n,) factors of segments of these colours (1 for a colour not in ``color_scale``), or None
        when the model has no scale."""
        if not self.color_scale:
            return None
        k = dict(self.color_scale)
        return np.array([k.get(str(c), 1.0) for c in colors], np.float64)

    @property
    def needs_edges(self) -> bool:
        """Whether :meth:`corrected_state` needs the segments' sub-pixel edges."""
        return self.features == "edges"

    def corrected_state(self, segments: np.ndarray, edges: np.ndarray | None = None) -> np.ndarray:
        """(n, 3) corrected initial state (w~, x, y~) of (n,) SEGMENT_DTYPE segments, px; with
        ``touch_px`` set, segments cut by a nearer one are re-estimated (pta.correct.corrected_state).

        edges : (n, 2) sub-pixel (top, height) of the segments (pta.segment.edge_rows); required
        by an ``edges`` model (ValueError without), ignored by a ``bbox`` one.
        """
        from pta.correct import corrected_state

        if self.needs_edges and edges is None:
            raise ValueError("this correction model reads sub-pixel edges (features: edges): pass the "
                             "segments' edges (robot.perception.Perception.perceive measures them)")
        return corrected_state(segments, self.far, self.near, self.y_from_w, self.split_y, self.touch_px,
                               self.pan_w, edges if self.needs_edges else None, self.merged_ratio,
                               self.scale_of(segments["color"]) if self.color_scale else None)


def correction_from_dict(data: Any, source: str = "<correction>") -> tuple[CorrectionModel, dict]:
    """Validate a mapping (as yaml.safe_load gives it); returns (model, {"fit", "provenance"})."""
    if not isinstance(data, dict):
        raise ModelFileError(f"{source}: the top level must be a mapping, got {type(data).__name__}")
    unknown = sorted(set(map(str, data)) - _TOP_KEYS)
    if unknown:
        raise ModelFileError(f"{source}: {unknown[0]}: unknown key (known: {', '.join(sorted(_TOP_KEYS))})")
    kwargs = keyed_numbers(data, _KEYS, f"{source}: ")
    features = data.get("features", "bbox")
    if features not in FEATURES:
        raise ModelFileError(f"{source}: features: {features!r} is not one of {', '.join(FEATURES)}")
    kwargs["features"] = features
    if data.get("color_scale") is not None:
        kwargs["color_scale"] = _color_scale(data["color_scale"], f"{source}: color_scale")
    meta = {k: plain_stats(mapping(data.get(k) or {}, f"{source}: {k}"), f"{source}: {k}")
            for k in ("fit", "provenance")}
    return CorrectionModel(**kwargs), meta


def correction_to_dict(model: CorrectionModel, fit: dict | None = None, provenance: dict | None = None) -> dict:
    """The YAML mapping of ``model`` (inverse of :func:`correction_from_dict`)."""
    out: dict[str, Any] = {"split_y": float(model.split_y), "far": [float(v) for v in model.far],
                           "near": [float(v) for v in model.near], "y_from_w": [float(v) for v in model.y_from_w],
                           "features": model.features}
    if model.color_scale:
        out["color_scale"] = {c: float(k) for c, k in model.color_scale}
    if fit:
        out["fit"] = plain_stats(fit, "fit")
    if provenance:
        out["provenance"] = plain_stats(provenance, "provenance")
    return out


def _color_scale(v: Any, where: str) -> tuple[tuple[str, float], ...]:
    out = []
    for c, k in mapping(v, where).items():
        k = num(k, f"{where}: {c}")
        if not SCALE_RANGE[0] <= k <= SCALE_RANGE[1]:
            raise ModelFileError(f"{where}: {c}: {k:g} is outside {SCALE_RANGE[0]:g}..{SCALE_RANGE[1]:g}")
        out.append((str(c), k))
    return tuple(out)


def load_correction(path: str | Path) -> tuple[CorrectionModel, dict]:
    """Read a correction-model YAML file; returns (model, meta) as :func:`correction_from_dict`."""
    return correction_from_dict(read_yaml(path, "correction model file", ModelFileError), str(path))


def save_correction(path: str | Path, model: CorrectionModel, fit: dict | None = None,
                    provenance: dict | None = None, header: str = "") -> Path:
    """Write a correction-model YAML file atomically (temporary name, fsync, rename)."""
    return write_yaml(path, correction_to_dict(model, fit, provenance), header)


def correction_from_config(cfg) -> CorrectionModel:
    """The correction model the config names (``correction.model``, relative to the project root),
    with the config's rules for partly hidden segments (``correction.occlusion_touch_px``) and for
    merged ones (``correction.merged_ratio``)."""
    from robot.config import project_path

    model = load_correction(project_path(cfg.correction.model))[0]
    return replace(model, touch_px=cfg.correction.occlusion_touch_px, merged_ratio=cfg.correction.merged_ratio,
                   pan_w=cfg.perception.pan_w)


__all__ = ["CorrectionModel", "correction_from_dict", "correction_to_dict", "load_correction",
           "save_correction", "correction_from_config"]
