"""Forward-model files and FM datasets: round trips, errors that name the file and key,
crash safety and resume, learning examples against hand-computed differences."""
import math
import os

import numpy as np
import pytest
import yaml

from pta.forward import ForwardModel, GeometricFM, PaperFM
from pta.moves import Move
from robot.config import DEFAULT_CONFIG, Config, ForwardConfig
from robot.dataset import (DatasetError, DatasetWriter, Sequence, SequenceBuilder, learning_examples,
                           load_dataset, load_sequence, observed_segments)
from robot.errors import BadInputError
from robot.models import forward_model_from_config, load_model, save_model

MODELS = DEFAULT_CONFIG.parent / "models"


# --------------------------------------------------------------------------- model files
def test_shipped_paper_model_has_the_papers_coefficients():
    params, meta = load_model(MODELS / "fm-paper.yaml")
    assert isinstance(params, PaperFM)
    # paper Sect. 3.2.1, typed from the paper
    assert params.dw == (0.00501, -0.482) and params.dx == (0.00555, -0.473) and params.dy == (0.00123, -0.118)
    assert params.left == (0.0, 60.0, 0.0) and params.right == (0.0, -60.0, 0.0)
    assert params.pan_w == 1571


def test_config_default_is_the_chosen_model_and_the_correction_step_follows_the_model_file(tmp_path):
    # models/fm.yaml is what make models chose (the geometric model, its file says correction off)
    fm = forward_model_from_config(Config())
    assert fm.kind == "geometric" and fm.correction is None
    assert load_model(MODELS / "fm.yaml")[1]["correction_step"] is False
    # the paper's file asks for the correction step, with the paper's constants from the config
    paper = forward_model_from_config(Config(), path=MODELS / "fm-paper.yaml")
    assert paper.kind == "paper" and paper.correction is not None
    assert paper.correction.w_from_y == (3.68, -318.2) and paper.correction.y_from_w == (0.265, 87.0)
    # forward.correction_step true/false overrides the file; the argument overrides both
    on = Config(forward=ForwardConfig(correction_step=True))
    off = Config(forward=ForwardConfig(correction_step=False))
    assert forward_model_from_config(on).correction is not None
    assert forward_model_from_config(off, path=MODELS / "fm-paper.yaml").correction is None
    assert forward_model_from_config(on, correction=False).correction is None
    # a file that does not say: on, as the paper
    save_model(tmp_path / "m.yaml", PaperFM())
    assert load_model(tmp_path / "m.yaml")[1]["correction_step"] is None
    assert forward_model_from_config(Config(), path=tmp_path / "m.yaml").correction is not None


@pytest.mark.parametrize("params", [
    PaperFM(dw=(0.0041, -0.39), left=(0.01, 59.8, -0.02)),
    GeometricFM(step_m=0.0773, w_offset=0.11, y_of_w=(85.2, 0.3085, -0.000197)),
])
def test_model_yaml_round_trip(tmp_path, params):
    fit = {"n_forward": 4536, "r2_dx": 0.98, "left_sd": [2.0, 2.0, 1.5]}
    prov = {"dataset": "/data/fm-01", "date": "2024-05-01T10:00:00+00:00", "n_examples": 9923}
    tactile = {"w": 186.25, "clearance_m": 0.35}
    path = save_model(tmp_path / "m.yaml", params, fit, prov, header="a test model", correction_step=False,
                      tactile=tactile)
    back, meta = load_model(path)
    assert back == params
    assert meta == {"correction_step": False, "tactile": tactile, "fit": fit, "provenance": prov}
    assert load_model(save_model(tmp_path / "n.yaml", params))[1]["tactile"] is None
    assert not (tmp_path / "m.yaml.tmp").exists()


def _paper_dict():
    return {"kind": "paper", "pan_w": 1571,
            "forward": {"dw": [0.00501, -0.482], "dx": [0.00555, -0.473], "dy": [0.00123, -0.118]},
            "rotation": {"left": [0, 60, 0], "right": [0, -60, 0]}}


def _edit(path, fn):
    d = _paper_dict()
    fn(d)
    path.write_text(yaml.safe_dump(d))


@pytest.mark.parametrize("edit, needle", [
    (lambda d: d.update(kind="mlp"), "kind: 'mlp' is not one of paper, geometric"),
    (lambda d: d["forward"].pop("dx"), "forward.dx: missing"),
    (lambda d: d["forward"].update(dx=[0.1]), "forward.dx: expected a list of 2 numbers, got [0.1]"),
    (lambda d: d["forward"].update(dy=[0.1, "a"]), "forward.dy[1]: expected a finite number, got 'a'"),
    (lambda d: d["forward"].update(dy=[0.1, float("nan")]), "forward.dy[1]: expected a finite number"),
    (lambda d: d["forward"].update(dw=[True, 1.0]), "forward.dw[0]: expected a finite number, got True"),
    (lambda d: d["forward"].update(step_m=0.1), "forward.step_m: unknown key for kind paper"),
    (lambda d: d.update(comment="x"), "comment: unknown key"),
    (lambda d: d["rotation"].pop("right"), "rotation.right: missing"),
    (lambda d: d.update(pan_w=0), "pan_w: expected an integer >= 2, got 0"),
    (lambda d: d.update(correction_step="yes"), "correction_step: expected true or false, got 'yes'"),
    (lambda d: d.update(kind="geometric", forward={"radius_m": -0.2, "step_m": 0.077, "w_offset": 0,
                                                   "y_of_w": [87, 0.265, 0]}), "radius_m: must be positive"),
])
def test_bad_model_files_are_named(tmp_path, edit, needle):
    path = tmp_path / "fm.yaml"
    _edit(path, edit)
    with pytest.raises(BadInputError) as e:
        load_model(path)
    msg = str(e.value)
    assert msg.startswith(str(path)) and needle in msg and "\n" not in msg


