"""The IM's training (paper Sect. 3.3.2): one PLS regression per pair of moves, the number of components
by grouped cross-validation, the conversion to paper Eq. 4 and the held-out scores -- steps 1-5 of
tools/im/train_im.py's docstring (its command line; ``python -m robot refit`` trains with it too,
tools/refit/pipeline.py)."""
from __future__ import annotations

import numpy as np

from pta.blob import BlobMapping, draw
from pta.inverse import PAIRS, InverseModel
from tools.im.examples import Examples, agreement, module_agreement, module_targets
from tools.im.examples import COMPONENT_RULES


# --------------------------------------------------------------------------- PLS
def pls_prefix_betas(pls, k: int) -> np.ndarray:
    """beta (P,) of the first k components of a fitted single-target PLSRegression(scale=False).

    coef = W (P^T W)^-1 q^T; P^T W is upper triangular, so the first k columns of the
    rotations are the rotations of the k-component fit.
    """
    return pls.x_rotations_[:, :k] @ pls.y_loadings_[0, :k]


def eq4_from_pls(pls, x_mean: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(x-bar, beta) of paper Eq. 4 for a fitted single-target PLSRegression.

    x_mean : (P,) the mean of the training images (what the fit centred on).  sklearn
    predicts c + (x - x_mean) . beta with c = intercept_; x-bar = x_mean - (c - 0.5) beta /
    |beta|^2 turns this into 0.5 + beta . (x - x-bar).
    """
    beta = np.asarray(pls.coef_, np.float64).reshape(-1)
    c = float(np.asarray(pls.intercept_).reshape(-1)[0])
    bb = float(beta @ beta)
    if bb == 0.0:
        if abs(c - 0.5) > 1e-12:
            raise ValueError(f"a module with beta = 0 and intercept {c} cannot be written as Eq. 4")
        return np.array(x_mean, np.float64), beta
    return np.asarray(x_mean, np.float64) - (c - 0.5) * beta / bb, beta


def choose_components(X, q, groups, max_k: int, folds: int, rule: str = "one-se") -> tuple[int, dict]:
    """The number of PLS components by grouped K-fold CV and ``rule`` (module docstring, step 3).

    X (N, P) images, q (N,) targets in [0, 1], groups (N,).  Returns (k, table) with table's
    ``mse``, ``se``, ``accuracy`` lists for k = 1..K, ``best_k`` (least mse) and ``rule``.
    """
    if rule not in COMPONENT_RULES:
        raise ValueError(f"rule: {rule!r} is not one of {list(COMPONENT_RULES)}")
    from sklearn.cross_decomposition import PLSRegression
    from sklearn.model_selection import GroupKFold

    n_groups = len(np.unique(groups))
    if n_groups < 2:
        raise ValueError("cross-validation needs examples from at least 2 groups")
    splits = list(GroupKFold(n_splits=min(folds, n_groups)).split(X, q, groups))
    kmax = min(max_k, min(len(tr) for tr, _ in splits) - 1, X.shape[1])
    if kmax < 1:
        raise ValueError("too few examples for cross-validation")
    mse, acc = np.zeros((len(splits), kmax)), np.zeros((len(splits), kmax))
    for f, (tr, va) in enumerate(splits):
        pls = PLSRegression(n_components=kmax, scale=False).fit(X[tr], q[tr])
        t = (X[va] - X[tr].mean(axis=0)) @ pls.x_rotations_                     # (n_va, K) scores
        pred = float(np.mean(q[tr])) + np.cumsum(t * pls.y_loadings_[0], axis=1)  # k = 1..K at once
        mse[f] = np.mean((pred - q[va, None]) ** 2, axis=0)
        acc[f] = np.mean((pred > 0.5) == (q[va, None] > 0.5), axis=0)
    mean = mse.mean(axis=0)
    se = mse.std(axis=0, ddof=1) / np.sqrt(len(splits))     # GroupKFold gives at least 2 folds
    best = int(np.argmin(mean))
    k = best + 1 if rule == "min-mse" else int(np.nonzero(mean <= mean[best] + se[best])[0][0]) + 1
    return k, {"folds": len(splits), "mse": mean.tolist(), "se": se.tolist(),
               "accuracy": acc.mean(axis=0).tolist(), "best_k": best + 1, "rule": rule}


def fit_module(X, q, groups, max_k: int, folds: int, rule: str = "one-se"):
    """One regression module: (x-bar, beta, k, cv table) on images X (N, P), targets q (N,) in [0, 1].

    Pixels that never change over these examples (the top rows no circle reaches) are left
    out of the fit: centred, they are zero columns, whose PLS weights and beta are 0 anyway.
    """
    from sklearn.cross_decomposition import PLSRegression

    cols = np.nonzero(X.min(axis=0) != X.max(axis=0))[0]
    Xv = X[:, cols]
    k, table = choose_components(Xv, q, groups, max_k, folds, rule)
    pls = PLSRegression(n_components=k, scale=False).fit(Xv, q)
    xbar_v, beta_v = eq4_from_pls(pls, Xv.mean(axis=0))
    xbar, beta = X.mean(axis=0), np.zeros(X.shape[1])
    xbar[cols], beta[cols] = xbar_v, beta_v
    table["varying_pixels"] = int(len(cols))
    return xbar, beta, k, table


def train(ex: Examples, blob: BlobMapping, tactile_w: float, max_k: int = 20, folds: int = 5,
          test_fraction: float = 0.25, rng: np.random.Generator | None = None, targets: str = "labels",
          components: str = "one-se", augment=None) -> tuple[InverseModel, dict]:
    """The IM from labelled examples, and its scores (module docstring, steps 1-5); targets and
    components: ``im.targets`` and ``im.components``.  augment : None, or a function of the
    training examples returning (examples to train on, its summary) (step 2b)."""
    rng = rng if rng is not None else np.random.default_rng(0)
    arrs = np.unique(ex.arrangement)
    n_test = int(round(test_fraction * len(arrs))) if len(arrs) > 1 else 0
    n_test = min(max(n_test, 1 if test_fraction > 0 and len(arrs) > 1 else 0), len(arrs) - 1)
    test_arr = np.sort(rng.permutation(arrs)[:n_test])
    is_test = np.isin(ex.arrangement, test_arr)
    fit = ex.take(~is_test)
    aug_info = None
    if augment is not None:
        fit, aug_info = augment(fit)
    X = draw(fit.states, blob).reshape(len(fit.states), -1).astype(np.float64)
    cv_groups = fit.arrangement if len(np.unique(fit.arrangement)) >= folds else fit.sequence
    means, betas, ks, tables = [], [], [], {}
    for m1, m2 in PAIRS:
        sel, q = module_targets(fit, m1, m2, targets)
        n1, n2 = int(np.sum(sel & (q > 0.5))), int(np.sum(sel & (q < 0.5)))
        name = f"{m1.name.lower()}-{m2.name.lower()}"
        if min(n1, n2) < 2:
            raise ValueError(f"module {name}: needs training examples of both moves, got {n1} {m1.name} "
                             f"and {n2} {m2.name}")
        xbar, beta, k, table = fit_module(X[sel], q[sel], cv_groups[sel], max_k, folds, components)
        means.append(xbar)
        betas.append(beta)
        ks.append(k)
        tables[name] = {"n_examples": [n1, n2], **({"n_ties": int(np.sum(sel & (q == 0.5)))}
                                                   if targets == "ties" else {}), "components": k, **table}
    del X
    model = InverseModel(np.array(means), np.array(betas), blob, tactile_w, tuple(ks))
    scores = {"targets": targets, "components_rule": components,
              "train_examples": int((~is_test).sum()), "test_examples": int(is_test.sum()),
              "test_arrangements": [int(a) for a in test_arr], "cv_groups": "arrangement"
              if cv_groups is fit.arrangement else "sequence", "modules": tables}
    if aug_info is not None:
        scores["augmentation"] = aug_info
    if is_test.any():
        X = draw(ex.states[is_test], blob).reshape(int(is_test.sum()), -1).astype(np.float64)
    if is_test.any():
        q = model.qhat_images(X)
        lab = ex.labels[is_test]
        opt = ex.optimal[is_test] if ex.optimal is not None else None
        for j, (m1, m2) in enumerate(PAIRS):
            name = f"{m1.name.lower()}-{m2.name.lower()}"
            a = module_agreement(q, lab, opt, j)
            tables[name]["test_accuracy"], tables[name]["test_examples"] = a.pop("accuracy"), a.pop("examples")
            tables[name].update({f"test_{k}": v for k, v in a.items()})
        a = agreement(q, lab, opt)
        scores["test_accuracy_det"] = a.pop("accuracy")
        scores.update({f"test_{k}_det" if k == "any_optimal" else f"test_{k}": v for k, v in a.items()})
        scores["test_label_counts"] = np.bincount(lab, minlength=3).tolist()
    return model, scores
