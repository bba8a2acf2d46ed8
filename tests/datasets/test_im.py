"""IM dataset files (robot/datasets/im.py): round trip of a collected start, bad files refused naming them."""
import numpy as np
import pytest

from robot.datasets.im import ImSequence, load_im_sequence


def _seq():
    t, k = 3, 2
    states = np.full((t, k, 3), np.nan)
    states[:, 0] = [[120.0, 10.0, 130.0], [125.0, 12.0, 131.0], [130.0, 14.0, 132.0]]
    states[2, 1] = [60.0, -400.0, 110.0]
    colors = np.where(np.isnan(states[..., 0]), -1, 1)
    return ImSequence(states=states, heights=states[..., 0] / 3, colors=colors, labels=[0, 1, 255],
                      cost=[0.0, 30.0, np.inf], first_costs=[[0.0, 40.0, np.inf], [np.inf, 30.0, 30.0],
                                                             [np.inf, np.inf, np.inf]], feasible=[True, True, False], start_contact=[False, False, True],
                      best=["FFFFFFF", "LFFFFFF", ""], n_predictions=[7, 12, 40], moves=[0, 1, 2],
                      odom=np.zeros((t, 3)), true_pose=np.full((t, 3), np.nan), arrangement=4, start=6,
                      info={"set_up": "im-05", "end": "length"})


def test_a_start_round_trips_through_its_file(tmp_path):
    seq = _seq()
    path = tmp_path / "seq-00000.npz"
    np.savez_compressed(path, **seq.arrays())
    back = load_im_sequence(path)
    for key in ("states", "heights", "colors", "labels", "cost", "first_costs", "feasible", "start_contact", "best",
                "moves"):
        np.testing.assert_array_equal(getattr(back, key), getattr(seq, key))
    assert (back.arrangement, back.start, back.info) == (4, 6, seq.info)
    assert back.label_counts() == {"F": 1, "L": 1, "R": 0, "none": 1}


def test_a_label_without_a_feasible_search_or_padding_with_a_colour_is_refused():
    with pytest.raises(ValueError, match="labels"):
        ImSequence(**{**_seq().__dict__, "labels": [0, 1, 2]})
    colors = np.ones((3, 2), int)
    with pytest.raises(ValueError, match="colors"):
        ImSequence(**{**_seq().__dict__, "colors": colors})


def test_a_corrupt_sequence_file_is_refused_naming_it(tmp_path):
    from robot.datasets.fm import DatasetError

    good = tmp_path / "good.npz"
    np.savez_compressed(good, **_seq().arrays())
    bad = tmp_path / "seq-00000.npz"
    bad.write_bytes(good.read_bytes()[:200])
    with pytest.raises(DatasetError, match="seq-00000.npz: corrupt"):
        load_im_sequence(bad)


def test_optimal_first_moves_are_the_ties_of_least_cost():
    seq = _seq()
    assert seq.has_first_costs
    # step 0: F alone (0 < 40); step 1: L and R both 30 (label L, the smaller); step 2: none
    np.testing.assert_array_equal(seq.optimal(), [[True, False, False], [False, True, True], [False, False, False]])


@pytest.mark.parametrize("fc, word", [([[0.0, 40.0, np.inf], [np.inf, 40.0, 30.0], [np.inf] * 3], "label 1 is not"),
                                      ([[0.0, 40.0, np.inf], [np.inf, 40.0, 40.0], [np.inf] * 3], "least 40.0 is not the cost 30.0"),
                                      ([[0.0, np.nan, 5.0], [np.inf, 30.0, 30.0], [np.inf] * 3], "NaN"),
                                      ([[0.0, -1.0, 5.0], [np.inf, 30.0, 30.0], [np.inf] * 3], "negative")])
def test_first_costs_that_contradict_the_label_or_cost_are_refused(fc, word):
    with pytest.raises(ValueError, match=word):
        ImSequence(**{**_seq().__dict__, "first_costs": fc})


def test_any_move_of_least_cost_may_be_the_label():
    # Step 1 ties L and R at 30: R is as good a label as L (the clearance tie-break may pick
    # it), F at 40 is not, and step 0's F (0 < 40) may not be replaced by L.
    base = _seq().__dict__
    assert ImSequence(**{**base, "labels": [0, 2, 255]}).labels[1] == 2
    for labels, step in (([0, 0, 255], 1), ([1, 1, 255], 0), ([0, 1, 0], 2)):
        with pytest.raises(ValueError, match=f"step {step}: label"):
            ImSequence(**{**base, "labels": labels, **({"feasible": [True, True, True]} if step == 2 else {})})


def _as_version_1(arrays: dict) -> dict:
    a = {k: v for k, v in arrays.items() if k != "first_costs"}
    a["version"] = np.array(1, np.int32)
    return a


def test_a_format_1_file_is_read_with_unknown_first_costs(tmp_path):
    path = tmp_path / "seq-00000.npz"
    np.savez_compressed(path, **_as_version_1(_seq().arrays()))
    back = load_im_sequence(path)
    assert not back.has_first_costs and np.isnan(back.first_costs).all()
    np.testing.assert_array_equal(back.labels, [0, 1, 255])
    # without the costs, the optimal moves are the labels alone
    np.testing.assert_array_equal(back.optimal(), [[True, False, False], [False, True, False], [False, False, False]])


def test_version_and_first_costs_must_agree(tmp_path):
    from robot.datasets.fm import DatasetError

    a = _seq().arrays()
    np.savez_compressed(tmp_path / "a.npz", **{k: v for k, v in a.items() if k != "first_costs"})
    with pytest.raises(DatasetError, match="a.npz: first_costs: missing in a version 2 file"):
        load_im_sequence(tmp_path / "a.npz")
    np.savez_compressed(tmp_path / "b.npz", **{**a, "version": np.array(1, np.int32)})
    with pytest.raises(DatasetError, match="b.npz: first_costs: in a version 1 file"):
        load_im_sequence(tmp_path / "b.npz")
    np.savez_compressed(tmp_path / "c.npz", **{**a, "version": np.array(3, np.int32)})
    with pytest.raises(DatasetError, match="c.npz: version"):
        load_im_sequence(tmp_path / "c.npz")


def test_a_format_1_folder_is_read_but_never_resumed(tmp_path):
    from robot.datasets.fm import DatasetError
    from robot.datasets.im import ImDatasetWriter, load_im_dataset

    new = tmp_path / "new"
    w = ImDatasetWriter(new, ["red", "green"], {"seed": 1})
    w.write(0, _seq())
    assert load_im_dataset(new).sequences[0][1].has_first_costs
    old = tmp_path / "old"
    old.mkdir()
    np.savez_compressed(old / "seq-00000.npz", **_as_version_1(_seq().arrays()))
    text = (new / "manifest.yaml").read_text().replace("pta-im-dataset/2", "pta-im-dataset/1")
    (old / "manifest.yaml").write_text(text)
    ds = load_im_dataset(old)
    assert len(ds) == 1 and not ds.sequences[0][1].has_first_costs
    before = (old / "manifest.yaml").read_bytes()
    with pytest.raises(DatasetError, match="manifest.yaml: format: 'pta-im-dataset/1' is an older IM dataset"):
        ImDatasetWriter(old, ["red", "green"], {"seed": 1})
    assert (old / "manifest.yaml").read_bytes() == before          # nothing touched
    # a format 2 folder holding a format 1 file (mixed) is refused naming the file
    np.savez_compressed(new / "seq-00001.npz", **_as_version_1(_seq().arrays()))
    with pytest.raises(DatasetError, match="seq-00001.npz: first_costs missing"):
        load_im_dataset(new)
