"""Inverse-model datasets: one file per start of the IM collection, crash-safe and resumable.

The folder follows robot/datasets/fm.py (``manifest.yaml`` with format ``pta-im-dataset/2``, one
``seq-NNNNN.npz`` per start, each written to a temporary name, fsynced, renamed; the files are
the truth, a rerun resumes after the last complete one) and is what tools/train_im.py reads.
The manifest's ``meta`` records what the labels depend on: ``tactile_w`` (px), ``fm_model``
(the FM file, relative to the project root), its sha256 and ``fm_correction``, the search's
costs and depth, and the walk's parameters.

A sequence file holds (T perceptions, each followed by one real move; K = most segments seen):

==============  ===============  ========================================================
key             shape, dtype     meaning
==============  ===============  ========================================================
states          (T, K, 3) f8     perceived s = (w, x, y) px, raw (no correction), NaN-padded
labels          (T,) u1          first move of the least-cost collision-free sequence
                                 (Move: 0 F, 1 L, 2 R); 255 = no label (every sequence collided)
cost            (T,) f8          its motor cost (inf when none)
first_costs     (T, 3) f8        least cost of a collision-free sequence starting with F, L, R
                                 (inf: none); the label is a move of least cost (which one: the
                                 search's tie-break, meta ``search.tie_break``; ``prefix`` when
                                 absent), the others of that cost are equally cheap optimal first moves
feasible        (T,) bool        some sequence was predicted to be collision-free
start_contact   (T,) bool        the tactile FM fired on the perceived state itself
best            (T,) unicode     the best sequence ('FFFFFLF'; '' when none)
n_predictions   (T,) i4          FM predictions the search made
heights         (T, K) f8        segment height h px (beside s, as the FM data keeps it), NaN-padded
colors          (T, K) i1        colour index into the manifest's ``colors``, -1 padding
moves           (T,) u1          the real move executed after perception t
odom            (T, 3) f8        odometry (x_mm, y_mm, theta_deg) at each perception
true_pose       (T, 3) f8        ground-truth pose (x_m, y_m, theta_deg) (simulated world), NaN if unknown
arrangement     () i4            set-up index (sorted file order)
start           () i4            viewing direction index within the set-up
info_keys       (n,) unicode     free-form description (set-up, seed, end, ...)
info_values     (n,) unicode
version         () i4            2
==============  ===============  ========================================================

Format 1 (``pta-im-dataset/1``, sequence version 1) had no ``first_costs``: such folders are
still read, with ``first_costs`` all NaN (unknown; :attr:`ImSequence.has_first_costs` False,
so tie-aware targets and scores cannot use them), but never resumed: a collection into one
is refused with one line saying to use a new folder.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pta.geometry import PAN_W
from robot.datasets.folder import (MANIFEST, DatasetError, FolderWriter, LoadedSequences, complete_indices,
                                   dataset_folder, read_manifest, seq_name)
from robot.files.npzfile import read_npz

FORMAT = "pta-im-dataset/2"
FORMATS_READ = ("pta-im-dataset/1", FORMAT)   # index = sequence file version - 1
VERSION = 2
NO_LABEL = 255
_PER_STEP = {"labels": "u", "cost": "f", "first_costs": "f", "feasible": "b", "start_contact": "b", "best": "U", "n_predictions": "i",
             "moves": "u"}
_KEYS = ("states", "heights", "colors", "odom", "true_pose", "arrangement", "start", "info_keys", "info_values",
         "version") + tuple(_PER_STEP)


def label_not_optimal(first_costs: np.ndarray, labels: np.ndarray) -> int | None:
    """The first step whose label is not a move of least cost (NO_LABEL exactly where every
    first cost is inf), or None.  Which least-cost move the label is depends on the search's
    tie-break, which the manifest records, so any of them is accepted here."""
    best = first_costs.min(axis=1)
    none = np.isinf(best)
    lab = np.asarray(labels)
    ok = np.where(none, lab == NO_LABEL, False)
    fine = ~none & (lab <= 2)
    ok[fine] = first_costs[np.flatnonzero(fine), lab[fine].astype(int)] == best[fine]
    return None if ok.all() else int(np.argmin(ok))


@dataclass(frozen=True)
class ImSequence:
    """The steps of one start (shapes in the module docstring)."""

    states: np.ndarray
    heights: np.ndarray
    colors: np.ndarray
    labels: np.ndarray
    cost: np.ndarray
    feasible: np.ndarray
    start_contact: np.ndarray
    best: np.ndarray
    n_predictions: np.ndarray
    moves: np.ndarray
    odom: np.ndarray
    true_pose: np.ndarray
    arrangement: int
    start: int
    info: dict = field(default_factory=dict)
    first_costs: np.ndarray | None = None     # (T, 3); None: unknown (format 1), stored as NaN

    def __post_init__(self):
        states = np.asarray(self.states, np.float64)
        if states.ndim != 3 or states.shape[2] != 3:
            raise ValueError(f"states: expected (T, K, 3), got {states.shape}")
        t, k = states.shape[:2]
        if self.first_costs is None:
            object.__setattr__(self, "first_costs", np.full((t, 3), np.nan))
        conv = {"heights": (np.float64, (t, k)), "colors": (np.int8, (t, k)), "labels": (np.uint8, (t,)),
                "cost": (np.float64, (t,)), "feasible": (np.bool_, (t,)), "start_contact": (np.bool_, (t,)),
                "best": (np.str_, (t,)), "n_predictions": (np.int32, (t,)), "moves": (np.uint8, (t,)),
                "odom": (np.float64, (t, 3)), "true_pose": (np.float64, (t, 3)),
                "first_costs": (np.float64, (t, 3))}
        object.__setattr__(self, "states", states)
        for name, (dtype, shape) in conv.items():
            a = np.asarray(getattr(self, name)).astype(dtype)
            if a.shape != shape:
                raise ValueError(f"{name}: expected shape {shape}, got {a.shape}")
            object.__setattr__(self, name, a)
        bad = (self.labels > 2) & (self.labels != NO_LABEL)
        if bad.any() or np.any(self.moves > 2):
            raise ValueError(f"labels/moves: values must be 0, 1, 2 (labels also {NO_LABEL})")
        if np.any((self.labels == NO_LABEL) == self.feasible):
            raise ValueError(f"labels: {NO_LABEL} exactly where no sequence is feasible")
        self._check_first_costs()
        seen = ~np.isnan(states[..., 0])
        if np.any(seen != (self.colors >= 0)):
            raise ValueError("colors: -1 exactly where a state row is padding")
        object.__setattr__(self, "arrangement", int(self.arrangement))
        object.__setattr__(self, "start", int(self.start))
        object.__setattr__(self, "info", {str(a): str(b) for a, b in dict(self.info).items()})

    def _check_first_costs(self) -> None:
        fc = self.first_costs
        known = ~np.isnan(fc).any(axis=1)
        if np.isnan(fc).any() and (known.any() or not np.all(np.isnan(fc))):
            raise ValueError("first_costs: NaN in some entries only (all NaN = unknown, else none)")
        if not known.any():
            return
        if np.any(fc < 0):
            raise ValueError("first_costs: negative")
        best = fc.min(axis=1)
        if np.any(best != self.cost):
            i = int(np.argmax(best != self.cost))
            raise ValueError(f"first_costs: step {i}: least {best[i]} is not the cost {self.cost[i]}")
        bad = label_not_optimal(fc, self.labels)
        if bad is not None:
            raise ValueError(f"first_costs: step {bad}: label {int(self.labels[bad])} is not a move of least cost "
                             f"{fc[bad].tolist()}")

    @property
    def has_first_costs(self) -> bool:
        """Whether each first move's least cost was recorded (format 2)."""
        return not bool(np.isnan(self.first_costs).any())

    def optimal(self) -> np.ndarray:
        """(T, 3) bool: the equally cheap optimal first moves of each step (none when no label);
        from the labels alone (one move each) when first_costs is unknown."""
        if self.has_first_costs:
            best = self.first_costs.min(axis=1, keepdims=True)
            return (self.first_costs == best) & np.isfinite(best)
        return (self.labels[:, None] == np.arange(3)) & (self.labels[:, None] != NO_LABEL)

    @property
    def n_steps(self) -> int:
        """T, perceptions (and labels) in this start."""
        return len(self.labels)

    def label_counts(self) -> dict:
        """{'F', 'L', 'R', 'none'}: labels of each kind."""
        c = np.bincount(self.labels[self.labels != NO_LABEL], minlength=3)
        return {"F": int(c[0]), "L": int(c[1]), "R": int(c[2]), "none": int(np.sum(self.labels == NO_LABEL))}

    def arrays(self) -> dict[str, np.ndarray]:
        """The plain arrays stored in a sequence file."""
        keys = sorted(self.info)
        out = {k: getattr(self, k) for k in ("states", "heights", "colors", "odom", "true_pose") + tuple(_PER_STEP)}
        out.update(arrangement=np.array(self.arrangement, np.int32), start=np.array(self.start, np.int32),
                   info_keys=np.array(keys, dtype=np.str_),
                   info_values=np.array([self.info[k] for k in keys], dtype=np.str_),
                   version=np.array(VERSION, np.int32))
        return out


