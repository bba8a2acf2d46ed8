"""Inverse-model files: ``im.npz`` of plain arrays and its YAML sidecar ``im.yaml``.

Format (docs/design.md "Models")::

    im.npz  (np.load(..., allow_pickle=False); every array plain numbers)
      version       () int32        1
      means         (3, P) float64  x-bar of each module (paper Eq. 4), PAIRS order, P = blob_h * blob_w
      betas         (3, P) float64  beta of each module
      blob          (8,) float64    the blob mapping: h-hat(w) a, b, c; radius_scale; pan_w, pan_h,
                                    blob_w, blob_h (pta.blob.BlobMapping.to_array)
      tactile_w     () float64      tactile threshold (px) of the short-term search behind the labels
      n_components  (3,) int32      PLS components of each module

    im.yaml  (the same name with .yaml; read with yaml.safe_load)
      format: pta-im/1
      tactile_w: 215.0              # must equal the npz's
      fm_model: models/fm.yaml      # the forward model the labels were searched with
      n_components: {forward-left: 4, forward-right: 5, left-right: 3}
      scores: {...}                 # cross-validation and held-out accuracies (numbers, lists, mappings)
      provenance: {...}             # dataset, seed, date, tool

:func:`load_im` refuses a missing, truncated, corrupt, pickled (object-array), wrong-shape or
non-finite file with one :class:`IMFileError` line naming the file and what is wrong.  A
model whose tactile threshold is not the one the caller expects (``forward.tactile_w``) is
logged as a warning naming both values, or refused with ``strict=True``.
"""
from __future__ import annotations

import logging
import math
from pathlib import Path

import numpy as np

from pta.blob import BlobMapping
from pta.inverse import PAIRS, InverseModel
from robot.files.atomic import write_atomic
from robot.errors import BadInputError
from robot.files.npzfile import read_npz
from robot.files.yamlfile import plain, read_format, write_yaml

FORMAT = "pta-im/1"
VERSION = 1
MODULE_NAMES = tuple(f"{a.name.lower()}-{b.name.lower()}" for a, b in PAIRS)  # forward-left, ...
_ARRAYS = {"version": "i", "means": "f", "betas": "f", "blob": "f", "tactile_w": "f", "n_components": "i"}

log = logging.getLogger(__name__)


class IMFileError(BadInputError):
    """An inverse-model file that cannot be used."""


def sidecar(path: str | Path) -> Path:
    """The YAML sidecar of an IM file: the same name with ``.yaml``."""
    return Path(path).with_suffix(".yaml")


