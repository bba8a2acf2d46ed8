"""One refit: recordings -> new FM, tactile threshold, correction, IM -> held-out scores -> files.

:func:`refit` is ``python -m robot refit --from DIR...`` without the install (robot/commands/refit.py
runs it as ``python -m tools.refit``, tools/refit/__main__.py).
The output folder holds a whole model set -- fm.yaml, correction.yaml, im.npz, im.yaml; a model
that could not be refitted (too few examples of it) is the current one copied -- and
``refit.yaml``, the provenance (docs/design.md "Refit": the recordings' sha256, the counts, the
held-out scores and the decision).

The correction is a calibration of the camera, fitted apart from the FM and the IM (the IM reads the raw
segments, the FM its own transitions): the refitted one enters the set only when its held-out error is
better beyond noise in every band of range (tools/refit/scores.py ``take_correction``).  Otherwise the set
holds the current one, the refitted one lies beside it as ``correction-refitted.yaml``, and the
correction's scores take no part in the set's decision (on the changed robot of docs/results.md refitted
corrections rode in with a better FM and cost dead ends).
"""
from __future__ import annotations

import datetime as _dt
import math
import shutil
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from robot.errors import BadInputError

FORMAT = "pta-refit/1"
HORIZONS = (1, 5)
ASSOCIATION_ROUNDS = 8      # fits at most, the obstacles associated again with each (fit_reassociated)
MAX_TURNS = 3               # transitions with more turns than this are not fitted on (None: all are; docs/method.md "Refit")


@dataclass
class Current:
    """The installed models as the config names them."""

    params: object            # GeometricFM
    meta: dict
    fm: object                # ForwardModel as long-term simulation uses it (its correction step)
    tactile_w: float
    correction: object        # CorrectionModel
    im: object | None         # InverseModel, None when the file is missing
    paths: dict = field(default_factory=dict)


def load_current(cfg) -> Current:
    from robot.config import project_path
    from robot.modelfiles.correction import correction_from_config
    from robot.modelfiles.fm import forward_model_from_config, load_model, tactile_w_from_config
    from robot.modelfiles.im import inverse_model_from_config
    from robot.modelfiles.installed import model_targets

    path = project_path(cfg.forward.model)
    params, meta = load_model(path)
    if params.kind != "geometric":
        raise BadInputError(f"{path}: kind {params.kind}: refit refits the geometric FM (the form make "
                            f"models chooses); point forward.model at a geometric one")
    fm = forward_model_from_config(cfg)
    im = None
    if project_path(cfg.im.model).is_file():
        im = inverse_model_from_config(cfg)[0]
    return Current(params, meta, fm, tactile_w_from_config(cfg), correction_from_config(cfg), im,
                   model_targets(cfg))


def _with_params(current_fm, params):
    from pta.forward import ForwardModel

    return ForwardModel(params, current_fm.correction)


def _frames_by_time(loaded, cut_ns: int):
    train = [f for f in loaded.frames if f[2] < cut_ns]
    held = [f for f in loaded.frames if f[2] >= cut_ns]
    return train, held


def _chain_of_frames(chains) -> dict:
    out = {}
    for ci, c in enumerate(chains):
        for n in c.frames:
            out[(c.source, int(n))] = ci
    return out


def _clusters(frames, chains) -> np.ndarray:
    """A cluster id per frame: its chain's, else one of its own."""
    of = _chain_of_frames(chains)
    return np.array([of.get((f[0], f[1]), len(chains) + i) for i, f in enumerate(frames)], int)


def _evenly(items: list, n: int) -> list:
    if n <= 0 or len(items) <= n:
        return list(items)
    idx = np.unique(np.linspace(0, len(items) - 1, n).round().astype(int))
    return [items[i] for i in idx]


@dataclass
class _Run:
    """What one refit has so far (the steps below fill it in order)."""

    cfg: object
    out: Path
    seed: int
    progress: bool
    log: object
    cur: Current
    loaded: object
    train: list
    held: list
    train_frames: list
    held_frames: list
    cut: int
    scores: dict = field(default_factory=dict)
    notes: dict = field(default_factory=dict)
    counts: dict = field(default_factory=dict)
    examples: dict | None = None
    correction_taken: bool = False


REFITTED_CORRECTION = "correction-refitted.yaml"   # a refitted correction not better than the current one


