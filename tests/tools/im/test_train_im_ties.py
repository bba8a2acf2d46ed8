"""Tie-aware targets and scores of the IM training (tools/im/train_im.py): module targets,
agreement with the label and with any equally cheap optimal first move, worked by hand;
the component rules; format 2 datasets read, checked and trained on."""
import numpy as np
import pytest

from pta.blob import BlobMapping
from robot.modelfiles.im import load_im
from tests.helpers.im_synth import make_dataset, rule_config
from tools.im import train_im

MAP = BlobMapping((-2.239, 0.6501, -0.001803))
LABELS = np.array([0, 1, 1, 2, 0])
OPTIMAL = np.array([[1, 0, 0], [0, 1, 1], [1, 1, 0], [0, 0, 1], [1, 0, 1]], bool)


def _ex(optimal=OPTIMAL):
    n = len(LABELS)
    return train_im.Examples(np.zeros((n, 1, 3)), LABELS, np.zeros(n, int), np.arange(n), {}, 0, optimal)


def test_module_targets_by_labels_and_by_ties():
    sel, q = train_im.module_targets(_ex(), 0, 1, "labels")            # forward-left, the paper's
    np.testing.assert_array_equal(sel, [1, 1, 1, 0, 1])
    np.testing.assert_array_equal(q[sel], [1, 0, 0, 1])
    sel, q = train_im.module_targets(_ex(), 0, 1, "ties")              # F alone, L alone, both, -, F alone
    np.testing.assert_array_equal(sel, [1, 1, 1, 0, 1])
    np.testing.assert_array_equal(q[sel], [1, 0, 0.5, 1])
    sel, q = train_im.module_targets(_ex(), 1, 2, "ties")              # left-right: -, both, L, R, R
    np.testing.assert_array_equal(sel, [0, 1, 1, 1, 1])
    np.testing.assert_array_equal(q[sel], [0.5, 1, 0, 0])
    with pytest.raises(ValueError, match="pta-im-dataset/2"):
        train_im.module_targets(_ex(None), 1, 2, "ties")
    with pytest.raises(ValueError, match="targets"):
        train_im.module_targets(_ex(), 1, 2, "both")


# module outputs (F-L, F-R, L-R) whose DET moves are F, R, L, F, R (g = min of each move's two q-hats)
Q = np.array([[0.9, 0.9, 0.5], [0.9, 0.1, 0.1], [0.1, 0.9, 0.9], [0.9, 0.9, 0.5], [0.9, 0.1, 0.1]])


def test_agreement_with_the_label_and_with_any_optimal_move():
    from pta.inverse import decide_det
    np.testing.assert_array_equal(decide_det(Q), [0, 2, 1, 0, 2])
    a = train_im.agreement(Q, LABELS, OPTIMAL)
    # labels F L L R F: right at 0 and 2; optimal sets {F} {L,R} {F,L} {R} {F,R}: right at 0, 1, 2, 4
    assert a == {"accuracy": pytest.approx(2 / 5), "any_optimal": pytest.approx(4 / 5), "ties": pytest.approx(3 / 5)}
    assert train_im.agreement(Q, LABELS, None) == {"accuracy": pytest.approx(2 / 5)}
    # left-right (q > 0.5 means L): says -, R, L, R, R; labelled L or R: steps 1 (wrong), 2, 3 (right)
    m = train_im.module_agreement(Q, LABELS, OPTIMAL, 2)
    assert m["examples"] == 3 and m["accuracy"] == pytest.approx(2 / 3)
    # L or R optimal at 1, 2, 3, 4: R, L, R, R are all optimal there
    assert m["any_optimal_examples"] == 4 and m["any_optimal"] == 1.0
    # forward-right (q > 0.5 means F): says F, R, F, F, R; F or R optimal at 0, 1, 2, 3, 4: F ok, R ok,
    # F ok, F wrong (only R), R ok
    m = train_im.module_agreement(Q, LABELS, OPTIMAL, 1)
    assert (m["any_optimal_examples"], m["any_optimal"]) == (5, pytest.approx(4 / 5))
    assert m["examples"] == 3 and m["accuracy"] == pytest.approx(1 / 3)        # steps 0, 3, 4: F ok, F wrong, R wrong


