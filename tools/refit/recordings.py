"""The training data of ``refit``: the supervisor's recordings read, checked, associated and split by time.

A recording (robot/files/recording.py) holds one frame a cycle, the segments perceived in it and
the moves the cycle executed after it (``supervisor.steps_per_cycle``, 5 by default); the next
frame is the view after those moves.  A *transition* is such a pair of frames with every move
between them executed (``ok``) -- F, L, R, one or more -- and a *chain* is a run of transitions,
one frame after the other in one file.  A frame without moves, a failed move or a gap in the
frame numbers ends a chain.

Obstacles are associated from one frame to the next as collect-fm associates them
(pta.associate.associate, its gates and ambiguity rule), with the expected motion of a cycle's
several moves taken from the current FM: each obstacle at t is predicted through the cycle's
moves, then matched against the segments at t+1 as after a forward move (no further shift).  The
result is a track index per segment, as in an FM dataset (robot/datasets/fm.py).

Held out by time (:func:`split_by_time`): every frame of every recording is put on one time line
(its wall-clock stamp); the newest ``fraction`` of the frames is held out, and a chain that crosses
the cut is split there (the transition across it is in neither part).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pta.associate import associate
from robot.errors import BadInputError

LETTERS = {"F": 0, "L": 1, "R": 2}


@dataclass
class Chain:
    """Frames 0..T of one file, each after the previous one's moves.

    tracks (T+1, K, 4) (w, h, x, y) px, NaN where track k was not seen; colors (K,) colour
    indices; moves: T tuples of Move values (the moves between frame t and t+1); t_ns (T+1,)
    wall-clock stamps; frames (T+1,) frame numbers in the file; source: index of the recording.
    """

    tracks: np.ndarray
    colors: np.ndarray
    moves: list
    t_ns: np.ndarray
    frames: np.ndarray
    source: int

    @property
    def n_steps(self) -> int:
        return len(self.moves)

    def states(self) -> np.ndarray:
        """(T+1, K, 3) (w, x, y) px."""
        return self.tracks[..., [0, 2, 3]]

    def part(self, lo: int, hi: int) -> "Chain":
        """Frames lo..hi (inclusive) as a chain of their own."""
        return Chain(self.tracks[lo:hi + 1], self.colors, self.moves[lo:hi], self.t_ns[lo:hi + 1],
                     self.frames[lo:hi + 1], self.source)


@dataclass
class Loaded:
    """The recordings that could be read: provenance per file, chains, and every frame's raw segments."""

    files: list = field(default_factory=list)         # {"path", "sha256", "bytes", "frames", "cut_short"}
    refused: list = field(default_factory=list)       # {"path", "why"}
    chains: list = field(default_factory=list)        # Chain
    frames: list = field(default_factory=list)        # (source, number, t_ns, segments (n, 4) w h x y, colors (n,))
    recordings: list = field(default_factory=list)    # robot.files.recording.Recording, by source index


def sha256_of(path: Path) -> str:
    from robot.files.atomic import sha256_file

    return sha256_file(path)


def recording_paths(sources) -> list[Path]:
    """The files named, and the ``*.mcap`` of the folders named (a data folder: its ``record/``), in order;
    BadInputError when a source does not exist."""
    from robot.files.recording import recording_files

    out: list[Path] = []
    for src in sources:
        p = Path(src)
        if p.is_dir():
            folder = p / "record" if (p / "record").is_dir() and not list(p.glob("*.mcap")) else p
            out.extend(recording_files(folder))
        elif p.is_file():
            out.append(p)
        else:
            raise BadInputError(f"--from: {p}: no such file or folder")
    seen, uniq = set(), []
    for p in out:
        if p.resolve() not in seen:
            seen.add(p.resolve())
            uniq.append(p)
    return uniq


def _segments(frame, color_index: dict) -> tuple[np.ndarray, np.ndarray]:
    segs = (frame.segments or {}).get("segments") or []
    rows, cols = [], []
    for s in segs:
        c = color_index.get(str(s.get("color")))
        vals = [s.get(k) for k in ("w", "h", "x", "y")]
        if c is None or not all(isinstance(v, (int, float)) for v in vals):
            continue
        rows.append([float(v) for v in vals])
        cols.append(c)
    return np.array(rows, float).reshape(-1, 4), np.array(cols, int)


def _moves_of(frame) -> tuple[int, ...] | None:
    """The frame's executed moves as Move values, or None when one failed or is unknown."""
    out = []
    for m in sorted(frame.moves, key=lambda m: m.get("index", 0)):
        if not m.get("ok", False) or m.get("move") not in LETTERS:
            return None
        out.append(LETTERS[m["move"]])
    return tuple(out)


def chains_of(rec, source: int, color_index: dict, fm) -> tuple[list, list]:
    """The chains of one recording and its frames' segments (see the module docstring).

    fm : the current visual FM (pta.forward.ForwardModel, no correction step needed): the expected
    motion of a cycle's moves for the association."""
    frames = sorted((f for f in rec.frames if f.segments is not None), key=lambda f: f.number)
    seen = []
    chains = []
    run: list = []          # [(frame, segs, cols, moves to next)]

    def close():
        if len(run) >= 2:
            chains.append(_build(run, source, fm))
        run.clear()

    for i, f in enumerate(frames):
        segs, cols = _segments(f, color_index)
        seen.append((source, f.number, int(f.t_ns), segs, cols))
        if run and (run[-1][0].number + 1 != f.number or not run[-1][3]):
            close()
        run.append((f, segs, cols, _moves_of(f)))
        if run[-1][3] is None:              # a failed move: the next frame is not its clean outcome
            close()
    close()
    return chains, seen


