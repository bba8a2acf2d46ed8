"""Grouped cross-validation of the whole IM on a training set: how the training choices agree.

    python -m tools.im.cv_im DATASET [--config F] [--max-components K] [--folds N] [--seed S]

For each choice of module targets (``im.targets``: labels, and ties when the dataset records
each first move's least cost) the examples of DATASET (tools/im/train_im.py's format) are split
by ``sklearn.model_selection.GroupKFold`` over arrangements (``--folds``, default
``im.cv_folds``); on each split the three modules are fitted with K components on the training
part (one fit holds every k <= K, train_im.pls_prefix_betas) and predict the validation part.
Reported, for each component rule (``im.components``: min-mse, one-se, on the modules' CV errors
of these folds) and for k = 1..K in every module: IM-DET's agreement with the search on the
validation frames, strict (its move is the label) and with any equally cheap optimal first
move (format 2).  This is how ``im.targets`` and ``im.components`` were chosen: on the training
set only, never on the held-out arrangements; the rules' figures share the folds they choose
on, so they flatter both rules alike.  With the config's augmentation (tools/im/augment.py) the
copies train in their originals' folds and only collected frames are validated, as train_im does.

Exit 0, 2 on bad input (one line).
"""
from __future__ import annotations

import argparse
import sys

import numpy as np

from pta.inverse import PAIRS
from tools.im.examples import COMPONENT_RULES, TARGETS, agreement, module_targets


def cv_outputs(X, ex, targets: str, max_k: int, folds: int, collected=None):
    """Module outputs of every example when validated: q (N, 3, K) for k = 1..K, and each
    module's CV squared error (n_folds, 3, K) on its own examples and targets.  collected :
    None, or (N,) bool: the examples validated on (the others, augmented copies, only train;
    they share their originals' arrangement, hence their fold); q is NaN for the others."""
    from sklearn.cross_decomposition import PLSRegression
    from sklearn.model_selection import GroupKFold

    splits = list(GroupKFold(n_splits=folds).split(X, ex.labels, ex.arrangement))
    q_all = np.full((len(X), 3, max_k), np.nan)
    err = np.zeros((len(splits), 3, max_k))
    for f, (tr, va) in enumerate(splits):
        va = va if collected is None else va[collected[va]]
        for j, (m1, m2) in enumerate(PAIRS):
            sel, q = module_targets(ex, m1, m2, targets)
            t_idx = tr[sel[tr]]
            if len(np.unique(q[t_idx])) < 2 or len(t_idx) <= max_k:
                raise ValueError(f"fold {f + 1}: module {m1.name.lower()}-{m2.name.lower()} has {len(t_idx)} "
                                 f"training examples of {len(np.unique(q[t_idx]))} targets (needs both moves and "
                                 f"more than {max_k})")
            Xs = X[t_idx]
            cols = np.nonzero(Xs.min(axis=0) != Xs.max(axis=0))[0]
            pls = PLSRegression(n_components=max_k, scale=False).fit(Xs[:, cols], q[t_idx])
            scores = (X[va][:, cols] - Xs[:, cols].mean(axis=0)) @ pls.x_rotations_
            q_all[va, j] = float(np.mean(q[t_idx])) + np.cumsum(scores * pls.y_loadings_[0], axis=1)
            v = va[sel[va]]
            err[f, j] = np.mean((q_all[v, j] - q[v, None]) ** 2, axis=0)
    return q_all, err


def rule_components(err: np.ndarray, rule: str) -> list[int]:
    """Components per module (1-based) by ``rule`` on CV errors (n_folds, 3, K)."""
    mean, se = err.mean(axis=0), err.std(axis=0, ddof=1) / np.sqrt(err.shape[0])
    best = mean.argmin(axis=1)
    if rule == "min-mse":
        return [int(b) + 1 for b in best]
    return [int(np.nonzero(mean[j] <= mean[j, best[j]] + se[j, best[j]])[0][0]) + 1 for j in range(3)]