def test_unreadable_model_files(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("kind: [paper\n")
    with pytest.raises(BadInputError, match=r"bad.yaml: not valid YAML at line"):
        load_model(bad)
    bad.write_text("- 1\n- 2\n")
    with pytest.raises(BadInputError, match="top level must be a mapping"):
        load_model(bad)
    bad.write_text("!!python/object:os.system {}\n")         # safe_load refuses objects
    with pytest.raises(BadInputError, match="not valid YAML"):
        load_model(bad)
    with pytest.raises(BadInputError, match="model file not found"):
        load_model(tmp_path / "none.yaml")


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

    import robot.dataset as dsmod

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


def test_fifty_step_error_is_zero_for_the_model_that_made_the_data(rng):
    from tools.fm.evaluation import fifty_step_error, fifty_step_pairs

    true = ForwardModel(PaperFM(dw=(0.0045, -0.42)))
    seqs = []
    for _ in range(4):
        moves = rng.choice(3, 60, p=[0.6, 0.2, 0.2]).astype(np.uint8)
        s0 = np.array([[rng.uniform(30, 120), rng.uniform(-700, 700), rng.uniform(95, 125)]])
        st = true.rollout(s0, moves)[:, :, :]                         # (61, 1, 3)
        tracks = np.concatenate([st[..., :1], np.full(st.shape[:2] + (1,), 20.0), st[..., 1:]], -1)
        tracks[:5, :, :] = np.nan                                     # first seen at step 5
        seqs.append(Sequence(moves=moves, tracks=tracks, colors=[0]))
    s0, mv, se = fifty_step_pairs(seqs)
    assert len(s0) == 4 and mv.shape == (50, 4)
    assert fifty_step_error(true, s0, mv, se) == {"x": 0.0, "y": 0.0, "w": 0.0, "n": 4}
    other = fifty_step_error(ForwardModel(PaperFM()), s0, mv, se)
    assert other["w"] > 1.0 and math.isfinite(other["x"])


def test_numpy_scalars_in_statistics_and_meta_are_stored_as_numbers(tmp_path):
    path = save_model(tmp_path / "m.yaml", PaperFM(), {"n_forward": np.int64(12), "r2_dx": np.float64(0.5)})
    assert load_model(path)[1]["fit"] == {"n_forward": 12, "r2_dx": 0.5}
    DatasetWriter(tmp_path / "ds", COLORS, {"seed": np.int64(3), "step": (0.1, 0.2)})
    DatasetWriter(tmp_path / "ds", COLORS, {"seed": 3, "step": [0.1, 0.2]})   # the same parameters: resumes


def test_fit_and_eval_commands_on_a_small_synthetic_dataset(tmp_path, capsys):
    from tools.fm import fit_fm, fm_eval
    from tools.fm.synth import write_dataset

    write_dataset(tmp_path / "ds", 8, seed=1, mean_len=55)
    out, geo = tmp_path / "fm.yaml", tmp_path / "fm-geo.yaml"
    assert fit_fm.main(["--dataset", str(tmp_path / "ds"), "--out", str(out), "--out-geometric", str(geo),
                        "--plots", str(tmp_path / "png")]) == 0
    assert load_model(out)[0].kind == "paper" and load_model(geo)[0].kind == "geometric"
    assert load_model(geo)[1]["provenance"]["dataset"] == str(tmp_path / "ds")
    assert (tmp_path / "png" / "fig5-surfaces.png").stat().st_size > 0
    capsys.readouterr()
    assert fm_eval.main(["--dataset", str(tmp_path / "ds"), "--model", str(out), "--model", str(geo)]) == 0
    text = capsys.readouterr().out
    assert "50-step test" in text and "range test" in text and "35.50" in text   # the paper's figures beside
    assert fit_fm.main(["--dataset", str(tmp_path / "nothing")]) == 2
    assert fm_eval.main(["--model", str(tmp_path / "none.yaml")]) == 2


def test_sequence_rejects_a_negative_move_as_a_value_error():
    # -1 does not fit uint8: it must be reported as a bad move, not wrapped to 255 or overflow
    with pytest.raises(ValueError, match=r"moves: values must be 0, 1 or 2, got \[-1, 0\]"):
        Sequence(moves=[0, -1], tracks=np.zeros((3, 0, 4)), colors=[])
