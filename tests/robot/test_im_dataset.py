"""IM dataset files (robot/im_dataset.py): round trip of a collected start, bad files refused naming them."""
import numpy as np
import pytest

from robot.im_dataset import ImSequence, load_im_sequence


def _seq():
    t, k = 3, 2
    states = np.full((t, k, 3), np.nan)
    states[:, 0] = [[120.0, 10.0, 130.0], [125.0, 12.0, 131.0], [130.0, 14.0, 132.0]]
    states[2, 1] = [60.0, -400.0, 110.0]
    colors = np.where(np.isnan(states[..., 0]), -1, 1)
    return ImSequence(states=states, heights=states[..., 0] / 3, colors=colors, labels=[0, 1, 255],
                      cost=[0.0, 30.0, np.inf], feasible=[True, True, False], start_contact=[False, False, True],
                      best=["FFFFFFF", "LFFFFFF", ""], n_predictions=[7, 12, 40], moves=[0, 1, 2],
                      odom=np.zeros((t, 3)), true_pose=np.full((t, 3), np.nan), arrangement=4, start=6,
                      info={"set_up": "im-05", "end": "length"})


def test_a_start_round_trips_through_its_file(tmp_path):
    seq = _seq()
    path = tmp_path / "seq-00000.npz"
    np.savez_compressed(path, **seq.arrays())
    back = load_im_sequence(path)
    for key in ("states", "heights", "colors", "labels", "cost", "feasible", "start_contact", "best", "moves"):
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
    from robot.dataset import DatasetError

    good = tmp_path / "good.npz"
    np.savez_compressed(good, **_seq().arrays())
    bad = tmp_path / "seq-00000.npz"
    bad.write_bytes(good.read_bytes()[:200])
    with pytest.raises(DatasetError, match="seq-00000.npz: corrupt"):
        load_im_sequence(bad)
