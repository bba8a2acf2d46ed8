"""FM datasets (robot/datasets/fm.py): sequences, crash safety and resume, errors that name the file
and key, learning examples against hand-computed differences."""
import os

import numpy as np
import pytest
import yaml

from pta.forward import PaperFM
from pta.moves import Move
from robot.datasets.fm import (DatasetError, DatasetWriter, Sequence, SequenceBuilder, learning_examples,
                           load_dataset, load_sequence, observed_segments)
from robot.modelfiles.fm import load_model, save_model


# --------------------------------------------------------------------------- sequences
def _tiny_sequence():
    """Two obstacles; track 7 is seen from step 1 on; the left turn takes track 3 across the seam."""
    b = SequenceBuilder(info={"setup": "hand"})
    b.observe([[50, 20, 760, 100]], [0], [3], odom=(0, 0, 90))
    b.move(Move.LEFT)
    b.observe([[50, 20, -751, 100], [30, 15, 10, 95]], [0, 2], [3, 7])
    b.move(Move.FORWARD, dropped=1)
    b.observe([[30, 15, 12, 96], [52, 21, -760, 99]], [2, 0], [7, 3])
    return b.build()


def test_learning_examples_against_hand_differences():
    s, m, ds = learning_examples([_tiny_sequence()], pan_w=1571)
    got = sorted(zip(m.tolist(), map(tuple, s.tolist()), map(tuple, ds.tolist())))
    want = sorted([
        (Move.LEFT, (50.0, 760.0, 100.0), (0.0, 60.0, 0.0)),        # -751 - 760 = -1511 -> +60 wrapped
        (Move.FORWARD, (50.0, -751.0, 100.0), (2.0, -9.0, -1.0)),
        (Move.FORWARD, (30.0, 10.0, 95.0), (0.0, 2.0, 1.0)),
    ])
    assert got == want
    assert observed_segments([_tiny_sequence()]).shape == (5, 4)


def test_builder_rejects_wrong_order_and_colour_changes():
    b = SequenceBuilder()
    with pytest.raises(ValueError, match="must follow"):
        b.move(Move.FORWARD)
    b.observe([[50, 20, 0, 100]], [0], [1])
    with pytest.raises(ValueError, match="twice"):
        b.observe([[50, 20, 0, 100]], [0], [1])
    b.move(Move.FORWARD)
    b.observe([[52, 20, 0, 101]], [1], [1])
    with pytest.raises(ValueError, match="changes colour"):
        b.build()


# --------------------------------------------------------------------------- datasets
META = {"source": "test", "seed": 5, "sequences": 5}
COLORS = ("red", "green", "yellow")


def test_sequence_files_hold_plain_arrays_only(tmp_path):
    w = DatasetWriter(tmp_path / "ds", COLORS, META)
    path = w.write(0, _tiny_sequence())
    with np.load(path, allow_pickle=False) as z:                 # would raise on object arrays
        kinds = {k: z[k].dtype.kind for k in z.files}
    assert set(kinds.values()) <= set("uifU")
    back = load_sequence(path)
    assert back.info == {"setup": "hand"} and back.dropped.tolist() == [0, 1]
    np.testing.assert_array_equal(back.tracks, _tiny_sequence().tracks)
    assert back.odom[0].tolist() == [0, 0, 90] and np.isnan(back.odom[1]).all()