def load_im_sequence(path: str | Path) -> ImSequence:
    """Read one IM sequence file (allow_pickle=False); anything wrong -> DatasetError naming the file."""
    path = Path(path)
    a = read_npz(path, tuple(k for k in _KEYS if k != "first_costs"), "sequence file", "an IM sequence file",
                 DatasetError, optional=("first_costs",))
    version = int(a["version"]) if a["version"].shape == () and a["version"].dtype.kind in "iu" else None
    if version not in (1, VERSION):
        raise DatasetError(f"{path}: version: {a['version']!r} is not 1 or {VERSION}")
    if (version == VERSION) != ("first_costs" in a):
        raise DatasetError(f"{path}: first_costs: " + ("missing in a version 2 file" if version == VERSION
                                                        else "in a version 1 file"))
    for key, kind in _PER_STEP.items():
        if key in a and a[key].dtype.kind != kind:
            raise DatasetError(f"{path}: {key}: dtype {a[key].dtype} (expected kind {kind})")
    try:
        return ImSequence(**{k: a[k] for k in _KEYS if k not in ("info_keys", "info_values", "version") and k in a},
                          info=dict(zip(a["info_keys"].tolist(), a["info_values"].tolist())))
    except (ValueError, TypeError) as err:
        raise DatasetError(f"{path}: {err}") from err


