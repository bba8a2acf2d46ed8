"""Forward-model datasets: a folder of movement sequences, crash-safe and resumable.

Layout (docs/design.md "Datasets")::

    DIR/manifest.yaml        format, pan_w, colour names, collection parameters (meta),
                             and an index of the completed sequences
    DIR/seq-00000.npz        one file per movement sequence (plain arrays, no pickle)
    DIR/seq-00001.npz ...

Crash safety: a sequence is written to ``seq-NNNNN.npz.tmp``, flushed and fsynced,
then renamed to ``seq-NNNNN.npz`` (atomic), and the directory is fsynced.  **The files
are the truth**: a sequence is complete exactly when its final name exists; the
manifest's index is rewritten (also atomically) after every sequence but is only a
summary.  A crash therefore loses at most the sequence in progress; a leftover ``.tmp``
is ignored and removed when the dataset is reopened, and :meth:`DatasetWriter.pending`
gives the sequence numbers still to collect, so a rerun resumes after the last complete
sequence.

A sequence file holds (T moves, T + 1 perceptions, K obstacle tracks):

=============  ================  ========================================================
key            shape, dtype      meaning
=============  ================  ========================================================
moves          (T,) uint8        m_t, Move values, executed between perception t and t+1
tracks         (T+1, K, 4) f8    perceived segment (w, h, x, y) px of track k at step t,
                                 NaN where track k was not seen
colors         (K,) i1           colour of track k, index into the manifest's ``colors``
dropped        (T,) i4           ambiguous associations dropped between t and t+1
odom           (T+1, 3) f8       odometry (x_mm, y_mm, theta_deg) at each perception, NaN if unknown
true_pose      (T+1, 3) f8       ground-truth pose (x_m, y_m, theta_deg) (simulated world), NaN if unknown
info_keys      (n,) unicode      free-form description of the sequence (set-up, seed, ...)
info_values    (n,) unicode
version        () i4             sequence format version (1)
=============  ================  ========================================================

The association of obstacles between t and t+1 is the track index: a segment at t and
one at t+1 in the same column k are the same obstacle.  A segment that could not be
associated starts a new track.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pta.geometry import PAN_W, wrap_x
from robot.files.atomic import write_atomic
from robot.files.npzfile import read_npz
from robot.datasets.folder import (DatasetError, FolderWriter, LoadedSequences, complete_indices, dataset_folder,
                                   read_manifest, seq_name)

FORMAT = "pta-fm-dataset/1"
VERSION = 1
_KEYS = ("moves", "tracks", "colors", "dropped", "odom", "true_pose", "info_keys", "info_values", "version")


# --------------------------------------------------------------------------- one sequence
@dataclass(frozen=True)
class Sequence:
    """One recorded movement sequence (shapes in the module docstring)."""

    moves: np.ndarray
    tracks: np.ndarray
    colors: np.ndarray
    dropped: np.ndarray | None = None
    odom: np.ndarray | None = None
    true_pose: np.ndarray | None = None
    info: dict = field(default_factory=dict)

    def __post_init__(self):
        raw_moves = np.asarray(self.moves)
        if np.any(raw_moves > 2) or np.any(raw_moves < 0):   # before the cast: uint8 would wrap or overflow
            raise ValueError(f"moves: values must be 0, 1 or 2, got {np.unique(raw_moves).tolist()}")
        moves = raw_moves.astype(np.uint8).reshape(-1)
        t = len(moves)
        tracks = np.asarray(self.tracks, np.float64)
        if tracks.ndim == 2 and tracks.shape[0] == t + 1 and tracks.shape[1] == 0:
            tracks = tracks.reshape(t + 1, 0, 4)
        if tracks.ndim != 3 or tracks.shape[0] != t + 1 or tracks.shape[2] != 4:
            raise ValueError(f"tracks: expected shape ({t + 1}, K, 4) for {t} moves, got {tracks.shape}")
        k = tracks.shape[1]
        colors = np.asarray(self.colors).reshape(-1)
        if colors.shape != (k,):
            raise ValueError(f"colors: expected shape ({k},), got {colors.shape}")
        nan3 = np.full((t + 1, 3), np.nan)
        odom = nan3 if self.odom is None else np.asarray(self.odom, np.float64)
        pose = nan3.copy() if self.true_pose is None else np.asarray(self.true_pose, np.float64)
        for name, a in (("odom", odom), ("true_pose", pose)):
            if a.shape != (t + 1, 3):
                raise ValueError(f"{name}: expected shape ({t + 1}, 3), got {a.shape}")
        dropped = np.zeros(t, np.int32) if self.dropped is None else np.asarray(self.dropped, np.int32)
        if dropped.shape != (t,):
            raise ValueError(f"dropped: expected shape ({t},), got {dropped.shape}")
        # a track is observed completely or not at all at a step
        part = np.isnan(tracks).any(-1) & ~np.isnan(tracks).all(-1)
        if part.any():
            raise ValueError("tracks: a segment has some NaN and some finite fields")
        for name, v in (("moves", moves), ("tracks", tracks), ("colors", colors.astype(np.int8)),
                        ("odom", odom), ("true_pose", pose), ("dropped", dropped),
                        ("info", {str(a): str(b) for a, b in dict(self.info).items()})):
            object.__setattr__(self, name, v)

    @property
    def n_steps(self) -> int:
        """T, the number of moves."""
        return len(self.moves)

    @property
    def n_tracks(self) -> int:
        return self.tracks.shape[1]

    def states(self) -> np.ndarray:
        """(T+1, K, 3) sensory states s = (w, x, y) px, NaN where a track was not seen."""
        return self.tracks[..., [0, 2, 3]]

    def n_examples(self) -> int:
        """Learning examples in this sequence: tracks seen at both t and t+1."""
        seen = ~np.isnan(self.tracks[..., 0])
        return int(np.sum(seen[:-1] & seen[1:]))

    def arrays(self) -> dict[str, np.ndarray]:
        """The plain arrays stored in a sequence file."""
        keys = sorted(self.info)
        return {"moves": self.moves, "tracks": self.tracks, "colors": self.colors, "dropped": self.dropped,
                "odom": self.odom, "true_pose": self.true_pose,
                "info_keys": np.array(keys, dtype=np.str_),
                "info_values": np.array([self.info[k] for k in keys], dtype=np.str_),
                "version": np.array(VERSION, np.int32)}


class SequenceBuilder:
    """Collects a sequence step by step: ``observe`` (T+1 times) alternating with ``move`` (T times).

    Track ids are whatever the association hands out (non-negative ints, stable across
    steps for one obstacle); :meth:`build` turns them into the columns of ``tracks``.
    """

    def __init__(self, info: dict | None = None):
        self.info = dict(info or {})
        self._obs: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
        self._moves: list[int] = []
        self._dropped: list[int] = []
        self._odom: list[np.ndarray] = []
        self._pose: list[np.ndarray] = []

    def observe(self, segments, colors, track_ids, odom=None, true_pose=None) -> None:
        """One perception: segments (n, 4) (w, h, x, y) px, colors (n,) colour indices,
        track_ids (n,) ints; odom (x_mm, y_mm, theta_deg) and true_pose (x_m, y_m, theta_deg) if known."""
        if len(self._obs) != len(self._moves):
            raise ValueError("observe() twice without a move() in between")
        seg = np.asarray(segments, np.float64).reshape(-1, 4)
        col = np.asarray(colors, np.int64).reshape(-1)
        ids = np.asarray(track_ids, np.int64).reshape(-1)
        if not (len(seg) == len(col) == len(ids)):
            raise ValueError(f"segments, colors, track_ids differ in length: {len(seg)}, {len(col)}, {len(ids)}")
        if len(np.unique(ids)) != len(ids) or np.any(ids < 0):
            raise ValueError(f"track ids must be distinct and non-negative, got {ids.tolist()}")
        self._obs.append((seg, col, ids))
        self._odom.append(np.full(3, np.nan) if odom is None else np.asarray(odom, np.float64))
        self._pose.append(np.full(3, np.nan) if true_pose is None else np.asarray(true_pose, np.float64))

    def move(self, m: int, dropped: int = 0) -> None:
        """The move executed after the last perception; ``dropped`` = ambiguous matches dropped
        when associating the next perception with the last one."""
        if len(self._obs) != len(self._moves) + 1:
            raise ValueError("move() must follow an observe()")
        self._moves.append(int(m))
        self._dropped.append(int(dropped))

    @property
    def n_steps(self) -> int:
        return len(self._moves)

    def build(self) -> Sequence:
        if len(self._obs) != len(self._moves) + 1:
            raise ValueError("a sequence ends with a perception: call observe() after the last move()")
        all_ids = sorted({int(i) for _, _, ids in self._obs for i in ids})
        col_of = {tid: j for j, tid in enumerate(all_ids)}
        tracks = np.full((len(self._obs), len(all_ids), 4), np.nan)
        colors = np.full(len(all_ids), -1, np.int64)
        for t, (seg, col, ids) in enumerate(self._obs):
            for row, c, tid in zip(seg, col, ids):
                j = col_of[int(tid)]
                if colors[j] not in (-1, c):
                    raise ValueError(f"track {tid} changes colour ({colors[j]} -> {c}) at step {t}")
                colors[j] = c
                tracks[t, j] = row
        return Sequence(moves=np.array(self._moves, np.uint8), tracks=tracks, colors=colors,
                        dropped=np.array(self._dropped, np.int32), odom=np.array(self._odom),
                        true_pose=np.array(self._pose), info=self.info)


# --------------------------------------------------------------------------- files
def save_sequence(path: str | Path, seq: Sequence) -> Path:
    """Write one sequence file crash-safely (temporary name, fsync, rename)."""
    path = Path(path)
    return write_atomic(path, lambda fh: np.savez_compressed(fh, **seq.arrays()))


def load_sequence(path: str | Path) -> Sequence:
    """Read one sequence file (allow_pickle=False); anything wrong -> DatasetError naming the file."""
    path = Path(path)
    a = read_npz(path, _KEYS, "sequence file", "a sequence file", DatasetError)
    if int(a["version"]) != VERSION:
        raise DatasetError(f"{path}: version: {int(a['version'])} is not {VERSION}")
    kinds = {"moves": "ui", "tracks": "f", "colors": "i", "dropped": "i", "odom": "f", "true_pose": "f",
             "info_keys": "U", "info_values": "U"}
    for key, ok in kinds.items():
        if a[key].dtype.kind not in ok:
            raise DatasetError(f"{path}: {key}: dtype {a[key].dtype} (expected kind {ok})")
    if a["info_keys"].shape != a["info_values"].shape:
        raise DatasetError(f"{path}: info_values: shape {a['info_values'].shape} differs from info_keys")
    try:
        return Sequence(moves=a["moves"], tracks=a["tracks"], colors=a["colors"], dropped=a["dropped"],
                        odom=a["odom"], true_pose=a["true_pose"],
                        info=dict(zip(a["info_keys"].tolist(), a["info_values"].tolist())))
    except ValueError as err:
        raise DatasetError(f"{path}: {err}") from err


def _entry(index: int, seq: Sequence) -> dict:
    return {"index": index, "file": seq_name(index), "steps": seq.n_steps, "tracks": seq.n_tracks,
            "examples": seq.n_examples()}


# --------------------------------------------------------------------------- writing
class DatasetWriter(FolderWriter):
    """Create or resume a forward-model dataset folder (robot.datasets.folder.FolderWriter's rules)."""

    FORMAT = FORMAT
    HEADER = ("pta-robot forward-model dataset (robot/datasets/fm.py). The seq-*.npz files are the truth;\n"
              "'sequences' is an index rewritten after every completed sequence.\n")
    load = staticmethod(lambda path: load_sequence(path))
    entry = staticmethod(lambda index, seq: _entry(index, seq))


# --------------------------------------------------------------------------- reading
@dataclass(frozen=True)
class Dataset(LoadedSequences):
    """A loaded dataset: manifest fields and the complete sequences (by sequence number)."""

    path: Path
    pan_w: int
    colors: tuple[str, ...]
    meta: dict
    sequences: tuple[tuple[int, Sequence], ...]
    missing: tuple[int, ...] = ()  # listed in the manifest, file gone


def load_dataset(path: str | Path) -> Dataset:
    """Read a dataset folder; a corrupt sequence file -> DatasetError naming it."""
    path = dataset_folder(path)
    data = read_manifest(path, FORMAT)
    idx = complete_indices(path)
    seqs = tuple((i, load_sequence(path / seq_name(i))) for i in idx)
    listed = {e.get("index") for e in (data.get("sequences") or []) if isinstance(e, dict)}
    missing = tuple(sorted(i for i in listed if isinstance(i, int) and i not in set(idx)))
    return Dataset(path=path, pan_w=int(data["pan_w"]), colors=tuple(data["colors"]),
                   meta=dict(data.get("meta") or {}), sequences=seqs, missing=missing)


def _sequences(dataset) -> list[Sequence]:
    return list(dataset) if not isinstance(dataset, Sequence) else [dataset]


def learning_examples(dataset, pan_w: int | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """All learning examples [(s_t, m_t) -> ds] of a dataset (paper Sect. 3.2.1).

    dataset : a :class:`Dataset`, or an iterable of :class:`Sequence`.
    Returns s_t (N, 3) (w, x, y) px, m_t (N,) uint8, ds (N, 3) px with ds = s_{t+1} - s_t
    and dx wrapped into [-pan_w/2, pan_w/2), for every track seen at both t and t+1.
    """
    pan_w = int(pan_w if pan_w is not None else getattr(dataset, "pan_w", PAN_W))
    s_all, m_all, d_all = [], [], []
    for seq in _sequences(dataset):
        st = seq.states()
        a, b = st[:-1], st[1:]
        ok = ~np.isnan(a[..., 0]) & ~np.isnan(b[..., 0])
        ds = b - a
        ds[..., 1] = wrap_x(ds[..., 1], pan_w)
        m = np.broadcast_to(seq.moves[:, None], ok.shape)
        s_all.append(a[ok])
        m_all.append(m[ok])
        d_all.append(ds[ok])
    if not s_all:
        return np.empty((0, 3)), np.empty(0, np.uint8), np.empty((0, 3))
    return np.concatenate(s_all), np.concatenate(m_all).astype(np.uint8), np.concatenate(d_all)


def observed_segments(dataset) -> np.ndarray:
    """Every perceived segment of a dataset, (M, 4) (w, h, x, y) px (for static relations such as y(w))."""
    parts = [seq.tracks[~np.isnan(seq.tracks[..., 0])] for seq in _sequences(dataset)]
    return np.concatenate(parts) if parts else np.empty((0, 4))
