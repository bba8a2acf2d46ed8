"""More IM training examples from the collected ones, each labelled by the dataset's own search.

The paper trains each module on the ~4800 states of its random walks (Sect. 3.3.2).  Two
transformations of a perceived state give states the robot could as well have perceived, and
the short-term search that labelled the dataset (the FM file, correction setting, tactile
threshold, costs and tie-break its manifest names, pta/search.py) labels them afresh:

* the mirror image, x -> -x (wrapped into [-pan_w / 2, pan_w / 2)): the arrangement seen in a
  mirror; its blob image is the original's flipped left to right, and with a left-right
  symmetric FM its label is the original's with L and R swapped (ours: 99.8 % of them; the
  search decides the others);
* a turn in place by a random angle within +-``turn_deg``, x -> x + K * angle (K = pan_w / 2 pi
  px per radian): the view from a slightly different heading (an omnidirectional camera turned
  in place sees the same panorama shifted).

A copy the search finds no collision-free sequence for is left out, as collect-im leaves out
such steps.  Only training examples are augmented; every accuracy is measured on perceived
frames alone.  Measured on the held-out set-ups of ``tools.gen_arrangements --seed 1`` (4729
frames never trained on; docs/method.md, 'Inverse model'): IM-DET agreed 88.6 % with the search without
augmentation, 89.7 % with mirror images, 90.4 % with mirror images and one turned copy of every
example and mirror image (7.5 deg), 90.3 % with two.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from pta import geometry
from robot.datasets.im import NO_LABEL
from tools.im.examples import Examples, IMDatasetError


def wrap_x(x: np.ndarray, pan_w: float) -> np.ndarray:
    """x px wrapped into [-pan_w / 2, pan_w / 2) by pta.geometry.wrap_x, values already inside left
    bit for bit as they are (so a mirror image of a mirror image is the original); NaN stays NaN."""
    half = pan_w / 2.0
    x = np.asarray(x, np.float64)
    return np.where((x >= -half) & (x < half), x, geometry.wrap_x(x, pan_w))


def mirrored(states: np.ndarray, pan_w: float) -> np.ndarray:
    """States (..., n, 3) (w, x, y) seen in a mirror: x -> -x, wrapped."""
    out = np.array(states, np.float64)
    out[..., 1] = wrap_x(-out[..., 1], pan_w)
    return out


def turned(states: np.ndarray, dx: np.ndarray, pan_w: float) -> np.ndarray:
    """States (N, n, 3) after turning in place so that every obstacle moves by dx (N,) px, wrapped."""
    out = np.array(states, np.float64)
    out[..., 1] = wrap_x(out[..., 1] + np.asarray(dx, np.float64)[:, None], pan_w)
    return out


@dataclass(frozen=True)
class Augmentation:
    """``im.augment_mirror``, ``im.augment_turns`` and ``im.augment_turn_deg`` (module docstring)."""

    mirror: bool = True
    turns: int = 1
    turn_deg: float = 7.5

    @property
    def active(self) -> bool:
        return self.mirror or self.turns > 0

    @classmethod
    def from_config(cls, cfg) -> "Augmentation":
        return cls(cfg.im.augment_mirror, cfg.im.augment_turns, cfg.im.augment_turn_deg)


Labeller = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]


def search_labeller(meta: dict, where: str, tactile_w: float, cfg=None) -> Labeller:
    """The dataset's own short-term search as a function of NaN-padded states (N, K, 3) ->
    (labels (N,) uint8, NO_LABEL where every sequence collides; optimal (N, 3) bool).

    meta : the dataset manifest's meta (collect-im writes fm_model, fm_sha256, fm_correction and
    search).  tactile_w : the threshold the training uses (:func:`tools.im.examples.dataset_tactile_w`).
    cfg : the config whose forward section gives the correction step's coefficients (default: the
    default config).  IMDatasetError, naming ``where``, when the meta lacks one of them or the FM
    file is no longer the one that labelled the dataset (its sha256 differs).
    """
    from pta.search import SearchCosts, label_many
    from robot.collect.im import file_sha256
    from robot.config import load_config, project_path
    from robot.modelfiles.fm import forward_model_from_config

    off = "; or set im.augment_mirror: false and im.augment_turns: 0"
    for key in ("fm_model", "fm_correction", "search"):
        if key not in meta:
            raise IMDatasetError(f"{where}: meta.{key}: missing (the augmentation relabels by the dataset's own "
                                 f"search){off}")
    search = dict(meta["search"]) if isinstance(meta["search"], dict) else None
    if search is None:
        raise IMDatasetError(f"{where}: meta.search: expected a mapping, got {meta['search']!r}")
    search.setdefault("tie_break", "prefix")        # datasets from before the tie-break was recorded
    try:
        costs = SearchCosts(**search)
    except (TypeError, ValueError) as err:
        raise IMDatasetError(f"{where}: meta.search: {err}") from err
    path = project_path(str(meta["fm_model"]))
    if not path.is_file():
        raise IMDatasetError(f"{where}: meta.fm_model: {path} does not exist{off}")
    if "fm_sha256" in meta and meta["fm_sha256"] != file_sha256(path):
        raise IMDatasetError(f"{where}: meta.fm_sha256: {path} has changed since the dataset was labelled "
                             f"(recollect with make collect-im{off})")
    fm = forward_model_from_config(cfg if cfg is not None else load_config(None), path,
                                   correction=bool(meta["fm_correction"]))
    tw = float(tactile_w)

    def label(states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        results = label_many((s[~np.isnan(s).any(axis=1)] for s in states), fm, tw, costs, first_costs=True)
        labels = np.array([NO_LABEL if r.first_move is None else int(r.first_move) for r in results], np.uint8)
        optimal = np.array([[m in r.optimal_moves for m in range(3)] for r in results], bool).reshape(-1, 3)
        return labels, optimal

    return label


def augmenter(cfg, meta: dict, where: str, tactile_w: float, seed: int, progress: bool = False):
    """The config's augmentation of a dataset's training examples as train_im and cv_im apply it:
    None when off, else a function Examples -> (examples, summary) that relabels with the dataset's
    own search (:func:`search_labeller`) and draws the turns from (seed, 1)."""
    aug = Augmentation.from_config(cfg)
    if not aug.active:
        return None
    label = search_labeller(meta, where, tactile_w, cfg)
    rng = np.random.default_rng([seed, 1])
    return lambda ex: augment(ex, label, aug, cfg.perception.pan_w, rng, progress)


def augment(ex: Examples, label: Labeller, aug: Augmentation, pan_w: float,
            rng: np.random.Generator, progress: bool = False) -> tuple[Examples, dict]:
    """``ex`` followed by its mirror images (``aug.mirror``), then ``aug.turns`` turned copies of
    every example so far, each labelled by ``label``; copies keep their originals' arrangement
    and sequence ids (so grouped cross-validation keeps them on their originals' side).  Returns
    the examples and a summary: copies added per kind, left out (no label), and how often a
    mirror image's label is the original's with L and R swapped."""
    from tqdm import tqdm

    parts, info = [ex], {}
    bar = tqdm(total=len(ex.labels) * ((2 if aug.mirror else 1) * (aug.turns + 1) - 1), desc="augment",
               unit="state", disable=not progress, leave=False)

    def relabel(kind: str, states: np.ndarray, src: Examples) -> tuple[Examples, np.ndarray]:
        labels, optimal = np.full(len(states), NO_LABEL, np.uint8), np.zeros((len(states), 3), bool)
        for a in range(0, len(states), 256):
            labels[a:a + 256], optimal[a:a + 256] = label(states[a:a + 256])
            bar.update(min(256, len(states) - a))
        keep = labels != NO_LABEL
        info[kind] = {"added": int(keep.sum()), "no_label": int((~keep).sum())}
        return Examples(states[keep], labels[keep].astype(src.labels.dtype), src.arrangement[keep],
                        src.sequence[keep], src.meta, 0, optimal[keep] if src.optimal is not None else None), keep

    try:
        if aug.mirror:
            m, keep = relabel("mirror", mirrored(ex.states, pan_w), ex)
            swapped = np.array([0, 2, 1])[np.asarray(ex.labels[keep], int)]
            info["mirror"]["swapped_label"] = float(np.mean(m.labels == swapped)) if len(m.labels) else None
            parts.append(m)
        if aug.turns > 0:
            base = concat(parts)
            px_per_rad = pan_w / (2.0 * math.pi)
            for t in range(aug.turns):
                dx = rng.uniform(-1.0, 1.0, len(base.labels)) * math.radians(aug.turn_deg) * px_per_rad
                parts.append(relabel(f"turn_{t + 1}", turned(base.states, dx, pan_w), base)[0])
    finally:
        bar.close()
    out = concat(parts)
    info["examples"] = {"collected": int(len(ex.labels)), "trained_on": int(len(out.labels))}
    return out, info


def concat(parts: list[Examples]) -> Examples:
    """The examples of ``parts`` one after the other (meta and n_unlabelled of the first)."""
    opt = None if any(p.optimal is None for p in parts) else np.concatenate([p.optimal for p in parts])
    return Examples(np.concatenate([p.states for p in parts]), np.concatenate([p.labels for p in parts]),
                    np.concatenate([p.arrangement for p in parts]), np.concatenate([p.sequence for p in parts]),
                    parts[0].meta, parts[0].n_unlabelled, opt)


__all__ = ["Augmentation", "augment", "augmenter", "concat", "mirrored", "search_labeller", "turned", "wrap_x"]