def _entry(index: int, seq: ImSequence) -> dict:
    return {"index": index, "file": seq_name(index), "arrangement": seq.arrangement, "start": seq.start,
            "steps": seq.n_steps, "labels": seq.label_counts()}


class ImDatasetWriter(FolderWriter):
    """Create or resume an IM dataset folder (robot.datasets.folder.FolderWriter's rules: meta must match)."""

    FORMAT = FORMAT
    HEADER = ("pta-robot inverse-model dataset (robot/datasets/im.py, collect-im). The seq-*.npz files are the\n"
              "truth; 'sequences' is an index rewritten after every completed start.\n")
    load = staticmethod(load_im_sequence)
    entry = staticmethod(_entry)

    def __init__(self, path, colors, meta=None, pan_w: int = PAN_W):
        fmt = _manifest_format(Path(path))
        if fmt is not None and fmt != FORMAT and fmt in FORMATS_READ:
            raise DatasetError(f"{Path(path) / MANIFEST}: format: {fmt!r} is an older IM dataset (no first_costs); "
                               f"it can be read and trained on but not resumed: collect into a new folder")
        super().__init__(path, colors, meta, pan_w)


@dataclass(frozen=True)
class ImDataset(LoadedSequences):
    """A loaded IM dataset: manifest fields and the complete sequences (by sequence number)."""

    path: Path
    colors: tuple[str, ...]
    meta: dict
    sequences: tuple[tuple[int, ImSequence], ...]


def load_im_dataset(path: str | Path) -> ImDataset:
    """Read an IM dataset folder; a corrupt file -> DatasetError naming it."""
    path = dataset_folder(path)
    fmt = _manifest_format(path)
    data = read_manifest(path, fmt if fmt in FORMATS_READ else FORMAT)
    seqs = tuple((i, load_im_sequence(path / seq_name(i))) for i in complete_indices(path))
    want = FORMATS_READ.index(data["format"]) + 1
    for i, seq in seqs:
        if (want == VERSION) != seq.has_first_costs:
            raise DatasetError(f"{path / seq_name(i)}: first_costs " + ("missing in a" if want == VERSION else "in a "
                               "format 1") + f" dataset ({data['format']})")
    return ImDataset(path=path, colors=tuple(data["colors"]), meta=dict(data.get("meta") or {}), sequences=seqs)


def _manifest_format(path: Path):
    """The ``format`` of ``path``'s manifest, None when there is none or it is not a mapping."""
    from robot.files.yamlfile import read_yaml

    mpath = path / MANIFEST
    if not mpath.is_file():
        return None
    data = read_yaml(mpath, "dataset manifest", DatasetError)
    return data.get("format") if isinstance(data, dict) else None


__all__ = ["FORMAT", "FORMATS_READ", "NO_LABEL", "MANIFEST", "ImSequence", "ImDatasetWriter", "ImDataset", "load_im_sequence",
           "load_im_dataset"]