def report(ex, X, max_k: int, folds: int, collected=None) -> dict:
    """{targets: {"rules": {rule: {components, accuracy, any_optimal}}, "common": [per k ...]}};
    collected as :func:`cv_outputs` (the agreement is measured on those alone)."""
    out = {}
    val = ex if collected is None else ex.take(collected)
    for targets in TARGETS:
        if targets == "ties" and ex.optimal is None:
            continue
        q, err = cv_outputs(X, ex, targets, max_k, folds, collected)
        q = q if collected is None else q[collected]
        res = {"rules": {}, "common": []}
        for rule in COMPONENT_RULES:
            ks = rule_components(err, rule)
            qk = np.stack([q[:, j, ks[j] - 1] for j in range(3)], axis=-1)
            res["rules"][rule] = {"components": ks, **agreement(qk, val.labels, val.optimal)}
        res["common"] = [agreement(q[:, :, k], val.labels, val.optimal) for k in range(max_k)]
        out[targets] = res
    return out


def main(argv: list[str] | None = None) -> int:
    from pta.blob import draw
    from robot.config import load_config
    from robot.errors import BadInputError, report_error
    from robot.modelfiles.im import blob_mapping_from_config
    from tools.im.augment import augmenter
    from tools.im.examples import dataset_tactile_w, load_examples

    ap = argparse.ArgumentParser(prog="python -m tools.im.cv_im", description=__doc__.splitlines()[0])
    ap.add_argument("dataset")
    ap.add_argument("--config", default=None)
    ap.add_argument("--max-components", type=int, default=None, help="default im.max_components")
    ap.add_argument("--folds", type=int, default=None, help="default im.cv_folds")
    ap.add_argument("--seed", type=int, default=0, help="seed of the augmentation's turns (as train_im --seed)")
    args = ap.parse_args(argv)
    try:
        cfg = load_config(args.config)
        ex = load_examples(args.dataset)
        max_k = args.max_components or cfg.im.max_components
        folds = args.folds or cfg.im.cv_folds
        n_arr = len(np.unique(ex.arrangement))
        if not 2 <= folds <= n_arr:
            raise BadInputError(f"--folds: {folds} folds need 2..{n_arr} (the dataset's arrangements)")
        if max_k < 1:
            raise BadInputError(f"--max-components: {max_k} is below 1")
        where = f"{args.dataset}/manifest.yaml"
        augment_fn = augmenter(cfg, ex.meta, where, dataset_tactile_w(ex, cfg, where), args.seed, progress=True)
        collected = None
        if augment_fn is not None:       # as train_im trains: copies in training folds, validated on collected frames
            n = len(ex.labels)
            ex, _ = augment_fn(ex)
            collected = np.arange(len(ex.labels)) < n
            print(f"augmentation: {n} examples -> {len(ex.labels)} (validated on the {n} collected)")
        X = draw(ex.states, blob_mapping_from_config(cfg)).reshape(len(ex.states), -1).astype(np.float64)
        try:
            rep = report(ex, X, max_k, folds, collected)
        except ValueError as err:
            raise BadInputError(f"{args.dataset}: {err}") from err
    except BadInputError as err:
        return report_error("cv_im", err)
    ex = ex if collected is None else ex.take(collected)
    print(f"{args.dataset}: {len(ex.labels)} frames, {n_arr} arrangements, {folds} folds by arrangement"
          + (f"; {np.mean(ex.optimal.sum(axis=1) > 1):.1%} of the frames have tied first moves"
             if ex.optimal is not None else "; first costs not recorded (format 1)"))
    for targets, res in rep.items():
        for rule, r in res["rules"].items():
            tie = f"  any optimal {r['any_optimal']:.3f}" if "any_optimal" in r else ""
            print(f"targets {targets:6s} components {rule:7s} {r['components']}: IM-DET agrees {r['accuracy']:.3f}{tie}")
        print(f"targets {targets:6s} k in every module, 1..{max_k}:")
        print("  agrees      " + " ".join(f"{a['accuracy']:.3f}" for a in res["common"]))
        if "any_optimal" in res["common"][0]:
            print("  any optimal " + " ".join(f"{a['any_optimal']:.3f}" for a in res["common"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