def test_crash_during_a_sequence_loses_only_that_sequence_and_resume_starts_there(tmp_path, monkeypatch):
    out = tmp_path / "ds"
    w = DatasetWriter(out, COLORS, META)
    for i in range(3):
        w.write(i, _tiny_sequence())

    import robot.files.atomic as dsmod

    real_replace = os.replace

    def crash(src, dst):     # the process dies after writing the temporary file, before the rename
        if str(dst).endswith("seq-00003.npz"):
            with open(src, "r+b") as fh:
                fh.truncate(100)          # half-written
            raise KeyboardInterrupt
        return real_replace(src, dst)

    monkeypatch.setattr(dsmod.os, "replace", crash)
    with pytest.raises(KeyboardInterrupt):
        w.write(3, _tiny_sequence())
    monkeypatch.setattr(dsmod.os, "replace", real_replace)
    assert (out / "seq-00003.npz.tmp").exists()

    assert [i for i, _ in load_dataset(out).sequences] == [0, 1, 2]   # the temp file is ignored
    w2 = DatasetWriter(out, COLORS, META)                              # rerun
    assert w2.completed == [0, 1, 2] and w2.pending(5) == [3, 4]
    assert not (out / "seq-00003.npz.tmp").exists()
    w2.write(3, _tiny_sequence())
    assert w2.pending(5) == [4]
    manifest = yaml.safe_load((out / "manifest.yaml").read_text())
    assert [e["index"] for e in manifest["sequences"]] == [0, 1, 2, 3]
    assert manifest["sequences"][0] == {"index": 0, "file": "seq-00000.npz", "steps": 2, "tracks": 2,
                                        "examples": 3}


def test_files_are_the_truth_when_the_manifest_lags(tmp_path, monkeypatch):
    """A crash between the rename and the manifest update: the sequence is complete."""
    out = tmp_path / "ds"
    w = DatasetWriter(out, COLORS, META)
    w.write(0, _tiny_sequence())
    monkeypatch.setattr(DatasetWriter, "_write_manifest", lambda self: None)
    w.write(1, _tiny_sequence())
    monkeypatch.undo()
    assert len(yaml.safe_load((out / "manifest.yaml").read_text())["sequences"]) == 1
    w2 = DatasetWriter(out, COLORS, META)
    assert w2.pending(3) == [2]
    assert len(yaml.safe_load((out / "manifest.yaml").read_text())["sequences"]) == 2


def test_resume_with_other_parameters_is_refused(tmp_path):
    out = tmp_path / "ds"
    DatasetWriter(out, COLORS, META)
    with pytest.raises(DatasetError, match="meta"):
        DatasetWriter(out, COLORS, META | {"seed": 6})
    with pytest.raises(DatasetError, match="colors"):
        DatasetWriter(out, ("red", "blue"), META)
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "x.txt").write_text("x")
    with pytest.raises(DatasetError, match="not empty"):
        DatasetWriter(tmp_path / "other", COLORS, META)


def test_corrupt_sequence_file_is_named(tmp_path):
    out = tmp_path / "ds"
    w = DatasetWriter(out, COLORS, META)
    w.write(0, _tiny_sequence())
    w.write(1, _tiny_sequence())
    bad = out / "seq-00001.npz"
    bad.write_bytes(bad.read_bytes()[:60])
    with pytest.raises(DatasetError) as e:
        load_dataset(out)
    assert str(e.value).startswith(str(bad)) and "corrupt" in str(e.value)
    np.savez(bad, **(_tiny_sequence().arrays() | {"moves": np.array([0, None], dtype=object)}))  # pickled
    with pytest.raises(DatasetError, match="seq-00001.npz"):
        load_dataset(out)
    arrays = _tiny_sequence().arrays() | {"moves": np.array([0, 5], np.uint8)}
    np.savez(bad, **arrays)
    with pytest.raises(DatasetError, match=r"seq-00001.npz: moves: values must be 0, 1 or 2"):
        load_dataset(out)


def test_numpy_scalars_in_statistics_and_meta_are_stored_as_numbers(tmp_path):
    path = save_model(tmp_path / "m.yaml", PaperFM(), {"n_forward": np.int64(12), "r2_dx": np.float64(0.5)})
    assert load_model(path)[1]["fit"] == {"n_forward": 12, "r2_dx": 0.5}
    DatasetWriter(tmp_path / "ds", COLORS, {"seed": np.int64(3), "step": (0.1, 0.2)})
    DatasetWriter(tmp_path / "ds", COLORS, {"seed": 3, "step": [0.1, 0.2]})   # the same parameters: resumes


def test_sequence_rejects_a_negative_move_as_a_value_error():
    # -1 does not fit uint8: it must be reported as a bad move, not wrapped to 255 or overflow
    with pytest.raises(ValueError, match=r"moves: values must be 0, 1 or 2, got \[-1, 0\]"):
        Sequence(moves=[0, -1], tracks=np.zeros((3, 0, 4)), colors=[])
