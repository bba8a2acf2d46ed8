"""`python -m robot classify`: bad input is one line and exit 2; --json gives docs/design.md's fields,
one line per input of a folder, the perceived corrected state and the run the scalar reference
gives for it; the same seed gives the same output."""
import json
import shutil
from pathlib import Path

import cv2
import numpy as np
import pytest

import robot.__main__ as cli
from tests.helpers.sim_im import write_config

ROOT = Path(__file__).resolve().parents[2]
ARR = ROOT / "data" / "arrangements" / "experiment"


@pytest.fixture(scope="module")
def cfg_file(tmp_path_factory):
    return write_config(tmp_path_factory.mktemp("classify"))


def classify(capsys, *args):
    code = cli.main(["classify", *map(str, args)])
    out, err = capsys.readouterr()
    return code, out.splitlines(), err.splitlines()


def one_line_error(code, out, err, *words):
    assert code == 2 and out == [] and len(err) == 1, (code, out, err)
    for w in words:
        assert w in err[0], err[0]


def test_a_missing_file_is_one_line_naming_it(capsys, cfg_file, tmp_path):
    gone = tmp_path / "nope.yaml"
    one_line_error(*classify(capsys, "--config", cfg_file, "--world", ARR / "corridor-01.yaml", gone), str(gone),
                   "not found")
    one_line_error(*classify(capsys, "--config", cfg_file, "--image", tmp_path / "x.png"), "x.png", "not found")


def test_an_unknown_condition_is_one_line_naming_the_bad_part(capsys, cfg_file):
    one_line_error(*classify(capsys, "--config", cfg_file, "--world", ARR / "corridor-01.yaml", "--condition",
                             "DET/SIDEWAYS/PARTIAL"), "SIDEWAYS")
    one_line_error(*classify(capsys, "--config", cfg_file, "--world", ARR / "corridor-01.yaml", "--condition",
                             "DET/FORWARD"), "DET/FORWARD")


def test_an_image_that_is_not_a_frame_is_one_line(capsys, cfg_file, tmp_path):
    small = tmp_path / "small.png"
    cv2.imwrite(str(small), np.random.default_rng(0).integers(0, 256, (100, 120, 3), dtype=np.uint8))
    one_line_error(*classify(capsys, "--config", cfg_file, "--image", small), "small.png", "120x100")
    text = tmp_path / "text.png"
    text.write_text("not an image")
    one_line_error(*classify(capsys, "--config", cfg_file, "--image", text), "text.png", "not a readable image")


@pytest.mark.parametrize("make, words", [
    (lambda: np.full((576, 720), 128, np.uint8), "a grey-scale image (one channel)"),
    (lambda: np.full((576, 720, 3), 128, np.uint8), "a uniform frame"),
    (lambda: np.zeros((576, 720, 3), np.uint8), "a black frame"),
    (lambda: np.full((576, 720, 3), 255, np.uint8), "a saturated frame"),
    (lambda: np.repeat(np.random.default_rng(1).integers(0, 256, (576, 720, 1), dtype=np.uint8), 3, axis=2),
     "a frame without colour"),
], ids=["grey-png", "uniform", "black", "saturated", "black-and-white"])
def test_a_frame_in_which_nothing_can_be_seen_is_refused_never_an_empty_corridor(capsys, cfg_file, tmp_path,
                                                                                  make, words):
    frame = tmp_path / "frame.png"
    cv2.imwrite(str(frame), make())
    code, out, err = classify(capsys, "--config", cfg_file, "--image", frame, "--json")
    one_line_error(code, out, err, "frame.png", words)
    assert out == []                                      # no verdict printed


def test_a_truncated_png_is_our_one_line_and_nothing_from_libpng(capfd, cfg_file, tmp_path):
    good = tmp_path / "good.png"
    cv2.imwrite(str(good), np.random.default_rng(2).integers(0, 256, (576, 720, 3), dtype=np.uint8))
    cut = tmp_path / "cut.png"
    cut.write_bytes(good.read_bytes()[:40000])
    assert cli.main(["classify", "--config", str(cfg_file), "--image", str(cut)]) == 2
    out, err = capfd.readouterr()                         # the C libraries' stderr too
    assert err.splitlines() == [f"pta-robot classify: {cut}: truncated PNG (its 'IDAT' chunk is cut short)"]


