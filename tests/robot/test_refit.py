"""refit (robot/refit/, robot/commands/refit.py): the step of a changed robot recovered from its own
recordings, bad recordings refused one line each, never worse, install and rollback byte for byte,
and the service never reading a half-installed set.

The recordings are tools.refit.synth's: the simulated world's motion (sim.forward_fraction and its
noise), the simulated camera, the robot's perception and the supervisor's Recorder; 5 set-ups x 6
cycles x 5 moves each (about 18 MB a recording).
"""
import shutil
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from robot.config import load_config, with_overrides
from robot.errors import BadInputError

ROOT = Path(__file__).resolve().parents[2]
FF = 0.77                  # sim.forward_fraction of the configured (unchanged) robot
LONGER = 1.15              # the changed robot's step: 15 % longer
SET_UPS, CYCLES = 5, 6

pytestmark = pytest.mark.xdist_group("refit")


def _cfg(forward_fraction=FF, models: Path | None = None):
    cfg = load_config(None)
    over = {"sim": {"forward_fraction": forward_fraction}}
    if models is not None:
        over |= {"forward": {"model": str(models / "fm.yaml")}, "correction": {"model": str(models / "correction.yaml")},
                 "im": {"model": str(models / "im.npz")}}
    return with_overrides(cfg, over)


@pytest.fixture(scope="module")
def recordings(tmp_path_factory):
    """{name: data folder}: the unchanged robot and the one whose step is 15 % longer, same seed."""
    from tools.refit.synth import record_walk

    out = {}
    for name, ff in (("same", FF), ("longer", FF * LONGER)):
        d = tmp_path_factory.mktemp(f"rec-{name}")
        record_walk(_cfg(ff), d, SET_UPS, CYCLES, seed=3)
        out[name] = d
    return out


@pytest.fixture(scope="module")
def refits(recordings, tmp_path_factory):
    """{name: (out folder, provenance record)} of a refit of each recording against the shipped models."""
    from robot.refit.pipeline import refit

    out = {}
    for name, d in recordings.items():
        o = tmp_path_factory.mktemp(f"refit-{name}")
        out[name] = (o, refit(_cfg(), [d], o, progress=False, warn=lambda _: None, log=lambda _: None))
    return out


@pytest.fixture
def models(tmp_path):
    """A copy of the shipped model set in a folder of its own."""
    m = tmp_path / "models"
    m.mkdir()
    for n in ("fm.yaml", "correction.yaml", "im.npz", "im.yaml"):
        shutil.copyfile(ROOT / "models" / n, m / n)
    return m


def _bytes(folder: Path) -> dict:
    return {n: (folder / n).read_bytes() for n in ("fm.yaml", "correction.yaml", "im.npz", "im.yaml")}


# ------------------------------------------------------------------ the step
def test_refit_recovers_a_15_percent_longer_step(refits):
    """The geometric FM's step_m is the executed forward step (m): on the changed robot it is 15 % longer
    than the one refitted on the unchanged robot from the same walk, within 3 %, and each is the
    simulated robot's executed step (0.1 m x forward_fraction) within 3 %."""
    same = refits["same"][1]["fm"]["after"]["step_m"]
    longer = refits["longer"][1]["fm"]["after"]["step_m"]
    assert longer / same == pytest.approx(LONGER, rel=0.03)
    assert same == pytest.approx(0.1 * FF, rel=0.03)
    assert longer == pytest.approx(0.1 * FF * LONGER, rel=0.03)
    before = refits["longer"][1]["fm"]["before"]["step_m"]
    assert before == pytest.approx(0.0767, rel=0.01)        # the shipped model: the unchanged robot's step


def test_the_changed_robot_refit_is_better_held_out_and_files_carry_provenance(refits, recordings):
    from robot.modelfiles.fm import load_model
    from robot.refit.recordings import sha256_of

    out, rec = refits["longer"]
    s = rec["scores"]["fm_1"]
    assert s["verdict"] == "better" and s["new"] < s["current"]
    assert rec["decision"]["install"] is True
    files = sorted((recordings["longer"] / "record").glob("*.mcap"))
    assert [r["sha256"] for r in rec["recordings"]] == [sha256_of(f) for f in files]
    params, meta = load_model(out / "fm.yaml")
    assert params.step_m == pytest.approx(rec["fm"]["after"]["step_m"])
    assert meta["provenance"]["recordings"][0]["sha256"] == sha256_of(files[0])
    assert meta["tactile"]["w"] > 150
    assert rec["counts"]["fm_examples"] > 100 and rec["counts"]["frames_heldout"] > 0
    assert rec["files"]["fm.yaml"] == sha256_of(out / "fm.yaml")


