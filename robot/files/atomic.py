"""Writing a file crash-safely: a temporary name, flushed and fsynced, renamed, the folder fsynced.

Datasets (sequence files, manifests), model files and their sidecars are all written here,
so a crash leaves either the old file or the new one, never half of one; a leftover
``NAME.tmp`` is the only trace of a write that did not finish.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import BinaryIO, Callable


def _fsync_dir(path: Path) -> None:
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def sha256_file(path: str | Path) -> str:
    """The sha256 of a file's bytes, hex, read a megabyte at a time."""
    import hashlib

    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def write_atomic(path: str | Path, write: Callable[[BinaryIO], object]) -> Path:
    """Call ``write(fh)`` on ``NAME.tmp`` opened for binary writing, fsync it, rename it to ``path``
    (atomic) and fsync the folder, so that the rename survives a crash.  Returns ``path``."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as fh:
        write(fh)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)
    _fsync_dir(path.parent)
    return path
