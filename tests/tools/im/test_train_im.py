"""IM training (tools/im/train_im.py): sklearn's PLS as Eq. 4, component choice, and a synthetic dataset."""
import numpy as np
import pytest
import yaml
from sklearn.cross_decomposition import PLSRegression

from pta.blob import BlobMapping, draw
from pta.inverse import InverseModel
from robot.modelfiles.im import load_im, sidecar
from tests.helpers.im_synth import make_dataset, rule, rule_config
from tools.im import train_im

MAP = BlobMapping((-2.239, 0.6501, -0.001803))


def blob_data(rng, n):
    w = rng.uniform(20, 220, (n, 4))
    x = rng.uniform(-785, 785, (n, 4))
    s = np.stack([w, x, 84.6 + 0.328 * w], -1)
    s[rng.random((n, 4)) < 0.3] = np.nan
    return s, draw(s, MAP).reshape(n, -1).astype(float)


def test_sklearn_predict_equals_eq4_and_the_span_path():
    rng = np.random.default_rng(0)
    s, X = blob_data(rng, 240)
    # imbalanced classes: the intercept (share of q = 1) is not 0.5, so x-bar must absorb it
    q = (np.nan_to_num(s[:, :, 1], nan=999) < 0).any(axis=1).astype(float)
    q[:40] = 1.0
    assert abs(q.mean() - 0.5) > 0.05
    models = [PLSRegression(n_components=k, scale=False).fit(X, q) for k in (2, 3, 5)]
    xbars, betas = zip(*(train_im.eq4_from_pls(p, X.mean(axis=0)) for p in models))
    s_new, X_new = blob_data(rng, 50)
    for p, xb, b in zip(models, xbars, betas):
        np.testing.assert_allclose(0.5 + (X_new - xb) @ b, p.predict(X_new).reshape(-1), rtol=0, atol=1e-9)
    im = InverseModel(np.array(xbars), np.array(betas), MAP, 215.0)
    want = np.stack([p.predict(X_new).reshape(-1) for p in models], -1)
    np.testing.assert_allclose(im.qhat(s_new), want, rtol=0, atol=1e-9)


def test_prefix_of_a_k_component_fit_is_the_smaller_fit():
    rng = np.random.default_rng(1)
    _, X = blob_data(rng, 150)
    q = (X[:, 30 * 197 + 90] > 0).astype(float)
    big = PLSRegression(n_components=6, scale=False).fit(X, q)
    for k in range(1, 7):
        small = PLSRegression(n_components=k, scale=False).fit(X, q)
        np.testing.assert_allclose(train_im.pls_prefix_betas(big, k), small.coef_.reshape(-1), rtol=1e-6,
                                   atol=1e-9 * np.abs(small.coef_).max())