def refit(cfg, sources, out_dir, holdout: float = 0.2, seed: int = 0, progress: bool = True, warn=print,
          correction_frames: int = 400, log=print, fit_fm_fn=None, examples: dict | None = None,
          fit_correction_fn=None) -> dict:
    """Refit from the recordings ``sources`` into ``out_dir``; returns the provenance record (refit.yaml).

    fit_fm_fn : the FM fitter (default tools.refit.fitting.fit_fm; tests hand in a worse one).
    fit_correction_fn : the correction fitter (default tools.refit.fitting.fit_correction), likewise.
    examples : if given, filled with each score's per-example values {name: (current, new, clusters)}
        (tools/refit/noise.py compares bootstrap rules on them).
    BadInputError when nothing usable is left (exit 2)."""
    from pta.forward import ForwardModel
    from tools.refit import fitting
    from tools.refit import scores as sc
    from tools.refit.recordings import load_recordings, recording_paths, split_by_time, time_cut

    if not 0.0 < holdout < 1.0:
        raise BadInputError(f"--holdout: {holdout} is outside (0, 1)")
    paths = recording_paths(sources)
    if not paths:
        raise BadInputError(f"--from: {', '.join(map(str, sources))}: no recordings (*.mcap) there")
    cur = load_current(cfg)
    loaded = load_recordings(paths, list(cfg.perception.colors), ForwardModel(cur.params), warn, progress)
    if not loaded.chains:
        why = f"{len(loaded.refused)} refused, " if loaded.refused else ""
        raise BadInputError(f"nothing usable in {len(paths)} recording(s) ({why}no two frames with the "
                            f"moves between them)")
    cut = time_cut(loaded, holdout)
    train, held = split_by_time(loaded.chains, cut)
    train_frames, held_frames = _frames_by_time(loaded, cut)
    log(f"refit: {len(loaded.files)} recording(s), {len(loaded.frames)} frames, "
        f"{sum(c.n_steps for c in loaded.chains)} transitions; held out from "
        f"{_iso(cut)}: {len(held_frames)} frames, {sum(c.n_steps for c in held)} transitions")
    run = _Run(cfg, Path(out_dir), seed, progress, log, cur, loaded, train, held, train_frames, held_frames, cut,
               examples=examples)
    run.out.mkdir(parents=True, exist_ok=True)
    params, fstats, new_fm, new_tw, tactile = _fm_step(run, fit_fm_fn or fitting.fit_fm)
    new_corr, corr_fit = _correction_step(run, correction_frames, fit_correction_fn or fitting.fit_correction)
    new_im, im_scores = _im_step(run, new_fm, new_tw)
    take, why_c = sc.take_correction(run.scores)        # a calibration of the camera: replaced only when shown better
    run.correction_taken = corr_fit is not None and take
    if corr_fit is not None and not take:
        run.notes["correction"] = (f"the current one kept, the refitted one {why_c} (it is {REFITTED_CORRECTION}, "
                                   f"not part of the set)")
    install_ok, why = sc.decide({k: v for k, v in run.scores.items()
                                 if run.correction_taken or k not in sc.CORRECTION_SCORES})
    return _write(run, params, fstats, new_tw, tactile, new_corr, corr_fit, new_im, im_scores, holdout,
                  {"install": install_ok, "why": why})


def fit_reassociated(loaded, cut_ns: int, current, colors: list, wy, fit_fm_fn, rounds: int = ASSOCIATION_ROUNDS,
                     max_turns: int | None = MAX_TURNS):
    """The FM fitted on the training transitions (before ``cut_ns``), their obstacles associated again with
    each fit's FM and the FM fitted again, until a fit leaves the parameters as they were (at most
    ``rounds`` fits; docs/method.md "Refit": the association is the current FM's prediction, and a
    cycle of many turns that the current FM turns too far matches the wrong neighbours, which pulls the
    fit back to the current turn).  Each fit starts from ``current``.  Returns (params, stats, training
    chains, examples of the last fit); ValueError from the fitter."""
    from pta.forward import ForwardModel
    from tools.refit.recordings import chains_of, split_by_time, transitions

    index = {c: i for i, c in enumerate(colors)}
    train, _ = split_by_time(loaded.chains, cut_ns)          # load_recordings associated them with the current FM
    seen = []
    while True:
        s0, mv, se, _ = transitions(train, 1)
        if max_turns is not None:
            keep = np.array([sum(m != 0 for m in moves) <= max_turns for moves in mv], bool)
            s0, se, mv = s0[keep], se[keep], [m for m, k in zip(mv, keep) if k]
        params, stats = fit_fm_fn(current, s0, mv, se, wy)
        key = np.array([params.step_m, params.w_offset, params.left[1], params.right[1]], float)
        done = len(seen) + 1 >= rounds or (len(seen) > 0 and bool(np.allclose(key, seen[-1], rtol=0.0, atol=1e-9)))
        seen.append(key)
        if done:
            break
        fm = ForwardModel(params)
        chains = [c for src, rec in enumerate(loaded.recordings) for c in chains_of(rec, src, index, fm)[0]]
        train, _ = split_by_time(chains, cut_ns)
    stats = dict(stats) | {"association_rounds": len(seen)}
    return params, stats, train, int(len(s0))