def test_a_bad_or_missing_im_file_is_one_line(capsys, tmp_path):
    bad = tmp_path / "im.npz"
    bad.write_bytes(b"PK\x03\x04 truncated rubbish")
    cfg = write_config(tmp_path, bad)
    one_line_error(*classify(capsys, "--config", cfg, "--world", ARR / "corridor-01.yaml"), str(bad))
    missing = tmp_path / "missing.yaml"
    missing.write_text("im:\n  model: models/no-such-im.npz\n")
    one_line_error(*classify(capsys, "--config", missing, "--world", ARR / "corridor-01.yaml"),
                   "models/no-such-im.npz not found: run make models")


def test_lines_already_printed_stay_when_a_later_input_is_bad(capsys, cfg_file, tmp_path):
    small = tmp_path / "b-small.png"
    cv2.imwrite(str(small), np.zeros((100, 120, 3), np.uint8))
    from robot.config import load_config
    from robot.sim.arrangement import load_arrangement
    from robot.sim.omnicam import OmniCamera
    cfg = load_config(cfg_file)
    arr = load_arrangement(ARR / "corridor-03.yaml", cfg.world)
    good = tmp_path / "a-good.png"
    cv2.imwrite(str(good), OmniCamera.from_config(cfg).render(arr.obstacles, arr.robot, np.random.default_rng(3)))
    code, out, err = classify(capsys, "--config", cfg_file, "--image", tmp_path, "--json",
                              "--condition", "RANDOM/FORWARD/FULL")
    assert code == 2 and len(err) == 1 and "b-small.png" in err[0]
    assert [json.loads(line)["input"] for line in out] == [str(good)]


def test_json_one_line_per_input_of_a_folder_equal_to_perception_and_the_reference(capsys, cfg_file, tmp_path):
    from pta.simulate import Condition, simulate_run
    from robot.config import load_config
    from robot.perception import Perception
    from robot.sim.arrangement import load_arrangement
    from robot.sim.omnicam import OmniCamera
    from robot.simulation import criterion_from_config, limits_from_config
    from tests.helpers.sim_im import hand_im

    folder = tmp_path / "set"
    folder.mkdir()
    names = ["dead_end-02.yaml", "corridor-05.yaml"]
    for n in names:
        shutil.copy(ARR / n, folder / n)
    (folder / "notes.txt").write_text("not an arrangement")
    code, out, err = classify(capsys, "--config", cfg_file, "--world", folder, "--json", "--seed", "7",
                              "--frame-seed", "11")
    assert code == 0, err
    assert len(out) == 2
    recs = [json.loads(line) for line in out]
    assert [r["input"] for r in recs] == [str(folder / n) for n in sorted(names)]
    cfg = load_config(cfg_file)
    perception = Perception(cfg)
    from robot.modelfiles.fm import forward_model_from_config
    fm = forward_model_from_config(cfg)
    for r, n in zip(recs, sorted(names)):
        assert {"label", "input", "trials", "fm_invocations", "im_invocations", "sequence", "obstacles",
                "condition", "seconds"} <= set(r)
        assert r["condition"] == "DET/FORWARD-CONTINUE/PARTIAL" and r["truth"] == n.split("-")[0]
        arr = load_arrangement(folder / n, cfg.world)
        # each start frame is its camera's first (the lab camera's light drifts from frame to frame), perceived
        # as a first frame (the mirror found afresh)
        perception.restart()
        _, s0 = perception.perceive(OmniCamera.from_config(cfg).render(arr.obstacles, arr.robot,
                                                                       np.random.default_rng(11)))
        np.testing.assert_allclose(np.array(r["obstacles"]), s0, atol=1e-3)
        ref = simulate_run(s0, fm, hand_im(), Condition(), np.random.default_rng(7), criterion_from_config(cfg, fm),
                           limits_from_config(cfg))
        assert (r["label"], r["trials"], r["fm_invocations"], r["im_invocations"], r["sequence"]) == \
            (ref.label, ref.trials, ref.fm_invocations, ref.im_invocations, ref.sequence)
        assert r["seconds"] > 0


