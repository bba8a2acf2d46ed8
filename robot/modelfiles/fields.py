"""Field checks that every model file shares: each failure is a :class:`ModelFileError` whose one
line names the file and key (``where``) and the bad value."""
from __future__ import annotations

import math
from typing import Any, Mapping

import numpy as np

from robot.errors import BadInputError


class ModelFileError(BadInputError):
    """A model file (visual FM, correction model) that cannot be used."""


def num(v: Any, where: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(float(v)):
        raise ModelFileError(f"{where}: expected a finite number, got {v!r}")
    return float(v)


def nums(v: Any, n: int, where: str) -> tuple[float, ...]:
    if not isinstance(v, (list, tuple)) or len(v) != n:
        raise ModelFileError(f"{where}: expected a list of {n} numbers, got {v!r}")
    return tuple(num(a, f"{where}[{i}]") for i, a in enumerate(v))


def mapping(v: Any, where: str) -> dict:
    if not isinstance(v, dict):
        raise ModelFileError(f"{where}: expected a mapping, got {v!r}")
    return v


def plain_stats(v: Any, where: str) -> Any:
    """Fit statistics and provenance: scalars, lists and mappings of them (no tags, no objects);
    numpy scalars become Python numbers."""
    if v is None or isinstance(v, (bool, str)):
        return v
    if isinstance(v, (np.bool_,)):
        return bool(v)
    if isinstance(v, (int, np.integer)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return float(v)
    if isinstance(v, (list, tuple)):
        return [plain_stats(a, f"{where}[{i}]") for i, a in enumerate(v)]
    if isinstance(v, dict):
        return {str(k): plain_stats(a, f"{where}.{k}") for k, a in v.items()}
    raise ModelFileError(f"{where}: expected a number, string, list or mapping, got {v!r}")


def keyed_numbers(data: Mapping, spec: Mapping[str, int | None], where: str, missing: str = "missing") -> dict:
    """Each key of ``spec`` from ``data``: a number (``None``) or a list of ``n`` numbers; a key
    absent is ``"{where}{key}: {missing}"``."""
    out: dict[str, Any] = {}
    for key, n in spec.items():
        if key not in data:
            raise ModelFileError(f"{where}{key}: {missing}")
        out[key] = num(data[key], f"{where}{key}") if n is None else nums(data[key], n, f"{where}{key}")
    return out