def _fm_step(run: _Run, fit_fm_fn):
    """The FM refitted, its tactile threshold (read back from the FM file written, as every reader reads
    it), and the held-out FM scores."""
    from robot.modelfiles.fm import save_model, tactile_w_from_config
    from tools.fm.tactile import tactile_record
    from tools.refit import fitting
    from tools.refit import scores as sc
    from tools.refit.recordings import transitions

    cur = run.cur
    wy = np.concatenate([f[3][:, [0, 3]] for f in run.train_frames] + [np.empty((0, 2))])
    try:
        params, fstats, run.train, n_examples = fit_reassociated(
            run.loaded, run.cut, cur.params, list(run.cfg.perception.colors), wy, fit_fm_fn)
    except ValueError as err:
        raise BadInputError(f"nothing usable: {err}") from err
    run.counts["fm_examples"] = n_examples
    tactile = tactile_record(run.cfg, params.w_offset, params.pan_w)
    save_model(run.out / "fm.yaml", params, fstats, correction_step=cur.meta.get("correction_step"), tactile=tactile)
    new_tw = tactile_w_from_config(run.cfg, run.out / "fm.yaml")
    new_fm = _with_params(cur.fm, params)
    run.log(f"refit: FM step_m {cur.params.step_m:.5f} -> {params.step_m:.5f} m, w_offset "
            f"{cur.params.w_offset:+.3f} -> {params.w_offset:+.3f} px, turns dx {cur.params.left[1]:+.2f}/"
            f"{cur.params.right[1]:+.2f} -> {params.left[1]:+.2f}/{params.right[1]:+.2f} px; tactile "
            f"{cur.tactile_w:.2f} -> {new_tw:.2f} px ({fstats['n_transitions']} transitions)")
    for h in HORIZONS:
        a0, amv, aend, cl = transitions(run.held, h)
        e_cur = sc.relative_errors(fitting.predict_through(cur.fm, a0, amv), aend, params.pan_w)
        e_new = sc.relative_errors(fitting.predict_through(new_fm, a0, amv), aend, params.pan_w)
        run.scores[f"fm_{h}"] = sc.compare(e_cur, e_new, cl, True, run.seed)
        if run.examples is not None:
            run.examples[f"fm_{h}"] = (e_cur, e_new, cl)
    return params, fstats, new_fm, new_tw, tactile


