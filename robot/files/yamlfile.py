"""Reading a YAML file the one safe way: ``yaml.safe_load``, every failure as one line; writing one
atomically.

Config files, arrangements, model files and dataset manifests all come through here, so
a missing, unreadable or malformed file is reported the same way everywhere: the path, what
the file was meant to be, and for a syntax error the line and column.  Model files, their
sidecars and dataset manifests are written by :func:`write_yaml` (``yaml.safe_dump``, key
order kept, a comment header, crash-safe through robot/files/atomic.py).
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import yaml

from robot.files.atomic import write_atomic
from robot.errors import BadInputError


def read_yaml(path: str | Path, what: str, error: type[BadInputError] = BadInputError) -> Any:
    """The parsed content of ``path``; raises ``error`` naming the file as a ``what``."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError as err:
        raise error(f"{path}: {what} not found") from err
    except (OSError, UnicodeDecodeError) as err:
        raise error(f"{path}: cannot read {what} ({err})") from err
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        at = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        raise error(f"{path}: not valid YAML{at}: {getattr(err, 'problem', err)}") from err


def read_format(path: str | Path, what: str, fmt: str, error: type[BadInputError] = BadInputError) -> dict:
    """The mapping in ``path`` (:func:`read_yaml`), whose ``format`` key must be ``fmt``; raises
    ``error`` naming the file when the top level is not a mapping or the format is another."""
    data = read_yaml(path, what, error)
    if not isinstance(data, dict):
        raise error(f"{path}: the top level must be a mapping, got {type(data).__name__}")
    if data.get("format") != fmt:
        raise error(f"{path}: format: {data.get('format')!r} is not {fmt!r}")
    return data


def plain(v: Any) -> Any:
    """``v`` as YAML-safe values for :func:`write_yaml`: mapping keys as strings, tuples and arrays as
    lists, numpy scalars as Python numbers, anything else that is not a plain value as its str."""
    if isinstance(v, dict):
        return {str(k): plain(a) for k, a in v.items()}
    if isinstance(v, (list, tuple, np.ndarray)):
        return [plain(a) for a in v]
    if isinstance(v, np.generic):
        return v.item()
    if v is None or isinstance(v, (bool, int, float, str)):
        return v
    return str(v)


def write_yaml(path: str | Path, data: Any, comment: str = "") -> Path:
    """Write ``data`` (YAML-safe values) to ``path`` atomically, creating the folder; every line of
    ``comment`` goes above it as ``# line``.  Keys stay in their order; block style for mappings,
    flow style for lists of scalars, lines up to 100 characters.  Returns ``path``."""
    path = Path(path)
    text = "".join(f"# {line}\n" for line in comment.splitlines())
    text += yaml.safe_dump(data, sort_keys=False, default_flow_style=None, width=100)
    path.parent.mkdir(parents=True, exist_ok=True)
    return write_atomic(path, lambda fh: fh.write(text.encode("utf-8")))
