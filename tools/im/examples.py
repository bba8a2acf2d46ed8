"""The IM training examples and agreement scores, shared by the IM tools (train_im, cv_im, make_im).

An IM dataset folder (tools/im/train_im.py's docstring gives the format; robot/datasets/im.py
writes it) read as labelled examples (:func:`load_examples`), each module's examples and
targets (:func:`module_targets`: ``im.targets`` labels or ties), and IM-DET's and each
module's agreement with the search, strict and with any equally cheap optimal first move
(:func:`agreement`, :func:`module_agreement`).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pta.inverse import PAIRS, decide_det
from robot.errors import BadInputError
from robot.datasets.folder import complete_indices, seq_name
from robot.datasets.im import NO_LABEL, label_not_optimal
from robot.files.npzfile import read_npz
from robot.files.yamlfile import read_yaml

FORMATS = ("pta-im-dataset/1", "pta-im-dataset/2")      # 2: with first_costs
TARGETS = ("labels", "ties")
COMPONENT_RULES = ("min-mse", "one-se")

class IMDatasetError(BadInputError):
    """An IM dataset folder, manifest or sequence file that cannot be used."""


# --------------------------------------------------------------------------- dataset
@dataclass(frozen=True)
class Examples:
    """Labelled IM examples: states (N, K, 3) px NaN-padded, labels (N,) Move values,
    arrangement (N,) and sequence (N,) group ids; meta: the manifest's meta; optimal (N, 3)
    bool, the equally cheap optimal first moves (format 2), or None (format 1: unknown)."""

    states: np.ndarray
    labels: np.ndarray
    arrangement: np.ndarray
    sequence: np.ndarray
    meta: dict
    n_unlabelled: int = 0
    optimal: np.ndarray | None = None

    def take(self, idx) -> "Examples":
        """The examples ``idx`` (a boolean mask or indices) picks, with the same meta."""
        return Examples(self.states[idx], self.labels[idx], self.arrangement[idx], self.sequence[idx], self.meta,
                        self.n_unlabelled, self.optimal[idx] if self.optimal is not None else None)

    def optimal_or_labels(self) -> np.ndarray:
        """(N, 3) bool: :attr:`optimal`, or the labels alone (one move each) when unknown."""
        return self.optimal if self.optimal is not None else self.labels[:, None] == np.arange(3)


def _load_sequence(path: Path, number: int, costs: bool) -> dict:
    a = read_npz(path, ("states", "labels") + (("first_costs",) if costs else ()), "sequence file",
                 "an IM sequence file", IMDatasetError, optional=("arrangement", "start"))
    s, lab = a["states"], a["labels"]
    if s.dtype.kind != "f" or s.ndim != 3 or s.shape[2] != 3:
        raise IMDatasetError(f"{path}: states: expected (T, K, 3) floats, got {s.dtype} {s.shape}")
    if lab.dtype != np.uint8 or lab.shape != (s.shape[0],):
        raise IMDatasetError(f"{path}: labels: expected ({s.shape[0]},) uint8, got {lab.dtype} {lab.shape}")
    bad = (lab > 2) & (lab != NO_LABEL)
    if bad.any():
        raise IMDatasetError(f"{path}: labels: {int(lab[bad][0])} is not 0, 1, 2 or {NO_LABEL} (step "
                             f"{int(np.argmax(bad))})")
    if np.isinf(s).any():
        raise IMDatasetError(f"{path}: states: infinite values")
    ids = {}
    for key, default in (("arrangement", number), ("start", 0)):
        v = a.get(key, np.array(default))
        if v.shape != () or v.dtype.kind not in "iu":
            raise IMDatasetError(f"{path}: {key}: expected one integer, got {v.dtype} {v.shape}")
        ids[key] = int(v)
    out = {"states": s.astype(np.float64), "labels": lab, **ids}
    if costs:
        fc = a["first_costs"]
        if fc.dtype.kind != "f" or fc.shape != (s.shape[0], 3) or np.isnan(fc).any() or (fc < 0).any():
            raise IMDatasetError(f"{path}: first_costs: expected ({s.shape[0]}, 3) costs >= 0 (inf: none), got "
                                 f"{fc.dtype} {fc.shape}" + (" with NaN or negative values" if fc.shape ==
                                                             (s.shape[0], 3) else ""))
        best = fc.min(axis=1)
        i = label_not_optimal(fc, lab)
        if i is not None:
            raise IMDatasetError(f"{path}: first_costs: step {i}: label {int(lab[i])} is not a move of least "
                                 f"cost {fc[i].tolist()}")
        out["optimal"] = (fc == best[:, None]) & np.isfinite(best)[:, None]
    return out


def load_examples(folder: str | Path) -> Examples:
    """The labelled examples of an IM dataset folder (format in the module docstring)."""
    folder = Path(folder)
    if not folder.is_dir():
        raise IMDatasetError(f"{folder}: not a dataset folder")
    mpath = folder / "manifest.yaml"
    data = read_yaml(mpath, f"dataset manifest (is {folder} an IM dataset folder?)", IMDatasetError)
    if not isinstance(data, dict) or data.get("format") not in FORMATS:
        got = data.get("format") if isinstance(data, dict) else type(data).__name__
        raise IMDatasetError(f"{mpath}: format: {got!r} is not one of {list(FORMATS)}")
    costs = data["format"] == FORMATS[1]
    meta = data.get("meta") or {}
    if not isinstance(meta, dict):
        raise IMDatasetError(f"{mpath}: meta: expected a mapping, got {meta!r}")
    files = [(i, folder / seq_name(i)) for i in complete_indices(folder)]
    if not files:
        raise IMDatasetError(f"{folder}: no seq-NNNNN.npz files")
    seqs = [_load_sequence(p, i, costs) for i, p in files]
    k = max(s["states"].shape[1] for s in seqs)
    states, labels, arr, seq, opt = [], [], [], [], []
    unlabelled = 0
    for (i, _), s in zip(files, seqs):
        keep = s["labels"] != NO_LABEL
        unlabelled += int(np.sum(~keep))
        st = np.full((int(keep.sum()), k, 3), np.nan)
        st[:, :s["states"].shape[1]] = s["states"][keep]
        states.append(st)
        labels.append(s["labels"][keep].astype(np.int64))
        arr.append(np.full(len(st), s["arrangement"]))
        seq.append(np.full(len(st), i))
        opt.append(s["optimal"][keep] if costs else None)
    return Examples(np.concatenate(states), np.concatenate(labels), np.concatenate(arr), np.concatenate(seq),
                    dict(meta), unlabelled, np.concatenate(opt) if costs else None)


def dataset_tactile_w(ex: Examples, cfg, where: str) -> float:
    """The threshold the dataset's labels were searched with: its meta's ``tactile_w``, else the
    config's (robot.modelfiles.fm.tactile_w_from_config); IMDatasetError naming ``where`` when not a positive number."""
    from robot.modelfiles.fm import tactile_w_from_config

    tw = ex.meta["tactile_w"] if "tactile_w" in ex.meta else tactile_w_from_config(cfg)
    if isinstance(tw, bool) or not isinstance(tw, (int, float)) or not tw > 0:
        raise IMDatasetError(f"{where}: meta.tactile_w: expected a positive number, got {tw!r}")
    return float(tw)


