"""Visual forward-model files (YAML): load with strict validation, save with provenance.

Format (docs/design.md "Models")::

    kind: paper                      # paper | geometric  (pta.forward.KINDS)
    pan_w: 1571                      # panorama width the coefficients belong to, px
    forward:                         # kind paper: (a, b) of trig(2 pi x / iw)(a y^2 + b y)
      dw: [0.00501, -0.482]
      dx: [0.00555, -0.473]
      dy: [0.00123, -0.118]
    # forward:                       # kind geometric
    #   radius_m: 0.2
    #   step_m: 0.077
    #   w_offset: 0.0
    #   y_of_w: [87.0, 0.265, 0.0]
    rotation:
      left: [0.0, 60.0, 0.0]         # constant (dw, dx, dy) of a left turn, px
      right: [0.0, -60.0, 0.0]
    correction_step: false           # optional: use the correction step with this model (make models
                                     # sets it by the tests; absent: on, as the paper)
    tactile:                         # optional: the tactile threshold for this camera (paper Sect. 3.2.3)
      w: 186.2                       # px: a collision when any predicted w exceeds it
      ...                            # how it was derived (clearance_m, radius_m, distance_m, w_offset, rule)
    fit: {...}                       # optional: fit statistics (numbers, strings, lists of numbers)
    provenance: {...}                # optional: source, dataset, date, n_examples, ...

Every error is a :class:`robot.errors.BadInputError` whose one line names the file,
the key and the bad value.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any


from pta.forward import KINDS, CorrectionStep, FMParams, ForwardModel, GeometricFM, PaperFM
from robot.files.yamlfile import read_yaml, write_yaml
from robot.modelfiles.fields import ModelFileError, keyed_numbers, mapping, num, nums, plain_stats

_FORWARD_KEYS = {
    "paper": {"dw": 2, "dx": 2, "dy": 2},
    "geometric": {"radius_m": None, "step_m": None, "w_offset": None, "y_of_w": 3},
}
_TOP_KEYS = {"kind", "pan_w", "forward", "rotation", "correction_step", "tactile", "fit", "provenance"}


def model_from_dict(data: Any, source: str = "<model>") -> tuple[FMParams, dict]:
    """Validate a mapping (as yaml.safe_load gives it) into FM parameters and its metadata.

    Returns (params, meta) with meta = {"correction_step": bool or None (absent), "tactile": {"w": px,
    ...} or None (absent), "fit": {...}, "provenance": {...}}.
    """
    if not isinstance(data, dict):
        raise ModelFileError(f"{source}: the top level must be a mapping, got {type(data).__name__}")
    unknown = sorted(set(map(str, data)) - _TOP_KEYS)
    if unknown:
        raise ModelFileError(f"{source}: {unknown[0]}: unknown key (known: {', '.join(sorted(_TOP_KEYS))})")
    for key in ("kind", "forward", "rotation"):
        if key not in data:
            raise ModelFileError(f"{source}: {key}: missing")
    kind = data["kind"]
    if kind not in KINDS:
        raise ModelFileError(f"{source}: kind: {kind!r} is not one of {', '.join(KINDS)}")
    pan_w = data.get("pan_w", 1571)
    if isinstance(pan_w, bool) or not isinstance(pan_w, int) or pan_w < 2:
        raise ModelFileError(f"{source}: pan_w: expected an integer >= 2, got {pan_w!r}")
    fwd = mapping(data["forward"], f"{source}: forward")
    spec = _FORWARD_KEYS[kind]
    for key in fwd:
        if key not in spec:
            raise ModelFileError(f"{source}: forward.{key}: unknown key for kind {kind} "
                                 f"(known: {', '.join(spec)})")
    kwargs = keyed_numbers(fwd, spec, f"{source}: forward.", f"missing (kind {kind})")
    rot = mapping(data["rotation"], f"{source}: rotation")
    for key in rot:
        if key not in ("left", "right"):
            raise ModelFileError(f"{source}: rotation.{key}: unknown key (known: left, right)")
    for key in ("left", "right"):
        if key not in rot:
            raise ModelFileError(f"{source}: rotation.{key}: missing")
        kwargs[key] = nums(rot[key], 3, f"{source}: rotation.{key}")
    try:
        params = KINDS[kind](pan_w=pan_w, **kwargs)
    except ValueError as err:  # the dataclass's own range checks (e.g. radius_m > 0)
        raise ModelFileError(f"{source}: forward.{err}") from err
    corr = data.get("correction_step")
    if corr is not None and not isinstance(corr, bool):
        raise ModelFileError(f"{source}: correction_step: expected true or false, got {corr!r}")
    tactile = data.get("tactile")
    if tactile is not None:
        tactile = plain_stats(mapping(tactile, f"{source}: tactile"), f"{source}: tactile")
        if "w" not in tactile:
            raise ModelFileError(f"{source}: tactile.w: missing")
        tw = num(tactile["w"], f"{source}: tactile.w")
        if tw <= 0:
            raise ModelFileError(f"{source}: tactile.w: expected a positive width in px, got {tactile['w']!r}")
        tactile["w"] = tw
    meta = {"correction_step": corr, "tactile": tactile,
            "fit": plain_stats(mapping(data.get("fit") or {}, f"{source}: fit"), f"{source}: fit"),
            "provenance": plain_stats(mapping(data.get("provenance") or {}, f"{source}: provenance"),
                                 f"{source}: provenance")}
    return params, meta


def model_to_dict(params: FMParams, fit: dict | None = None, provenance: dict | None = None,
                  correction_step: bool | None = None, tactile: dict | None = None) -> dict:
    """The YAML mapping of ``params`` (inverse of :func:`model_from_dict`)."""
    if isinstance(params, PaperFM):
        forward = {"dw": list(params.dw), "dx": list(params.dx), "dy": list(params.dy)}
    elif isinstance(params, GeometricFM):
        forward = {"radius_m": params.radius_m, "step_m": params.step_m, "w_offset": params.w_offset,
                   "y_of_w": list(params.y_of_w)}
    else:  # pragma: no cover - a programming error
        raise TypeError(f"not a forward-model parameter set: {params!r}")
    out = {"kind": params.kind, "pan_w": params.pan_w, "forward": forward,
           "rotation": {"left": list(params.left), "right": list(params.right)}}
    if correction_step is not None:
        out["correction_step"] = bool(correction_step)
    if fit:
        out["fit"] = plain_stats(fit, "fit")
    if provenance:
        out["provenance"] = plain_stats(provenance, "provenance")
    if tactile:
        out["tactile"] = plain_stats(tactile, "tactile")     # last: the FM's own lines stay as they were
    return out


def load_model(path: str | Path) -> tuple[FMParams, dict]:
    """Read a forward-model YAML file.  Returns (params, meta) as :func:`model_from_dict`."""
    data = read_yaml(path, "model file", ModelFileError)
    return model_from_dict(data, str(path))


def save_model(path: str | Path, params: FMParams, fit: dict | None = None,
               provenance: dict | None = None, header: str = "", correction_step: bool | None = None,
               tactile: dict | None = None) -> Path:
    """Write a forward-model YAML file atomically (temporary name, fsync, rename)."""
    return write_yaml(path, model_to_dict(params, fit, provenance, correction_step, tactile), header)


def forward_model_from_config(cfg, path: str | Path | None = None,
                              correction: bool | None = None) -> ForwardModel:
    """The visual FM the config names (``forward.model``) with the correction step on or off:
    ``correction`` if given, else ``forward.correction_step`` if set (true/false), else what the
    model file says (its ``correction_step``; a file without it: on, as the paper)."""
    from robot.config import project_path

    params, meta = load_model(project_path(path if path is not None else cfg.forward.model))
    on = correction if correction is not None else cfg.forward.correction_step
    if on is None:
        on = True if meta["correction_step"] is None else meta["correction_step"]
    step = CorrectionStep(w_from_y=tuple(cfg.forward.w_from_y), y_from_w=tuple(cfg.forward.y_from_w))
    return ForwardModel(params, step if on else None)


def tactile_w_from_config(cfg, path: str | Path | None = None) -> float:
    """The tactile threshold, px (paper Sect. 3.2.3), as every reader must use it (the search, the IM
    file check, the IM training, the benchmarks): ``forward.tactile_w`` if set, else the ``tactile.w``
    of the FM file the config names (``forward.model``, or ``path``), which make models derives from
    the robot's clearance and the camera geometry.  ModelFileError when neither gives one."""
    if cfg.forward.tactile_w is not None:
        return float(cfg.forward.tactile_w)
    from robot.config import project_path

    p = project_path(path if path is not None else cfg.forward.model)
    tactile = load_model(p)[1]["tactile"]
    if tactile is None:
        raise ModelFileError(f"{p}: tactile: missing (no tactile threshold in this FM file; rerun make models or "
                             f"set forward.tactile_w, e.g. the paper's 215)")
    return float(tactile["w"])


__all__ = ["ModelFileError", "tactile_w_from_config", "load_model", "save_model", "model_from_dict", "model_to_dict",
           "forward_model_from_config"]
