"""Train the inverse model (paper Sect. 3.3.2): one PLS regression per pair of moves.

    python -m tools.im.train_im DATASET [--out models/im.npz] [--config F] [--seed 0]
                             [--max-components K] [--plots DIR]

DATASET is a folder written by the IM collection (``collect-im``, the short-term searches
of paper Sect. 3.3.2), following the conventions of robot/datasets/fm.py::

    DATASET/manifest.yaml    format: pta-im-dataset/2 (or /1: no first_costs)
                             meta: {tactile_w: 215.0, fm_model: models/fm.yaml, ...}  (the search's)
    DATASET/seq-00000.npz    one file per movement sequence (one set-up and start), plain arrays:
      states       (T, K, 3) float64  perceived state s = (w, x, y) px per step, NaN-padded obstacles
      labels       (T,) uint8         first move of the best sequence (Move: 0 F, 1 L, 2 R);
                                      255 = no label (every searched sequence collided)
      first_costs  (T, 3) float64     format 2: each first move's least cost (inf: none); the
                                      moves of least cost are the step's optimal first moves
      arrangement  () int             set-up index (optional; default: the file's number)
      start        () int             start index within the set-up (optional; default 0)

Steps:

1. Examples: every step with a label; its blob image (pta.blob.draw, the config's ``im``
   mapping) flattened to 8274 pixels (0/1).
2. Held out: ``im.test_fraction`` of the arrangements (drawn with --seed) are kept apart.
2b. Augmentation (tools/im/augment.py; ``im.augment_mirror``, ``im.augment_turns``,
   ``im.augment_turn_deg``): the training examples' mirror images and turned copies (random
   turns drawn with --seed), each labelled by the dataset's own short-term search (the FM file
   its manifest names, unchanged since: its sha256 is checked), are trained on beside them;
   held-out scores are on collected frames alone.
3. Per module (m1, m2) in pta.inverse.PAIRS, its examples and targets (``im.targets``):
   ``labels`` (the paper's): the training examples labelled m1 (q = 1) or m2 (q = 0);
   ``ties`` (needs format 2): those where m1 or m2 is an optimal first move, q = 1 when only
   m1 is, 0 when only m2 is, 0.5 when both are (the search's tie-break between equally cheap
   first moves is then not imposed on the module).
   ``sklearn.cross_decomposition.PLSRegression`` (scale=False: the pixels share one scale).
   The number of components, 1..``im.max_components``, is chosen by grouped
   cross-validation (``sklearn.model_selection.GroupKFold`` over arrangements, or over
   sequences when there are fewer arrangements than folds, so neighbouring frames never sit
   on both sides), by ``im.components``: ``min-mse``, the k of least mean squared error, or
   ``one-se``, the smallest k whose error is within one standard error of the least (the
   one-standard-error rule).  A fit with K components holds every fit with k < K (NIPALS
   deflates one component at a time), so each fold is fitted once.
4. Conversion to paper Eq. 4: sklearn predicts q = c + (x - x-mean) . beta with c the mean
   training target (the share of m1), so x-bar = x-mean - (c - 0.5) beta / |beta|^2 gives
   0.5 + beta . (x - x-bar) exactly (:func:`eq4_from_pls`).
5. Scores: each module's accuracy (q > 0.5 means m1) and the whole IM's (IM-DET, pta.inverse)
   against the labels on the held-out arrangements, strict (``accuracy``: the search's own
   label) and, with format 2, ``any_optimal`` (the IM's move is one of the equally cheap
   optimal first moves; for a module: its preferred move is optimal, on the examples where
   either is); written to the model's YAML sidecar with the chosen components and the CV
   table.  The model (trained on the training arrangements) is saved with robot/modelfiles/im.py.
6. ``--plots DIR``: DIR/fig6-im.png, the paper's Fig. 6: a blob image, then each module's
   mean image and beta image (positive white, negative black), written with cv2.imwrite.

Exit 0 on success, 2 on bad input (one line naming the file), 1 on a run-time failure.
"""
from __future__ import annotations

import argparse
import dataclasses
import datetime as _dt
import sys
from pathlib import Path

import numpy as np

from pta.blob import draw
from pta.inverse import PAIRS, InverseModel
from robot.errors import BadInputError
from tools.im.augment import Augmentation, augmenter
from tools.im.examples import (COMPONENT_RULES, FORMATS, NO_LABEL, TARGETS, Examples, IMDatasetError,  # noqa: F401
                               agreement, dataset_tactile_w, load_examples, module_agreement, module_targets)
from tools.im.pls import choose_components, eq4_from_pls, fit_module, pls_prefix_betas, train  # noqa: F401