# ------------------------------------------------------------------ bad recordings
def test_corrupt_and_truncated_recordings_are_refused_one_line_each_and_refit_goes_on(recordings, tmp_path):
    from robot.refit.pipeline import refit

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
    rec = refit(_cfg(), [folder], tmp_path / "out", progress=False, warn=lines.append, log=lambda _: None)
    refused = [ln for ln in lines if "refused" in ln]
    assert len(refused) == 2 and all("\n" not in ln for ln in refused)
    assert any("rec-000002.mcap" in ln and "corrupt" in ln for ln in refused)
    assert any("rec-000003.mcap" in ln for ln in refused)
    assert [Path(r["path"]).name for r in rec["refused"]] == ["rec-000002.mcap", "rec-000003.mcap"]
    assert [Path(r["path"]).name for r in rec["recordings"]] == ["rec-000001.mcap"]
    assert rec["fm"]["after"]["step_m"] == pytest.approx(0.1 * FF * LONGER, rel=0.03)


def test_a_recording_cut_mid_chunk_is_used_up_to_its_last_complete_chunk_and_named(recordings, tmp_path):
    from robot.refit.pipeline import refit

    good = next((recordings["longer"] / "record").glob("*.mcap"))
    data = good.read_bytes()
    (tmp_path / "rec-000001.mcap").write_bytes(data[: int(len(data) * 0.7)])
    lines = []
    rec = refit(_cfg(), [tmp_path / "rec-000001.mcap"], tmp_path / "out", progress=False, warn=lines.append,
                log=lambda _: None)
    assert len(lines) == 1 and "rec-000001.mcap" in lines[0] and "cut short" in lines[0]
    assert rec["recordings"][0]["cut_short"] and 0 < rec["counts"]["frames"] < SET_UPS * CYCLES


def test_nothing_usable_left_is_exit_2_with_one_line_per_file(tmp_path):
    (tmp_path / "a.mcap").write_bytes(b"not a recording at all")
    (tmp_path / "b.mcap").write_bytes(b"\x89MCAP0\r\n")
    p = subprocess.run([sys.executable, "-m", "robot", "refit", "--from", str(tmp_path), "--out",
                        str(tmp_path / "out"), "--no-progress"], cwd=ROOT, capture_output=True, text=True)
    assert p.returncode == 2
    err = p.stderr.strip().splitlines()
    assert len(err) == 3, err
    assert "a.mcap" in err[0] and "b.mcap" in err[1] and "nothing usable" in err[2]
    assert not (tmp_path / "out").exists()


def test_an_unknown_schema_version_is_refused_naming_it(recordings, tmp_path):
    from mcap.writer import Writer

    from robot.refit.pipeline import refit

    with open(tmp_path / "rec-000009.mcap", "wb") as fh:
        w = Writer(fh)
        w.start()
        w.add_metadata("pta-robot-recording", {"version": "99"})
        w.finish()
    lines = []
    good = next((recordings["same"] / "record").glob("*.mcap"))
    refit(_cfg(), [tmp_path / "rec-000009.mcap", good], tmp_path / "out", progress=False, warn=lines.append,
          log=lambda _: None)
    assert len(lines) == 1 and "rec-000009.mcap" in lines[0] and "version 99" in lines[0]


# ------------------------------------------------------------------ never worse, install, rollback
def test_a_worse_model_is_not_installed(recordings, models, tmp_path):
    """A fitter that returns a step 40 % short: its held-out FM error is worse beyond noise, and
    --install leaves the models folder as it was."""
    import dataclasses

    from robot.commands.refit import maybe_install
    from robot.refit.fitting import fit_fm
    from robot.refit.pipeline import refit

    def worse(current, *a):
        p, stats = fit_fm(current, *a)
        return dataclasses.replace(p, step_m=p.step_m * 0.6), stats

    cfg = _cfg(models=models)
    before = _bytes(models)
    rec = refit(cfg, [recordings["same"]], tmp_path / "out", progress=False, warn=lambda _: None,
                log=lambda _: None, fit_fm_fn=worse)
    assert rec["scores"]["fm_1"]["verdict"] == "worse"
    assert rec["decision"]["install"] is False and "worse" in rec["decision"]["why"]
    assert maybe_install(cfg, tmp_path / "out", rec) is False
    assert _bytes(models) == before and not (models / "previous").exists()


