"""robot/modelfiles/installed.py: refit --install keeps the previous set, --rollback restores it byte
for byte, and a reader of the set (the service at start) never sees half an install."""
import dataclasses
import shutil
import threading
from pathlib import Path

import numpy as np
import pytest

from tests.helpers.model_set import MODEL_FILES, copy_models, model_bytes

from robot.config import load_config, with_overrides
from robot.errors import BadInputError

ROOT = Path(__file__).resolve().parents[2]


def _cfg(models: Path):
    return with_overrides(load_config(None), {
        "forward": {"model": str(models / "fm.yaml")}, "correction": {"model": str(models / "correction.yaml")},
        "im": {"model": str(models / "im.npz")}})


@pytest.fixture
def models(tmp_path):
    """A copy of the shipped model set in a folder of its own."""
    return copy_models(tmp_path / "models")


@pytest.fixture
def new_set(tmp_path):
    """Another whole set, written by the model-file writers: every file differs from the shipped one."""
    from robot.modelfiles.correction import load_correction, save_correction
    from robot.modelfiles.fm import load_model, save_model
    from robot.modelfiles.im import load_im, save_im

    out = tmp_path / "new"
    out.mkdir()
    p, meta = load_model(ROOT / "models" / "fm.yaml")
    save_model(out / "fm.yaml", dataclasses.replace(p, step_m=p.step_m * 1.15), {}, {"source": "test"},
               correction_step=meta["correction_step"], tactile=meta["tactile"])
    c = load_correction(ROOT / "models" / "correction.yaml")[0]
    save_correction(out / "correction.yaml", dataclasses.replace(c, far=(c.far[0] * 1.01, *c.far[1:])))
    im, _ = load_im(ROOT / "models" / "im.npz")
    save_im(out / "im.npz", dataclasses.replace(im, betas=np.asarray(im.betas) * 1.01), {"fm_model": "models/fm.yaml"})
    shipped = model_bytes(ROOT / "models")
    assert all(model_bytes(out)[n] != shipped[n] for n in MODEL_FILES)
    return out


def test_install_keeps_the_previous_set_and_rollback_restores_it_byte_for_byte(models, new_set):
    from robot.modelfiles.installed import install, rollback

    cfg = _cfg(models)
    before = model_bytes(models)
    prev = install(cfg, new_set, {"why": "test"})
    assert prev == models / "previous"
    assert model_bytes(models) == model_bytes(new_set)
    assert model_bytes(prev) == before
    assert sorted(rollback(cfg)) == sorted(models / n for n in MODEL_FILES)
    assert model_bytes(models) == before
    assert sorted(p.name for p in models.iterdir()) == sorted(MODEL_FILES)       # no previous/, no staging left
    with pytest.raises(BadInputError, match="no previous model set"):
        rollback(cfg)


def test_a_second_install_keeps_the_set_it_replaced(models, new_set, tmp_path):
    from robot.modelfiles.installed import install, rollback

    cfg = _cfg(models)
    install(cfg, new_set)
    shutil.copytree(new_set, tmp_path / "third")
    with open(tmp_path / "third" / "fm.yaml", "a") as fh:
        fh.write("# third\n")
    install(cfg, tmp_path / "third")
    rollback(cfg)
    assert model_bytes(models) == model_bytes(new_set)


def test_rollback_refuses_a_previous_set_whose_files_changed(models, new_set):
    from robot.modelfiles.installed import install, rollback

    cfg = _cfg(models)
    install(cfg, new_set)
    with open(models / "previous" / "fm.yaml", "ab") as fh:
        fh.write(b"# edited\n")
    with pytest.raises(BadInputError, match="sha256"):
        rollback(cfg)
    assert model_bytes(models) == model_bytes(new_set)


def test_install_refuses_a_folder_without_the_whole_set(models, new_set):
    from robot.modelfiles.installed import install

    (new_set / "im.yaml").unlink()
    before = model_bytes(models)
    with pytest.raises(BadInputError, match="im.yaml missing"):
        install(_cfg(models), new_set)
    assert model_bytes(models) == before and not (models / "previous").exists()


def test_a_reader_never_sees_half_an_install(models, new_set):
    """While install renames its files into place, a reader of the set (reading_models, what the
    service holds while it loads its models at start) waits, then reads the new set whole; each file
    is at every moment the whole old or the whole new one."""
    from robot.modelfiles.installed import install, reading_models

    cfg = _cfg(models)
    new, old = model_bytes(new_set), model_bytes(models)
    seen, reader = {}, []

    def read():
        with reading_models(cfg):
            seen.update(model_bytes(models))

    def between(k):
        now = model_bytes(models)
        assert all(now[n] in (old[n], new[n]) for n in now)
        if k == 2:                                        # two files renamed, two to go
            assert sum(now[n] == new[n] for n in now) == 2
            t = threading.Thread(target=read)
            t.start()
            t.join(0.5)
            reader.append((t, t.is_alive()))

    install(cfg, new_set, between=between)
    (t, waited), = reader
    t.join(5)
    assert waited, "the reader did not wait for the install"
    assert seen == new


def test_an_install_waits_for_a_reader(models, new_set):
    from robot.modelfiles.installed import install, reading_models

    cfg = _cfg(models)
    done = threading.Event()
    with reading_models(cfg):
        t = threading.Thread(target=lambda: (install(cfg, new_set), done.set()))
        t.start()
        assert not done.wait(0.5)
        assert model_bytes(models) == model_bytes(ROOT / "models")
    t.join(10)
    assert done.is_set() and model_bytes(models) == model_bytes(new_set)


def test_a_file_a_running_reader_has_open_stays_whole(models, new_set):
    """Each file is renamed into place, never rewritten in place: a reader that opened the old file
    (a running service, part way through reading it) reads the whole old file to its end."""
    from robot.modelfiles.installed import install

    old = model_bytes(models)
    handles = {n: open(models / n, "rb") for n in MODEL_FILES}
    try:
        for n, fh in handles.items():
            fh.read(10)
        install(_cfg(models), new_set)
        for n, fh in handles.items():
            assert old[n][:10] + fh.read() == old[n], n
    finally:
        for fh in handles.values():
            fh.close()
    assert model_bytes(models) == model_bytes(new_set)
