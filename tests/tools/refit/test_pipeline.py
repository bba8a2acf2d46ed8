"""tools/refit/pipeline.py (the fitting of ``python -m robot refit``): the step of a changed robot
recovered from its own recordings, bad recordings refused one line each while the rest go on,
provenance, and a worse model not installed.

The recordings are tools.refit.synth's: the simulated world's motion (sim.forward_fraction and its
noise), the simulated camera, the robot's perception and the supervisor's own Recorder; 5 IM
set-ups x 6 cycles x 5 moves (about 18 MB a recording, a few seconds each).
"""
import dataclasses
import shutil
from pathlib import Path

import pytest

from robot.config import with_overrides
from tests.helpers.clean import clean_config

ROOT = Path(__file__).resolve().parents[3]
FF = 0.77                  # sim.forward_fraction of the unchanged robot: the clean one, whose executed step is
                           # 0.1 m x FF (the lab's wheels slip and lose 3 %), with its models (models/clean/)
LONGER = 1.15              # the changed robot's step: 15 % longer
SET_UPS, CYCLES = 5, 6
MODEL_FILES = ("fm.yaml", "correction.yaml", "im.npz", "im.yaml")

pytestmark = pytest.mark.xdist_group("refit")


def _cfg(forward_fraction=FF, models: Path | None = None):
    over = {"sim": {"forward_fraction": forward_fraction}}
    if models is not None:
        over |= {"forward": {"model": str(models / "fm.yaml")}, "correction": {"model": str(models / "correction.yaml")},
                 "im": {"model": str(models / "im.npz")}}
    return with_overrides(clean_config(), over)


def _quiet(cfg, sources, out, **kw):
    from tools.refit.pipeline import refit

    return refit(cfg, sources, out, progress=False, log=lambda _: None, **({"warn": lambda _: None} | kw))


@pytest.fixture(scope="module")
def recordings(tmp_path_factory):
    """{name: data folder}: the unchanged robot and the one whose step is 15 % longer, the same walk seed."""
    from tools.refit.walk import record_walk

    out = {}
    for name, ff in (("same", FF), ("longer", FF * LONGER)):
        d = tmp_path_factory.mktemp(f"rec-{name}")
        record_walk(_cfg(ff), d, SET_UPS, CYCLES, seed=3)
        out[name] = d
    return out


@pytest.fixture(scope="module")
def refits(recordings, tmp_path_factory):
    """{name: (out folder, provenance record)}: a refit of each recording against the shipped models."""
    out = {}
    for name, d in recordings.items():
        o = tmp_path_factory.mktemp(f"refit-{name}")
        out[name] = (o, _quiet(_cfg(), [d], o))
    return out


def _bytes(folder: Path) -> dict:
    return {n: (folder / n).read_bytes() for n in MODEL_FILES}


# ------------------------------------------------------------------ the step
def test_refit_recovers_a_15_percent_longer_step(refits):
    """The geometric FM's step_m is the executed forward step (m).  On the changed robot it is 15 %
    longer than the one refitted on the unchanged robot from the same walk, within 3 %, and each is
    the simulated robot's executed step (0.1 m x sim.forward_fraction, ground truth the refit never
    sees) within 3 %."""
    same = refits["same"][1]["fm"]["after"]["step_m"]
    longer = refits["longer"][1]["fm"]["after"]["step_m"]
    assert longer / same == pytest.approx(LONGER, rel=0.03)
    assert same == pytest.approx(0.1 * FF, rel=0.03)
    assert longer == pytest.approx(0.1 * FF * LONGER, rel=0.03)
    assert refits["longer"][1]["fm"]["before"]["step_m"] == pytest.approx(0.1 * FF, rel=0.01)   # the shipped FM


def test_the_changed_robot_refit_is_better_held_out_and_its_files_carry_provenance(refits, recordings):
    from robot.files.atomic import sha256_file
    from robot.modelfiles.fm import load_model

    out, rec = refits["longer"]
    s = rec["scores"]["fm_1"]
    assert s["verdict"] == "better" and s["new"] < s["current"] and s["interval"][0] > 0
    assert rec["decision"]["install"] is True
    files = sorted((recordings["longer"] / "record").glob("*.mcap"))
    assert [r["sha256"] for r in rec["recordings"]] == [sha256_file(f) for f in files]
    params, meta = load_model(out / "fm.yaml")
    assert params.step_m == pytest.approx(rec["fm"]["after"]["step_m"])
    assert meta["provenance"]["recordings"][0]["sha256"] == sha256_file(files[0])
    assert meta["tactile"]["w"] == pytest.approx(rec["fm"]["after"]["tactile_w"])
    c = rec["counts"]
    assert c["fm_examples"] > 100 and c["frames_heldout"] > 0 and c["frames_train"] + c["frames_heldout"] == c["frames"]
    assert rec["files"] == {n: sha256_file(out / n) for n in MODEL_FILES}


def test_the_unchanged_robot_refit_installs_nothing_worse(refits):
    rec = refits["same"][1]
    assert all(s["verdict"] != "worse" for s in rec["scores"].values())