def save_im(path: str | Path, model: InverseModel, meta: dict | None = None) -> Path:
    """Write ``model`` to ``path`` (.npz) and its sidecar (.yaml), each atomically.

    meta : fm_model, scores, provenance (anything YAML-safe); format, tactile_w and
    n_components are taken from the model.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    arrays = {"version": np.array(VERSION, np.int32), "means": model.means, "betas": model.betas,
              "blob": model.blob.to_array(), "tactile_w": np.array(model.tactile_w, np.float64),
              "n_components": np.array(model.n_components, np.int32)}
    meta = dict(meta or {})
    side = {"format": FORMAT, "tactile_w": model.tactile_w, "fm_model": meta.pop("fm_model", None),
            "n_components": dict(zip(MODULE_NAMES, model.n_components))}
    side.update(meta)
    write_atomic(path, lambda fh: np.savez_compressed(fh, **arrays))
    write_yaml(sidecar(path), plain(side),
               f"pta-robot inverse model (robot/modelfiles/im.py); the arrays are in {path.name}")
    return path


def _check_arrays(path: Path, a: dict[str, np.ndarray]) -> InverseModel:
    for key, kind in _ARRAYS.items():
        if a[key].dtype.kind not in kind:
            raise IMFileError(f"{path}: {key}: dtype {a[key].dtype}, expected {'float' if kind == 'f' else 'integer'}")
    for key in ("version", "tactile_w"):
        if a[key].shape != ():
            raise IMFileError(f"{path}: {key}: expected a single number, got shape {a[key].shape}")
    if int(a["version"]) != VERSION:
        raise IMFileError(f"{path}: version: {int(a['version'])} is not {VERSION}")
    if a["blob"].shape != (8,):
        raise IMFileError(f"{path}: blob: expected shape (8,), got {a['blob'].shape}")
    try:
        blob = BlobMapping.from_array(a["blob"])
    except ValueError as err:
        raise IMFileError(f"{path}: blob: {err}") from err
    want = (3, blob.n_pixels)
    for key in ("means", "betas"):
        if a[key].shape != want:
            raise IMFileError(f"{path}: {key}: expected shape {want} for a {blob.blob_w} x {blob.blob_h} blob "
                              f"image, got {a[key].shape}")
        bad = ~np.isfinite(a[key])
        if bad.any():
            k, p = np.argwhere(bad)[0]
            raise IMFileError(f"{path}: {key}: {int(bad.sum())} non-finite values (first: module {MODULE_NAMES[k]}, "
                              f"pixel {p})")
    tw = float(a["tactile_w"])
    if not (math.isfinite(tw) and tw > 0):
        raise IMFileError(f"{path}: tactile_w: expected a positive number, got {tw!r}")
    if a["n_components"].shape != (3,) or np.any(a["n_components"] < 0):
        raise IMFileError(f"{path}: n_components: expected 3 non-negative integers, got {a['n_components']!r}")
    return InverseModel(means=a["means"], betas=a["betas"], blob=blob, tactile_w=tw,
                        n_components=tuple(int(k) for k in a["n_components"]))


def _read_sidecar(path: Path, model: InverseModel) -> dict:
    side = sidecar(path)
    data = read_format(side, f"IM sidecar of {path.name}", FORMAT, IMFileError)
    tw = data.get("tactile_w")
    if isinstance(tw, bool) or not isinstance(tw, (int, float)) or float(tw) != model.tactile_w:
        raise IMFileError(f"{side}: tactile_w: {tw!r} differs from {path.name}'s {model.tactile_w}")
    return data


def load_im(path: str | Path, expect_tactile_w: float | None = None,
            strict: bool = False) -> tuple[InverseModel, dict]:
    """Read an IM file and its sidecar.  Returns (model, meta) with meta the sidecar's mapping.

    expect_tactile_w : the configured tactile threshold (``forward.tactile_w``); a model
    trained with another one is logged as a warning naming both values, or refused
    (:class:`IMFileError`) when ``strict``.
    """
    path = Path(path)
    model = _check_arrays(path, read_npz(path, _ARRAYS, "IM file", "an IM file", IMFileError))
    meta = _read_sidecar(path, model)
    if expect_tactile_w is not None and float(expect_tactile_w) != model.tactile_w:
        msg = (f"{path}: tactile_w: the model's labels were searched with a tactile threshold of "
               f"{model.tactile_w:g} px, the config says {float(expect_tactile_w):g} px (forward.tactile_w)")
        if strict:
            raise IMFileError(msg + "; retrain the IM or set im.strict_tactile: false")
        log.warning("%s", msg)
    return model, meta


def blob_mapping_from_config(cfg) -> BlobMapping:
    """The blob mapping the config's ``im`` section calibrates for the configured panorama."""
    return BlobMapping(cfg.im.blob_h_of_w, cfg.im.blob_radius_scale, cfg.perception.pan_w, cfg.perception.pan_h)


def inverse_model_from_config(cfg, path: str | Path | None = None) -> tuple[InverseModel, dict]:
    """The IM the config names (``im.model``), checked against the configured tactile threshold
    (robot.modelfiles.fm.tactile_w_from_config: ``forward.tactile_w``, else the FM file's)."""
    from robot.config import project_path
    from robot.modelfiles.fm import tactile_w_from_config

    return load_im(project_path(path if path is not None else cfg.im.model),
                   expect_tactile_w=tactile_w_from_config(cfg), strict=cfg.im.strict_tactile)


__all__ = ["IMFileError", "MODULE_NAMES", "save_im", "load_im", "sidecar", "inverse_model_from_config"]