# --------------------------------------------------------------------------- Fig. 6
def figure6(model: InverseModel, example: np.ndarray, zoom: int = 3) -> np.ndarray:
    """The paper's Fig. 6 as a BGR image: a blob image, each module's mean and beta image."""
    import cv2

    h, w = model.blob.blob_h, model.blob.blob_w

    def big(img01):
        g = np.clip(np.round(255 * img01), 0, 255).astype(np.uint8)
        g = cv2.resize(g, (w * zoom, h * zoom), interpolation=cv2.INTER_NEAREST)
        return cv2.copyMakeBorder(g, 22, 6, 6, 6, cv2.BORDER_CONSTANT, value=96)

    def title(img, text):
        cv2.putText(img, text, (6, 16), cv2.FONT_HERSHEY_SIMPLEX, 0.45, 255, 1, cv2.LINE_AA)
        return img

    blob = title(big(draw(example, model.blob).astype(float)), "blob image")
    tiles_m, tiles_b = [], []
    for j, (m1, m2) in enumerate(PAIRS):
        name = f"{m1.name.lower()}-{m2.name.lower()}"
        tiles_m.append(title(big(model.means[j].reshape(h, w)), f"mean {name}"))
        b = model.betas[j].reshape(h, w)
        scale = float(np.max(np.abs(b))) or 1.0
        tiles_b.append(title(big(0.5 + 0.5 * b / scale), f"beta {name} (+-{scale:.2g})"))
    rows = [np.hstack(tiles_m), np.hstack(tiles_b)]
    top = np.full_like(rows[0][: blob.shape[0]], 96)
    x0 = (top.shape[1] - blob.shape[1]) // 2
    top[:, x0:x0 + blob.shape[1]] = blob
    return cv2.cvtColor(np.vstack([top] + rows), cv2.COLOR_GRAY2BGR)


# --------------------------------------------------------------------------- command line
def main(argv: list[str] | None = None) -> int:
    from robot.config import load_config, project_path
    from robot.modelfiles.im import blob_mapping_from_config, save_im

    ap = argparse.ArgumentParser(prog="python -m tools.im.train_im", description=__doc__.split("\n")[0])
    ap.add_argument("dataset", help="IM dataset folder (collect-im)")
    ap.add_argument("--out", default=None, help="model file (default: the config's im.model)")
    ap.add_argument("--config", default=None)
    ap.add_argument("--seed", type=int, default=0, help="seed of the held-out arrangement draw")
    ap.add_argument("--max-components", type=int, default=None, help="override im.max_components")
    ap.add_argument("--plots", default=None, metavar="DIR", help="write DIR/fig6-im.png (paper Fig. 6)")
    ap.add_argument("--no-progress", action="store_true", help="no progress bar for the augmentation's searches")
    args = ap.parse_args(argv)
    try:
        cfg = load_config(args.config)
        ex = load_examples(args.dataset)
        meta = ex.meta
        where = str(Path(args.dataset) / "manifest.yaml")
        tw = dataset_tactile_w(ex, cfg, where)
        if args.max_components is not None and args.max_components < 1:
            raise BadInputError(f"--max-components: {args.max_components} is below 1")
        blob = blob_mapping_from_config(cfg)
        max_k = args.max_components or cfg.im.max_components
        augment_fn = augmenter(cfg, meta, where, tw, args.seed,
                               progress=not args.no_progress)
        try:
            model, scores = train(ex, blob, tw, max_k, cfg.im.cv_folds, cfg.im.test_fraction,
                                  np.random.default_rng(args.seed), cfg.im.targets, cfg.im.components, augment_fn)
        except ValueError as err:
            raise IMDatasetError(f"{args.dataset}: {err}") from err
        out = project_path(args.out if args.out is not None else cfg.im.model)
        side = {"fm_model": meta.get("fm_model", cfg.forward.model), "scores": scores,
                "provenance": {"source": "tools.im.train_im", "dataset": str(args.dataset), "seed": args.seed,
                               "examples": int(len(ex.labels)), "unlabelled_steps": ex.n_unlabelled,
                               "tactile_w_from": "dataset meta" if "tactile_w" in meta else "config (not in the "
                               "dataset's meta)", "max_components": max_k, "cv_folds": cfg.im.cv_folds,
                               "targets": cfg.im.targets, "components_rule": cfg.im.components,
                               "augmentation": dataclasses.asdict(Augmentation.from_config(cfg)),
                               "date": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
                               "dataset_meta": meta}}
        save_im(out, model, side)
    except BadInputError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    if "augmentation" in scores:
        a = scores["augmentation"]
        kinds = ", ".join(f"{k.replace('_', ' ')} +{v['added']}" + (f" ({v['no_label']} without a label)"
                                                                      if v["no_label"] else "")
                          for k, v in a.items() if k != "examples")
        swap = a.get("mirror", {}).get("swapped_label")
        print(f"augmentation: {a['examples']['collected']} training examples -> {a['examples']['trained_on']} "
              f"({kinds})" + (f"; {swap:.1%} of the mirror images have the L/R-swapped label" if swap is not None
                              else ""))
    for name, t in scores["modules"].items():
        print(f"{name:14s} components {t['components']:2d} ({t['rule']}; CV best {t['best_k']}, {t['folds']} folds)  "
              f"CV mse {t['mse'][t['components'] - 1]:.4f}  CV acc {t['accuracy'][t['components'] - 1]:.3f}  "
              f"held-out acc {t.get('test_accuracy', float('nan')) or float('nan'):.3f} "
              f"({t.get('test_examples', 0)} ex.)")
    if "test_accuracy_det" in scores:
        tie = (f", any optimal first move {scores['test_any_optimal_det']:.3f} ({scores['test_ties']:.1%} of them "
               f"tied)" if "test_any_optimal_det" in scores else "")
        print(f"IM-DET held-out accuracy {scores['test_accuracy_det']:.3f}{tie} on {scores['test_examples']} "
              f"examples of arrangements {scores['test_arrangements']}")
    print(f"wrote {out}")
    if args.plots:
        import cv2

        d = Path(args.plots)
        d.mkdir(parents=True, exist_ok=True)
        png = d / "fig6-im.png"
        if not cv2.imwrite(str(png), figure6(model, ex.states[0])):
            print(f"error: {png}: cv2.imwrite failed", file=sys.stderr)
            return 1
        print(f"wrote {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