def test_the_same_seed_gives_the_same_output(capsys, cfg_file):
    def once(seed):
        code, out, _ = classify(capsys, "--config", cfg_file, "--world", ARR / "corridor-07.yaml", "--json",
                                "--condition", "PROB/FORWARD/FULL", "--seed", seed)
        assert code == 0
        r = json.loads(out[0])
        r.pop("seconds")
        return r
    a, b, c = once(5), once(5), once(6)
    assert a == b
    assert (a["sequence"], a["fm_invocations"], a["obstacles"]) != (c["sequence"], c["fm_invocations"], c["obstacles"])


def _recorded(cfg_file, folder, names):
    """A recording (the recorder itself) of the start frames of ``names`` (rendered, seed k)."""
    from robot.config import load_config
    from robot.sim.arrangement import load_arrangement
    from robot.sim.omnicam import OmniCamera
    from robot.supervisor.recorder import Item, Recorder

    cfg = load_config(cfg_file)
    cam = OmniCamera.from_config(cfg)
    rec = Recorder(folder)
    for k, n in enumerate(names, 1):
        arr = load_arrangement(ARR / n, cfg.world)
        frame = cam.render(arr.obstacles, arr.robot, np.random.default_rng(k))
        rec.cycle(Item(k, k, frame, None, None, [], [], {"state": "ACTING", "label": None, "executed": ""}, []))
    rec.close()
    return folder / "record" / "rec-000001.mcap"


def test_classify_on_a_recordings_frames_is_classify_on_those_frames_saved_as_png(capsys, cfg_file, tmp_path):
    """--image REC.mcap --frame N gives what --image on frame N gives, taken from the file by the mcap
    package alone and written as PNG; the whole recording and its folder give one line per frame."""
    import base64

    from mcap.reader import make_reader

    rec = _recorded(cfg_file, tmp_path, ["dead_end-02.yaml", "corridor-05.yaml", "dead_end-04.yaml"])
    with open(rec, "rb") as fh:
        images = [json.loads(m.data) for _, ch, m in make_reader(fh).iter_messages() if ch.topic == "/camera/image"]
    png = tmp_path / "frame-2.png"
    png.write_bytes(base64.b64decode(images[1]["data"]))
    code, out, err = classify(capsys, "--config", cfg_file, "--image", rec, "--frame", 2, "--json")
    assert code == 0 and len(out) == 1, err
    got = json.loads(out[0])
    code, out, err = classify(capsys, "--config", cfg_file, "--image", png, "--json")
    want = json.loads(out[0])
    assert got["input"] == str(rec) and got["frame"] == 2 and want["frame"] is None
    for k in ("label", "obstacles", "sequence", "trials", "fm_invocations"):
        assert got[k] == want[k], k
    assert got["label"] == "corridor" and len(got["obstacles"]) >= 4
    code, out, err = classify(capsys, "--config", cfg_file, "--image", tmp_path / "record", "--json")
    assert code == 0 and [(json.loads(x)["input"], json.loads(x)["frame"]) for x in out] == \
        [(str(rec), 1), (str(rec), 2), (str(rec), 3)]
    code, out, err = classify(capsys, "--config", cfg_file, "--image", rec)
    assert code == 0 and [x.split(": ")[0] for x in out] == [f"{rec} frame {k}" for k in (1, 2, 3)]
    one_line_error(*classify(capsys, "--config", cfg_file, "--image", rec, "--frame", 4), str(rec),
                   "no frame 4", "frames 1-3")
    one_line_error(*classify(capsys, "--config", cfg_file, "--image", png, "--frame", 1), "--frame 1",
                   "recordings")


def test_classify_on_a_recording_cut_short_classifies_its_whole_frames_and_says_it_was_cut(capsys, cfg_file,
                                                                                          tmp_path):
    rec = _recorded(cfg_file, tmp_path, ["corridor-05.yaml", "dead_end-02.yaml"])
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(rec.read_bytes()[:rec.stat().st_size - 20_000])       # into the last frame's chunk
    code, out, err = classify(capsys, "--config", cfg_file, "--image", cut, "--json")
    assert code == 0 and [json.loads(x)["frame"] for x in out] == [1]
    assert len(err) == 1 and err[0].startswith(f"{cut}: cut short at byte") and "1 complete frame" in err[0]