def _correction_step(run: _Run, n_frames: int, fit_correction_fn):
    """The correction refitted on the training frames' fully visible segments, and its held-out score."""
    from tools.refit import fitting
    from tools.refit import scores as sc

    cur = run.cur
    frames = [(f[0], f[1]) for f in _evenly(run.train_frames, n_frames)]
    new_corr, corr_fit = cur.correction, None
    try:
        collected, _ = fitting.fully_visible(run.cfg, run.loaded.recordings, frames, cur.correction, run.progress)
        run.counts["correction_segments"] = int(len(collected.w))
        new_corr, corr_fit = fit_correction_fn(collected, cur.correction)
    except ValueError as err:
        run.notes["correction"] = f"not refitted: {err}"
    held = [(f[0], f[1]) for f in _evenly(run.held_frames, max(1, n_frames // 4))]
    hc, which = fitting.fully_visible(run.cfg, run.loaded.recordings, held, cur.correction, run.progress)
    w = np.asarray(hc.w, float)
    c_cur, c_new = fitting.w_hat_errors(cur.correction, hc) / w, fitting.w_hat_errors(new_corr, hc) / w
    for name, band in sc.range_bands(w, run.cfg.world.obstacle_diameter_m / 2, run.cfg.perception.pan_w).items():
        run.scores[name] = sc.compare(c_cur[band], c_new[band], which[band], True, run.seed)   # a frame: a cluster
        if run.examples is not None:
            run.examples[name] = (c_cur[band], c_new[band], which[band])
    return new_corr, corr_fit


def _im_step(run: _Run, new_fm, new_tw: float):
    """Training frames labelled by the search with the new FM, the IM trained, and the held-out agreement
    of each set's IM with the search under its own set's FM."""
    from pta.inverse import decide_det
    from robot.collect.im import search_costs
    from robot.datasets.im import NO_LABEL
    from robot.modelfiles.im import blob_mapping_from_config
    from tools.im.augment import Augmentation, augment
    from tools.im.examples import Examples
    from tools.im.pls import train
    from tools.refit import fitting
    from tools.refit import scores as sc

    cfg, cur = run.cfg, run.cur
    costs = search_costs(cfg)
    states = [f[3][:, [0, 2, 3]] for f in run.train_frames]
    labels, optimal = fitting.label_states(states, new_fm, new_tw, costs, run.progress, "labels (train)")
    keep = labels != NO_LABEL
    groups = _clusters(run.train_frames, run.train)
    ex = Examples(fitting.padded(states)[keep], labels[keep], groups[keep], groups[keep],
                  {"tactile_w": new_tw, "source": "python -m robot refit"}, int((~keep).sum()), optimal[keep])
    run.counts |= {"im_examples": int(keep.sum()), "im_unlabelled": int((~keep).sum()),
                   "im_label_counts": np.bincount(labels[keep], minlength=3).tolist()}
    new_im, im_scores = cur.im, None
    aug = Augmentation.from_config(cfg)

    def label(batch):                       # the augmentation's copies, labelled by the same search
        lab, opt = fitting.label_states([b[~np.isnan(b).any(axis=1)] for b in batch], new_fm, new_tw, costs)
        return lab.astype(np.uint8), opt

    rng = np.random.default_rng([run.seed, 1])
    augment_fn = (lambda e: augment(e, label, aug, cfg.perception.pan_w, rng, run.progress)) if aug.active else None
    try:
        with warnings.catch_warnings():     # a CV fold whose targets are all one move: PLS says so, harmless
            warnings.filterwarnings("ignore", message="y residual is constant", category=UserWarning)
            new_im, im_scores = train(ex, blob_mapping_from_config(cfg), new_tw, cfg.im.max_components,
                                      cfg.im.cv_folds, 0.0, np.random.default_rng(run.seed), cfg.im.targets,
                                      cfg.im.components, augment_fn)
    except ValueError as err:
        run.notes["im"] = f"not retrained: {err}"
    hstates = [f[3][:, [0, 2, 3]] for f in run.held_frames]
    hs = fitting.padded(hstates)

    def agree(im, fm, tw, desc):
        lab, _ = fitting.label_states(hstates, fm, tw, costs, run.progress, desc)
        if im is None or not len(lab):
            return np.full(len(lab), np.nan)
        out = (decide_det(im.qhat(hs)) == lab).astype(float)
        out[lab == NO_LABEL] = np.nan
        return out

    a_cur = agree(cur.im, cur.fm, cur.tactile_w, "labels (held out, current)")
    a_new = agree(new_im, new_fm, new_tw, "labels (held out, new FM)")
    frames = np.arange(len(hstates))                      # one state a frame
    run.scores["im"] = sc.compare(a_cur, a_new, frames, False, run.seed)
    if run.examples is not None:
        run.examples["im"] = (a_cur, a_new, frames)
    return new_im, im_scores


def _write(run: _Run, params, fstats, new_tw, tactile, new_corr, corr_fit, new_im, im_scores, holdout,
           decision) -> dict:
    """The model set and refit.yaml into the output folder; returns the record."""
    from robot.files.yamlfile import write_yaml
    from robot.modelfiles.correction import save_correction
    from robot.modelfiles.fm import save_model
    from robot.modelfiles.im import save_im
    from tools.refit import scores as sc
    from tools.refit.recordings import sha256_of

    cur, loaded, out = run.cur, run.loaded, run.out
    date = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
    run.counts = {"recordings": len(loaded.files), "refused": len(loaded.refused), "frames": len(loaded.frames),
                  "frames_train": len(run.train_frames), "frames_heldout": len(run.held_frames),
                  "transitions": sum(c.n_steps for c in loaded.chains),
                  "transitions_train": sum(c.n_steps for c in run.train),
                  "transitions_heldout": sum(c.n_steps for c in run.held), "correction_segments": 0} | run.counts
    current = {name: {"file": str(p), "sha256": sha256_of(p) if p.is_file() else None}
               for name, p in cur.paths.items()}
    base = {"source": "python -m robot refit", "date": date,
            "recordings": [{"path": f["path"], "sha256": f["sha256"]} for f in loaded.files], "counts": run.counts}
    fm_fit = dict(fstats) | {"heldout": {k: v for k, v in run.scores.items() if k.startswith("fm_")}}
    save_model(out / "fm.yaml", params, fm_fit, base | {"model": "geometric", "refitted_from": current["fm.yaml"]},
               header="Visual FM (geometric) refitted by python -m robot refit from the supervisor's recordings\n"
                      "(tools/refit/); provenance.recordings: the files and their sha256.",
               correction_step=cur.meta.get("correction_step"), tactile=tactile)
    if corr_fit is not None:
        kept = not run.correction_taken
        save_correction(out / (REFITTED_CORRECTION if kept else "correction.yaml"), new_corr, corr_fit,
                        base | {"data": "fully visible recorded segments (tools/refit/fitting.py)",
                                "features": new_corr.features},
                        header="Correction (paper Sect. 2.2.2) refitted by python -m robot refit from the "
                               "supervisor's recordings.")
        if kept:
            shutil.copyfile(cur.paths["correction.yaml"], out / "correction.yaml")
    else:
        shutil.copyfile(cur.paths["correction.yaml"], out / "correction.yaml")
    if "im" not in run.notes:
        save_im(out / "im.npz", new_im, {"fm_model": str(run.cfg.forward.model), "scores": im_scores,
                                         "provenance": base | {"examples": run.counts["im_examples"]}})
    elif cur.im is not None:
        for n in ("im.npz", "im.yaml"):
            shutil.copyfile(cur.paths[n], out / n)
    record = {"format": FORMAT, "date": date,
              "holdout": {"fraction": holdout, "from": _iso(run.cut), "from_ns": run.cut, "seed": run.seed,
                          "bootstrap": sc.B, "level": sc.LEVEL},
              "recordings": loaded.files, "refused": loaded.refused, "counts": run.counts, "current": current,
              "fm": {"before": _fm_numbers(cur.params, cur.tactile_w), "after": _fm_numbers(params, new_tw)},
              "notes": run.notes, "scores": run.scores, "decision": decision,
              "files": {n: sha256_of(out / n) for n in ("fm.yaml", "correction.yaml", "im.npz", "im.yaml")
                        if (out / n).is_file()}}
    write_yaml(out / "refit.yaml", _plain(record), "python -m robot refit: provenance of this model set "
                                                   "(docs/design.md \"Refit\").")
    return record


def _fm_numbers(p, tw) -> dict:
    return {"step_m": p.step_m, "w_offset": p.w_offset, "left_dx": p.left[1], "right_dx": p.right[1],
            "y_of_w": list(p.y_of_w), "tactile_w": tw}


def _iso(t_ns: int) -> str:
    return _dt.datetime.fromtimestamp(t_ns / 1e9, _dt.timezone.utc).isoformat(timespec="seconds")


def _plain(v):
    from robot.files.yamlfile import plain

    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: _plain(a) for k, a in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(a) for a in v]
    return plain(v)


def print_report(record: dict, out=print) -> None:
    """The held-out scores, current beside new, and the decision."""
    from tools.refit import scores as sc

    out(f"{'held-out score':28s} {'current':>9s} {'new':>9s}  {'95 % interval of the gain':>27s}  verdict")
    names = {"fm_1": "FM error, 1 step", "fm_5": "FM error, 5 steps", "im": "IM agreement"} | {
        k: f"correction {k.split('_')[1]} |w-w^|/w" for k in sc.CORRECTION_SCORES}
    for k, s in record["scores"].items():
        iv = s.get("interval")
        ivs = f"[{iv[0]:+.4f}, {iv[1]:+.4f}]" if iv else "-"
        f = (lambda v: f"{v:9.4f}" if isinstance(v, (int, float)) else f"{'-':>9s}")
        out(f"{names.get(k, k):28s} {f(s.get('current'))} {f(s.get('new'))}  {ivs:>27s}  {s['verdict']} "
            f"({s['n']} ex., {s['clusters']} clusters)")
    for k, v in record.get("notes", {}).items():
        out(f"refit: {k}: {v}")
    out(f"refit: {record['decision']['why']}")
