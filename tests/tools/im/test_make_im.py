"""The IM part of make models (tools/im/make_im.py), and the collection's dataset as
tools/im/train_im.py reads it."""
import dataclasses
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pta.blob import BlobMapping
from pta.inverse import InverseModel
from robot.collect.im import collect_im
from robot.config import load_config
from robot.datasets.im import NO_LABEL, load_im_dataset
from robot.modelfiles.fm import load_model
from tools.im.make_im import heldout_scores

ROOT = Path(__file__).resolve().parents[3]
IM = ROOT / "data" / "arrangements" / "im"


@pytest.fixture(scope="module")
def dataset(tmp_path_factory):
    d = tmp_path_factory.mktemp("im-setups")
    shutil.copy(IM / "im-02.yaml", d / "im-02.yaml")
    cfg = load_config()
    cfg = dataclasses.replace(cfg, robot=dataclasses.replace(cfg.robot, port="sim://make-im-test"),
                              collect_im=dataclasses.replace(cfg.collect_im, steps=12, headings=2))
    out = tmp_path_factory.mktemp("im") / "ds"
    collect_im(cfg, out, seed=7, progress=False, set_ups=d)
    return out


def test_train_im_reads_the_collection_as_written(dataset):
    from tools.im.train_im import load_examples

    ds = load_im_dataset(dataset)
    ex = load_examples(dataset)
    keep = [seq.labels != NO_LABEL for seq in ds]
    assert len(ex.labels) == sum(int(k.sum()) for k in keep) and ex.n_unlabelled == sum(int((~k).sum()) for k in keep)
    np.testing.assert_array_equal(ex.labels, np.concatenate([seq.labels[k] for seq, k in zip(ds, keep)]))
    # the config leaves forward.tactile_w null: the FM file's threshold
    assert load_config().forward.tactile_w is None
    assert set(ex.arrangement) == {0} and ex.meta["tactile_w"] == load_model(ROOT / "models" / "fm.yaml")[1]["tactile"]["w"]
    row = 0
    for seq, k in zip(ds, keep):
        st = seq.states[k]
        np.testing.assert_array_equal(ex.states[row:row + len(st), :st.shape[1]], st)
        row += len(st)


def _model(means_offset: float | None) -> InverseModel:
    """Betas zero (every q-hat 0.5), or beta = 1 on pixel 0 with x-bar -0.1 there (every q-hat >= 0.6)."""
    cfg = load_config()
    blob = BlobMapping(cfg.im.blob_h_of_w, cfg.im.blob_radius_scale, cfg.perception.pan_w, cfg.perception.pan_h)
    means, betas = np.zeros((3, blob.n_pixels)), np.zeros((3, blob.n_pixels))
    if means_offset is not None:
        betas[:, 0], means[:, 0] = 1.0, means_offset
    return InverseModel(means, betas, blob, 215.0)


def test_heldout_scores_count_agreement_per_module_and_overall(dataset):
    lab = np.concatenate([seq.labels[seq.labels != NO_LABEL] for seq in load_im_dataset(dataset)]).astype(int)
    n = {m: int(np.sum(lab == m)) for m in (0, 1, 2)}
    assert min(n.values()) > 0
    # every q-hat 0.5: each module says its second move (q > 0.5 is m1), DET ties to F
    s = heldout_scores(_model(None), dataset)
    assert s["examples"] == len(lab) and s["label_counts"] == [n[0], n[1], n[2]]
    assert s["accuracy_det"] == pytest.approx(n[0] / len(lab))
    assert s["modules"]["forward-left"]["accuracy"] == pytest.approx(n[1] / (n[0] + n[1]))
    assert s["modules"]["forward-right"]["accuracy"] == pytest.approx(n[2] / (n[0] + n[2]))
    assert s["modules"]["left-right"]["accuracy"] == pytest.approx(n[2] / (n[1] + n[2]))
    # every q-hat above 0.5: each module says its first move, DET says F
    s = heldout_scores(_model(-0.1), dataset)
    assert s["modules"]["forward-left"]["accuracy"] == pytest.approx(n[0] / (n[0] + n[1]))
    assert s["modules"]["left-right"]["accuracy"] == pytest.approx(n[1] / (n[1] + n[2]))
    assert s["accuracy_det"] == pytest.approx(n[0] / len(lab))


def test_make_im_refuses_dataset_with_out_in_one_line(tmp_path):
    r = subprocess.run([sys.executable, "-m", "tools.im.make_im", "--dataset", str(tmp_path), "--out", str(tmp_path)],
                       cwd=ROOT, capture_output=True, text=True, env=dict(os.environ, PYTHONPATH=str(ROOT)), timeout=60)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1 and "--dataset" in r.stderr


def test_make_im_trains_on_everything_only_with_a_heldout_set(tmp_path):
    r = subprocess.run([sys.executable, "-m", "tools.im.make_im", "--dataset", str(tmp_path), "--train-all"],
                       cwd=ROOT, capture_output=True, text=True, env=dict(os.environ, PYTHONPATH=str(ROOT)), timeout=60)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1 and "--train-all" in r.stderr


def test_heldout_scores_with_any_optimal_first_move(dataset):
    ds = load_im_dataset(dataset)
    assert all(seq.has_first_costs for seq in ds)          # the collection records format 2
    opt = np.concatenate([seq.optimal()[seq.labels != NO_LABEL] for seq in ds])
    lab = np.concatenate([seq.labels[seq.labels != NO_LABEL] for seq in ds]).astype(int)
    assert opt[np.arange(len(lab)), lab].all()
    s = heldout_scores(_model(None), dataset)              # DET says F; every module its second move
    assert s["any_optimal_det"] == pytest.approx(np.mean(opt[:, 0]))
    assert s["ties"] == pytest.approx(np.mean(opt.sum(axis=1) > 1))
    fl = s["modules"]["forward-left"]                      # says L where F or L is optimal
    sel = opt[:, 0] | opt[:, 1]
    assert fl["any_optimal_examples"] == int(sel.sum()) and fl["any_optimal"] == pytest.approx(np.mean(opt[sel, 1]))
    assert s["any_optimal_det"] >= s["accuracy_det"]


def test_a_lost_robot_link_stops_make_im_with_one_line_and_exit_1(tmp_path, monkeypatch, capsys):
    from robot.errors import RobotConnectionError
    from tools.im import make_im

    def lost(*a, **k):
        raise RobotConnectionError("turn(15 deg): the link to the robot on sim:// is down (no SIP for 0.5 s)")

    monkeypatch.setattr(make_im, "collect", lost)
    assert make_im.main(["--out", str(tmp_path / "im"), "--model", str(tmp_path / "im.npz")]) == 1
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "link to the robot" in err and "rerun the same command to resume" in err
    assert not (tmp_path / "im.npz").exists()
