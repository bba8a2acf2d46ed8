"""A dataset folder: ``manifest.yaml`` and one ``seq-NNNNN.npz`` per sequence, crash-safe and resumable.

Both kinds of training dataset (robot/datasets/fm.py, robot/datasets/im.py) are such folders.
Each sequence file is written to a temporary name, flushed, then renamed: the files are the
truth, and the manifest's ``sequences`` is an index rebuilt from them whenever a collection
resumes.  A crash loses at most the sequence in progress (docs/design.md, "Files").
"""
from __future__ import annotations

import datetime as _dt
import re
from pathlib import Path
from typing import Any, Callable, Iterable

import numpy as np
import yaml

from pta.geometry import PAN_W
from robot.errors import BadInputError
from robot.files.atomic import write_atomic
from robot.files.yamlfile import plain, read_format, write_yaml

MANIFEST = "manifest.yaml"
SEQ_RE = re.compile(r"^seq-(\d{5})\.npz$")


class DatasetError(BadInputError):
    """A dataset folder, manifest or sequence file that cannot be used."""


def seq_name(index: int) -> str:
    return f"seq-{index:05d}.npz"


def read_manifest(path: Path, fmt: str) -> dict:
    """The manifest of dataset folder ``path``, checked: its ``format`` is ``fmt``, its pan_w, colours,
    meta and sequence index are of the right types (DatasetError naming the file otherwise)."""
    mpath = path / MANIFEST
    data = read_format(mpath, f"dataset manifest (is {path} a dataset folder?)", fmt, DatasetError)
    pan_w = data.get("pan_w")
    if isinstance(pan_w, bool) or not isinstance(pan_w, int) or pan_w < 2:
        raise DatasetError(f"{mpath}: pan_w: expected an integer >= 2, got {pan_w!r}")
    colors = data.get("colors")
    if not isinstance(colors, list) or not all(isinstance(c, str) for c in colors):
        raise DatasetError(f"{mpath}: colors: expected a list of colour names, got {colors!r}")
    if not isinstance(data.get("meta", {}), dict):
        raise DatasetError(f"{mpath}: meta: expected a mapping, got {data.get('meta')!r}")
    if not isinstance(data.get("sequences", []) or [], list):
        raise DatasetError(f"{mpath}: sequences: expected a list, got {data.get('sequences')!r}")
    return data


def complete_indices(path: Path) -> list[int]:
    """The sequence numbers whose file (``seq-NNNNN.npz``) is complete in ``path``, sorted: a file is
    there only once it was written whole (written to a temporary name, then renamed)."""
    out = []
    for p in path.iterdir():
        m = SEQ_RE.match(p.name)
        if m and p.is_file():
            out.append(int(m.group(1)))
    return sorted(out)


class FolderWriter:
    """Create a dataset folder, or reopen one to resume collecting into it.

    path : the folder.  colors : colour names (index = the value stored in ``colors``).
    meta : collection parameters (seed, planned sequences, set-ups, step...); when the
        folder exists, ``meta``, ``colors`` and ``pan_w`` must equal what its manifest
        says, else DatasetError (resuming with other parameters would mix two collections).

    Each kind of dataset (robot/datasets/fm.py, robot/datasets/im.py) subclasses it with its own
    ``FORMAT``, ``HEADER`` (the manifest's comment lines, without ``#``), ``load`` (a sequence
    file -> its object) and ``entry`` (its manifest line).
    """

    FORMAT: str
    HEADER: str
    load: Callable[[Path], Any]
    entry: Callable[[int, Any], dict]

    def __init__(self, path: str | Path, colors: Iterable[str], meta: dict | None = None, pan_w: int = PAN_W):
        self.path = Path(path)
        self.colors = [str(c) for c in colors]
        self.meta = plain(dict(meta or {}))
        self.pan_w = int(pan_w)
        if (self.path / MANIFEST).exists():
            data = read_manifest(self.path, self.FORMAT)
            mpath = self.path / MANIFEST
            for key, mine in (("colors", self.colors), ("pan_w", self.pan_w), ("meta", self._plain_meta())):
                if data.get(key, {} if key == "meta" else None) != mine:
                    raise DatasetError(f"{mpath}: {key}: {data.get(key)!r} differs from this collection's "
                                       f"{mine!r} (use a new output folder, or the same parameters to resume)")
            self.created = str(data.get("created", ""))
            for tmp in self.path.glob("seq-*.npz.tmp"):  # a sequence interrupted by a crash
                tmp.unlink()
            # the files are the truth: (re)build the index from them, checking each one
            self._index = {i: self.entry(i, self.load(self.path / seq_name(i)))
                           for i in complete_indices(self.path)}
            self._write_manifest()
        else:
            if self.path.exists() and any(self.path.iterdir()):
                raise DatasetError(f"{self.path}: folder exists, is not empty and has no {MANIFEST}")
            self.path.mkdir(parents=True, exist_ok=True)
            self.created = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
            self._index = {}
            self._write_manifest()

    def _plain_meta(self) -> dict:
        return yaml.safe_load(yaml.safe_dump(self.meta))  # as it round-trips through the manifest

    @property
    def completed(self) -> list[int]:
        """Sequence numbers whose file is complete (the files are the truth)."""
        return complete_indices(self.path)

    def pending(self, n: int) -> list[int]:
        """Sequence numbers in range(n) still to collect."""
        done = set(self.completed)
        return [i for i in range(n) if i not in done]

    def write(self, index: int, seq) -> Path:
        """Store sequence ``index`` crash-safely, then refresh the manifest's index."""
        if index < 0 or index > 99999:
            raise ValueError(f"sequence index out of range: {index}")
        if seq.colors.size and (seq.colors.min() < -1 or seq.colors.max() >= len(self.colors)):
            raise ValueError(f"colour index out of range for {self.colors}: {seq.colors.tolist()}")
        out = self.path / seq_name(index)
        write_atomic(out, lambda fh: np.savez_compressed(fh, **seq.arrays()))
        self._index[index] = self.entry(index, seq)
        self._write_manifest()
        return out

    def _write_manifest(self) -> None:
        index = [self._index[i] for i in sorted(self._index)]
        data = {"format": self.FORMAT, "created": self.created, "pan_w": self.pan_w, "colors": self.colors,
                "meta": self.meta, "sequences": index}
        write_yaml(self.path / MANIFEST, data, self.HEADER)


class LoadedSequences:
    """What a loaded dataset iterates over: its ``sequences`` ((number, sequence) pairs), in order."""

    sequences: tuple

    def __iter__(self):
        return iter(seq for _, seq in self.sequences)

    def __len__(self):
        return len(self.sequences)


def dataset_folder(path: str | Path) -> Path:
    """``path`` as a Path, or DatasetError when it is not a folder."""
    path = Path(path)
    if not path.is_dir():
        raise DatasetError(f"{path}: not a dataset folder")
    return path
