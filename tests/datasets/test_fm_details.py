"""FM dataset details (robot/datasets/fm.py), each against values worked out by hand: examples only
where a track is seen at t AND t+1, index and colour limits, duplicate track ids, partly-NaN
segments, a foreign version, a listed sequence whose file is gone, segments of every sequence
(model-file defaults: test_models_details.py)."""
import numpy as np
import pytest

from pta.moves import Move
from robot.datasets.fm import (DatasetError, DatasetWriter, Sequence, SequenceBuilder, learning_examples,
                           load_dataset, observed_segments)

COLORS = ("red", "green", "yellow")


def _lost_at_the_end():
    """Track 1 is seen at steps 0 and 1 and lost at 2; track 2 is seen at 1 and 2 only."""
    b = SequenceBuilder()
    b.observe([[50, 20, 100, 100]], [0], [1])
    b.move(Move.FORWARD)
    b.observe([[52, 21, 104, 101], [30, 15, -50, 95]], [0, 1], [1, 2])
    b.move(Move.LEFT)
    b.observe([[30, 15, 10, 95]], [1], [2])
    return b.build()


def test_examples_need_the_track_at_both_steps():
    seq = _lost_at_the_end()
    s, m, ds = learning_examples([seq])
    # (0 -> 1) of track 1 and (1 -> 2) of track 2; nothing from track 1 at step 1 (lost at 2)
    got = sorted(zip(m.tolist(), map(tuple, s.tolist()), map(tuple, ds.tolist())))
    assert got == [(Move.FORWARD, (50.0, 100.0, 100.0), (2.0, 4.0, 1.0)),
                   (Move.LEFT, (30.0, -50.0, 95.0), (0.0, 60.0, 0.0))]
    assert seq.n_examples() == 2


def test_observed_segments_of_every_sequence():
    seq = _lost_at_the_end()
    assert observed_segments([seq, seq]).shape == (2 * 4, 4)      # 1 + 2 + 1 segments each


def test_sequence_index_and_colour_limits(tmp_path):
    w = DatasetWriter(tmp_path / "ds", COLORS, {})
    seq = _lost_at_the_end()
    with pytest.raises(ValueError, match="index"):
        w.write(100000, seq)                                      # seq-NNNNN.npz has five digits
    w.write(99999, seq)
    bad = Sequence(moves=seq.moves, tracks=seq.tracks, colors=[0, 3])   # 3 = a fourth colour of three
    with pytest.raises(ValueError, match="colour index"):
        w.write(0, bad)
    w.write(1, Sequence(moves=seq.moves, tracks=seq.tracks, colors=[0, 2]))


def test_duplicate_track_ids_and_partly_nan_segments_are_refused():
    b = SequenceBuilder()
    with pytest.raises(ValueError, match="distinct"):
        b.observe([[50, 20, 100, 100], [40, 20, 0, 100]], [0, 0], [4, 4])
    tracks = np.full((2, 1, 4), np.nan)
    tracks[0, 0] = (50, 20, 100, 100)
    tracks[1, 0, 0] = 52.0                                        # w seen, the rest missing
    with pytest.raises(ValueError, match="some NaN"):
        Sequence(moves=[0], tracks=tracks, colors=[0])


def test_a_sequence_of_another_version_and_a_missing_file(tmp_path):
    out = tmp_path / "ds"
    w = DatasetWriter(out, COLORS, {})
    w.write(0, _lost_at_the_end())
    w.write(1, _lost_at_the_end())
    (out / "seq-00001.npz").unlink()                              # listed in the manifest, gone
    d = load_dataset(out)
    assert len(d) == 1 and d.missing == (1,)
    path = out / "seq-00000.npz"
    with np.load(path) as z:
        arrays = {k: z[k] for k in z.files}
    arrays["version"] = np.array(2, np.int32)
    np.savez(path, **arrays)
    with pytest.raises(DatasetError, match=r"seq-00000.npz: version: 2"):
        load_dataset(out)