def test_one_standard_error_rule_on_a_known_signal():
    # q depends on 2 directions of a 40-dim X, plus noise: CV must stop near 2, not at the cap
    rng = np.random.default_rng(2)
    X = rng.normal(size=(300, 40))
    q = (X[:, 0] + 0.7 * X[:, 1] + 0.3 * rng.normal(size=300) > 0).astype(float)
    k, table = train_im.choose_components(X, q, np.arange(300) // 10, max_k=12, folds=5)
    mse, se = np.array(table["mse"]), np.array(table["se"])
    best = int(np.argmin(mse))
    assert table["best_k"] == best + 1 and len(mse) == 12
    assert mse[k - 1] <= mse[best] + se[best]
    assert all(mse[j] > mse[best] + se[best] for j in range(k - 1))   # the smallest such k
    assert 1 <= k <= 4
    # the table's errors (all k from one K-component fit per fold) are those of separate k-component fits
    from sklearn.model_selection import GroupKFold
    groups = np.arange(300) // 10
    for kk in (1, 2, 5):
        errs = []
        for tr, va in GroupKFold(n_splits=5).split(X, q, groups):
            p = PLSRegression(n_components=kk, scale=False).fit(X[tr], q[tr])
            errs.append(np.mean((p.predict(X[va]).reshape(-1) - q[va]) ** 2))
        assert mse[kk - 1] == pytest.approx(np.mean(errs), rel=1e-9)


def test_training_on_a_synthetic_dataset_by_the_command_line(tmp_path, capsys):
    ds = make_dataset(tmp_path / "ds", np.random.default_rng(2), n_arrangements=30, starts=2, steps=10)
    # the dataset's labels are the rule's
    ex = train_im.load_examples(ds)
    assert all(rule(s) == lab for s, lab in zip(ex.states[:100], ex.labels[:100]))
    out = tmp_path / "models" / "im.npz"
    rc = train_im.main([str(ds), "--out", str(out), "--max-components", "10", "--plots", str(tmp_path / "plots"),
                        "--seed", "0", "--config", rule_config(tmp_path)])
    assert rc == 0
    text = capsys.readouterr().out
    assert "IM-DET held-out accuracy" in text
    model, meta = load_im(out, expect_tactile_w=215.0)
    sc = meta["scores"]
    # held out: whole arrangements, none of them seen in training
    test_arr = set(sc["test_arrangements"])
    assert len(test_arr) == round(0.25 * 30)
    assert sc["train_examples"] + sc["test_examples"] == len(ex.labels)
    assert sc["test_examples"] == int(np.isin(ex.arrangement, list(test_arr)).sum())
    # the labels' majority class is ~50 %: the IM must do far better on unseen arrangements
    majority = max(np.bincount(ex.labels[np.isin(ex.arrangement, list(test_arr))])) / sc["test_examples"]
    assert sc["test_accuracy_det"] >= 0.9 > majority + 0.3
    for name, t in sc["modules"].items():
        assert t["test_accuracy"] >= 0.85, name
        assert 1 <= t["components"] <= t["best_k"] <= 10
    # recomputed from the saved model on the held-out examples
    sel = np.isin(ex.arrangement, list(test_arr))
    from pta.inverse import decide_det
    assert np.mean(decide_det(model.qhat(ex.states[sel])) == ex.labels[sel]) == pytest.approx(sc["test_accuracy_det"])
    assert model.n_components == tuple(t["components"] for t in sc["modules"].values())
    assert meta["fm_model"] == "models/fm.yaml" and meta["tactile_w"] == 215.0
    # Fig. 6: blob image on top, 3 means and 3 betas below; betas both white and black
    import cv2
    fig = cv2.imread(str(tmp_path / "plots" / "fig6-im.png"))
    tile_h, tile_w = 42 * 3 + 28, 197 * 3 + 12
    assert fig.shape == (3 * tile_h, 3 * tile_w, 3)
    for j in range(3):   # grey 128 is beta = 0; the largest |beta| of a module is white 255 or black 0
        beta = fig[2 * tile_h + 22:3 * tile_h - 6, j * tile_w + 6:(j + 1) * tile_w - 6, 0].astype(int)
        assert beta.max() > 150 and beta.min() < 105 and (beta.max() == 255 or beta.min() == 0)
        assert np.median(beta) == pytest.approx(128, abs=3)


def test_bad_datasets_exit_2_with_one_line(tmp_path, capsys):
    ds = make_dataset(tmp_path / "ds", np.random.default_rng(3), n_arrangements=3, starts=1, steps=4)
    np.savez(ds / "seq-00001.npz", states=np.zeros((4, 2, 3)), labels=np.array([0, 1, 7, 2], np.uint8))
    assert train_im.main([str(ds), "--out", str(tmp_path / "im.npz")]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "seq-00001.npz: labels: 7" in err
    (ds / "seq-00001.npz").write_bytes(b"PK\x03\x04 truncated")
    assert train_im.main([str(ds), "--out", str(tmp_path / "im.npz")]) == 2
    assert "seq-00001.npz: corrupt" in capsys.readouterr().err
    (ds / "manifest.yaml").write_text(yaml.safe_dump({"format": "pta-fm-dataset/1"}))
    assert train_im.main([str(ds)]) == 2
    assert "format" in capsys.readouterr().err
    assert not (tmp_path / "im.npz").exists()


def test_a_module_without_both_moves_is_bad_input(tmp_path, capsys):
    ds = tmp_path / "ds"
    make_dataset(ds, np.random.default_rng(4), n_arrangements=4, starts=1, steps=6)
    for p in ds.glob("seq-*.npz"):
        with np.load(p) as z:
            a = dict(z)
        a["labels"] = np.where(a["labels"] == 2, 1, a["labels"]).astype(np.uint8)   # no right turns at all
        np.savez(p, **a)
    assert train_im.main([str(ds), "--out", str(tmp_path / "im.npz"), "--config", rule_config(tmp_path)]) == 2
    assert "forward-right: needs training examples of both moves" in capsys.readouterr().err
    assert not sidecar(tmp_path / "im.npz").exists()