def _build(run, source: int, fm) -> Chain:
    next_id = 0
    ids_all, prev = [], None
    for f, segs, cols, _ in run:
        ids = np.full(len(segs), -1, int)
        if prev is not None:
            p_segs, p_cols, p_ids, p_moves = prev
            pred = p_segs[:, [0, 2, 3]].copy()
            for m in p_moves:
                pred = fm.predict(pred, m) if len(pred) else pred
            match, _ = associate(pred, p_cols, segs[:, [0, 2, 3]], cols, 0)
            for i, j in enumerate(match):
                if j >= 0:
                    ids[j] = p_ids[i]
        for j in np.flatnonzero(ids < 0):
            ids[j] = next_id
            next_id += 1
        ids_all.append(ids)
        prev = (segs, cols, ids, run[len(ids_all) - 1][3] or ())
    tracks = np.full((len(run), next_id, 4), np.nan)
    colors = np.full(next_id, -1, int)
    for t, ((f, segs, cols, _), ids) in enumerate(zip(run, ids_all)):
        tracks[t, ids] = segs
        colors[ids] = cols
    return Chain(tracks, colors, [r[3] for r in run[:-1]], np.array([r[0].t_ns for r in run], np.int64),
                 np.array([r[0].number for r in run]), source)


def load_recordings(paths, colors, fm, warn=print, progress: bool = False) -> Loaded:
    """Read every recording; one that cannot be read is refused with one line (``warn``) naming it
    and why, and the rest go on.  Chains and frames of the readable ones (module docstring)."""
    from tqdm import tqdm

    from robot.files.recording import read_recording

    color_index = {c: i for i, c in enumerate(colors)}
    out = Loaded()
    for p in tqdm(paths, desc="refit: recordings", unit="file", disable=not progress, leave=False):
        try:
            rec = read_recording(p)
        except BadInputError as err:
            warn(f"refit: refused: {err}")
            out.refused.append({"path": str(p), "why": str(err)})
            continue
        source = len(out.recordings)
        if rec.cut_short:
            warn(f"refit: {p}: {rec.cut_short}")
        out.recordings.append(rec)
        chains, frames = chains_of(rec, source, color_index, fm)
        out.chains.extend(chains)
        out.frames.extend(frames)
        out.files.append({"path": str(p), "sha256": sha256_of(Path(p)), "bytes": Path(p).stat().st_size,
                          "frames": len(rec.frames), "transitions": sum(c.n_steps for c in chains),
                          "cut_short": rec.cut_short})
    return out


def time_cut(loaded: Loaded, fraction: float) -> int:
    """The wall-clock stamp (ns) from which frames are held out: the newest ``fraction`` of the frames."""
    t = np.sort(np.array([f[2] for f in loaded.frames], np.int64))
    if not len(t):
        return 0
    k = int(np.clip(np.floor((1.0 - fraction) * len(t)), 0, len(t) - 1))
    return int(t[k])


def split_by_time(chains, cut_ns: int) -> tuple[list, list]:
    """(train, held-out) chains: frames before ``cut_ns`` and from it on (a chain that crosses is split)."""
    train, held = [], []
    for c in chains:
        late = c.t_ns >= cut_ns
        if not late.any():
            train.append(c)
        elif late.all():
            held.append(c)
        else:
            k = int(np.argmax(late))
            if k >= 1:
                train.append(c.part(0, k - 1))
            if k <= c.n_steps - 1:
                held.append(c.part(k, c.n_steps))
    return [c for c in train if c.n_steps], [c for c in held if c.n_steps]


def block_length(horizon: int) -> int:
    """Start frames per bootstrap block at ``horizon``: 1 (transitions share no move) at 1, else 2 x horizon
    (windows of neighbouring start frames share moves; tools/refit/scores.py)."""
    return 1 if horizon <= 1 else 2 * horizon


def transitions(chains, horizon: int = 1):
    """Every track seen at frame t and t + ``horizon`` of a chain: (s0 (P, 3), moves [P tuples], s_end
    (P, 3), cluster (P,)): the cluster is the block of :func:`block_length` start frames of one chain."""
    s0, mv, se, cl = [], [], [], []
    for ci, c in enumerate(chains):
        st = c.states()
        seen = ~np.isnan(st[..., 0])
        for t in range(c.n_steps - horizon + 1):
            moves = tuple(m for step in c.moves[t:t + horizon] for m in step)
            if not moves:
                continue
            for k in np.flatnonzero(seen[t] & seen[t + horizon]):
                s0.append(st[t, k])
                se.append(st[t + horizon, k])
                mv.append(moves)
                cl.append(ci * 100000 + t // block_length(horizon))
    return (np.array(s0, float).reshape(-1, 3), mv, np.array(se, float).reshape(-1, 3), np.array(cl, int))
