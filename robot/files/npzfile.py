"""Reading an ``.npz`` archive the one safe way: ``allow_pickle=False``, every failure as one line.

Dataset sequence files (robot/datasets/fm.py, robot/datasets/im.py) and IM files (robot/modelfiles/im.py)
come through here, so a missing, truncated, corrupt or pickled file is refused the same way
everywhere: the path, what the file was meant to be, and what is wrong with it.  Nothing is
ever unpickled: a pickle, or an archive holding an object array, is named as such.
"""
from __future__ import annotations

import zipfile
import zlib
from pathlib import Path
from typing import Iterable

import numpy as np

from robot.errors import BadInputError


def read_npz(path: str | Path, keys: Iterable[str], what: str, hint: str,
             error: type[BadInputError] = BadInputError, optional: Iterable[str] = ()) -> dict[str, np.ndarray]:
    """The arrays ``keys`` of the archive at ``path``, each as a plain numpy array, and those of
    ``optional`` that it holds.

    what : what the file was meant to be ("sequence file", "IM file"); hint : the guess
    given when an array is missing ("an IM file" -> "missing array (not an IM file?)").
    Raises ``error`` naming the file: not found, unreadable, not an .npz archive (a pickle,
    a single .npy array), a pickled (object) array, a missing array, corrupt or truncated.
    """
    path = Path(path)
    keys = tuple(keys)
    optional = tuple(optional)
    try:
        with open(path, "rb") as fh:
            head = fh.read(6)
    except FileNotFoundError as err:
        raise error(f"{path}: {what} not found") from err
    except OSError as err:
        raise error(f"{path}: cannot read {what} ({err})") from err
    if not head.startswith(b"PK"):
        kind = ("a pickle, which is never loaded" if head[:1] == b"\x80" else
                "a single .npy array" if head == b"\x93NUMPY" else f"starts with {head!r}")
        raise error(f"{path}: not an .npz archive ({kind})")
    try:
        with np.load(path, allow_pickle=False) as z:
            missing = [k for k in keys if k not in z.files]
            if missing:
                raise error(f"{path}: {missing[0]}: missing array (not {hint}?)")
            return {k: z[k] for k in keys + tuple(k for k in optional if k in z.files)}
    except error:
        raise
    except FileNotFoundError as err:
        raise error(f"{path}: {what} not found") from err
    except ValueError as err:
        if "pickle" in str(err).lower() or "object" in str(err).lower():
            raise error(f"{path}: holds a pickled (object) array; {what}s are plain arrays only") from err
        raise error(f"{path}: corrupt or unreadable {what} ({type(err).__name__}: {err})") from err
    except (zipfile.BadZipFile, zlib.error, OSError, EOFError, KeyError) as err:
        raise error(f"{path}: corrupt or truncated {what} ({type(err).__name__}: {err})") from err