def test_install_keeps_the_previous_set_and_rollback_restores_it_byte_for_byte(refits, models):
    from robot.commands.refit import maybe_install
    from robot.refit.install import rollback

    cfg = _cfg(models=models)
    out, rec = refits["longer"]
    before = _bytes(models)
    assert maybe_install(cfg, out, rec) is True
    assert _bytes(models) == _bytes(out)                 # the new set, whole
    assert _bytes(models) != before
    assert _bytes(models / "previous") == before
    restored = rollback(cfg)
    assert len(restored) == 4
    assert _bytes(models) == before
    assert not (models / "previous").exists()
    assert sorted(p.name for p in models.iterdir()) == ["correction.yaml", "fm.yaml", "im.npz", "im.yaml"]
    with pytest.raises(BadInputError, match="no previous model set"):
        rollback(cfg)


def test_rollback_refuses_a_previous_set_whose_files_changed(refits, models):
    from robot.refit.install import install, rollback

    cfg = _cfg(models=models)
    install(cfg, refits["longer"][0])
    installed = _bytes(models)
    with open(models / "previous" / "fm.yaml", "ab") as fh:
        fh.write(b"# edited\n")
    with pytest.raises(BadInputError, match="sha256"):
        rollback(cfg)
    assert _bytes(models) == installed


def test_refit_install_cli_on_a_refit_folder_follows_its_decision(refits, models, tmp_path):
    """--install without --from reads --out's refit.yaml: a 'not better' decision installs nothing."""
    import yaml

    out = tmp_path / "out"
    shutil.copytree(refits["longer"][0], out)
    rec = yaml.safe_load((out / "refit.yaml").read_text())
    rec["decision"] = {"install": False, "why": "not installed: (test)"}
    (out / "refit.yaml").write_text(yaml.safe_dump(rec))
    cfg_file = tmp_path / "config.yaml"
    text = (ROOT / "config.yaml").read_text()
    for key, name in (("model: models/fm.yaml", "fm.yaml"), ("model: models/correction.yaml", "correction.yaml"),
                      ("model: models/im.npz", "im.npz")):
        assert key in text
        text = text.replace(key, f"model: {models / name}")
    cfg_file.write_text(text)
    before = _bytes(models)
    p = subprocess.run([sys.executable, "-m", "robot", "refit", "--config", str(cfg_file), "--install", "--out",
                        str(out)], cwd=ROOT, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert "nothing installed" in p.stdout and _bytes(models) == before


# ------------------------------------------------------------------ the service's view
def test_a_start_never_loads_a_half_installed_set(refits, models):
    """While an install renames its files into place, a reader of the set (the service at start,
    robot.refit.install.reading_models) waits; it then reads the new set whole."""
    from robot.refit.install import install, reading_models

    cfg = _cfg(models=models)
    new = _bytes(refits["longer"][0])
    old = _bytes(models)
    seen, reader = {}, []

    def read():
        with reading_models(cfg):
            seen.update(_bytes(models))

    def between(k):
        if k == 2:                                        # two files renamed, two to go
            t = threading.Thread(target=read)
            t.start()
            t.join(0.5)
            reader.append((t, t.is_alive()))
            mixed = _bytes(models)
            assert {n for n in mixed if mixed[n] == new[n]} == {"fm.yaml", "correction.yaml"}
            assert all(mixed[n] in (old[n], new[n]) for n in mixed)      # each file whole, old or new

    install(cfg, refits["longer"][0], between=between)
    (t, waited), = reader
    t.join(5)
    assert waited, "the reader did not wait for the install"
    assert seen == new


def test_run_reads_every_model_under_the_shared_lock(monkeypatch, tmp_path):
    """robot/commands/run.py builds the simulation (FM, tactile, IM) and the correction inside
    reading_models: with the lock held elsewhere, neither is read."""
    import contextlib

    import robot.refit.install as inst
    import robot.supervisor.loop as loop
    from robot.commands import run as run_cmd

    state = {"inside": False, "sim": None, "corr": None}

    @contextlib.contextmanager
    def spy(cfg):
        state["inside"] = True
        try:
            yield
        finally:
            state["inside"] = False

    class Stop(Exception):
        pass

    real_sim = loop.supervisor_simulation

    def sim(cfg, im=None):
        state["sim"] = state["inside"]
        return real_sim(cfg, im)

    import robot.perception as perception_mod

    def corr(cfg):
        state["corr"] = state["inside"]
        raise Stop()

    monkeypatch.setattr(inst, "reading_models", spy)
    monkeypatch.setattr(loop, "supervisor_simulation", sim)
    monkeypatch.setattr(perception_mod, "correction_from_config", corr)
    import argparse

    p = argparse.ArgumentParser()
    run_cmd.add_arguments(p)
    args = p.parse_args(["--cycles", "1", "--out", str(tmp_path)])
    with pytest.raises(Stop):
        run_cmd.run(args, load_config(None))
    assert state["sim"] is True and state["corr"] is True