def module_targets(ex: Examples, m1: int, m2: int, targets: str = "labels") -> tuple[np.ndarray, np.ndarray]:
    """(sel (N,) bool, q (N,) float): module (m1, m2)'s examples and targets (module docstring, step 3)."""
    if targets == "labels":
        return np.isin(ex.labels, (m1, m2)), (ex.labels == m1).astype(np.float64)
    if targets != "ties":
        raise ValueError(f"targets: {targets!r} is not one of {list(TARGETS)}")
    if ex.optimal is None:
        raise ValueError("im.targets 'ties' needs each first move's least cost (an IM dataset of format "
                         "pta-im-dataset/2; this one is format 1): recollect, or set im.targets: labels")
    a, b = ex.optimal[:, m1], ex.optimal[:, m2]
    return a | b, np.where(a & b, 0.5, a.astype(np.float64))


def agreement(q: np.ndarray, labels: np.ndarray, optimal: np.ndarray | None) -> dict:
    """IM-DET's agreement with the search on examples with module outputs q (N, 3): ``accuracy``
    (its move is the label) and, when optimal (N, 3) is known, ``any_optimal`` (its move is one
    of the equally cheap optimal first moves) and ``ties`` (share of examples with several)."""
    d = decide_det(q)
    out = {"accuracy": float(np.mean(d == labels))}
    if optimal is not None:
        out["any_optimal"] = float(np.mean(optimal[np.arange(len(d)), d]))
        out["ties"] = float(np.mean(optimal.sum(axis=1) > 1))
    return out


def module_agreement(q: np.ndarray, labels: np.ndarray, optimal: np.ndarray | None, j: int) -> dict:
    """Module j's agreement: ``accuracy`` on the examples labelled m1 or m2 (q > 0.5 means m1) and,
    when optimal is known, ``any_optimal`` on those where m1 or m2 is optimal (its preferred move is)."""
    m1, m2 = PAIRS[j]
    sel = np.isin(labels, (m1, m2))
    out = {"examples": int(sel.sum()),
           "accuracy": float(np.mean((q[sel, j] > 0.5) == (labels[sel] == m1))) if sel.any() else None}
    if optimal is not None:
        sel = optimal[:, m1] | optimal[:, m2]
        pick = np.where(q[:, j] > 0.5, int(m1), int(m2))
        out["any_optimal_examples"] = int(sel.sum())
        out["any_optimal"] = float(np.mean(optimal[np.arange(len(pick)), pick][sel])) if sel.any() else None
    return out
