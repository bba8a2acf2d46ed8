"""The IM's grouped cross-validation (tools/im/cv_im.py): its validation outputs are those of
separate k-component fits, the component rules on worked errors, the command line."""
import numpy as np
import pytest
from sklearn.cross_decomposition import PLSRegression
from sklearn.model_selection import GroupKFold

from pta.blob import BlobMapping, draw
from tests.helpers.im_synth import make_dataset, rule_config
from tools.im import cv_im, train_im

MAP = BlobMapping((-2.239, 0.6501, -0.001803))


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    ds = make_dataset(tmp_path_factory.mktemp("cv") / "ds", np.random.default_rng(11), n_arrangements=8, starts=2,
                      steps=12, costs=True)
    ex = train_im.load_examples(ds)
    return ds, ex, draw(ex.states, MAP).reshape(len(ex.states), -1).astype(float)


@pytest.mark.parametrize("targets", ["labels", "ties"])
def test_validation_outputs_are_separate_fits_on_the_other_arrangements(data, targets):
    _, ex, X = data
    q, err = cv_im.cv_outputs(X, ex, targets, max_k=5, folds=4)
    splits = list(GroupKFold(n_splits=4).split(X, ex.labels, ex.arrangement))
    tr, va = splits[1]
    assert not set(ex.arrangement[tr]) & set(ex.arrangement[va])
    for j, (m1, m2) in enumerate(train_im.PAIRS):
        sel, target = train_im.module_targets(ex, m1, m2, targets)
        t_idx = tr[sel[tr]]
        for k in (1, 4):
            pls = PLSRegression(n_components=k, scale=False).fit(X[t_idx], target[t_idx])
            np.testing.assert_allclose(q[va, j, k - 1], pls.predict(X[va]).reshape(-1), atol=1e-8)
        v = va[sel[va]]
        pls = PLSRegression(n_components=2, scale=False).fit(X[t_idx], target[t_idx])
        assert err[1, j, 1] == pytest.approx(np.mean((pls.predict(X[v]).reshape(-1) - target[v]) ** 2))
    assert not np.isnan(q).any()                   # every example validated once


def test_augmented_copies_train_in_their_originals_folds_and_are_never_validated(data):
    # copies (here: mirror images with swapped labels) share their originals' arrangement, so
    # GroupKFold keeps them together; only the collected frames are validated
    _, ex, X = data
    from tools.im.augment import concat, mirrored

    m = ex.take(np.arange(len(ex.labels)))
    m = train_im.Examples(mirrored(m.states, 1571), np.array([0, 2, 1])[m.labels], m.arrangement, m.sequence,
                          m.meta, 0, m.optimal[:, [0, 2, 1]])
    big = concat([ex, m])
    Xb = draw(big.states, MAP).reshape(len(big.states), -1).astype(float)
    collected = np.arange(len(big.labels)) < len(ex.labels)
    q, err = cv_im.cv_outputs(Xb, big, "labels", max_k=3, folds=4, collected=collected)
    assert np.isnan(q[~collected]).all() and not np.isnan(q[collected]).any()
    tr, va = list(GroupKFold(n_splits=4).split(Xb, big.labels, big.arrangement))[2]
    va = va[collected[va]]
    sel, target = train_im.module_targets(big, 1, 2, "labels")          # left-right
    t_idx = tr[sel[tr]]
    assert (~collected[t_idx]).any()                                      # the copies train
    pls = PLSRegression(n_components=2, scale=False).fit(Xb[t_idx], target[t_idx])
    np.testing.assert_allclose(q[va, 2, 1], pls.predict(Xb[va]).reshape(-1), atol=1e-8)
    v = va[sel[va]]
    assert err[2, 2, 1] == pytest.approx(np.mean((pls.predict(Xb[v]).reshape(-1) - target[v]) ** 2))
    rep = cv_im.report(big, Xb, 3, 4, collected)
    assert rep["labels"]["common"][1] == train_im.agreement(q[collected][:, :, 1], ex.labels, ex.optimal)


def test_component_rules_on_worked_errors():
    # two folds at m -+ d: mean m, standard error d; least 0.29 at k = 3, within 0.31 first at k = 2
    m, d = np.array([0.5, 0.3, 0.29, 0.31]), 0.02
    err = np.stack([np.tile(m - d, (3, 1)), np.tile(m + d, (3, 1))])
    m3 = np.array([0.305, 0.29, 0.3, 0.5])              # module 3: least at k = 2, 0.305 within 0.31 at k = 1
    err[:, 2] = np.stack([m3 - d, m3 + d])
    assert cv_im.rule_components(err, "min-mse") == [3, 3, 2]
    assert cv_im.rule_components(err, "one-se") == [2, 2, 1]


def test_command_line(data, tmp_path, capsys):
    ds, ex, _ = data
    c = ["--config", rule_config(tmp_path)]
    assert cv_im.main([str(ds), "--max-components", "4", "--folds", "4", *c]) == 0
    out = capsys.readouterr().out
    assert "targets labels components min-mse" in out and "targets ties   components one-se" in out
    assert f"{np.mean(ex.optimal.sum(axis=1) > 1):.1%} of the frames have tied" in out
    old = make_dataset(tmp_path / "old", np.random.default_rng(1), n_arrangements=4, starts=3, steps=10)
    assert cv_im.main([str(old), "--max-components", "3", "--folds", "2", *c]) == 0
    out = capsys.readouterr().out
    assert "targets ties" not in out and "first costs not recorded" in out
    assert cv_im.main([str(old), "--folds", "9", *c]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "--folds: 9" in err
    assert cv_im.main([str(old), "--max-components", "200", "--folds", "2", *c]) == 2   # more components than examples
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "training examples" in err