def test_min_mse_rule_takes_the_least_error_and_one_se_a_smaller_k():
    rng = np.random.default_rng(2)
    X = rng.normal(size=(300, 40))
    q = (X[:, 0] + 0.7 * X[:, 1] + 0.3 * rng.normal(size=300) > 0).astype(float)
    g = np.arange(300) // 10
    k_min, t_min = train_im.choose_components(X, q, g, max_k=12, folds=5, rule="min-mse")
    k_se, t_se = train_im.choose_components(X, q, g, max_k=12, folds=5, rule="one-se")
    assert t_min["mse"] == t_se["mse"] and (t_min["rule"], t_se["rule"]) == ("min-mse", "one-se")
    assert k_min == t_min["best_k"] == int(np.argmin(t_min["mse"])) + 1
    assert k_se <= k_min
    with pytest.raises(ValueError, match="rule"):
        train_im.choose_components(X, q, g, max_k=12, folds=5, rule="max")


def test_a_format_2_dataset_gives_the_optimal_moves(tmp_path):
    ds = make_dataset(tmp_path / "ds", np.random.default_rng(5), n_arrangements=4, starts=2, steps=20, costs=True)
    ex = train_im.load_examples(ds)
    rows = []
    for p in sorted(ds.glob("seq-*.npz")):
        with np.load(p) as z:
            keep = z["labels"] != 255
            fc = z["first_costs"][keep]
        rows.append(fc == fc.min(axis=1, keepdims=True))
    np.testing.assert_array_equal(ex.optimal, np.concatenate(rows))
    assert ex.optimal[np.arange(len(ex.labels)), ex.labels].all()      # the label is always optimal
    assert (ex.optimal.sum(axis=1) == 2).any()                          # and ties occur
    assert train_im.load_examples(make_dataset(tmp_path / "old", np.random.default_rng(5), 2, 1, 5)).optimal is None


def test_first_costs_that_contradict_a_label_are_refused_in_one_line(tmp_path, capsys):
    ds = make_dataset(tmp_path / "ds", np.random.default_rng(6), n_arrangements=3, starts=1, steps=6, costs=True)
    with np.load(ds / "seq-00001.npz") as z:
        a = dict(z)
    t = int(np.nonzero(a["labels"] != 255)[0][0])
    lab = int(a["labels"][t])
    a["first_costs"][t] = 5.0
    a["first_costs"][t, lab] = 50.0                 # the labelled move is the dearest
    np.savez(ds / "seq-00001.npz", **a)
    assert train_im.main([str(ds), "--out", str(tmp_path / "im.npz")]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and f"seq-00001.npz: first_costs: step {t}: label {lab} is not" in err
    del a["first_costs"]
    np.savez(ds / "seq-00001.npz", **a)
    assert train_im.main([str(ds), "--out", str(tmp_path / "im.npz")]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "seq-00001.npz" in err and "first_costs" in err


def test_training_with_tie_targets(tmp_path, capsys):
    ds = make_dataset(tmp_path / "ds", np.random.default_rng(7), n_arrangements=16, starts=2, steps=15, costs=True)
    ex = train_im.load_examples(ds)
    model, sc = train_im.train(ex, MAP, 215.0, max_k=6, folds=4, test_fraction=0.25,
                               rng=np.random.default_rng(0), targets="ties", components="min-mse")
    tr = ~np.isin(ex.arrangement, sc["test_arrangements"])
    both = ex.optimal[:, 1] & ex.optimal[:, 2]
    lr = sc["modules"]["left-right"]
    assert lr["n_ties"] == int(np.sum(tr & both)) > 0
    # examples of L alone (q = 1) and of R alone (q = 0); the ties are neither
    assert lr["n_examples"] == [int(np.sum(tr & ex.optimal[:, 1] & ~both)), int(np.sum(tr & ex.optimal[:, 2] & ~both))]
    assert sc["targets"] == "ties" and sc["components_rule"] == "min-mse"
    assert sc["test_any_optimal_det"] >= sc["test_accuracy_det"]
    assert 0 < sc["test_ties"] < 1
    # the command line reads im.targets from the config (at most 6 components, as above: the
    # config's 20 only cost time); format 1 with ties: one line, exit 2
    out = tmp_path / "im.npz"
    assert train_im.main([str(ds), "--out", str(out), "--max-components", "6",
                          "--config", rule_config(tmp_path, targets="ties")]) == 0
    assert "any optimal first move" in capsys.readouterr().out
    assert load_im(out, expect_tactile_w=215.0)[1]["scores"]["targets"] == "ties"     # trained on the ties
    old = make_dataset(tmp_path / "old", np.random.default_rng(7), n_arrangements=4, starts=1, steps=10)
    assert train_im.main([str(old), "--out", str(tmp_path / "x.npz"),
                          "--config", rule_config(tmp_path, targets="ties")]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "pta-im-dataset/2" in err and not (tmp_path / "x.npz").exists()