# ------------------------------------------------------------------ bad recordings
def test_corrupt_and_truncated_recordings_are_refused_one_line_each_and_refit_goes_on(recordings, tmp_path):
    good = next((recordings["longer"] / "record").glob("*.mcap"))
    data = good.read_bytes()
    folder = tmp_path / "rec"
    folder.mkdir()
    shutil.copyfile(good, folder / "rec-000001.mcap")
    bad = bytearray(data)
    mid = len(bad) // 2
    bad[mid:mid + 64] = bytes(64)                        # inside a chunk: its CRC fails
    (folder / "rec-000002.mcap").write_bytes(bytes(bad))
    (folder / "rec-000003.mcap").write_bytes(data[:40])  # cut short before its version record
    lines = []
    rec = _quiet(_cfg(), [folder], tmp_path / "out", warn=lines.append)
    assert len(lines) == 2 and all("\n" not in ln and "refused" in ln for ln in lines)
    assert "rec-000002.mcap" in lines[0] and "corrupt" in lines[0]
    assert "rec-000003.mcap" in lines[1] and "cut short" in lines[1]
    assert [Path(r["path"]).name for r in rec["refused"]] == ["rec-000002.mcap", "rec-000003.mcap"]
    assert [Path(r["path"]).name for r in rec["recordings"]] == ["rec-000001.mcap"]
    assert rec["fm"]["after"]["step_m"] == pytest.approx(0.1 * FF * LONGER, rel=0.03)


def test_a_recording_cut_mid_chunk_is_used_up_to_its_last_complete_chunk_and_named(recordings, tmp_path):
    data = next((recordings["longer"] / "record").glob("*.mcap")).read_bytes()
    (tmp_path / "rec-000001.mcap").write_bytes(data[: int(len(data) * 0.7)])
    lines = []
    rec = _quiet(_cfg(), [tmp_path / "rec-000001.mcap"], tmp_path / "out", warn=lines.append)
    assert len(lines) == 1 and "rec-000001.mcap" in lines[0] and "cut short" in lines[0]
    assert rec["recordings"][0]["cut_short"] and 0 < rec["counts"]["frames"] < SET_UPS * CYCLES


def test_an_unknown_schema_version_is_refused_naming_it(recordings, tmp_path):
    from mcap.writer import Writer

    with open(tmp_path / "rec-000009.mcap", "wb") as fh:
        w = Writer(fh)
        w.start()
        w.add_metadata("pta-robot-recording", {"version": "99"})
        w.finish()
    lines = []
    good = next((recordings["same"] / "record").glob("*.mcap"))
    _quiet(_cfg(), [tmp_path / "rec-000009.mcap", good], tmp_path / "out", warn=lines.append)
    assert len(lines) == 1 and "rec-000009.mcap" in lines[0] and "version 99" in lines[0]


# ------------------------------------------------------------------ never worse
def test_a_worse_model_is_not_installed(recordings, tmp_path):
    """A fitter whose step is 40 % short: its held-out FM error is worse beyond noise, and the
    install step leaves the models folder as it was."""
    from robot.commands.refit import maybe_install
    from tools.refit.fitting import fit_fm

    def worse(current, *a):
        p, stats = fit_fm(current, *a)
        return dataclasses.replace(p, step_m=p.step_m * 0.6), stats

    models = tmp_path / "models"
    models.mkdir()
    for n in MODEL_FILES:
        shutil.copyfile(ROOT / "models" / "clean" / n, models / n)
    cfg = _cfg(models=models)
    before = _bytes(models)
    rec = _quiet(cfg, [recordings["same"]], tmp_path / "out", fit_fm_fn=worse)
    assert rec["scores"]["fm_1"]["verdict"] == "worse"
    assert rec["decision"]["install"] is False and "worse" in rec["decision"]["why"]
    assert maybe_install(cfg, tmp_path / "out", rec) is False
    assert _bytes(models) == before and sorted(p.name for p in models.iterdir()) == sorted(MODEL_FILES)


def test_a_correction_not_better_stays_the_current_one_and_does_not_hold_back_a_better_fm(recordings, tmp_path):
    """The camera's correction is replaced only when its own held-out scores are better beyond noise and worse in
    no range band: a fitter whose far w-hat is 6 px too wide scores worse, and the set the changed robot's
    refit writes keeps the
    current correction byte for byte (the refitted one beside it, outside the set) while its better FM
    is still installed."""
    from robot.files.atomic import sha256_file
    from robot.modelfiles.correction import load_correction
    from tools.refit.fitting import fit_correction

    fitted = []

    def wide(collected, current):
        m, fit = fit_correction(collected, current)
        fitted.append(m)
        return dataclasses.replace(m, far=(m.far[0], m.far[1], m.far[2] + 6.0)), fit

    out = tmp_path / "out"
    rec = _quiet(_cfg(), [recordings["longer"]], out, fit_correction_fn=wide)
    from tools.refit.scores import CORRECTION_SCORES

    assert any(rec["scores"][k]["verdict"] == "worse" for k in CORRECTION_SCORES)
    # relative errors, that of the distance: the shipped correction's are a few percent in every band with data
    assert all(0 < rec["scores"][k]["current"] < 0.15 for k in CORRECTION_SCORES if rec["scores"][k]["n"])
    assert rec["scores"]["fm_1"]["verdict"] == "better"
    assert rec["decision"]["install"] is True
    shipped = ROOT / "models" / "clean" / "correction.yaml"
    assert (out / "correction.yaml").read_bytes() == shipped.read_bytes()
    assert rec["files"]["correction.yaml"] == sha256_file(shipped)
    refitted, _ = load_correction(out / "correction-refitted.yaml")
    assert len(fitted) == 1 and refitted.far == pytest.approx((*fitted[0].far[:2], fitted[0].far[2] + 6.0))
    # the refit's own fit is the camera's: near the shipped one (fitted in px, the refit for relative errors)
    assert fitted[0].far[2] == pytest.approx(load_correction(shipped)[0].far[2], abs=20.0)
    assert fitted[0].color_scale == load_correction(shipped)[0].color_scale     # kept: no truth to fit them on
    assert "current one kept" in rec["notes"]["correction"]
